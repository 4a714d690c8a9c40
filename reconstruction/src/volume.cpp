#include "ellipsis/recon/volume.h"

namespace ellipsis {

std::vector<double> Volume::cell_centres(double lo, double hi, int n) {
  std::vector<double> c(n);
  for (int i = 0; i < n; ++i) c[i] = lo + (i + 0.5) * (hi - lo) / n;
  return c;
}

}  // namespace ellipsis

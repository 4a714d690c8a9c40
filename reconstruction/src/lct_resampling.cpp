#include "ellipsis/recon/lct_resampling.h"

#include <algorithm>
#include <cmath>

namespace ellipsis {

LctResampling::LctResampling(int m) : m_m(m) {
  // In t-bin units (s = m t), v-bin i is the s-interval [sqrt(i m), sqrt((i + 1) m)) and A(i, j)
  // its overlap with [j, j + 1). Rows are built from their s-interval directly (double precision,
  // no accumulation across rows), so every column sums to 1 up to rounding.
  m_row_start.reserve(std::size_t(m) + 1);
  m_row_start.push_back(0);
  for (int i = 0; i < m; ++i) {
    const double a = std::sqrt(double(i) * m), b = std::sqrt(double(i + 1) * m);
    const int j_lo = int(std::floor(a)), j_hi = std::min(m - 1, int(std::ceil(b)) - 1);
    for (int j = j_lo; j <= j_hi; ++j) {
      const double overlap = std::min(b, double(j + 1)) - std::max(a, double(j));
      if (overlap > 0.0) {
        m_col.push_back(j);
        m_val.push_back(float(overlap));
      }
    }
    m_row_start.push_back(int(m_col.size()));
  }
}

void LctResampling::apply(const float* t, float* v) const {
  for (int i = 0; i < m_m; ++i) {
    float s = 0.0f;
    for (int k = m_row_start[i]; k < m_row_start[i + 1]; ++k) s += m_val[k] * t[m_col[k]];
    v[i] = s;
  }
}

void LctResampling::apply_transpose(const float* v, float* t) const {
  std::fill(t, t + m_m, 0.0f);
  for (int i = 0; i < m_m; ++i) {
    const float vi = v[i];
    for (int k = m_row_start[i]; k < m_row_start[i + 1]; ++k) t[m_col[k]] += m_val[k] * vi;
  }
}

double LctResampling::entry(int i, int j) const {
  if (i < 0 || i >= m_m) return 0.0;
  for (int k = m_row_start[i]; k < m_row_start[i + 1]; ++k)
    if (m_col[k] == j) return m_val[k];
  return 0.0;
}

}  // namespace ellipsis

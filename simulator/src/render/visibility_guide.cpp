// The visibility guide (visibility_guide.h): anchor lattice, one ray per (anchor, centroid),
// bilinear cells.
#include "ellipsis/render/visibility_guide.h"

#include <algorithm>

#include "ellipsis/core/parallel.h"
#include "ellipsis/scene/embree_scene.h"

namespace ellipsis {

namespace {

// Anchor positions along an axis of `len` points: 0, stride, 2 stride, ..., and len - 1.
std::vector<int> anchor_axis(int len, int stride) {
  std::vector<int> a;
  for (int i = 0; i < len - 1; i += stride) a.push_back(i);
  a.push_back(len - 1);
  return a;
}

// The anchor interval [a[k], a[k+1]] holding index i, and i's weight towards a[k+1].
void locate(const std::vector<int>& a, int i, int* k, double* w1) {
  if (a.size() < 2) {
    *k = 0;
    *w1 = 0.0;
    return;
  }
  const int j = int(std::upper_bound(a.begin(), a.end(), i) - a.begin()) - 1;
  *k = std::clamp(j, 0, int(a.size()) - 2);
  *w1 = std::clamp(double(i - a[*k]) / double(a[*k + 1] - a[*k]), 0.0, 1.0);
}

// An anchor's rays go to Embree this many at a time (bounds the per-thread buffers).
constexpr std::size_t kRayChunk = 4096;

// The lattice's stride for n targets within max_rays (capped at kGuideRayCap), 0 for no guide.
constexpr double kGuideRayCap = 5e7;  // one byte per ray
int lattice_stride(int nx, int ny, std::size_t n, double max_rays) {
  if (n == 0 || nx * ny < 1 || !(max_rays > 0)) return 0;
  max_rays = std::min(max_rays, kGuideRayCap);
  auto anchors = [&](int stride) {
    return double(anchor_axis(nx, stride).size()) * double(anchor_axis(ny, stride).size());
  };
  int stride = 1;
  while (stride < std::max(nx, ny) && anchors(stride) * double(n) > max_rays) ++stride;
  if (anchors(stride) * double(n) > 4 * max_rays) return 0;  // too many triangles for any lattice
  return stride;
}

}  // namespace

std::size_t VisibilityGuide::anchors(const SpotGrid& grid, std::size_t targets, double max_rays) {
  const int stride = lattice_stride(grid.nx, grid.ny, targets, max_rays);
  if (stride == 0) return 0;
  return anchor_axis(grid.nx, stride).size() * anchor_axis(grid.ny, stride).size();
}

VisibilityGuide::VisibilityGuide(const EmbreeScene& rays, const SpotGrid& grid,
                                 const std::vector<Vec3>& centroids,
                                 const std::vector<double>& diameters, double max_rays) {
  const std::size_t n = centroids.size();
  const int nx = grid.nx, ny = grid.ny;
  const int stride = lattice_stride(nx, ny, n, max_rays);
  if (stride == 0) return;
  const std::vector<int> ax = anchor_axis(nx, stride), ay = anchor_axis(ny, stride);
  const std::size_t na = ax.size() * ay.size();
  m_triangles = n;
  m_stride = stride;
  m_bits.assign(na * n, 0);
  // An anchor's rays go to Embree as a stream of single rays, a chunk at a time (the 940,544-
  // triangle bunny's scene setup 2.1-2.7 s against 2.4-3.2 s one ray per call; as coherent
  // packets along a Morton curve of the centroids, 2.7-3.4 s).
  parallel_for(na, [&](std::size_t a) {
    const Vec3& s = grid.spots[std::size_t(ax[a / ay.size()]) * ny + ay[a % ay.size()]].p;
    std::vector<std::uint32_t> targets;
    std::vector<Vec3> points;
    std::vector<std::uint8_t> seen;
    for (std::size_t f0 = 0; f0 < n; f0 += kRayChunk) {
      targets.clear();
      points.clear();
      for (std::size_t f = f0; f < std::min(n, f0 + kRayChunk); ++f) {
        // A triangle that is not small against its distance can be partly visible whatever its
        // centroid says (and the part in a given bin need not be the centroid's): no guidance.
        if (diameters[f] < kSmall * (centroids[f] - s).norm()) {
          targets.push_back(std::uint32_t(f));
          points.push_back(centroids[f]);
        } else {
          m_bits[a * n + f] = 1;
        }
      }
      seen.resize(targets.size());
      rays.visible_from(s, points.data(), points.size(), seen.data(),
                        EmbreeScene::Coherence::Incoherent);
      for (std::size_t j = 0; j < targets.size(); ++j) m_bits[a * n + targets[j]] = seen[j];
    }
  });
  build_near(ax.size(), ay.size());
  // Spot (ix, iy) is grid.spots[ix * ny + iy].
  m_cells.resize(grid.size());
  const std::uint32_t nay = std::uint32_t(ay.size());
  for (int ix = 0; ix < nx; ++ix) {
    int x0;
    double wx;
    locate(ax, ix, &x0, &wx);
    const int x1 = std::min(x0 + 1, int(ax.size()) - 1);
    for (int iy = 0; iy < ny; ++iy) {
      int y0;
      double wy;
      locate(ay, iy, &y0, &wy);
      const int y1 = std::min(y0 + 1, int(ay.size()) - 1);
      Cell& c = m_cells[std::size_t(ix) * ny + iy];
      c.anchor = {x0 * nay + y0, x1 * nay + y0, x0 * nay + y1, x1 * nay + y1};
      c.w = {(1 - wx) * (1 - wy), wx * (1 - wy), (1 - wx) * wy, wx * wy};
      c.block = std::uint32_t(x0) * nay + std::uint32_t(y0);
    }
  }
}

VisibilityGuide VisibilityGuide::subset(const std::vector<std::uint32_t>& ids) const {
  VisibilityGuide g;
  if (empty()) return g;
  g.m_triangles = ids.size();
  g.m_stride = m_stride;
  g.m_cells = m_cells;
  const auto gather = [&](const std::vector<std::uint8_t>& from, std::vector<std::uint8_t>* to) {
    const std::size_t rows = from.size() / m_triangles;
    to->resize(rows * ids.size());
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t j = 0; j < ids.size(); ++j)
        (*to)[r * ids.size() + j] = from[r * m_triangles + ids[j]];
  };
  gather(m_bits, &g.m_bits);
  gather(m_near, &g.m_near);
  return g;
}

// m_near for every anchor interval (x0, y0), indexed like its first anchor x0 * nay + y0: the OR of
// the bits of anchors x0 - 1 .. x0 + 2 by y0 - 1 .. y0 + 2 (clipped to the lattice).
void VisibilityGuide::build_near(std::size_t nax, std::size_t nay) {
  const std::size_t n = m_triangles;
  m_near.assign(nax * nay * n, 0);
  parallel_for(nax * nay, [&](std::size_t b) {
    const long x0 = long(b / nay), y0 = long(b % nay);
    std::uint8_t* out = &m_near[b * n];
    for (long x = std::max(0L, x0 - 1); x <= std::min(long(nax) - 1, x0 + 2); ++x)
      for (long y = std::max(0L, y0 - 1); y <= std::min(long(nay) - 1, y0 + 2); ++y) {
        const std::uint8_t* bits = &m_bits[(std::size_t(x) * nay + std::size_t(y)) * n];
        for (std::size_t f = 0; f < n; ++f) out[f] |= bits[f];
      }
  });
}

}  // namespace ellipsis

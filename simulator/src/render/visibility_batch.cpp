// A scan point's occlusion rays traced together (visibility_batch.h).
#include "ellipsis/render/visibility_batch.h"

#include <numeric>

namespace ellipsis {

void VisibilityBatch::resolve(const EmbreeScene& rays, const Vec3& l, const Vec3& s, bool one_leg,
                              double* sums) {
  const std::size_t n = m_pending.size();
  if (n == 0) return;
  m_points.resize(n);
  for (std::size_t i = 0; i < n; ++i) m_points[i] = m_pending[i].x;
  if (m_coherent) {
    m_order = m_curve.order(m_points.data(), n);
    for (std::size_t i = 0; i < n; ++i) m_points[i] = m_pending[m_order[i]].x;
  } else {
    m_order.resize(n);
    std::iota(m_order.begin(), m_order.end(), 0u);
  }
  const auto coherence =
      m_coherent ? EmbreeScene::Coherence::Coherent : EmbreeScene::Coherence::Incoherent;
  m_lit.resize(n);
  m_seen.resize(n);
  rays.visible_from(s, m_points.data(), n, m_lit.data(), coherence);
  for (std::size_t i = 0; i < n; ++i) m_seen[m_order[i]] = m_lit[i];
  if (!one_leg) {
    m_still.clear();
    for (std::size_t i = 0; i < n; ++i)
      if (m_lit[i]) m_still.push_back(m_order[i]);
    const std::size_t m = m_still.size();
    for (std::size_t j = 0; j < m; ++j) m_points[j] = m_pending[m_still[j]].x;
    rays.visible_from(l, m_points.data(), m, m_lit.data(), coherence);
    for (std::size_t j = 0; j < m; ++j) m_seen[m_still[j]] = m_lit[j];
  }
  for (std::size_t i = 0; i < n; ++i)
    if (m_seen[i]) sums[m_pending[i].bin] += m_pending[i].value;
  m_pending.clear();
}

}  // namespace ellipsis

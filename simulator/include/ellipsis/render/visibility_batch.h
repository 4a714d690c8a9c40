// The occlusion rays of a scan point's samples, traced together: every sample of a pair is seen
// from the same two wall spots, so its rays share their origins and Embree traces them as
// coherent packets (EmbreeScene::visible_from; 9 % less time than one ray at a time at 64
// samples per bin on the bunny, docs/bench.md). A sample's value is added to its bin's sum only
// once both legs are clear, in the order the samples were added: the sums are bit for bit those
// of testing each sample as it is drawn.
#pragma once

#include <cstdint>
#include <vector>

#include "ellipsis/geometry/triangle.h"
#include "ellipsis/scene/embree_scene.h"

namespace ellipsis {

class VisibilityBatch {
 public:
  // Samples held at most before the caller resolves them (bounds the memory at any sample count).
  static constexpr std::size_t kCapacity = 1024;

  void clear() { m_pending.clear(); }
  // A sample of bin `bin` (an index into the caller's sums) at x, worth `value` where visible.
  // True when the batch is full: resolve it before adding more.
  bool add(int bin, const Vec3& x, double value) {
    m_pending.push_back({bin, x, value});
    return m_pending.size() >= kCapacity;
  }
  // V(x, s), then V(l, x) for the samples s sees (not when one_leg: l = s, one ray in all), as
  // EmbreeScene::visible tests them; each visible sample's value is added to sums[bin]. Empties
  // the batch.
  void resolve(const EmbreeScene& rays, const Vec3& l, const Vec3& s, bool one_leg, double* sums);

 private:
  struct Pending {
    int bin;
    Vec3 x;
    double value;
  };
  std::vector<Pending> m_pending;
  std::vector<Vec3> m_points;
  std::vector<std::uint8_t> m_seen, m_lit;
  std::vector<std::uint32_t> m_still;  // the samples s sees, for the l leg
};

}  // namespace ellipsis

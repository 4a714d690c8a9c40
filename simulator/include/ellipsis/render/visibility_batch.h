// The occlusion rays of a scan point's samples, traced together: every sample of a pair is seen
// from the same two wall spots, so its rays share their origins and go to Embree as one stream
// (EmbreeScene::visible_from). A sample's value is added to its bin's sum only once both legs are
// clear, in the order the samples were added: the sums are bit for bit those of testing each
// sample as it is drawn, whatever order the rays are traced in.
// How they are traced depends on how densely the batch covers the scene. The samples come in bin
// order, so consecutive rays go to far-apart points; Embree's packets (its coherent mode) then
// cost about twice its single-ray stream (the incoherent mode). Where a batch holds many samples
// of few bins (a high sample count), its rays are dense enough that, ordered along a Morton curve
// of their end points, packets of neighbours share most of their traversal and beat the single
// rays (set_coherent; measured in docs/bench.md, "Occlusion rays").
#pragma once

#include <cstdint>
#include <vector>

#include "ellipsis/geometry/morton_order.h"
#include "ellipsis/geometry/triangle.h"
#include "ellipsis/scene/embree_scene.h"

namespace ellipsis {

class VisibilityBatch {
 public:
  // Samples held at most before the caller resolves them (bounds the memory at any sample count).
  static constexpr std::size_t kCapacity = 1024;

  void clear() { m_pending.clear(); }
  // Trace the rays along the curve as coherent packets (true) or in order as single rays (false,
  // the default). Either way every ray's answer is the same.
  void set_coherent(bool on) { m_coherent = on; }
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
  // The curve's grid: up to 8^4 = 4096 cells, four for each point of a full batch.
  static constexpr int kCurveBits = 4;

  std::vector<Pending> m_pending;
  bool m_coherent = false;
  MortonOrder m_curve{kCurveBits};
  std::vector<std::uint32_t> m_order;  // the order the rays are traced in
  std::vector<Vec3> m_points;
  std::vector<std::uint8_t> m_seen, m_lit;
  std::vector<std::uint32_t> m_still;  // the samples s sees, for the l leg, in tracing order
};

}  // namespace ellipsis

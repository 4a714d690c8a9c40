// Ray queries against the hidden scene through Embree 3: first hits (for path tracing and ground
// truth) and occlusion between two points (visibility of ellipsoidal connections). Embree works
// in single precision; callers keep positions in double and only ask Embree for t and the
// primitive.
#pragma once

#include <cstdint>
#include <memory>

#include "ellipsis/scene/scene.h"

namespace ellipsis {

struct RayHit {
  bool hit = false;
  double t = 0.0;          // distance along the unit direction
  std::uint32_t face = 0;  // index into Scene::faces
};

class EmbreeScene {
 public:
  explicit EmbreeScene(const Scene& scene);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // First hit along origin + t * dir (dir unit), t in (tnear, tfar).
  RayHit intersect(const Vec3& origin, const Vec3& dir, double tnear = 0.0,
                   double tfar = std::numeric_limits<double>::infinity()) const;

  // True if nothing lies strictly between `from` and `to`. The end points' own surfaces are
  // excluded by a relative margin (1e-5 of the distance, ~100x float rounding at the
  // scene's scale), so a point on a triangle is visible from outside it.
  bool visible(const Vec3& from, const Vec3& to) const;
  // How the rays of one visible_from call lie. Coherent: neighbours in the array point nearly the
  // same way (Embree traces them as packets, which pays only then); Incoherent: anything else.
  enum class Coherence { Incoherent, Coherent };
  // visible(from, to[i]) for i < n into out[i] (1 or 0), traced as one stream: the same rays as
  // visible(), bit for bit, in either mode.
  void visible_from(const Vec3& from, const Vec3* to, std::size_t n, std::uint8_t* out,
                    Coherence coherence) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace ellipsis

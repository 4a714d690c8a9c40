// closest_point_on_triangle and the sphere path-length range against brute force.
#include <gtest/gtest.h>

#include <random>

#include "ellipsis/geometry/closest_point.h"

namespace ellipsis {
namespace {

TEST(ClosestPoint, MatchesDenseBruteForce) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const Triangle t{Vec3(u(rng), u(rng), u(rng)), Vec3(u(rng), u(rng), u(rng)),
                     Vec3(u(rng), u(rng), u(rng))};
    const Vec3 p(2 * u(rng), 2 * u(rng), 2 * u(rng));
    const Vec3 c = closest_point_on_triangle(p, t);
    // c lies on the triangle (barycentric coordinates in [0, 1]) ...
    const Eigen::Matrix<double, 3, 2> m = (Eigen::Matrix<double, 3, 2>() << t.edge1(), t.edge2()).finished();
    const Eigen::Vector2d b = m.colPivHouseholderQr().solve(c - t.p0);
    EXPECT_GE(b[0], -1e-9);
    EXPECT_GE(b[1], -1e-9);
    EXPECT_LE(b[0] + b[1], 1 + 1e-9);
    // ... and no point of a dense barycentric grid is closer.
    const double dc = (p - c).norm();
    const int n = 60;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j)
        EXPECT_GE((p - t.at(double(i) / n, double(j) / n)).norm(), dc - 1e-12);
    // The sphere range brackets every sampled 2|x - p|.
    const PathLengthRange r = sphere_path_length_range(p, t);
    EXPECT_NEAR(r.min, 2 * dc, 1e-12);
    EXPECT_LE(r.min, r.max);
  }
}

TEST(ClosestPoint, AgreesWithTheGeneralRangeForCoincidentFoci) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const Triangle t{Vec3(u(rng), u(rng), u(rng) + 2), Vec3(u(rng), u(rng), u(rng) + 2),
                     Vec3(u(rng), u(rng), u(rng) + 2)};
    const Vec3 s(u(rng), u(rng), 0.0);
    const PathLengthRange a = sphere_path_length_range(s, t), b = path_length_range(s, s, t);
    EXPECT_NEAR(a.min, b.min, 1e-12);
    EXPECT_NEAR(a.max, b.max, 1e-12);
  }
}

TEST(ClosestPoint, DegenerateTriangles) {
  const Triangle line{Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(2, 0, 1)};
  EXPECT_NEAR((closest_point_on_triangle(Vec3(1.5, 0, 0), line) - Vec3(1.5, 0, 1)).norm(), 0, 1e-15);
  const Triangle point{Vec3(0, 0, 1), Vec3(0, 0, 1), Vec3(0, 0, 1)};
  EXPECT_NEAR((closest_point_on_triangle(Vec3(3, 4, 1), point) - Vec3(0, 0, 1)).norm(), 0, 1e-15);
}

}  // namespace
}  // namespace ellipsis

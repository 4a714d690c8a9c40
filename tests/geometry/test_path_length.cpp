// Exact path-length bounds over segments, triangles and boxes against brute force.
#include <gtest/gtest.h>

#include <random>

#include "geometry_test_util.h"

namespace ellipsis {
namespace {

TEST(PathLength, SegmentMinMatchesDenseSampling) {
  std::mt19937_64 rng(30);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 f1 = test::random_in_cube(rng, 1),
               f2 = (i % 5 == 0) ? f1 : test::random_in_cube(rng, 1);
    const Vec3 p = test::random_in_cube(rng, 1), q = test::random_in_cube(rng, 1);
    const double got = segment_path_length_min(f1, f2, p, q);
    double brute = 1e300;
    for (int k = 0; k <= 4000; ++k)
      brute = std::min(brute, path_length(f1, f2, p + (q - p) * (k / 4000.0)));
    ASSERT_LE(got, brute + 1e-12);
    ASSERT_GE(got, brute - 2.0 * (q - p).norm() / 4000.0);
  }
}

// Brute-force twin: dense barycentric grid plus random points; the exact min must never be above
// a sampled value and within the grid's Lipschitz slack (L is 2-Lipschitz) below the grid min.
TEST(PathLength, TriangleRangeMatchesBruteForce) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 600; ++i) {
    Triangle t{test::random_in_cube(rng, 1), test::random_in_cube(rng, 1),
               test::random_in_cube(rng, 1)};
    Vec3 f1 = test::random_in_cube(rng, 1.5), f2 = test::random_in_cube(rng, 1.5);
    if (i % 6 == 0) f2 = f1;
    if (i % 6 == 1) f1 = t.at(0.2, 0.3) + 1e-3 * t.normal();  // focus just above the face
    if (i % 6 == 2) {
      f1 = t.at(0.3, 0.3);
      f2 = t.at(0.1, 0.6);
    }                                                        // segment in the triangle
    if (i % 6 == 3) f2 = t.at(0.2, 0.2) - 0.5 * t.normal();  // crossing the face
    const PathLengthRange r = path_length_range(f1, f2, t);
    constexpr int kN = 200;
    double mn = 1e300, mx = 0.0;
    for (int a = 0; a <= kN; ++a) {
      for (int b = 0; a + b <= kN; ++b) {
        const double v = path_length(f1, f2, t.at(double(a) / kN, double(b) / kN));
        mn = std::min(mn, v);
        mx = std::max(mx, v);
      }
    }
    ASSERT_NEAR(r.max, mx, 1e-12);
    ASSERT_LE(r.min, mn + 1e-12) << i;
    ASSERT_GE(r.min, mn - 2.0 * t.diameter() / kN) << i;
    for (int k = 0; k < 200; ++k) {
      ASSERT_GE(path_length(f1, f2, t.at(u(rng) * 0.5, u(rng) * 0.5)), r.min - 1e-12);
    }
  }
}

// The range takes an edge's minimiser at a vertex as that vertex's value and evaluates every other
// minimiser once: the same bits as the minimum of L over path_length_minimisers' points, with the
// cross product given or computed, foci near and far (far foci put the edge minimisers at
// vertices, the case the shortcut serves).
TEST(PathLength, TriangleRangeIsTheMinimisersMinimumBitForBit) {
  std::mt19937_64 rng(36);
  int at_vertex = 0;
  for (int i = 0; i < 4000; ++i) {
    const Triangle t{test::random_in_cube(rng, 0.02), test::random_in_cube(rng, 0.02),
                     test::random_in_cube(rng, 0.02)};
    const double far = (i % 2 == 0) ? 1.0 : 0.02;
    const Vec3 f1 = test::random_in_cube(rng, far),
               f2 = (i % 7 == 0) ? t.p1 : test::random_in_cube(rng, far);
    Vec3 m[5];
    const int count = path_length_minimisers(f1, f2, t, m);
    PathLengthRange want;
    want.max =
        std::max({path_length(f1, f2, t.p0), path_length(f1, f2, t.p1), path_length(f1, f2, t.p2)});
    want.min = want.max;
    for (int k = 0; k < count; ++k) want.min = std::min(want.min, path_length(f1, f2, m[k]));
    for (int k = 0; k < 3; ++k) at_vertex += (m[k] == t.p0 || m[k] == t.p1 || m[k] == t.p2);
    const PathLengthRange got = path_length_range(f1, f2, t);
    const PathLengthRange given = path_length_range(f1, f2, t, t.accurate_cross());
    ASSERT_EQ(got.min, want.min) << i;
    ASSERT_EQ(got.max, want.max) << i;
    ASSERT_EQ(given.min, got.min) << i;
    ASSERT_EQ(given.max, got.max) << i;
  }
  EXPECT_GT(at_vertex, 4000);  // the vertex shortcut was taken, often
}

TEST(PathLength, BoxRangeMatchesBruteForce) {
  std::mt19937_64 rng(32);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 300; ++i) {
    Box3 b;
    b.extend(test::random_in_cube(rng, 1));
    b.extend(test::random_in_cube(rng, 1));
    const Vec3 f1 = test::random_in_cube(rng, 2),
               f2 = (i % 4 == 0) ? f1 : test::random_in_cube(rng, 2);
    const PathLengthRange r = path_length_range(f1, f2, b);
    const PathLengthRange fast = path_length_bounds_fast(f1, f2, b);
    double mn = 1e300, mx = 0.0;
    constexpr int kN = 40;
    for (int x = 0; x <= kN; ++x)
      for (int y = 0; y <= kN; ++y)
        for (int z = 0; z <= kN; ++z) {
          const Vec3 p = b.lo + (b.hi - b.lo).cwiseProduct(Vec3(x, y, z) / kN);
          const double v = path_length(f1, f2, p);
          mn = std::min(mn, v);
          mx = std::max(mx, v);
        }
    const double slack = 2.0 * (b.hi - b.lo).norm() / kN;
    ASSERT_NEAR(r.max, mx, 1e-12);
    ASSERT_LE(r.min, mn + 1e-12);
    ASSERT_GE(r.min, mn - slack);
    // The fast bounds contain the exact range, and equal it for the sphere.
    ASSERT_LE(fast.min, r.min + 1e-12);
    ASSERT_GE(fast.max, r.max - 1e-12);
    if (f1 == f2) {
      ASSERT_NEAR(fast.min, r.min, 1e-12);
      ASSERT_NEAR(fast.max, r.max, 1e-12);
    }
  }
}

}  // namespace
}  // namespace ellipsis

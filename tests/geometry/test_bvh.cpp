// The culling BVH: structure invariants and query == brute force on random scenes.
#include <gtest/gtest.h>

#include <algorithm>

#include <random>

#include "ellipsis/geometry/bvh_query.h"
#include "geometry_test_util.h"

namespace ellipsis {
namespace {

std::vector<Triangle> random_scene(std::mt19937_64& rng, int n, int kind) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Triangle> tris;
  tris.reserve(n);
  for (int i = 0; i < n; ++i) {
    Vec3 c = test::random_in_cube(rng, 1.0) + Vec3(0, 0, 1.5);
    if (kind == 1) c = Vec3(0.3 * std::round(3 * c.x()), 0.0, 1.0) + 1e-3 * c;  // clusters
    const double s = kind == 2 ? std::pow(10.0, -4.0 + 4.0 * u(rng)) : 0.05;
    Triangle t{c + s * test::random_in_cube(rng, 1), c + s * test::random_in_cube(rng, 1),
               c + s * test::random_in_cube(rng, 1)};
    if (i % 17 == 0) t.p2 = t.p1;  // degenerate ones too
    tris.push_back(t);
  }
  return tris;
}

void check_tree(const PathLengthBvh& bvh) {
  const auto& nodes = bvh.nodes();
  std::vector<int> seen(bvh.size(), 0);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const auto& nd = nodes[i];
    if (nd.count > 0) {
      for (uint32_t s = nd.offset; s < nd.offset + nd.count; ++s) {
        ++seen[bvh.order()[s]];
        const Box3 tb = Box3::of(bvh.slot_triangle(s));
        // The slot's cross product is its triangle's, bit for bit.
        ASSERT_TRUE(bvh.slot_cross(s) == bvh.slot_triangle(s).accurate_cross());
        ASSERT_TRUE((tb.lo.array() >= nd.box.lo.array()).all());
        ASSERT_TRUE((tb.hi.array() <= nd.box.hi.array()).all());
      }
    } else {
      for (uint32_t c : {static_cast<uint32_t>(i + 1), nd.offset}) {
        ASSERT_LT(c, nodes.size());
        ASSERT_TRUE((nodes[c].box.lo.array() >= nd.box.lo.array()).all());
        ASSERT_TRUE((nodes[c].box.hi.array() <= nd.box.hi.array()).all());
      }
    }
  }
  for (int s : seen) ASSERT_EQ(s, 1);
}

TEST(Bvh, TreeCoversEveryTriangleOnce) {
  std::mt19937_64 rng(40);
  for (int kind = 0; kind < 3; ++kind) {
    for (int n : {1, 5, 100, 5000}) check_tree(PathLengthBvh(random_scene(rng, n, kind)));
  }
  // Every triangle with the same centroid: the median fallback.
  std::vector<Triangle> same(50, Triangle{Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1)});
  check_tree(PathLengthBvh(same));
}

TEST(Bvh, QueryEqualsBruteForceOnRandomScenes) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<uint32_t> got, want, ids;
  std::vector<PathLengthRange> ranges;
  for (int kind = 0; kind < 3; ++kind) {
    const auto tris = random_scene(rng, 8000, kind);
    const PathLengthBvh bvh(tris);
    PathLengthQuery query(bvh);
    for (int p = 0; p < 12; ++p) {
      // Wall points (confocal and not), and foci inside the scene.
      Vec3 f1(2 * u(rng) - 1, 2 * u(rng) - 1, 0.0);
      Vec3 f2 = p % 3 == 0 ? f1 : Vec3(2 * u(rng) - 1, 2 * u(rng) - 1, 0.0);
      if (p % 5 == 4) f1 = tris[p].centroid();
      query.set_foci(f1, f2);
      for (int b = 0; b < 30; ++b) {
        const double t0 = (f2 - f1).norm() + 6.0 * u(rng);
        const double t1 = t0 + (b % 3 == 0 ? 1e-3 : 0.05 * u(rng));
        query.query(t0, t1, &got);
        brute_force_path_length_query(tris, f1, f2, t0, t1, query.margin(), &want);
        ASSERT_EQ(got, want) << "kind " << kind << " p " << p << " b " << b;
        // The unsorted form: the same set, each id with its exact range.
        query.query(t0, t1, &ids, &ranges);
        ASSERT_EQ(ids.size(), ranges.size());
        for (std::size_t i = 0; i < ids.size(); ++i) {
          const PathLengthRange r = query.triangle_range(ids[i]);
          ASSERT_EQ(ranges[i].min, r.min);
          ASSERT_EQ(ranges[i].max, r.max);
        }
        // With an accept filter: the unfiltered list (same order, same ranges) less the
        // rejected ids.
        const auto odd = [](uint32_t id) { return id % 3 != 0; };
        std::vector<uint32_t> fids;
        std::vector<PathLengthRange> franges;
        query.query(t0, t1, &fids, &franges, odd);
        std::size_t j = 0;
        for (std::size_t i = 0; i < ids.size(); ++i) {
          if (!odd(ids[i])) continue;
          ASSERT_LT(j, fids.size());
          ASSERT_EQ(fids[j], ids[i]);
          ASSERT_EQ(franges[j].min, ranges[i].min);
          ++j;
        }
        ASSERT_EQ(j, fids.size());
        std::sort(ids.begin(), ids.end());
        ASSERT_EQ(ids, want) << "kind " << kind << " p " << p << " b " << b;
      }
    }
  }
}

// A window holding the root's whole range takes the linear leaf scan, any other the traversal:
// both report leaf order (ascending slot), so the two paths agree on order as well as on the set.
TEST(Bvh, WholeWindowScanAndTraversalReportLeafOrder) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto tris = random_scene(rng, 5000, 0);
  const PathLengthBvh bvh(tris);
  PathLengthQuery query(bvh);
  std::vector<uint32_t> ids, want;
  std::vector<PathLengthRange> ranges;
  for (int p = 0; p < 6; ++p) {
    const Vec3 f1(2 * u(rng) - 1, 2 * u(rng) - 1, 0.0);
    const Vec3 f2 = p % 2 == 0 ? f1 : Vec3(2 * u(rng) - 1, 2 * u(rng) - 1, 0.0);
    query.set_foci(f1, f2);
    const PathLengthRange root = path_length_bounds_fast(f1, f2, bvh.bounds());
    // Whole window (scan), then windows cutting the scene (traversal).
    const std::pair<double, double> windows[] = {{root.min - 1e-3, root.max + 1e-3},
                                                 {root.min, 0.5 * (root.min + root.max)},
                                                 {0.5 * (root.min + root.max), root.max + 1.0}};
    for (const auto& [t0, t1] : windows) {
      query.query_slots(t0, t1, &ids, &ranges, [](uint32_t) { return true; });
      for (std::size_t i = 1; i < ids.size(); ++i) ASSERT_LT(ids[i - 1], ids[i]);
      for (std::size_t i = 0; i < ids.size(); ++i) {  // the cached range is the exact one
        const PathLengthRange exact = query.exact_slot_range(ids[i]);
        ASSERT_EQ(ranges[i].min, exact.min);
        ASSERT_EQ(ranges[i].max, exact.max);
        ids[i] = bvh.order()[ids[i]];
      }
      brute_force_path_length_query(tris, f1, f2, t0, t1, query.margin(), &want);
      std::sort(ids.begin(), ids.end());
      ASSERT_EQ(ids, want) << "p " << p << " window [" << t0 << ", " << t1 << "]";
    }
    // The slot filter sees slots: keeping the even slots keeps exactly their triangles.
    query.query_slots(root.min - 1e-3, root.max + 1e-3, &ids, &ranges,
                      [](uint32_t slot) { return slot % 2 == 0; });
    for (const uint32_t slot : ids) ASSERT_EQ(slot % 2, 0u);
    std::size_t even_with_range = 0;
    for (uint32_t s = 0; s < bvh.size(); s += 2)
      even_with_range +=
          query.triangle_range(bvh.order()[s])
              .meets(root.min - 1e-3 - query.margin(), root.max + 1e-3 + query.margin());
    ASSERT_EQ(ids.size(), even_with_range);
  }
}

TEST(Bvh, IndexedMeshAcrossFociSwitches) {
  std::vector<Vec3> v;
  std::vector<std::array<uint32_t, 3>> idx;
  constexpr int kN = 40;  // a 40 x 40 grid mesh of a tilted quad
  for (int j = 0; j <= kN; ++j)
    for (int i = 0; i <= kN; ++i)
      v.emplace_back(-0.5 + double(i) / kN, -0.5 + double(j) / kN, 0.8 + 0.3 * i / kN);
  for (int j = 0; j < kN; ++j)
    for (int i = 0; i < kN; ++i) {
      const uint32_t a = j * (kN + 1) + i;
      idx.push_back({a, a + 1, a + kN + 2});
      idx.push_back({a, a + kN + 2, a + kN + 1});
    }
  const PathLengthBvh bvh = PathLengthBvh::from_mesh(v, idx);
  ASSERT_EQ(bvh.size(), idx.size());
  PathLengthQuery q(bvh);
  std::vector<uint32_t> got, want;
  const Vec3 a(0.1, 0.2, 0.0), b(-0.3, 0.1, 0.0);
  for (int rep = 0; rep < 3; ++rep) {
    for (const Vec3& f : {a, b}) {  // switching back and forth: each pair of foci its own set
      q.set_foci(f, f);
      q.query(2.0, 2.05, &got);
      brute_force_path_length_query(bvh.triangles(), f, f, 2.0, 2.05, q.margin(), &want);
      ASSERT_EQ(got, want);
      ASSERT_FALSE(got.empty());
      for (uint32_t id : got) {
        const PathLengthRange r = q.triangle_range(id);
        ASSERT_TRUE(r.meets(2.0 - q.margin(), 2.05 + q.margin()));
      }
    }
  }
  PathLengthQuery fresh(bvh);
  fresh.query(0.0, 10.0, &got);  // no foci set yet: nothing, no crash
  EXPECT_TRUE(got.empty());
}

}  // namespace
}  // namespace ellipsis

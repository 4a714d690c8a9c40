// `ellipsis render` and `ellipsis info` with paths beyond three bounces: per-order sibling files
// with the capture's key set, the energy per order, and the summary's word on exact zeros.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "apps/cli_runner.h"
#include "apps/h5_keys.h"
#include "ellipsis/io/capture_file.h"
#include "ellipsis/io/scene_info.h"

namespace ellipsis {
namespace {

namespace fs = std::filesystem;
using test::run_ellipsis;

fs::path fresh_dir(const std::string& name) { return test::fresh_temp_dir("ellipsis_cli_" + name); }

using test::root_keys;

const char* kCorner =
    "scene: {objects: [{shape: quad, size: [0.5, 0.5], position: [0, 0, 0.6]},"
    " {shape: quad, size: [0.5, 0.5], position: [0.25, 0, 0.35], rotation: [0, 90, 0]}]}\n"
    "capture: {grid: [3, 3], extent: [0.3, 0.3]}\n"
    "time: {bins: 48, bin_width: 0.05, start: 0.5}\n"
    "render: {method: pathtrace, samples: 2000, max_bounces: 4}\n"
    "output: {path: out/corner.h5, per_order: true, previews: false}\n"
    "ground_truth: {enabled: false}\n";

TEST(CliOrders, PerOrderFilesBesideTheSumWithTheSameKeys) {
  const fs::path d = fresh_dir("orders");
  std::ofstream(d / "corner.yaml") << kCorner;
  const auto r = run_ellipsis("render corner.yaml --quiet", d);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("orders 3-4"), std::string::npos) << r.err;
  const fs::path sum = d / "out/corner.h5", o3 = d / "out/corner.order3.h5", o4 = d / "out/corner.order4.h5";
  ASSERT_TRUE(fs::exists(o3));
  ASSERT_TRUE(fs::exists(o4));
  EXPECT_EQ(root_keys(o3), root_keys(sum));
  EXPECT_EQ(root_keys(o4), root_keys(sum));
  EXPECT_EQ(root_keys(sum).size(), 15u);
  const Capture cs = read_capture(sum), c3 = read_capture(o3), c4 = read_capture(o4);
  for (std::size_t i = 0; i < cs.H.size(); ++i)
    ASSERT_NEAR(cs.H[i], c3.H[i] + c4.H[i], 1e-6 * cs.H[i] + 1e-30) << i;
  EXPECT_EQ(stored_order(c4.scene_info), 4);
  EXPECT_EQ(tal_scene_info_problem(c4.scene_info), "");
  const auto energy = stored_order_energy(cs.scene_info);
  ASSERT_EQ(energy.size(), 2u);
  EXPECT_EQ(energy[1].first, 4);
  EXPECT_GT(energy[1].second, 0.0);

  const auto info = run_ellipsis("info out/corner.h5", d);
  ASSERT_EQ(info.status, 0) << info.err;
  EXPECT_NE(info.out.find("order 3:"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("order 4:"), std::string::npos) << info.out;
  const auto info4 = run_ellipsis("info out/corner.order4.h5", d);
  EXPECT_NE(info4.out.find("order:        4"), std::string::npos) << info4.out;
  fs::remove_all(d);
}

TEST(CliOrders, ConvexSceneSummarySaysHigherOrdersAreExactlyZero) {
  const fs::path d = fresh_dir("convex");
  std::ofstream(d / "box.yaml")
      << "scene: {objects: [{shape: box, size: [0.2, 0.2, 0.2], position: [0, 0, 0.5]}]}\n"
         "capture: {grid: [2, 2]}\ntime: {bins: 32, bin_width: 0.05, start: 0.6}\n"
         "render: {method: pathtrace, samples: 200, max_bounces: 5}\n"
         "output: {path: box.h5, previews: false}\nground_truth: {enabled: false}\n";
  const auto r = run_ellipsis("render box.yaml --quiet", d);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("orders above 3 exactly 0, not sampled: no interreflection in one convex object"),
            std::string::npos)
      << r.err;
  // A located error for an impossible filter, and nothing written.
  const auto bad = run_ellipsis("render box.yaml --quiet --set 'render.bounces=[5, 4]' -o bad.h5", d);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("min exceeds max"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(d / "bad.h5"));
  fs::remove_all(d);
}

}  // namespace
}  // namespace ellipsis

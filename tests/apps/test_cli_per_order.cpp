// One output per bounce order from the command line (docs/path_orders.md "What is written"):
// `ellipsis convert` of a tal capture to the Zaragoza layout takes its per-order siblings onto
// the bounce axis (slice n - 2 = order n) and refuses siblings that are not the capture's parts;
// an exhaustive render streams every order to its own file, the files summing to the capture.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cfloat>
#include <cmath>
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

fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("ellipsis_per_order_" + name + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

using test::root_keys;

// The Zaragoza file's `data` as stored (C order as h5py sees it) and its shape.
std::vector<float> zaragoza_data(const fs::path& path, std::vector<hsize_t>& dims) {
  std::vector<float> out;
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return out;
  const hid_t d = H5Dopen2(f, "data", H5P_DEFAULT);
  const hid_t space = H5Dget_space(d);
  dims.assign(std::size_t(H5Sget_simple_extent_ndims(space)), 0);
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  std::size_t n = 1;
  for (hsize_t v : dims) n *= v;
  out.resize(n);
  H5Dread(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
  return out;
}

// Bounce slice b of `data` (axis 2 of (colours, T, B, ...)), in stored order.
std::vector<float> slice(const std::vector<float>& data, const std::vector<hsize_t>& dims,
                         hsize_t b) {
  std::size_t inner = 1;
  for (std::size_t i = 3; i < dims.size(); ++i) inner *= std::size_t(dims[i]);
  std::vector<float> out;
  for (hsize_t t = 0; t < dims[1]; ++t) {
    const auto from = data.begin() + std::ptrdiff_t((t * dims[2] + b) * inner);
    out.insert(out.end(), from, from + std::ptrdiff_t(inner));
  }
  return out;
}

double energy(const std::vector<float>& v) {
  double e = 0.0;
  for (float x : v) e += x;
  return e;
}

// The capture is the sum of the orders within float32 rounding (each file rounds its own value).
void expect_sum_of_orders(const Capture& total, const std::vector<Capture>& orders) {
  for (std::size_t j = 0; j < total.H.size(); ++j) {
    double sum = 0.0, magnitude = std::fabs(total.H[j]);
    for (const Capture& o : orders) {
      sum += o.H[j];
      magnitude += std::fabs(o.H[j]);
    }
    ASSERT_LE(std::fabs(sum - total.H[j]), FLT_EPSILON * magnitude + 1e-40) << j;
  }
}

// Two perpendicular quads (a corner interreflects: orders 4 and 5 carry signal).
const char* kCorner =
    "scene: {objects: [{shape: quad, size: [0.5, 0.5], position: [0, 0, 0.6]},"
    " {shape: quad, size: [0.5, 0.5], position: [0.25, 0, 0.35], rotation: [0, 90, 0]}]}\n"
    "time: {bins: 12, bin_width: 0.2, start: 0.5}\n"
    "ground_truth: {enabled: false}\n";

TEST(CliPerOrder, ConvertPutsTheSiblingsOnTheZaragozaBounceAxis) {
  const fs::path d = fresh_dir("convert");
  std::ofstream(d / "corner.yaml")
      << kCorner << "capture: {grid: [4, 4], extent: [0.3, 0.3]}\n"
      << "render: {method: pathtrace, samples: 1500, max_bounces: 5}\n"
      << "output: {path: corner.h5, per_order: true, previews: false}\n";
  ASSERT_EQ(run_ellipsis("render corner.yaml --quiet", d).status, 0);
  const auto c = run_ellipsis("convert corner.h5 corner.hdf5", d);
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_NE(c.err.find("orders 3-5 on the bounce axis"), std::string::npos) << c.err;

  // (colours, T, bounces, Sy, Sx): slice 0 empty, slice n - 2 = order n, shifted by the device
  // legs exactly as the order's own file is when converted alone (no siblings: one slice).
  std::vector<hsize_t> dims;
  const std::vector<float> data = zaragoza_data(d / "corner.hdf5", dims);
  ASSERT_EQ(dims.size(), 5u);
  EXPECT_EQ(dims[2], 4u);
  EXPECT_EQ(energy(slice(data, dims, 0)), 0.0);
  for (int n = 3; n <= 5; ++n) {
    const std::string name = "corner.order" + std::to_string(n);
    ASSERT_EQ(run_ellipsis("convert --quiet " + name + ".h5 " + name + ".hdf5", d).status, 0);
    std::vector<hsize_t> alone_dims;
    const std::vector<float> alone = zaragoza_data(d / (name + ".hdf5"), alone_dims);
    ASSERT_EQ(alone_dims[2], 1u);
    const std::vector<float> s = slice(data, dims, hsize_t(n - 2));
    EXPECT_EQ(s, alone) << "order " << n;
    // The shifts keep each order's energy.
    const double e = energy(read_capture(d / (name + ".h5")).H);
    EXPECT_GT(e, 0.0) << n;
    EXPECT_NEAR(energy(s), e, 1e-5 * e) << n;
  }
  // The reader sums the slices back to the capture's energy.
  const double total = energy(read_capture(d / "corner.h5").H);
  EXPECT_NEAR(energy(read_capture(d / "corner.hdf5").H), total, 1e-5 * total);
  fs::remove_all(d);
}

TEST(CliPerOrder, ConvertRefusesSiblingsThatDoNotBelong) {
  const fs::path d = fresh_dir("refuse");
  std::ofstream(d / "corner.yaml")
      << kCorner << "capture: {grid: [4, 4], extent: [0.3, 0.3]}\n"
      << "render: {method: pathtrace, samples: 300, max_bounces: 5}\n"
      << "output: {path: corner.h5, per_order: true, previews: false}\n";
  ASSERT_EQ(run_ellipsis("render corner.yaml --quiet", d).status, 0);
  // The same scene with another seed (same header, other values) and with other bins.
  ASSERT_EQ(run_ellipsis("render corner.yaml --quiet --set render.seed=9 -o seed9.h5", d).status,
            0);
  ASSERT_EQ(run_ellipsis("render corner.yaml --quiet --set time.bins=13 -o bins13.h5", d).status,
            0);
  const fs::path o4 = d / "corner.order4.h5";
  auto refused = [&](const std::string& what, const std::string& names) {
    const auto r = run_ellipsis("convert corner.h5 corner.hdf5", d);
    EXPECT_EQ(r.status, 2) << what << ": " << r.err;
    EXPECT_NE(r.err.find(names), std::string::npos) << what << ": " << r.err;
    EXPECT_FALSE(fs::exists(d / "corner.hdf5")) << what;
  };
  fs::copy_file(d / "bins13.order4.h5", o4, fs::copy_options::overwrite_existing);
  refused("other bins", "corner.order4.h5");
  fs::copy_file(d / "seed9.order4.h5", o4, fs::copy_options::overwrite_existing);
  refused("another render's order", "do not sum");
  fs::copy_file(d / "corner.order3.h5", o4, fs::copy_options::overwrite_existing);
  refused("another order's file", "says order 3");
  fs::remove(o4);
  refused("a gap", "corner.order4.h5");

  // Without siblings: today's conversion, the sum in the one slice.
  fs::remove(d / "corner.order3.h5");
  fs::remove(d / "corner.order5.h5");
  const auto r = run_ellipsis("convert corner.h5 corner.hdf5", d);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("bounce axis"), std::string::npos) << r.err;
  std::vector<hsize_t> dims;
  zaragoza_data(d / "corner.hdf5", dims);
  ASSERT_EQ(dims.size(), 5u);
  EXPECT_EQ(dims[2], 1u);
  fs::remove_all(d);
}

TEST(CliPerOrder, ExhaustiveRenderStreamsEveryOrderToItsOwnFile) {
  const fs::path d = fresh_dir("exhaustive");
  std::ofstream(d / "corner.yaml")
      << kCorner
      << "capture: {mode: exhaustive, grid: [2, 2], extent: [0.3, 0.3], laser_grid: [2, 2],"
         " laser_extent: [0.3, 0.3]}\n"
      << "render: {method: pathtrace, samples: 1500, max_bounces: 4}\n"
      << "output: {path: out/corner.h5, per_order: true, previews: false}\n";
  const auto r = run_ellipsis("render corner.yaml --quiet", d);
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path sum = d / "out/corner.h5", o3 = d / "out/corner.order3.h5",
                 o4 = d / "out/corner.order4.h5";
  EXPECT_NE(r.out.find(o4.filename().string()), std::string::npos) << r.out;  // listed as written
  ASSERT_TRUE(fs::exists(o3));
  ASSERT_TRUE(fs::exists(o4));
  EXPECT_EQ(root_keys(o3), root_keys(sum));
  EXPECT_EQ(root_keys(o4), root_keys(sum));
  const Capture cs = read_capture(sum), c3 = read_capture(o3), c4 = read_capture(o4);
  EXPECT_EQ(cs.mode, CaptureMode::Exhaustive);
  EXPECT_EQ(c4.mode, CaptureMode::Exhaustive);
  EXPECT_EQ(cs.pairs(), 16u);
  EXPECT_EQ(stored_order(c3.scene_info), 3);
  EXPECT_EQ(stored_order(c4.scene_info), 4);
  EXPECT_EQ(tal_scene_info_problem(c4.scene_info), "");
  expect_sum_of_orders(cs, {c3, c4});
  EXPECT_GT(energy(c4.H), 0.0);
  EXPECT_GT(energy(c3.H), energy(c4.H));

  // The rank-7 Zaragoza layout of it: orders 3 and 4 in slices 1 and 2 of six.
  ASSERT_EQ(run_ellipsis("convert out/corner.h5 corner.hdf5", d).status, 0);
  std::vector<hsize_t> dims;
  const std::vector<float> data = zaragoza_data(d / "corner.hdf5", dims);
  ASSERT_EQ(dims.size(), 7u);
  ASSERT_EQ(dims[2], 6u);
  for (hsize_t b : {0, 3, 4, 5}) EXPECT_EQ(energy(slice(data, dims, b)), 0.0) << b;
  EXPECT_NEAR(energy(slice(data, dims, 1)), energy(c3.H), 1e-5 * energy(c3.H));
  EXPECT_NEAR(energy(slice(data, dims, 2)), energy(c4.H), 1e-5 * energy(c4.H));
  fs::remove_all(d);
}

// A failure at the end (order 4's file cannot be put in place: a non-empty directory holds its
// name) leaves none of the files, not the sum nor order 3, which were already renamed.
TEST(CliPerOrder, ExhaustiveFailureLeavesNoneOfTheFiles) {
  const fs::path d = fresh_dir("exhaustive_fail");
  std::ofstream(d / "corner.yaml")
      << kCorner
      << "capture: {mode: exhaustive, grid: [2, 2], extent: [0.3, 0.3], laser_grid: [2, 2],"
         " laser_extent: [0.3, 0.3]}\n"
      << "render: {method: pathtrace, samples: 100, max_bounces: 4}\n"
      << "output: {path: corner.h5, per_order: true, previews: false}\n";
  fs::create_directories(d / "corner.order4.h5" / "keep");
  const auto r = run_ellipsis("render corner.yaml --quiet", d);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("corner.order4.h5"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "corner.h5"));
  EXPECT_FALSE(fs::exists(d / "corner.order3.h5"));
  std::size_t entries = 0;  // corner.yaml and the directory: no temporary left
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++entries;
  EXPECT_EQ(entries, 2u);
  fs::remove_all(d);
}

}  // namespace
}  // namespace ellipsis

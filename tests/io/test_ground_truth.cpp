#include "ellipsis/io/ground_truth.h"

#include <gtest/gtest.h>

#include "ellipsis/core/error.h"
#include "io_test_util.h"
#include "raw_hdf5.h"

namespace ellipsis {
namespace {

using GroundTruthTest = test::ScratchDir;

GroundTruth make_gt(int nx, int ny) {
  GroundTruth gt;
  gt.nx = nx, gt.ny = ny, gt.extent_x = 1.0, gt.extent_y = 0.75;
  gt.depth.assign(std::size_t(nx) * ny, -1.0f);
  gt.normal.assign(std::size_t(nx) * ny * 3, 0.0f);
  for (int ix = 0; ix < nx; ++ix)
    for (int iy = 0; iy < ny; ++iy)
      if ((ix + iy) % 3 != 0) {
        const std::size_t p = std::size_t(ix) * ny + iy;
        gt.depth[p] = 0.5f + 0.01f * float(ix) + 0.001f * float(iy);
        gt.normal[p * 3 + 0] = 0.6f;
        gt.normal[p * 3 + 2] = -0.8f;
      }
  return gt;
}

TEST(GroundTruthPath, SidecarName) {
  EXPECT_EQ(ground_truth_path("a/b/render.h5"), std::filesystem::path("a/b/render.gt.h5"));
  EXPECT_EQ(ground_truth_path("out.hdf5"), std::filesystem::path("out.gt.hdf5"));
}

TEST_F(GroundTruthTest, RoundTripIsExactAndKeysAreDocumented) {
  const GroundTruth gt = make_gt(6, 4);
  const auto path = dir() / "render.gt.h5";
  write_ground_truth(gt, path);
  const GroundTruth r = read_ground_truth(path);
  EXPECT_EQ(r.nx, 6);
  EXPECT_EQ(r.ny, 4);
  EXPECT_EQ(r.extent_x, 1.0);
  EXPECT_EQ(r.extent_y, 0.75);
  EXPECT_EQ(r.depth, gt.depth);
  EXPECT_EQ(r.normal, gt.normal);
  const test::RawH5 f = test::RawH5::open(path);
  EXPECT_EQ(f.dims("depth"), (std::vector<hsize_t>{6, 4}));
  EXPECT_EQ(f.dims("normal"), (std::vector<hsize_t>{6, 4, 3}));
  const std::vector<float> x = f.read_floats("x"), y = f.read_floats("y");
  ASSERT_EQ(x.size(), 6u);
  ASSERT_EQ(y.size(), 4u);
  EXPECT_FLOAT_EQ(x[0], float(-0.5 + 0.5 / 6));
  EXPECT_FLOAT_EQ(y[3], float(0.375 - 0.375 / 4));
}

TEST_F(GroundTruthTest, OneWideGridKeepsItsExtent) {
  GroundTruth gt = make_gt(1, 3);
  const auto path = dir() / "thin.gt.h5";
  write_ground_truth(gt, path);
  EXPECT_EQ(read_ground_truth(path).extent_x, 1.0);
}

TEST_F(GroundTruthTest, MalformedFilesAreInputErrors) {
  const auto bad = dir() / "bad.gt.h5";
  {
    test::RawH5 f = test::RawH5::create(bad);
    f.floats("depth", {2, 2}, {1, 1, 1, 1});
    f.floats("normal", {2, 3, 3}, std::vector<float>(18, 0.0f));
    f.floats("x", {2}, {-0.25f, 0.25f});
    f.floats("y", {2}, {-0.25f, 0.25f});
  }
  try {
    read_ground_truth(bad);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("normal"), std::string::npos);
  }
  EXPECT_THROW(read_ground_truth(dir() / "missing.gt.h5"), InputError);
  GroundTruth nan = make_gt(2, 2);
  nan.depth[1] = std::nanf("");
  EXPECT_THROW(write_ground_truth(nan, dir() / "nan.gt.h5"), RuntimeError);
  EXPECT_FALSE(std::filesystem::exists(dir() / "nan.gt.h5"));
}

}  // namespace
}  // namespace ellipsis

// f-k migration: option parsing, point-scatterer localisation (with zero and non-zero t_start).
#include <gtest/gtest.h>

#include <cmath>

#include "ellipsis/core/error.h"
#include "ellipsis/recon/fk.h"
#include "synthetic_capture.h"
#include "test_lct_common.h"

namespace ellipsis {
namespace {

TEST(FkOptions, DefaultsAndParsing) {
  EXPECT_EQ(default_fk_options("stanford").falloff, DepthWeight::Z2);
  EXPECT_EQ(default_fk_options("ellipsis").falloff, DepthWeight::Z2);
  FkOptions o;
  auto doc = ConfigDocument::load_string("fk: {falloff: z4}", "t");
  parse_fk_options(ConfigNode::root(doc).child("fk"), o);
  EXPECT_EQ(o.falloff, DepthWeight::Z4);
  auto bad = ConfigDocument::load_string("fk: {falloff: r4}", "t");
  EXPECT_THROW(parse_fk_options(ConfigNode::root(bad).child("fk"), o), ConfigError);
  auto unknown = ConfigDocument::load_string("fk: {stolt: linear}", "t");
  EXPECT_THROW(parse_fk_options(ConfigNode::root(unknown).child("fk"), o), ConfigError);
}

TEST(Fk, PointScattererPeakWithinOneVoxel) {
  const Vec3 p(-0.11, 0.07, 0.55);
  for (double t_start : {0.0, 0.6, 0.6043}) {
    Capture c = test::empty_capture(32, 0.8, 256 - int(t_start / 0.008), 0.008, t_start);
    test::add_point(c, p);
    const Volume v = fk_reconstruct(c, FkOptions{});
    const test::VoxelPeak pk = test::volume_peak(v);
    EXPECT_NEAR(pk.x, p.x(), test::axis_step(v.x) * 1.01) << t_start;
    EXPECT_NEAR(pk.y, p.y(), test::axis_step(v.y) * 1.01) << t_start;
    EXPECT_NEAR(pk.z, p.z(), test::axis_step(v.z) * 1.01) << t_start;
    for (float a : v.data) ASSERT_TRUE(std::isfinite(a) && a >= 0.0f);
  }
}

}  // namespace
}  // namespace ellipsis

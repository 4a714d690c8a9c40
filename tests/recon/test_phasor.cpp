// Phasor fields: option parsing, point-scatterer localisation (with zero and non-zero t_start).
#include <gtest/gtest.h>

#include <cmath>

#include "ellipsis/core/error.h"
#include "ellipsis/recon/phasor.h"
#include "synthetic_capture.h"
#include "test_lct_common.h"

namespace ellipsis {
namespace {

TEST(PhasorOptions, DefaultsAndParsing) {
  const PhasorOptions d = default_phasor_options("stanford");
  EXPECT_EQ(d.wavelength, 0.0);
  EXPECT_EQ(d.cycles, 5.0);
  EXPECT_EQ(d.falloff, DepthWeight::None);
  PhasorOptions o;
  auto doc = ConfigDocument::load_string("pf: {wavelength: 0.05, cycles: 4, falloff: z2}", "t");
  parse_phasor_options(ConfigNode::root(doc).child("pf"), o);
  EXPECT_DOUBLE_EQ(o.wavelength, 0.05);
  EXPECT_DOUBLE_EQ(o.cycles, 4.0);
  EXPECT_EQ(o.falloff, DepthWeight::Z2);
  auto bad = ConfigDocument::load_string("pf: {cycles: -2}", "t");
  EXPECT_THROW(parse_phasor_options(ConfigNode::root(bad).child("pf"), o), ConfigError);
  auto unknown = ConfigDocument::load_string("pf: {sigma: 2}", "t");
  EXPECT_THROW(parse_phasor_options(ConfigNode::root(unknown).child("pf"), o), ConfigError);
}

TEST(Phasor, PointScattererPeakWithinOneVoxel) {
  const Vec3 p(0.05, 0.12, 0.58);
  for (double t_start : {0.0, 0.6, 0.6043}) {
    // 48 x 48 over 0.6 m: the default wavelength (4 x 12.5 mm) resolves the point to ~2 cm.
    Capture c = test::empty_capture(48, 0.6, 256 - int(t_start / 0.008), 0.008, t_start);
    test::add_point(c, p);
    const Volume v = phasor_reconstruct(c, PhasorOptions{});
    const test::VoxelPeak pk = test::volume_peak(v);
    EXPECT_NEAR(pk.x, p.x(), test::axis_step(v.x) * 1.01) << t_start;
    EXPECT_NEAR(pk.y, p.y(), test::axis_step(v.y) * 1.01) << t_start;
    EXPECT_NEAR(pk.z, p.z(), test::axis_step(v.z) * 1.01) << t_start;
    for (float a : v.data) ASSERT_TRUE(std::isfinite(a) && a >= 0.0f);
  }
}

TEST(Phasor, RejectsUnresolvedWavelength) {
  Capture c = test::empty_capture(8, 0.5, 64, 0.01);
  PhasorOptions o;
  o.wavelength = 0.015;  // below 2 bin widths
  EXPECT_THROW(phasor_reconstruct(c, o), InputError);
}

}  // namespace
}  // namespace ellipsis

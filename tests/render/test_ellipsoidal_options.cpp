// The ellipsoidal estimator's own keys (render/ellipsoidal_options.cpp): parsed through the
// estimator options registry with the rest of the render section, their defaults, their
// round trip through the resolved config, and located errors.
#include <gtest/gtest.h>

#include "ellipsis/render/ellipsoidal_options.h"
#include "ellipsis/scene/render_config.h"
#include "scene/config_test_util.h"

namespace ellipsis {
namespace {

RenderConfig parse(const std::string& text) {
  return test::parse_config(text);
}
std::string config_error(const std::string& text) {
  return test::config_error_of(text);
}

TEST(EllipsoidalOptions, SamplingKeys) {
  const RenderConfig d = parse("");
  EXPECT_EQ(ellipsoidal_options(d).allocation, EllipsoidalOptions::Allocation::Deviation);
  EXPECT_EQ(ellipsoidal_options(d).guide_rays, 1500000);
  EXPECT_EQ(ellipsoidal_options(d).cluster_above, 65536);
  EXPECT_EQ(ellipsoidal_options(parse("render: {cluster_above: 0}\n")).cluster_above, 0);
  EXPECT_EQ(
      ellipsoidal_options(parse(to_yaml(parse("render: {cluster_above: 5}\n")))).cluster_above, 5);
  EXPECT_TRUE(ellipsoidal_options(d).visibility_shortcuts);
  for (const auto& [name, value] :
       {std::pair{"deviation", EllipsoidalOptions::Allocation::Deviation},
        std::pair{"proportional", EllipsoidalOptions::Allocation::Proportional},
        std::pair{"uniform", EllipsoidalOptions::Allocation::Uniform}}) {
    const RenderConfig c = parse(std::string("render: {allocation: ") + name + "}\n");
    EXPECT_EQ(ellipsoidal_options(c).allocation, value) << name;
    EXPECT_EQ(ellipsoidal_options(parse(to_yaml(c))).allocation, value) << name;  // round trip
  }
  const RenderConfig u =
      parse("render: {allocation: uniform, guide_rays: 0, visibility_shortcuts: false}\n");
  EXPECT_EQ(ellipsoidal_options(u).allocation, EllipsoidalOptions::Allocation::Uniform);
  EXPECT_EQ(ellipsoidal_options(u).guide_rays, 0);
  EXPECT_FALSE(ellipsoidal_options(u).visibility_shortcuts);
  const RenderConfig back = parse(to_yaml(u));
  EXPECT_EQ(ellipsoidal_options(back).allocation, EllipsoidalOptions::Allocation::Uniform);
  EXPECT_EQ(ellipsoidal_options(back).guide_rays, 0);
  EXPECT_FALSE(ellipsoidal_options(back).visibility_shortcuts);
  const std::string msg = config_error("render:\n  allocation: even\n");
  EXPECT_NE(msg.find("test.yaml:2:15"), std::string::npos) << msg;
  EXPECT_NE(msg.find("deviation"), std::string::npos) << msg;  // the choices are listed
  EXPECT_NE(msg.find("proportional"), std::string::npos) << msg;
  const std::string range = config_error("render: {guide_rays: -1}\n");
  EXPECT_NE(range.find("out of range"), std::string::npos) << range;
}

// A config built in code (no parse) renders with the defaults.
TEST(EllipsoidalOptions, DefaultsWithoutParsing) {
  const RenderConfig c;
  EXPECT_EQ(ellipsoidal_options(c).allocation, EllipsoidalOptions::Allocation::Deviation);
  EXPECT_EQ(ellipsoidal_options(c).guide_rays, 1500000);
}

// The render section's valid keys, listed on an unknown one, include the estimator's keys.
TEST(EllipsoidalOptions, UnknownKeyListsTheEstimatorsKeys) {
  const std::string msg = config_error("render: {guide_ray: 5}\n");
  EXPECT_NE(msg.find("unknown key 'guide_ray' in 'render'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("guide_rays"), std::string::npos) << msg;
  EXPECT_NE(msg.find("allocation"), std::string::npos) << msg;
}

}  // namespace
}  // namespace ellipsis

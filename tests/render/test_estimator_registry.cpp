// render.method names an estimator that registered itself (render/estimator.h); the config layer
// takes any name, and the render refuses one that no estimator registered, at the key's
// location and before it builds or allocates anything.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "ellipsis/core/error.h"
#include "ellipsis/render/estimator.h"
#include "ellipsis/render/renderer.h"
#include "scene/config_test_util.h"

namespace ellipsis {
namespace {

constexpr const char* kTinyScene =
    "scene:\n"
    "  objects:\n"
    "    - {shape: quad, position: [0, 0, 0.5], scale: 0.2}\n"
    "capture: {grid: [2, 2], extent: [0.5, 0.5]}\n"
    "time: {bins: 16, bin_width: 0.05, start: 0.6}\n"
    "ground_truth: {enabled: false}\n";

TEST(EstimatorRegistry, BothEstimatorsAreRegisteredAndRender) {
  const std::vector<std::string> names = estimator_names();
  for (const char* name : {"ellipsoidal", "pathtrace"}) {
    ASSERT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
    const RenderConfig c = test::parse_config(
        kTinyScene, {std::string("render.method=") + name, "render.samples=64"});
    EXPECT_EQ(c.render.method, name);
    double total = 0.0;
    for (float v : render(c).capture.H) total += v;
    EXPECT_GT(total, 0.0) << name;  // the quad faces the wall: every estimator sees it
  }
}

TEST(EstimatorRegistry, UnregisteredMethodIsALocatedErrorBeforeRendering) {
  // An exhaustive capture far too large for memory: a name check after the memory plan would
  // report the size instead, so the error proves the name is checked first.
  const RenderConfig c = test::parse_config(std::string(kTinyScene) + "render:\n  method: raytrace\n",
                                            {"capture.mode=exhaustive", "capture.grid=[4096, 4096]"});
  EXPECT_EQ(c.render.method, "raytrace");  // the config layer does not know the estimators
  try {
    (void)render(c);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("test.yaml:8:11"), std::string::npos) << msg;
    EXPECT_NE(msg.find("no estimator 'raytrace'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("ellipsoidal, pathtrace"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace ellipsis

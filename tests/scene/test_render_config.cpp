// The typed config layer: defaults, located errors (file:line:column), overrides, paths.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "ellipsis/scene/render_config.h"
#include "scene/config_test_util.h"

namespace ellipsis {
namespace {

RenderConfig parse(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return test::parse_config(text, overrides);
}

// Runs `f`, expects a ConfigError, returns its message.
template <class F>
std::string config_error(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError thrown";
  return {};
}

TEST(Config, DefaultsAreTheContractDefaults) {
  const RenderConfig c = parse("");
  EXPECT_EQ(c.capture.grid[0], 64);
  EXPECT_EQ(c.capture.grid[1], 64);
  EXPECT_DOUBLE_EQ(c.capture.extent[0], 1.0);
  EXPECT_EQ(c.time.bins, 512);
  EXPECT_DOUBLE_EQ(c.time.bin_width, 0.01);
  EXPECT_DOUBLE_EQ(c.time.start, 0.0);
  EXPECT_FALSE(c.time.include_device_legs);
  EXPECT_EQ(c.render.method, "ellipsoidal");
  EXPECT_EQ(c.render.samples, 64);
  EXPECT_TRUE(c.render.visibility);
  EXPECT_DOUBLE_EQ(c.wall.albedo, 1.0);
  EXPECT_DOUBLE_EQ(c.capture.laser_position[0], -0.5);
  EXPECT_DOUBLE_EQ(c.capture.sensor_position[2], 0.25);
}

TEST(Config, UnknownKeyNamesLineColumnAndValidKeys) {
  const std::string msg = config_error([] { parse("time:\n  bins: 4\n  bin_wdth: 0.01\n"); });
  EXPECT_NE(msg.find("test.yaml:3:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("bin_wdth"), std::string::npos) << msg;
  EXPECT_NE(msg.find("bin_width"), std::string::npos) << msg;  // the valid keys are listed
}

TEST(Config, UnknownTopLevelKey) {
  const std::string msg = config_error([] { parse("capture: {grid: [2, 2]}\nrendr: {}\n"); });
  EXPECT_NE(msg.find("test.yaml:2:1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("ground_truth"), std::string::npos) << msg;
}

TEST(Config, WrongTypeIsLocated) {
  const std::string msg = config_error([] { parse("render:\n  samples: many\n"); });
  EXPECT_NE(msg.find("test.yaml:2:12"), std::string::npos) << msg;
  EXPECT_NE(msg.find("render.samples"), std::string::npos) << msg;
}

TEST(Config, OutOfRangeIsLocated) {
  const std::string msg =
      config_error([] { parse("scene:\n  objects:\n    - shape: quad\n      albedo: 1.5\n"); });
  EXPECT_NE(msg.find("test.yaml:4:15"), std::string::npos) << msg;
  EXPECT_NE(msg.find("out of range"), std::string::npos) << msg;
}

TEST(Config, ImpossibleParameters) {
  config_error([] { parse("time: {bin_width: 0}\n"); });
  config_error([] { parse("capture: {extent: [3.0, 1.0]}\n"); });  // larger than the 2 m wall
  config_error([] { parse("capture: {grid: [0, 4]}\n"); });
  config_error([] { parse("scene: {objects: [{shape: disk, size: [0.1, 0.2]}]}\n"); });
  config_error([] { parse("scene: {objects: [{shape: mesh}]}\n"); });
  config_error([] { parse("scene: {objects: [{size: [1, 1]}]}\n"); });  // shape missing
  // An unknown render.method is the render's error, not the parser's: the estimators register
  // above this room (tests/render/test_estimator_registry.cpp).
  config_error([] { parse("render: {method: [ellipsoidal]}\n"); });
  config_error([] { parse("render: {guide_rays: -1}\n"); });
}

TEST(Config, CaptureModes) {
  const RenderConfig d = parse("");
  EXPECT_EQ(d.capture.mode, CapturePairing::Confocal);
  // Exhaustive: the laser grid defaults to the sensor grid.
  const RenderConfig e = parse("capture: {mode: exhaustive, grid: [8, 4], extent: [0.5, 0.4]}\n");
  EXPECT_EQ(e.capture.mode, CapturePairing::Exhaustive);
  EXPECT_EQ(e.capture.laser_grid, (std::array<int, 2>{8, 4}));
  EXPECT_EQ(e.capture.laser_extent, (std::array<double, 2>{0.5, 0.4}));
  const RenderConfig e2 = parse(
      "capture: {mode: exhaustive, grid: [8, 4], laser_grid: [2, 3], laser_extent: [1.5, 0.2]}\n");
  EXPECT_EQ(e2.capture.laser_grid, (std::array<int, 2>{2, 3}));
  EXPECT_EQ(e2.capture.laser_extent, (std::array<double, 2>{1.5, 0.2}));
  // Single: the laser spot defaults to the wall centre.
  const RenderConfig s1 = parse("capture: {mode: single}\n");
  EXPECT_EQ(s1.capture.mode, CapturePairing::Single);
  EXPECT_EQ(s1.capture.laser_spot, (std::array<double, 2>{0.0, 0.0}));
  const RenderConfig s2 = parse("capture: {mode: single, laser_spot: [0.3, -0.2]}\n");
  EXPECT_EQ(s2.capture.laser_spot, (std::array<double, 2>{0.3, -0.2}));
  // The resolved YAML keeps the mode's keys.
  const RenderConfig back = parse(to_yaml(e2)), back_s = parse(to_yaml(s2));
  EXPECT_EQ(back.capture.laser_grid, e2.capture.laser_grid);
  EXPECT_EQ(back_s.capture.laser_spot, s2.capture.laser_spot);
  // Keys of another mode, spots off the wall, unknown modes: located errors.
  std::string msg = config_error([] { parse("capture:\n  laser_spot: [0.1, 0]\n"); });
  EXPECT_NE(msg.find("test.yaml:2:15"), std::string::npos) << msg;
  EXPECT_NE(msg.find("mode: single"), std::string::npos) << msg;
  msg = config_error([] { parse("capture: {mode: single, laser_grid: [2, 2]}\n"); });
  EXPECT_NE(msg.find("mode: exhaustive"), std::string::npos) << msg;
  msg = config_error([] { parse("capture: {mode: single, laser_spot: [1.5, 0]}\n"); });
  EXPECT_NE(msg.find("off the wall"), std::string::npos) << msg;
  config_error([] { parse("capture: {mode: exhaustive, laser_extent: [3, 1]}\n"); });
  config_error([] { parse("capture: {mode: exhaustive, laser_grid: [0, 1]}\n"); });
  msg = config_error([] { parse("capture: {mode: scanning}\n"); });
  EXPECT_NE(msg.find("exhaustive"), std::string::npos) << msg;
}

TEST(Config, MalformedYamlIsLocated) {
  const std::string msg = config_error([] { parse("time:\n  bins: [1, 2\n"); });
  EXPECT_NE(msg.find("test.yaml:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("malformed YAML"), std::string::npos) << msg;
}

TEST(Config, OverridesApplyWithYamlSyntax) {
  const RenderConfig c = parse("scene:\n  objects:\n    - shape: quad\n      albedo: 0.5\n",
                               {"capture.grid=[8, 4]", "render.method=pathtrace",
                                "scene.objects.0.albedo=0.25", "time.start=1.5"});
  EXPECT_EQ(c.capture.grid[0], 8);
  EXPECT_EQ(c.capture.grid[1], 4);
  EXPECT_EQ(c.render.method, "pathtrace");
  EXPECT_DOUBLE_EQ(c.objects.at(0).albedo, 0.25);
  EXPECT_DOUBLE_EQ(c.time.start, 1.5);
}

TEST(Config, OverrideErrorsNameTheOverride) {
  std::string msg = config_error([] { parse("", {"render.samples=abc"}); });
  EXPECT_NE(msg.find("--set render.samples=abc"), std::string::npos) << msg;
  msg = config_error([] { parse("", {"capture.grid=[4, -1]"}); });
  EXPECT_NE(msg.find("--set capture.grid=[4, -1]"), std::string::npos) << msg;
  msg = config_error([] { parse("", {"render.sample=4"}); });  // unknown key via --set
  EXPECT_NE(msg.find("sample"), std::string::npos) << msg;
  config_error([] { parse("", {"noequals"}); });
  config_error([] { parse("scene: {objects: [{shape: quad}]}", {"scene.objects.3.albedo=1"}); });
}

TEST(Config, PathsAreRelativeToTheConfigFile) {
  const auto dir = std::filesystem::temp_directory_path() / ("ellipsis_test_config_paths_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir / "sub");
  const auto file = dir / "sub" / "scene.yaml";
  std::ofstream(file) << "scene:\n  objects:\n    - shape: mesh\n      mesh: meshes/m.obj\n"
                         "output:\n  path: out/x.h5\n";
  const RenderConfig c = load_render_config(file);
  EXPECT_EQ(c.objects.at(0).mesh, (dir / "sub" / "meshes" / "m.obj").lexically_normal());
  EXPECT_EQ(c.output.path, (dir / "sub" / "out" / "x.h5").lexically_normal());
  std::filesystem::remove_all(dir);
}

TEST(Config, MissingConfigFileIsInputError) {
  EXPECT_THROW(load_render_config("/nonexistent/ellipsis.yaml"), InputError);
}

TEST(Config, ResolvedYamlRoundTrips) {
  const RenderConfig a = parse(
      "scene:\n  objects:\n    - {shape: box, size: [0.1, 0.2, 0.3], position: [0.1, 0, 0.7], "
      "rotation: [10, 20, 30], albedo: 0.3}\ncapture: {grid: [16, 8]}\ntime: {bins: 100, "
      "bin_width: 0.003, start: 0.25, include_device_legs: true}\nrender: {method: pathtrace, "
      "seed: 7}\n");
  const RenderConfig b = parse(to_yaml(a));
  EXPECT_EQ(to_yaml(a), to_yaml(b));
  EXPECT_EQ(b.objects.at(0).shape, ShapeKind::Box);
  EXPECT_DOUBLE_EQ(b.objects[0].rotation[2], 30.0);
  EXPECT_EQ(b.render.seed, 7u);
  EXPECT_TRUE(b.time.include_device_legs);
  EXPECT_DOUBLE_EQ(b.time.bin_width, 0.003);
}

TEST(Config, ShippedDefaultConfigParses) {
  const RenderConfig c = load_render_config(std::filesystem::path(ELLIPSIS_SOURCE_DIR) / "configs/default.yaml");
  ASSERT_EQ(c.objects.size(), 1u);
  EXPECT_EQ(c.objects[0].shape, ShapeKind::Mesh);
  EXPECT_TRUE(std::filesystem::exists(c.objects[0].mesh));
  EXPECT_EQ(c.capture.grid[0], 64);
  EXPECT_EQ(c.time.bins, 512);
  EXPECT_DOUBLE_EQ(c.time.bin_width, 0.005);
}

}  // namespace
}  // namespace ellipsis

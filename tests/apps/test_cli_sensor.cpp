// The SPAD sensor from the command line: `render` with sensor.model spad writes integer counts,
// OUT.mean.h5 beside them (same key set) and scene_info's `sensor` entry (still tal-readable);
// the ideal sensor leaves H unchanged; counts do not depend on --threads; `sensor fit` writes a
// block that a render config includes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "apps/cli_runner.h"
#include "ellipsis/io/capture_file.h"
#include "ellipsis/io/scene_info.h"

namespace ellipsis {
namespace {

namespace fs = std::filesystem;
using test::run_ellipsis;

fs::path fresh_dir(const std::string& name) { return test::fresh_temp_dir("ellipsis_cli_sensor_" + name); }

const char* kScene =
    "scene:\n"
    "  objects:\n"
    "    - {shape: quad, size: [0.6, 0.6], position: [0, 0, 0.5]}\n"
    "capture: {grid: [6, 6], extent: [0.4, 0.4]}\n"
    "time: {bins: 300, bin_width: 0.002, start: 0.9}\n"
    "render: {samples: 4}\n"
    "ground_truth: {enabled: false}\n"
    "output: {path: out/c.h5, previews: false}\n";

const char* kSpad =
    "sensor:\n"
    "  model: spad\n"
    "  temporal_response: {shape: gaussian_exp, fwhm: 0.015, tail: 0.005}\n"
    "  photons: {peak: 200}\n"
    "  ambient: 0.3\n"
    "  dead_time: 20\n"
    "  pulses: {count: 100000}\n"
    "  seed: 2\n";

TEST(CliSensor, SpadRenderWritesCountsMeanAndSceneInfo) {
  const fs::path d = fresh_dir("spad");
  std::ofstream(d / "spad.yaml") << kScene << kSpad;
  std::ofstream(d / "ideal.yaml") << kScene << "sensor: {model: ideal}\n";
  std::ofstream(d / "none.yaml") << kScene;
  auto r = run_ellipsis("render spad.yaml --quiet --threads 1", d);
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_TRUE(fs::exists(d / "out/c.mean.h5")) << r.out;
  EXPECT_NE(r.out.find("c.mean.h5"), std::string::npos);
  const Capture counts = read_capture(d / "out/c.h5");
  const Capture mean = read_capture(d / "out/c.mean.h5");
  ASSERT_EQ(counts.H.size(), mean.H.size());
  double total = 0, expected = 0;
  for (std::size_t i = 0; i < counts.H.size(); ++i) {
    ASSERT_TRUE(std::isfinite(counts.H[i]) && std::isfinite(mean.H[i]));
    ASSERT_GE(counts.H[i], 0.0f);
    ASSERT_EQ(counts.H[i], std::floor(counts.H[i]));
    total += counts.H[i];
    expected += mean.H[i];
  }
  EXPECT_NEAR(total, expected, 5 * std::sqrt(expected));
  EXPECT_EQ(tal_scene_info_problem(counts.scene_info), "") << counts.scene_info;
  EXPECT_NE(counts.scene_info.find("\nsensor:"), std::string::npos) << counts.scene_info;
  EXPECT_NE(counts.scene_info.find("photon_scale"), std::string::npos);
  EXPECT_EQ(mean.scene_info, counts.scene_info);
  // Same seed, two threads: the same counts.
  r = run_ellipsis("render spad.yaml --quiet --threads 2 -o out/c2.h5", d);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_capture(d / "out/c2.h5").H, counts.H);
  // The ideal sensor changes nothing.
  ASSERT_EQ(run_ellipsis("render ideal.yaml --quiet -o out/i.h5", d).status, 0);
  ASSERT_EQ(run_ellipsis("render none.yaml --quiet -o out/n.h5", d).status, 0);
  EXPECT_EQ(read_capture(d / "out/i.h5").H, read_capture(d / "out/n.h5").H);
  EXPECT_FALSE(fs::exists(d / "out/i.mean.h5"));
  fs::remove_all(d);
}

TEST(CliSensor, FitWritesABlockThatARenderIncludes) {
  const fs::path d = fresh_dir("fit");
  std::ofstream(d / "spad.yaml") << kScene << kSpad;
  ASSERT_EQ(run_ellipsis("render spad.yaml --quiet", d).status, 0);
  auto r = run_ellipsis("sensor fit out/c.h5 -o fitted.yaml", d);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("fwhm:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("+-"), std::string::npos) << r.out;
  ASSERT_TRUE(fs::exists(d / "fitted.yaml"));
  std::ofstream(d / "again.yaml") << kScene << "sensor: fitted.yaml\n";
  r = run_ellipsis("render again.yaml --quiet -o out/again.h5", d);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(d / "out/again.mean.h5"));
  // A missing capture is bad usage (exit 2), and so is an unknown subcommand.
  EXPECT_EQ(run_ellipsis("sensor fit missing.h5", d).status, 2);
  EXPECT_EQ(run_ellipsis("sensor frobnicate", d).status, 2);
  fs::remove_all(d);
}

}  // namespace
}  // namespace ellipsis

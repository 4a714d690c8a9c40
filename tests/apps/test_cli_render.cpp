// `ellipsis render` as a user runs it: exit statuses, located error messages, atomic outputs.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "apps/cli_runner.h"
#include "ellipsis/io/capture_file.h"
#include "ellipsis/io/scene_info.h"

namespace ellipsis {
namespace {

namespace fs = std::filesystem;
using test::run_ellipsis;

fs::path fresh_dir(const std::string& name) { return test::fresh_temp_dir("ellipsis_cli_" + name); }

const char* kSmallScene =
    "scene:\n"
    "  objects:\n"
    "    - shape: quad\n"
    "      size: [0.3, 0.3]\n"
    "      position: [0, 0, 0.5]\n"
    "capture: {grid: [4, 4]}\n"
    "time: {bins: 64, bin_width: 0.05}\n"
    "render: {method: pathtrace, samples: 64}\n"
    "ground_truth: {resolution: [8, 8]}\n"
    "output: {path: out/small.h5}\n";

TEST(CliRender, RendersAConfigWithOutputsBesideIt) {
  const fs::path d = fresh_dir("ok");
  std::ofstream(d / "scene.yaml") << kSmallScene;
  const auto r = run_ellipsis("render scene.yaml --quiet", d);
  ASSERT_EQ(r.status, 0) << r.err;
  // Output paths are relative to the config file; the program prints every file it wrote.
  EXPECT_TRUE(fs::exists(d / "out/small.h5"));
  EXPECT_TRUE(fs::exists(d / "out/small.gt.h5"));
  EXPECT_TRUE(fs::exists(d / "out/small_sum.png"));
  EXPECT_NE(r.out.find((d / "out/small.h5").string()), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("ellipsis render:"), std::string::npos) << r.err;  // one-line summary
  const Capture c = read_capture(d / "out/small.h5");
  EXPECT_EQ(c.nx, 4);
  EXPECT_EQ(c.bins, 64);
  EXPECT_NE(c.scene_info.find("samples: 64"), std::string::npos);
  // tal loads scene_info as YAML and treats a `config` key as its own render config.
  EXPECT_EQ(tal_scene_info_problem(c.scene_info), "") << c.scene_info;
  const auto config = stored_render_config(c.scene_info);
  ASSERT_TRUE(config.has_value()) << c.scene_info;
  EXPECT_NE(config->find("samples: 64"), std::string::npos) << *config;
  fs::remove_all(d);
}

TEST(CliRender, OverridesAndOutputFlag) {
  const fs::path d = fresh_dir("set");
  std::ofstream(d / "scene.yaml") << kSmallScene;
  const auto r = run_ellipsis("render scene.yaml --quiet -o here.h5 --set capture.grid=[2,3] "
                              "--set render.seed=5 --threads 1", d);
  ASSERT_EQ(r.status, 0) << r.err;
  const Capture c = read_capture(d / "here.h5");
  EXPECT_EQ(c.nx, 2);
  EXPECT_EQ(c.ny, 3);
  EXPECT_NE(c.scene_info.find("seed: 5"), std::string::npos);
  fs::remove_all(d);
}

struct BadCase {
  const char* name;
  std::string config;
  std::string extra_args;
  std::string expect;  // substring of the error message
};

TEST(CliRender, BadInputExitsTwoWithLocationAndWritesNothing) {
  const std::vector<BadCase> cases = {
      {"unknown_key", "render: {method: pathtrace, sample: 3}\noutput: {path: o.h5}\n", "",
       "scene.yaml:1:29: unknown key 'sample' in 'render'"},
      {"wrong_type", "time:\n  bins: lots\noutput: {path: o.h5}\n", "", "scene.yaml:2:9"},
      {"out_of_range", "time: {bins: 16, bin_width: -1}\noutput: {path: o.h5}\n", "",
       "scene.yaml:1:29"},
      {"missing_mesh", "scene:\n  objects:\n    - {shape: mesh, mesh: nowhere.obj}\n"
                       "render: {method: pathtrace}\noutput: {path: o.h5}\n", "",
       "nowhere.obj: mesh file not found (mesh requested at "},
      {"malformed", "time: [1, 2\n", "", "scene.yaml:"},
      {"bad_set", "output: {path: o.h5}\n", "--set render.samples=zero", "--set render.samples=zero"},
  };
  for (const auto& bc : cases) {
    const fs::path d = fresh_dir(bc.name);
    std::ofstream(d / "scene.yaml") << bc.config;
    const auto r = run_ellipsis("render scene.yaml --quiet " + bc.extra_args, d);
    EXPECT_EQ(r.status, 2) << bc.name << ": " << r.err;
    EXPECT_NE(r.err.find(bc.expect), std::string::npos) << bc.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(d / "o.h5")) << bc.name;
    // Nothing at all is left behind (no temporary files either).
    std::size_t files = 0;
    for (const auto& e : fs::recursive_directory_iterator(d)) files += e.is_regular_file();
    EXPECT_EQ(files, 1u) << bc.name;
    fs::remove_all(d);
  }
}

TEST(CliRender, MissingConfigFileAndBadUsageExitTwo) {
  auto r = run_ellipsis("render /nonexistent/scene.yaml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("/nonexistent/scene.yaml"), std::string::npos) << r.err;
  r = run_ellipsis("render --no-such-flag");
  EXPECT_EQ(r.status, 2);
  r = run_ellipsis("frobnicate");
  EXPECT_EQ(r.status, 2);
  r = run_ellipsis("render --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("--set"), std::string::npos);
}

TEST(CliRender, FailedRunDoesNotClobberAnExistingOutput) {
  const fs::path d = fresh_dir("keep");
  std::ofstream(d / "scene.yaml") << kSmallScene;
  ASSERT_EQ(run_ellipsis("render scene.yaml --quiet -o keep.h5", d).status, 0);
  const auto before = fs::file_size(d / "keep.h5");
  const auto r = run_ellipsis("render scene.yaml --quiet -o keep.h5 --set time.bins=0", d);
  EXPECT_EQ(r.status, 2);
  ASSERT_TRUE(fs::exists(d / "keep.h5"));
  EXPECT_EQ(fs::file_size(d / "keep.h5"), before);
  EXPECT_NO_THROW(read_capture(d / "keep.h5"));
  fs::remove_all(d);
}

}  // namespace
}  // namespace ellipsis

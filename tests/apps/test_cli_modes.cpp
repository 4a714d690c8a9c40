// `ellipsis render` for non-confocal captures: a single-laser and an exhaustive capture as a
// user renders them (read back in the tal layout), the peak memory of a streamed exhaustive
// render measured from outside (wait4 on the child process), and the refusal of captures that
// cannot fit, before anything is allocated or written.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "apps/cli_runner.h"
#include "ellipsis/io/capture_file.h"
#include "sanitizer.h"

namespace ellipsis {
namespace {

namespace fs = std::filesystem;
using test::run_ellipsis;

fs::path fresh_dir(const std::string& name) { return test::fresh_temp_dir("ellipsis_modes_" + name); }

const char* kQuad =
    "scene: {objects: [{shape: quad, size: [0.4, 0.4], position: [0.05, 0, 0.5], rotation: [20, 0, "
    "0]}]}\n"
    "time: {bins: 64, bin_width: 0.03, start: 0.6}\n"
    "ground_truth: {enabled: false}\n";

TEST(CliModes, SingleAndExhaustiveCapturesRoundTrip) {
  const fs::path d = fresh_dir("rt");
  std::ofstream(d / "single.yaml")
      << kQuad << "capture: {mode: single, laser_spot: [0.2, -0.1], grid: [4, 3]}\n"
      << "render: {method: ellipsoidal, samples: 4}\noutput: {path: single.h5}\n";
  std::ofstream(d / "exhaustive.yaml")
      << kQuad
      << "capture: {mode: exhaustive, grid: [4, 3], laser_grid: [2, 3], laser_extent: [0.5, 0.5]}\n"
      << "render: {method: pathtrace, samples: 200}\noutput: {path: exhaustive.h5}\n";
  for (const std::string name : {"single", "exhaustive"}) {
    const auto r = run_ellipsis("render " + name + ".yaml --quiet", d);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << r.err;  // the summary names the mode
    const Capture c = read_capture(d / (name + ".h5"));
    EXPECT_EQ(to_string(c.mode), name);
    EXPECT_EQ(c.nx, 4);
    EXPECT_EQ(c.ny, 3);
    EXPECT_EQ(c.laser_points(), name == "single" ? 1u : 6u);
    ASSERT_EQ(c.H.size(), c.pairs() * 64);
    double total = 0;
    for (float v : c.H) total += v;
    EXPECT_GT(total, 0) << name;
    if (name == "single") {
      EXPECT_NEAR(c.laser_grid_xyz[0].x(), 0.2, 1e-6);
      EXPECT_NEAR(c.laser_grid_xyz[0].y(), -0.1, 1e-6);
    } else {  // laser grid cell centres over [-0.25, 0.25]^2
      EXPECT_NEAR(c.laser_grid_xyz[0].x(), -0.125, 1e-6);
      EXPECT_NEAR(c.laser_grid_xyz[0].y(), -0.5 / 3, 1e-6);
    }
  }
  fs::remove_all(d);
}

// Runs the program with `args` in `dir`; returns the exit status and the child's peak resident
// set size in bytes (ru_maxrss of wait4 is in KiB on Linux).
std::pair<int, long long> run_measured(const std::vector<std::string>& args, const fs::path& dir) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(127);
    if (!freopen("/dev/null", "w", stderr) || !freopen("/dev/null", "w", stdout)) _exit(127);
    std::vector<char*> argv{const_cast<char*>(ELLIPSIS_EXE)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(ELLIPSIS_EXE, argv.data());
    _exit(127);
  }
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, (long long)ru.ru_maxrss * 1024};
}

// 16 x 16 laser spots x 16 x 16 sensor spots x 512 bins: H is 128 MiB of float32. Streamed
// one laser spot's slab (512 KiB) at a time, the render adds a few MiB to the resident set of
// the same program rendering a 2 x 2 x 2 x 2 capture (the libraries alone take about 60 MiB).
// AddressSanitizer's quarantine holds up to 256 MiB of freed memory and its shadow adds to the
// RSS, so the bound below is not the program's under .ci/sanitize (docs/reliability.md).

TEST(CliModes, StreamedExhaustiveRenderStaysBelowItsOutput) {
#ifdef ELLIPSIS_TEST_UNDER_ASAN
  GTEST_SKIP() << "peak RSS is not the program's under AddressSanitizer";
#endif
  const fs::path d = fresh_dir("rss");
  std::ofstream(d / "big.yaml")
      << "scene: {objects: [{shape: quad, size: [0.4, 0.4], position: [0, 0, 0.5]}]}\n"
      << "capture: {mode: exhaustive, grid: [16, 16], laser_grid: [16, 16]}\n"
      << "time: {bins: 512, bin_width: 0.005, start: 0.9}\n"
      << "render: {method: pathtrace, samples: 2}\nground_truth: {enabled: false}\n"
      << "output: {path: big.h5, previews: false}\n";
  const auto [status0, base] =
      run_measured({"render", "big.yaml", "--quiet", "--set", "capture.grid=[2,2]", "--set",
                    "capture.laser_grid=[2,2]"},
                   d);
  ASSERT_EQ(status0, 0);
  const auto [status, rss] = run_measured({"render", "big.yaml", "--quiet"}, d);
  ASSERT_EQ(status, 0);
  const long long output = 16LL * 16 * 16 * 16 * 512 * 4;
  EXPECT_GE((long long)fs::file_size(d / "big.h5"), output);
  std::printf("streamed exhaustive: output %.0f MiB, peak RSS %.1f MiB (%.1f MiB for 2^4 pairs)\n",
              output / 1048576.0, rss / 1048576.0, base / 1048576.0);
  EXPECT_LT(rss - base, output / 8);
  fs::remove_all(d);
}

TEST(CliModes, OversizedCapturesAreRefusedBeforeAllocating) {
  const fs::path d = fresh_dir("big");
  std::ofstream(d / "scene.yaml") << kQuad << "output: {path: out.h5}\n";
  struct Case {
    std::string sets;
    std::vector<std::string> keys;
  };
  const std::vector<Case> cases = {
      {"--set 'capture.grid=[4096,4096]' --set time.bins=4096", {"capture.grid", "time.bins"}},
      {"--set capture.mode=exhaustive --set 'capture.grid=[1024,1024]' --set "
       "'capture.laser_grid=[1024,1024]' --set time.bins=512",
       {"capture.grid", "capture.laser_grid", "time.bins"}},
  };
  for (const Case& c : cases) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = run_ellipsis("render scene.yaml --quiet " + c.sets, d);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("GiB"), std::string::npos) << r.err;  // names the size
    for (const auto& k : c.keys) EXPECT_NE(r.err.find(k), std::string::npos) << r.err;
    EXPECT_LT(seconds, 10.0);  // refused up front, not after rendering
    EXPECT_FALSE(fs::exists(d / "out.h5"));
    for (const auto& e : fs::directory_iterator(d))
      EXPECT_EQ(e.path().filename(), "scene.yaml") << "written: " << e.path();
  }
  fs::remove_all(d);
}

}  // namespace
}  // namespace ellipsis

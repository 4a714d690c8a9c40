// `ellipsis bench` as a user runs it: the shipped smoke scene end to end (CSV, plot, summary),
// the reference cache (second run loads it), and located errors with exit status 2.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "apps/cli_runner.h"

namespace ellipsis {
namespace {

namespace fs = std::filesystem;
using test::run_ellipsis;
using test::slurp;

fs::path fresh_dir(const std::string& name) { return test::fresh_temp_dir("ellipsis_cli_bench_" + name); }

TEST(CliBench, TinySceneWritesResultsAndReusesItsReference) {
  const fs::path d = fresh_dir("tiny");
  const std::string args = "bench '" + std::string(ELLIPSIS_SOURCE_DIR) + "/bench/tiny.yaml' -o '" +
                           (d / "out").string() + "' --cache-dir '" + (d / "cache").string() +
                           "' --threads 2 --quiet";
  const auto first = run_ellipsis(args);
  ASSERT_EQ(first.status, 0) << first.err;
  for (const char* f : {"results.csv", "speed_vs_error.png", "summary.md"})
    EXPECT_GT(fs::file_size(d / "out" / f), 100u) << f;
  const std::string csv = slurp(d / "out" / "results.csv");
  EXPECT_EQ(csv.rfind("method,budget,seconds,samples,rel_l2_error", 0), 0u) << csv.substr(0, 80);
  // 5 pathtrace + 4 ellipsoidal rungs, plus the header.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 10);
  const std::string summary = slurp(d / "out" / "summary.md");
  EXPECT_NE(summary.find("Time to 1 %"), std::string::npos);
  EXPECT_EQ(summary.find("loaded from the cache"), std::string::npos);
  int refs = 0;
  for (const auto& e : fs::directory_iterator(d / "cache")) refs += e.path().extension() == ".ref";
  EXPECT_EQ(refs, 1);
  const auto second = run_ellipsis(args);
  ASSERT_EQ(second.status, 0) << second.err;
  EXPECT_NE(slurp(d / "out" / "summary.md").find("loaded from the cache"), std::string::npos);
  fs::remove_all(d);
}

TEST(CliBench, BadBenchKeysExitTwoWithLocation) {
  const fs::path d = fresh_dir("bad");
  std::ofstream(d / "bad.yaml") << "scene: {objects: [{shape: quad}]}\n"
                                   "capture: {grid: [4, 4]}\n"
                                   "bench:\n  ladders: {pathtrace: [4]}\n";
  const auto r = run_ellipsis("bench '" + (d / "bad.yaml").string() + "' -o '" +
                              (d / "out").string() + "' --no-cache --quiet");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("bad.yaml:4:3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ladder"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out" / "results.csv"));
  fs::remove_all(d);
}

}  // namespace
}  // namespace ellipsis

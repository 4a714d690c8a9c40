// The speed bench (bench/speed_bench.h): its error measures on hand-made transients with exact
// values, the log-log summaries on hand-made ladders, the bench config section, the reference
// cache, and a smoke run on a tiny scene producing results.csv, speed_vs_error.png and
// summary.md (decoded independently with OpenCV).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "ellipsis/core/error.h"
#include "ellipsis/render/estimator.h"
#include "ellipsis/bench/speed_bench.h"

namespace ellipsis {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("ellipsis_speed_bench_" + std::to_string(getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

fs::path write_file(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p;
}

TEST(SpeedBenchError, NearestRankQuantile) {
  // 2000 errors 1..2000 (shuffled order): the 99.9th percentile is rank 1998; 0.5 is rank 1000.
  std::vector<double> v;
  for (int i = 2000; i >= 1; --i) v.push_back(double((i * 7919) % 2000 + 1));
  EXPECT_EQ(nearest_rank_quantile(v, 0.999), 1998.0);
  EXPECT_EQ(nearest_rank_quantile(v, 0.5), 1000.0);
  EXPECT_EQ(nearest_rank_quantile(v, 1.0), 2000.0);
  std::vector<double> none;
  EXPECT_EQ(nearest_rank_quantile(none, 0.999), 0.0);
  // One firefly among 2000 bins moves the maximum, not the percentile.
  std::vector<float> ref(2000, 1.0f), h(2000, 1.01f);
  h[17] = 3.0f;
  const ErrorMetrics m = compare_to_reference(h, ref);
  EXPECT_NEAR(m.max_bin, 2.0, 1e-6);
  EXPECT_NEAR(m.p999_bin, 0.01, 1e-6);
}

TEST(SpeedBenchError, HandMadeCase) {
  // Reference peak 100: bins >= 1 are judged; the 0.5 bin is below 1 % of the peak.
  const std::vector<float> ref{1.0f, 2.0f, 0.0f, 100.0f, 0.5f};
  const std::vector<float> h{1.5f, 2.0f, 0.0f, 98.0f, 1.5f};
  const ErrorMetrics m = compare_to_reference(h, ref);
  // ||h - r||^2 = 0.25 + 4 + 1 = 5.25; ||r||^2 = 1 + 4 + 10000 + 0.25 = 10005.25.
  EXPECT_NEAR(m.rel_l2, std::sqrt(5.25 / 10005.25), 1e-12);
  // Judged: 1 (0.5 / 1), 2 (0), 100 (2 / 100): max 0.5; the 0.5 bin (error 2.0) is not.
  EXPECT_EQ(m.bins_judged, 3u);
  EXPECT_NEAR(m.max_bin, 0.5, 1e-12);
  // Of 3 judged bins the 99.9th percentile by nearest rank is the largest (rank ceil(2.997)).
  EXPECT_NEAR(m.p999_bin, 0.5, 1e-12);
  // Sums: h 103, r 103.5.
  EXPECT_NEAR(m.rel_sum, 0.5 / 103.5, 1e-9);
  // A lower threshold brings the 0.5 bin in: error |1.5 - 0.5| / 0.5 = 2.
  EXPECT_NEAR(compare_to_reference(h, ref, 0.004).max_bin, 2.0, 1e-12);
  EXPECT_EQ(compare_to_reference(ref, ref).rel_l2, 0.0);
  EXPECT_THROW(compare_to_reference({1.0f}, ref), RuntimeError);
  EXPECT_THROW(compare_to_reference({0.0f, 0.0f}, {0.0f, 0.0f}), RuntimeError);
}

TEST(SpeedBenchError, HalfDifference) {
  // A = (3, 4), B = (1, 0): ||A - B|| = sqrt(4 + 16); mean (2, 2), ||mean|| = sqrt(8).
  EXPECT_NEAR(half_difference_error({3.0f, 4.0f}, {1.0f, 0.0f}), 0.5 * std::sqrt(20.0 / 8.0),
              1e-12);
}

std::vector<BenchRun> ladder(std::string m, std::vector<std::pair<double, double>> te) {
  std::vector<BenchRun> out;
  for (auto [t, e] : te) {
    BenchRun r;
    r.method = m;
    r.seconds = t;
    r.rel_l2 = e;
    out.push_back(r);
  }
  return out;
}

TEST(SpeedBenchSummary, TimeToErrorInterpolatesInLogLog) {
  // e = 0.1 t^-1/2 exactly: 1 % at t = 100; rungs at 1, 16, 256 bracket it between 16 and 256.
  auto runs = ladder(kBaselineMethod, {{256, 0.1 / 16}, {1, 0.1}, {16, 0.1 / 4}});
  const auto t = time_to_error(runs, kBaselineMethod, 0.01);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 100.0, 1e-9);
  EXPECT_FALSE(time_to_error(runs, kBaselineMethod, 1e-4));
  EXPECT_FALSE(time_to_error(runs, kDefaultReferenceMethod, 0.01));
  EXPECT_NEAR(*time_to_error(runs, kBaselineMethod, 0.5), 1.0, 1e-12);  // first rung
  const auto [a, b] = power_law_fit(runs, kBaselineMethod);
  EXPECT_NEAR(b, -0.5, 1e-12);
  EXPECT_NEAR(a, std::log(0.1), 1e-12);
  // Error at t = 4 (between 1 and 16): 0.1 / 2.
  EXPECT_NEAR(*error_at_time(runs, kBaselineMethod, 4.0), 0.05, 1e-12);
  EXPECT_FALSE(error_at_time(runs, kBaselineMethod, 0.5));
  EXPECT_FALSE(error_at_time(runs, kBaselineMethod, 300.0));
}

TEST(SpeedBenchConfig, ParsesSectionAndRejectsUnknownKeys) {
  const fs::path d = scratch("config");
  const std::string scene = R"(scene:
  objects:
    - shape: quad
      size: [0.4, 0.4]
      position: [0, 0, 0.5]
capture: {grid: [4, 4], extent: [0.5, 0.5]}
time: {bins: 32, bin_width: 0.02, start: 0.9}
)";
  const fs::path good = write_file(d / "good.yaml", scene + R"(bench:
  methods: [ellipsoidal, pathtrace]
  ladder: {pathtrace: [8, 16], ellipsoidal: [1, 2, 4]}
  time_ladder: {pathtrace: [0.05]}
  reference: {samples: 64}
  repeats: 2
)");
  const BenchConfig c = load_bench_config(good, {"bench.repeats=3"});
  ASSERT_EQ(c.bench.ladders.size(), 2u);
  EXPECT_EQ(c.bench.ladders[0].method, kDefaultReferenceMethod);
  EXPECT_EQ(c.bench.ladders[0].samples, (std::vector<long long>{1, 2, 4}));
  EXPECT_EQ(c.bench.ladders[1].time_budgets, (std::vector<double>{0.05}));
  EXPECT_EQ(c.bench.reference_method, kDefaultReferenceMethod);
  EXPECT_EQ(c.bench.reference_samples, 64);
  EXPECT_EQ(c.bench.repeats, 3);
  EXPECT_EQ(c.render.capture.grid[0], 4);
  EXPECT_EQ(c.name, "good");

  // Defaults: both methods, doubling ladders, reference 8 x the ellipsoidal top rung.
  const BenchConfig dflt = load_bench_config(write_file(d / "plain.yaml", scene));
  ASSERT_EQ(dflt.bench.ladders.size(), 2u);
  EXPECT_EQ(dflt.bench.ladders[1].samples.back(), 64);
  EXPECT_EQ(dflt.bench.reference_samples, 512);

  auto error_of = [&](const std::string& bench) -> std::string {
    try {
      load_bench_config(write_file(d / "bad.yaml", scene + bench));
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  const std::string unknown = error_of("bench:\n  ladders: {}\n");
  EXPECT_NE(unknown.find("bad.yaml:9:3"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("unknown key 'ladders'"), std::string::npos) << unknown;
  const std::string order = error_of("bench:\n  ladder: {pathtrace: [16, 8]}\n");
  EXPECT_NE(order.find("strictly increasing"), std::string::npos) << order;
  const std::string missing =
      error_of("bench:\n  methods: [pathtrace]\n  ladder: {ellipsoidal: [1]}\n");
  EXPECT_NE(missing.find("not in bench.methods"), std::string::npos) << missing;
  // A typo elsewhere is still the render config's error.
  const std::string other = error_of("bench: {}\nrender: {samplez: 3}\n");
  EXPECT_NE(other.find("unknown key 'samplez'"), std::string::npos) << other;
}

TEST(SpeedBenchConfig, ShippedBenchScenesLoad) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(ELLIPSIS_SOURCE_DIR) / "bench")) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    const BenchConfig c = load_bench_config(e.path());
    EXPECT_FALSE(c.render.objects.empty());
    EXPECT_EQ(c.bench.ladders.size(), 2u);
    for (const auto& o : c.render.objects)
      if (o.shape == ShapeKind::Mesh) {
        EXPECT_TRUE(fs::exists(o.mesh)) << o.mesh;
      }
    ++n;
  }
  EXPECT_GE(n, 7);
}

// A tiny scene: one tilted quad, 3x3 scan, 24 bins.
BenchConfig tiny_config(const fs::path& dir) {
  const fs::path p = write_file(dir / "tiny.yaml", R"(scene:
  objects:
    - shape: quad
      size: [0.4, 0.3]
      position: [0.05, 0, 0.45]
      rotation: [20, 10, 0]
capture: {grid: [3, 3], extent: [0.4, 0.4]}
time: {bins: 24, bin_width: 0.04, start: 0.7}
bench:
  ladder: {pathtrace: [16, 64, 256], ellipsoidal: [1, 4, 16]}
  time_ladder: {pathtrace: [0.02]}
  reference: {method: ellipsoidal, samples: 1024}
)");
  return load_bench_config(p);
}

TEST(SpeedBenchReference, CachedByConfigHash) {
  const fs::path d = scratch("cache");
  const BenchConfig c = tiny_config(d);
  const BenchReference a = get_reference(c.render, kDefaultReferenceMethod, 256, d / "c", 1);
  EXPECT_FALSE(a.from_cache);
  EXPECT_TRUE(fs::exists(a.file));
  EXPECT_GT(a.rel_l2_error, 0.0);
  EXPECT_LT(a.rel_l2_error, 0.2);
  const BenchReference b = get_reference(c.render, kDefaultReferenceMethod, 256, d / "c", 1);
  EXPECT_TRUE(b.from_cache);
  EXPECT_EQ(a.key, b.key);
  EXPECT_EQ(a.H, b.H);
  EXPECT_EQ(a.rel_l2_error, b.rel_l2_error);
  // Seeds and sample counts of a run do not change the key; the scene does.
  RenderConfig seeded = c.render;
  seeded.render.seed = 77;
  seeded.render.samples = 3;
  EXPECT_EQ(hash_hex(reference_identity(seeded, kDefaultReferenceMethod, 256)), a.key);
  RenderConfig moved = c.render;
  moved.objects[0].position[2] = 0.46;
  EXPECT_NE(hash_hex(reference_identity(moved, kDefaultReferenceMethod, 256)), a.key);
  EXPECT_NE(hash_hex(reference_identity(c.render, kDefaultReferenceMethod, 512)), a.key);
  // A reference rendered by another sampler revision is another reference.
  const std::string id = reference_identity(c.render, kDefaultReferenceMethod, 256);
  EXPECT_NE(id.find("estimator_revision: " + std::to_string(kEstimatorRevision) + "\n"),
            std::string::npos);
  // The two halves are independent: twice the samples, about 1/sqrt(2) the error.
  const BenchReference big = get_reference(c.render, kDefaultReferenceMethod, 1024, {}, 1);
  EXPECT_FALSE(big.from_cache);
  EXPECT_LT(big.rel_l2_error, a.rel_l2_error);
}

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

TEST(SpeedBenchSmoke, TinySceneWritesCsvPlotAndSummary) {
  const fs::path d = scratch("smoke");
  const BenchConfig c = tiny_config(d);
  BenchOptions opt;
  opt.threads = 2;
  opt.cache_dir = d / "cache";
  const BenchReport report = run_speed_bench(c, opt);
  const auto files = write_bench_outputs(report, d / "out");
  for (const auto& f : files) EXPECT_TRUE(fs::exists(f)) << f;

  const auto rows = read_csv(d / "out" / "results.csv");
  ASSERT_EQ(rows.size(), 8u);  // header + 3 + 1 (time rung) + 3
  const std::vector<std::string> head{"method", "budget", "seconds", "samples", "rel_l2_error",
                                      "max_bin_error", "budget_kind"};
  ASSERT_GE(rows[0].size(), head.size());
  for (std::size_t i = 0; i < head.size(); ++i) EXPECT_EQ(rows[0][i], head[i]);
  EXPECT_EQ(rows[0][rows[0].size() - 2], "p999_bin_error");
  EXPECT_EQ(rows[0].back(), "cpu_seconds");
  std::map<std::string, std::vector<double>> budgets, errors;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    ASSERT_EQ(rows[r].size(), rows[0].size());
    const std::string key = rows[r][0] + "/" + rows[r][6];
    budgets[key].push_back(std::stod(rows[r][1]));
    EXPECT_GT(std::stod(rows[r][2]), 0.0);
    const long long samples = std::stoll(rows[r][3]);
    if (rows[r][6] == "samples") {
      errors[rows[r][0]].push_back(std::stod(rows[r][4]));
      EXPECT_EQ(samples, std::llround(std::stod(rows[r][1])));
    } else {
      // A time rung renders passes fitted to its 0.02 s (render/pass_schedule.h): it ends
      // within one unit of the budget (50 ms for the threads to see it), every pair sampled.
      EXPECT_EQ(rows[r][6], "seconds");
      EXPECT_GT(samples, 0);
      EXPECT_LE(std::stod(rows[r][2]), 1.1 * 0.02 + 0.05);
    }
  }
  ASSERT_EQ(budgets.size(), 3u);
  for (const auto& [m, b] : budgets)
    for (std::size_t i = 1; i < b.size(); ++i) EXPECT_GT(b[i], b[i - 1]) << m;
  // 16x the samples: the error falls (by ~4 in expectation; > 1.5 is a 5-sigma-safe bound here).
  ASSERT_EQ(errors.size(), 2u);
  for (const auto& [m, e] : errors) {
    EXPECT_GT(e.front() / e.back(), 1.5) << m;
    for (double v : e) EXPECT_TRUE(std::isfinite(v) && v > 0) << m;
  }

  const cv::Mat png = cv::imread((d / "out" / "speed_vs_error.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(png.empty());
  EXPECT_GE(png.cols, 400);
  EXPECT_GE(png.rows, 300);
  // Both curve colours are drawn (BGR, exact: markers are filled, not antialiased squares).
  int orange = 0;
  for (int y = 0; y < png.rows; ++y)
    for (int x = 0; x < png.cols; ++x)
      if (png.at<cv::Vec3b>(y, x) == cv::Vec3b(14, 127, 255)) ++orange;
  EXPECT_GT(orange, 50);

  std::ifstream md(d / "out" / "summary.md");
  std::stringstream ss;
  ss << md.rdbuf();
  const std::string summary = ss.str();
  for (const char* s : {"Time to 1 %", "Equal-time MSE ratio", "hardware threads", "Reference"})
    EXPECT_NE(summary.find(s), std::string::npos) << s;
  fs::remove_all(d);
}

}  // namespace
}  // namespace ellipsis

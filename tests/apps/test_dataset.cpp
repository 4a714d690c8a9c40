// `ellipsis dataset sample` and the datasets_gen Snakemake workflow: the sampler is
// deterministic in (seed, index), every sampled scene is a valid render config whose objects
// lie in front of the wall and whose signal fits the bins, and the real workflow generates,
// validates, skips and regenerates scenes as a resumable build.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <thread>
#include <string>

#include "cli_runner.h"
#include "ellipsis/core/config_node.h"
#include "ellipsis/datasets/dataset_sampler.h"
#include "ellipsis/scene/render_config.h"

namespace fs = std::filesystem;
using ellipsis::test::run_ellipsis;
using ellipsis::test::slurp;

namespace {

fs::path fresh_dir(const std::string& name) {
  return ellipsis::test::fresh_temp_dir("ellipsis_dataset_" + name + "_");
}

// A dataset with every object kind (the shipped bunny too), distractors and a tiny scan.
fs::path write_dataset(const fs::path& dir, int grid, int seed = 11) {
  const fs::path p = dir / "dataset.yaml";
  std::ofstream(p) << "seed: " << seed << "\n"
                   << "objects:\n  library:\n"
                   << "    - {mesh: " << ELLIPSIS_SOURCE_DIR << "/configs/meshes/bunny.obj}\n"
                   << "    - {shape: quad, size: [1, 0.5]}\n"
                   << "    - {shape: disk}\n    - {shape: box, weight: 2}\n"
                   << "    - {shape: sphere, tessellation: 2}\n"
                   << "    - {shape: glyph, text: SU}\n"
                   << "  count: [1, 3]\n  size: [0.2, 0.6]\n  albedo: [0.3, 0.9]\n"
                   << "  depth: [0.05, 0.9]\n  lateral: [-0.4, 0.4]\n"
                   << "distractors: {count: [0, 2]}\n"
                   << "base:\n  capture: {grid: [" << grid << ", " << grid << "]}\n"
                   << "  time: {bins: 400, bin_width: 0.01, start: 0.0}\n"
                   << "  render: {samples: 2}\n  ground_truth: {resolution: [16, 16]}\n";
  return p;
}

// Procedural shapes only.
ellipsis::DatasetConfig shapes_dataset(const std::string& extra = "") {
  auto doc = ellipsis::ConfigDocument::load_string(
      "seed: 5\nobjects:\n  library: [{shape: quad}, {shape: box, size: [1, 2, 0.5]}, "
      "{shape: sphere}, {shape: disk}, {shape: glyph, text: '0123456789'}]\n  count: [1, 4]\n  size: [0.1, 0.8]\n"
      "  depth: [0.0, 1.2]\n  lateral: [-0.5, 0.5]\ndistractors: {count: [0, 3]}\n"
      "base:\n  time: {bins: 300, bin_width: 0.01, start: 0.0}\n" +
          extra,
      "inline.yaml");
  return ellipsis::parse_dataset_config(ellipsis::ConfigNode::root(doc));
}

}  // namespace

TEST(DatasetSampler, DeterministicInSeedAndIndex) {
  const auto d = shapes_dataset();
  EXPECT_EQ(ellipsis::sample_scene_yaml(d, 3, "a.h5"), ellipsis::sample_scene_yaml(d, 3, "a.h5"));
  EXPECT_NE(ellipsis::sample_scene_yaml(d, 3, "a.h5"), ellipsis::sample_scene_yaml(d, 4, "a.h5"));
  // Scene i does not depend on which scenes were drawn before it (own stream per index).
  const auto d2 = shapes_dataset();
  for (int i = 0; i < 5; ++i) (void)ellipsis::sample_scene(d2, std::uint64_t(i), "x.h5");
  EXPECT_EQ(ellipsis::sample_scene_yaml(d, 7, "a.h5"), ellipsis::sample_scene_yaml(d2, 7, "a.h5"));
  // Another seed, another scene.
  auto other = shapes_dataset();
  other.seed = 6;
  EXPECT_NE(ellipsis::sample_scene_yaml(d, 3, "a.h5"),
            ellipsis::sample_scene_yaml(other, 3, "a.h5"));
}

TEST(DatasetSampler, ScenesRespectRangesWallAndTimeWindow) {
  const auto d = shapes_dataset();
  std::set<ellipsis::ShapeKind> kinds;
  std::set<std::size_t> counts;
  std::set<char> digits;
  for (std::uint64_t i = 0; i < 300; ++i) {
    const auto c = ellipsis::sample_scene(d, i, "s.h5");
    ASSERT_GE(c.objects.size(), 1u);
    ASSERT_LE(c.objects.size(), 7u);
    counts.insert(c.objects.size());
    for (const auto& o : c.objects) {
      kinds.insert(o.shape);
      EXPECT_LE(std::abs(o.position[0]), 0.5);
      EXPECT_LE(std::abs(o.position[1]), 0.5);
      // The bounding sphere (rotation invariant) is clear of the wall: every vertex at z > 0.
      std::array<double, 3> box{};
      if (o.shape == ellipsis::ShapeKind::Box) box = {o.size[0], o.size[1], o.size[2]};
      if (o.shape == ellipsis::ShapeKind::Quad) box = {o.size[0], o.size[1], 0};
      if (o.shape == ellipsis::ShapeKind::Glyph) {
        box = {o.size[0], o.size[1], o.size[2]};
        ASSERT_EQ(o.text.size(), 1u);
        digits.insert(o.text[0]);
      }
      const double r = ellipsis::bounding_radius(o, box);
      EXPECT_GT(o.position[2] - r, 0.0);
      // The configured depth range is honoured unless the clamp had to push the object out.
      EXPECT_LE(o.position[2], std::max(1.2, r + 1e-3) + 1e-12);
      // Every path lies inside [start, start + bins * dt) = [0, 3) m.
      const auto b = ellipsis::path_length_bounds(c, o.position, r);
      EXPECT_GE(b[0], 0.0);
      EXPECT_LT(b[1], 3.0);
    }
  }
  EXPECT_EQ(kinds.size(), 5u);   // every library entry is drawn
  EXPECT_EQ(digits.size(), 10u);  // and every character of the glyph entry
  EXPECT_GE(counts.size(), 5u);  // 1..4 objects plus 0..3 distractors
}

TEST(DatasetSampler, PathBoundsContainTheExtremeConfocalPaths) {
  // Brute force over scan spots and points of the sphere: every 2|x - s| within the bounds.
  ellipsis::RenderConfig c;
  c.capture.extent = {1.0, 0.6};
  const std::array<double, 3> p{0.7, -0.2, 0.4};
  const double r = 0.15;
  const auto b = ellipsis::path_length_bounds(c, p, r);
  double lo = 1e9, hi = 0;
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j)
      for (int k = 0; k < 200; ++k) {
        const double sx = -0.5 + i * 0.05, sy = -0.3 + j * 0.03;
        const double th = std::acos(1 - 2 * (k + 0.5) / 200), ph = k * 2.399963;
        const double x = p[0] + r * std::sin(th) * std::cos(ph);
        const double y = p[1] + r * std::sin(th) * std::sin(ph);
        const double z = p[2] + r * std::cos(th);
        const double L = 2 * std::hypot(x - sx, y - sy, z);
        lo = std::min(lo, L);
        hi = std::max(hi, L);
      }
  EXPECT_LE(b[0], lo);
  EXPECT_GE(b[1], hi);
  EXPECT_NEAR(b[0], lo, 0.02);  // and tight: the extremes are attained on the sphere
  EXPECT_NEAR(b[1], hi, 0.02);
}

TEST(DatasetSampler, IncompatibleRangesAndBadKeysAreLocatedErrors) {
  // A window of 0.5 m cannot hold any path of an object at depth >= 1 m.
  EXPECT_THROW(
      {
        auto d = shapes_dataset();
        d.base.time.bins = 50;
        d.max_attempts = 50;
        (void)ellipsis::sample_scene(d, 0, "s.h5");
      },
      ellipsis::ConfigError);
  try {
    auto doc =
        ellipsis::ConfigDocument::load_string("seed: 1\nobjects: {count: [2, 1]}\n", "bad.yaml");
    (void)ellipsis::parse_dataset_config(ellipsis::ConfigNode::root(doc));
    FAIL() << "expected a ConfigError";
  } catch (const ellipsis::ConfigError& e) {
    EXPECT_EQ(e.where().line, 2);
    EXPECT_NE(std::string(e.what()).find("objects.count"), std::string::npos) << e.what();
  }
  auto doc = ellipsis::ConfigDocument::load_string("base: {scene: {objects: []}}\n", "b.yaml");
  EXPECT_THROW((void)ellipsis::parse_dataset_config(ellipsis::ConfigNode::root(doc)),
               ellipsis::ConfigError);
}

TEST(DatasetCli, SampledConfigsAreDeterministicAndRender) {
  const fs::path dir = fresh_dir("cli");
  const fs::path ds = write_dataset(dir, 4);
  auto r = run_ellipsis("dataset sample '" + ds.string() + "' --count 6 -o '" +
                        (dir / "scenes").string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  auto one = run_ellipsis("dataset sample '" + ds.string() + "' --index 4 -o '" +
                          (dir / "again" / "scene_00004.yaml").string() + "'");
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_EQ(slurp(dir / "scenes" / "scene_00004.yaml"), slurp(dir / "again" / "scene_00004.yaml"));
  EXPECT_NE(slurp(dir / "scenes" / "scene_00004.yaml"), slurp(dir / "scenes" / "scene_00005.yaml"));
  for (int i = 0; i < 6; ++i) {
    const fs::path cfg = dir / "scenes" / ("scene_0000" + std::to_string(i) + ".yaml");
    ASSERT_NO_THROW((void)ellipsis::load_render_config(cfg)) << cfg;
    // Rendered from another working directory: mesh and output paths still resolve.
    auto rr = run_ellipsis("render '" + cfg.string() + "' --quiet", fs::temp_directory_path());
    ASSERT_EQ(rr.status, 0) << cfg << "\n" << rr.err;
    const fs::path h5 = dir / "scenes" / ("scene_0000" + std::to_string(i) + ".h5");
    auto info = run_ellipsis("info '" + h5.string() + "'");
    ASSERT_EQ(info.status, 0) << info.err;
    EXPECT_NE(info.out.find("non-finite:   0"), std::string::npos) << info.out;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(info.out, m, std::regex("total signal: (\\S+)")));
    EXPECT_GT(std::stod(m[1]), 0.0);
  }
  // Usage errors: exit 2, the dataset file named.
  auto bad = run_ellipsis("dataset sample '" + ds.string() + "' -o x.yaml");
  EXPECT_EQ(bad.status, 2);
  std::ofstream(dir / "broken.yaml") << "seed: 1\nobjects: {colour: red}\n";
  bad = run_ellipsis("dataset sample '" + (dir / "broken.yaml").string() + "' --index 0 -o x.yaml");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("broken.yaml:2"), std::string::npos) << bad.err;
  fs::remove_all(dir);
}

namespace {

struct Workflow {
  fs::path dir, ds;
  std::string run(const std::string& extra = "") const {
    const std::string cmd = "cd '" + dir.string() + "' && ELLIPSIS='" + ELLIPSIS_EXE +
                            "' snakemake -s '" + ELLIPSIS_SOURCE_DIR +
                            "/datasets_gen/Snakefile' --cores 2 --config scenes=4 out_dir=ds "
                            "dataset='" +
                            ds.string() + "' " + extra + " > '" + (dir / "log.txt").string() +
                            "' 2>&1";
    const int raw = std::system(cmd.c_str());
    const std::string log = slurp(dir / "log.txt");
    EXPECT_EQ(WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, 0) << log;
    return log;
  }
};

// How many jobs of `rule` Snakemake's job-stats table lists (0 when absent).
int jobs_of(const std::string& log, const std::string& rule) {
  std::smatch m;
  if (!std::regex_search(log, m, std::regex("\\n" + rule + "\\s+(\\d+)\\s+\\d+\\s+\\d+"))) return 0;
  return std::stoi(m[1]);
}

}  // namespace

TEST(DatasetWorkflow, SnakemakeGeneratesValidatesResumesAndRegenerates) {
  if (std::system("command -v snakemake > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "snakemake is not on PATH (Debian package `snakemake`): workflow not tested";
  Workflow w;
  w.dir = fresh_dir("workflow");
  w.ds = write_dataset(w.dir, 8, 23);

  const std::string first = w.run();
  EXPECT_EQ(jobs_of(first, "sample"), 4) << first;
  EXPECT_EQ(jobs_of(first, "render"), 4) << first;
  EXPECT_EQ(jobs_of(first, "validate"), 4) << first;
  const fs::path out = w.dir / "ds";
  std::ifstream manifest(out / "manifest.jsonl");
  std::string line;
  std::set<std::string> ids;
  std::map<std::string, fs::file_time_type> stamps;
  while (std::getline(manifest, line)) {
    std::smatch m;
    ASSERT_TRUE(std::regex_search(line, m, std::regex("\"scene_id\": \"(\\d{5})\""))) << line;
    const std::string id = m[1];
    ids.insert(id);
    for (const char* key : {"\"seed\": 23", "\"render_seconds\"", "\"sha256\"", "\"objects\"",
                            "\"sizes\"", "\"split\""})
      EXPECT_NE(line.find(key), std::string::npos) << key << " missing in " << line;
    const fs::path h5 = out / "captures" / ("scene_" + id + ".h5");
    EXPECT_NE(line.find("captures/scene_" + id + ".h5"), std::string::npos);
    auto info = run_ellipsis("info '" + h5.string() + "'");
    ASSERT_EQ(info.status, 0) << info.err;
    EXPECT_NE(info.out.find("(400, 8, 8)"), std::string::npos) << info.out;
    EXPECT_NE(info.out.find("non-finite:   0"), std::string::npos);
    EXPECT_NE(line.find("\"capture\": " + std::to_string(fs::file_size(h5))), std::string::npos)
        << "size of " << h5 << " in " << line;
    stamps[id] = fs::last_write_time(h5);
  }
  EXPECT_EQ(ids, (std::set<std::string>{"00000", "00001", "00002", "00003"}));
  // The splits partition the scenes.
  std::multiset<std::string> split_ids;
  for (const char* s : {"train", "val", "test"}) {
    std::ifstream in(out / "splits" / (std::string(s) + ".txt"));
    while (std::getline(in, line)) split_ids.insert(line);
  }
  EXPECT_EQ(split_ids, (std::multiset<std::string>(ids.begin(), ids.end())));

  // Rerun: nothing to do.
  const std::string again = w.run();
  EXPECT_NE(again.find("Nothing to be done"), std::string::npos) << again;

  // One capture deleted: exactly that scene is rendered (and validated) again.
  fs::remove(out / "captures" / "scene_00002.h5");
  const std::string redo = w.run();
  EXPECT_EQ(jobs_of(redo, "render"), 1) << redo;
  EXPECT_EQ(jobs_of(redo, "validate"), 1) << redo;
  EXPECT_EQ(jobs_of(redo, "sample"), 0) << redo;
  ASSERT_TRUE(fs::exists(out / "captures" / "scene_00002.h5"));
  for (const auto& [id, stamp] : stamps)
    if (id != "00002") {
      EXPECT_EQ(fs::last_write_time(out / "captures" / ("scene_" + id + ".h5")), stamp) << id;
    }

  // A corrupt capture fails validation, which removes it; the next run renders it again.
  std::ofstream(out / "captures" / "scene_00001.h5", std::ios::trunc) << "not hdf5";
  {
    const std::string cmd = "cd '" + w.dir.string() + "' && ELLIPSIS='" + ELLIPSIS_EXE +
                            "' snakemake -s '" + ELLIPSIS_SOURCE_DIR +
                            "/datasets_gen/Snakefile' --cores 2 --config scenes=4 out_dir=ds "
                            "dataset='" +
                            w.ds.string() + "' > /dev/null 2>&1";
    EXPECT_NE(std::system(cmd.c_str()), 0);
  }
  EXPECT_FALSE(fs::exists(out / "captures" / "scene_00001.h5"));
  const std::string healed = w.run();
  EXPECT_EQ(jobs_of(healed, "render"), 1) << healed;
  EXPECT_TRUE(fs::exists(out / "captures" / "scene_00001.h5"));

  // No wall-time bound here: it failed under load; the workflow's cost is the renders', which
  // `ellipsis bench` measures.
  fs::remove_all(w.dir);
}

TEST(DatasetSampler, SensorParametersDrawnFromRanges) {
  const auto plain = shapes_dataset();
  const auto d = shapes_dataset("sensor:\n  peak: [10, 10000]\n  ambient: [0.1, 2]\n  fwhm: [0.01, 0.03]\n");
  ASSERT_TRUE(d.sensor.enabled);
  double log_sum = 0;
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    const ellipsis::RenderConfig c = ellipsis::sample_scene(d, std::uint64_t(i), "x.h5");
    ASSERT_TRUE(c.sensor.spad());
    EXPECT_GE(c.sensor.photons.peak, 10.0);
    EXPECT_LE(c.sensor.photons.peak, 10000.0);
    EXPECT_GE(c.sensor.ambient, 0.1);
    EXPECT_LE(c.sensor.ambient, 2.0);
    EXPECT_GE(c.sensor.temporal_response.fwhm, 0.01);
    EXPECT_LE(c.sensor.temporal_response.fwhm, 0.03);
    log_sum += std::log10(c.sensor.photons.peak);
    // The geometry is the one drawn without the sensor section (separate stream).
    const ellipsis::RenderConfig g = ellipsis::sample_scene(plain, std::uint64_t(i), "x.h5");
    ASSERT_EQ(c.objects.size(), g.objects.size());
    for (std::size_t k = 0; k < c.objects.size(); ++k) EXPECT_EQ(c.objects[k].position, g.objects[k].position);
  }
  // Log-uniform over [1, 4] decades: mean 2.5, standard error 0.87 / sqrt(n).
  EXPECT_NEAR(log_sum / n, 2.5, 5 * 0.87 / std::sqrt(double(n)));
  // The sampled config, written and read back, keeps its sensor.
  auto doc = ellipsis::ConfigDocument::load_string(ellipsis::sample_scene_yaml(d, 3, "a.h5"), "s.yaml");
  const ellipsis::RenderConfig back = ellipsis::parse_render_config(ellipsis::ConfigNode::root(doc));
  EXPECT_TRUE(back.sensor.spad());
  EXPECT_EQ(back.sensor.seed, ellipsis::sample_scene(d, 3, "a.h5").sensor.seed);
}

// kill -9 of snakemake itself mid-run (its render job orphaned or cut short), then the README's
// command again: it finds no "Directory cannot be locked" (the stale lock is removed), redoes only
// the scenes whose captures are missing, and the workflow's state lives with the dataset
// (--directory), not in the directory it was launched from.
TEST(DatasetWorkflow, KillNineOfSnakemakeThenRerunRedoesOnlyTheMissingWork) {
  if (std::system("command -v snakemake > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "snakemake is not on PATH (Debian package `snakemake`): workflow not tested";
  const fs::path dir = fresh_dir("kill");
  const fs::path ds = write_dataset(dir, 8, 29);
  const std::string command = "cd '" + dir.string() + "' && ELLIPSIS='" + ELLIPSIS_EXE +
                              "' exec snakemake -s '" + ELLIPSIS_SOURCE_DIR +
                              "/datasets_gen/Snakefile' --cores 1 --rerun-incomplete "
                              "--directory out/ds --config scenes=4 dataset='" +
                              ds.string() + "'";
  const fs::path captures = dir / "out/ds/captures";
  auto count_captures = [&] {
    int n = 0;
    if (fs::exists(captures))
      for (const auto& e : fs::directory_iterator(captures))
        n += e.path().filename().string().ends_with(".gt.h5");
    return n;
  };

  const pid_t pid = fork();
  if (pid == 0) {
    const std::string quiet = command + " > '" + (dir / "killed.log").string() + "' 2>&1";
    execl("/bin/sh", "sh", "-c", quiet.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill as soon as the first scene is rendered, while the others are pending or running.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (count_captures() < 1 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  waitpid(pid, nullptr, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // an orphaned render may finish
  const int done_before = count_captures();
  ASSERT_GE(done_before, 1);
  ASSERT_LT(done_before, 4) << "the run finished before the kill: nothing to test";
  ASSERT_TRUE(fs::exists(dir / "out/ds/.snakemake/locks")) << slurp(dir / "killed.log");
  EXPECT_FALSE(fs::is_empty(dir / "out/ds/.snakemake/locks")) << "no stale lock to handle";

  const std::string log_path = (dir / "rerun.log").string();
  const int raw = std::system((command + " > '" + log_path + "' 2>&1").c_str());
  const std::string log = slurp(log_path);
  ASSERT_EQ(WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, 0) << log;
  EXPECT_EQ(log.find("cannot be locked"), std::string::npos) << log;
  EXPECT_NE(log.find("stale Snakemake lock"), std::string::npos) << log;
  // Scenes whose captures were complete are not rendered again (at most one was cut short).
  const int rerendered = jobs_of(log, "render");
  EXPECT_GE(rerendered, 4 - done_before) << log;
  EXPECT_LE(rerendered, 4 - done_before + 1) << log;
  EXPECT_EQ(count_captures(), 4);
  EXPECT_TRUE(fs::exists(dir / "out/ds/manifest.jsonl"));
  // State with the dataset; nothing in the launch directory.
  EXPECT_TRUE(fs::exists(dir / "out/ds/.snakemake/metadata"));
  EXPECT_FALSE(fs::exists(dir / ".snakemake"));
  fs::remove_all(dir);
}

// Shared helpers of the io tests: a per-test scratch directory and small deterministic captures.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <random>
#include <set>
#include <string>

#include "ellipsis/core/error.h"
#include "ellipsis/io/capture.h"

namespace ellipsis::test {

class ScratchDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    m_dir = std::filesystem::temp_directory_path() /
            ("ellipsis_io_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
             std::to_string(getpid()));
    std::filesystem::remove_all(m_dir);
    std::filesystem::create_directories(m_dir);
  }
  void TearDown() override { std::filesystem::remove_all(m_dir); }
  const std::filesystem::path& dir() const { return m_dir; }
  // Entries of the scratch directory (to check that no temporary file is left behind).
  std::size_t entries(const std::filesystem::path& d) const {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(d)) ++n;
    return n;
  }
  std::size_t entries() const { return entries(m_dir); }

 private:
  std::filesystem::path m_dir;
};

// The time axis, device positions and histogram values that the test captures share: values
// that differ in every bin (and sub-normal-free floats with full mantissas).
inline void fill_capture(Capture& c, unsigned seed) {
  c.delta_t = 0.005;
  c.t_start = 0.125;
  c.laser_xyz = Vec3(-0.5, 0.0, 0.25);
  c.sensor_xyz = Vec3(-0.4, 0.1, 0.3);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (float& v : c.H) v = u(rng) * 1e-3f;
}

// A confocal capture on the default wall, non-square so that transposes show, with values that
// differ in every bin (and sub-normal-free floats with full mantissas).
inline Capture make_capture(int nx = 5, int ny = 3, int bins = 7, unsigned seed = 1) {
  Capture c;
  c.resize(nx, ny, bins);
  set_planar_grid(c, 1.0, 0.6);
  fill_capture(c, seed);
  c.scene_info = "scene:\n  objects:\n    - shape: quad\n      albedo: 0.8\nnote: \"größe µm\"\n";
  return c;
}

// A capture of any mode on the default wall: sensor grid nx x ny over 1.0 x 0.6 m; laser grid
// (exhaustive) laser_nx x laser_ny over 0.8 x 0.4 m, or (single) one spot off the centre.
inline Capture make_mode_capture(CaptureMode mode, int laser_nx, int laser_ny, int nx, int ny,
                                 int bins, unsigned seed = 1) {
  Capture c;
  c.resize(mode, laser_nx, laser_ny, nx, ny, bins);
  set_planar_grid(c, 1.0, 0.6);
  if (mode == CaptureMode::Exhaustive) set_planar_laser_grid(c, 0.8, 0.4);
  if (mode == CaptureMode::Single) c.laser_grid_xyz[0] = Vec3(0.15, -0.05, 0.0);
  fill_capture(c, seed);
  c.scene_info = "scene:\n  objects:\n    - shape: quad\n";
  return c;
}

// The root keys of a tal capture file, exactly (docs/conventions.md "Output: capture file").
inline const std::set<std::string> kTalKeys = {"H",
                                               "H_format",
                                               "sensor_xyz",
                                               "laser_xyz",
                                               "sensor_grid_xyz",
                                               "laser_grid_xyz",
                                               "sensor_grid_normals",
                                               "laser_grid_normals",
                                               "sensor_grid_format",
                                               "laser_grid_format",
                                               "volume_format",
                                               "delta_t",
                                               "t_start",
                                               "t_accounts_first_and_last_bounces",
                                               "scene_info"};

// Expects an InputError whose message names the file and contains `what`.
template <typename F>
void expect_input_error(F&& f, const std::filesystem::path& file, const std::string& what) {
  try {
    f();
    ADD_FAILURE() << "no InputError for " << file << " (" << what << ")";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

// read() must throw an InputError whose message holds every one of `needles`.
template <class Read>
void expect_input_error(Read&& read, std::initializer_list<std::string> needles) {
  try {
    read();
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    for (const std::string& n : needles) EXPECT_NE(msg.find(n), std::string::npos) << msg;
  }
}

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace ellipsis::test

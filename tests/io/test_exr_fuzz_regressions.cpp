// Regressions found by fuzz/fuzz_exr (docs/reliability.md "Fuzzing"): EXR headers whose sizes
// made OpenEXR allocate (and ASan clear) gigabytes before reading anything are refused by the
// header check in read_exr (simulator/src/io/exr_file.cpp, check_exr_header), quickly, with the
// file named, before OpenEXR opens the file; a streak set is sized as a capture before one is
// allocated.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

#include "ellipsis/core/error.h"
#include "ellipsis/io/capture_format.h"
#include "ellipsis/io/exr_file.h"
#include "io_test_util.h"

namespace ellipsis {
namespace {

using ExrFuzzRegression = test::ScratchDir;
namespace fs = std::filesystem;

const fs::path kData = fs::path(ELLIPSIS_SOURCE_DIR) / "tests/data/fuzz";
// OpenEXR took over 10 s (under ASan) on the reproducer; the header check takes microseconds.
constexpr double kQuickSeconds = 1.0;

void expect_quick_refusal(const fs::path& path, const std::string& needle) {
  const auto t0 = std::chrono::steady_clock::now();
  test::expect_input_error([&] { (void)read_exr(path); }, {path.string(), needle});
  const std::chrono::duration<double> took = std::chrono::steady_clock::now() - t0;
  EXPECT_LT(took.count(), kQuickSeconds);
}

// A 4 x 2 float EXR from our writer whose dataWindow max (x, y) is then set to the given values.
fs::path exr_with_window(const fs::path& dir, const std::string& name, std::int32_t max_x,
                         std::int32_t max_y) {
  ExrImage img;
  img.width = 4;
  img.height = 2;
  img.channels = {"Y"};
  img.planes = {std::vector<float>(8, 0.5f)};
  const fs::path path = dir / name;
  write_exr(img, path);
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string key("dataWindow\0box2i\0", 17);
  const std::size_t at = bytes.find(key);
  EXPECT_NE(at, std::string::npos);
  const std::size_t box = at + key.size() + 4;  // after the int32 size: xMin yMin xMax yMax
  std::memcpy(&bytes[box + 8], &max_x, 4);
  std::memcpy(&bytes[box + 12], &max_y, 4);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  return path;
}

TEST_F(ExrFuzzRegression, AttributeClaimingMoreBytesThanTheFileIsRefused) {
  // The fuzzer's reproducer: attribute ellipsis_mode claims 1886220131 bytes in a 779-byte file.
  expect_quick_refusal(kData / "exr_attribute_claims_too_much.exr",
                       "attribute 'ellipsis_mode' claims 1886220131 bytes");
}

TEST_F(ExrFuzzRegression, DataWindowNeedingMoreChunksThanTheFileHoldsIsRefused) {
  // 2^30 scan lines need 2^26 ZIP chunks, each with an 8-byte offset, in a file of ~300 bytes.
  expect_quick_refusal(exr_with_window(dir(), "tall.exr", 3, (1 << 30) - 1), "chunk offsets");
}

TEST_F(ExrFuzzRegression, DataWindowBeyondTheMemoryBudgetIsRefused) {
  // One scan line (one chunk) of 2^30 pixels: 4 GiB of float32, over a 256 MiB budget.
  setenv("ELLIPSIS_MEMORY_BUDGET", "256M", 1);
  expect_quick_refusal(exr_with_window(dir(), "wide.exr", (1 << 30) - 1, 0), "memory budget");
  unsetenv("ELLIPSIS_MEMORY_BUDGET");
}

TEST_F(ExrFuzzRegression, FixedSizeAttributeWithAnotherSizeIsRefused) {
  // The fuzzer's reproducer: ellipsis_sensor_z, a double, claims 30 bytes. OpenEXR reads 8, and
  // its parse of the rest of the header then meets an attribute of garbage size.
  expect_quick_refusal(kData / "exr_double_attribute_of_30_bytes.exr",
                       "'ellipsis_sensor_z' of type double claims 30 bytes; that type has 8");
}

TEST_F(ExrFuzzRegression, StreakSetWhoseFirstFrameClaimsAHugeScanIsRefusedBeforeAllocating) {
  // The fuzzer's reproducer (fuzz_exr, 2026-12-18; libFuzzer's out-of-memory): a frame_0.exr
  // whose data window is millions of pixels wide and one bin tall. The image itself fits the
  // budget, but the capture it describes (a position and a normal per scan point, 48 bytes,
  // against 4 for its one bin of H) was allocated unchecked: 800 MB.
  setenv("ELLIPSIS_MEMORY_BUDGET", "256M", 1);
  fs::create_directories(dir() / "streaks");
  fs::copy_file(kData / "exr_streak_claims_wide_grid.exr", dir() / "streaks/frame_0.exr");
  const fs::path frame = dir() / "streaks/frame_0.exr";
  test::expect_input_error([&] { (void)read_capture(dir() / "streaks", {}); },
                           {frame.string(), "reading this streak set", "sensor grid"});
  unsetenv("ELLIPSIS_MEMORY_BUDGET");
}

TEST_F(ExrFuzzRegression, UnmodifiedFileStillReads) {
  const ExrImage img = read_exr(exr_with_window(dir(), "same.exr", 3, 1));
  EXPECT_EQ(img.width, 4);
  EXPECT_EQ(img.height, 2);
  EXPECT_EQ(img.planes.at(0), std::vector<float>(8, 0.5f));
}

}  // namespace
}  // namespace ellipsis

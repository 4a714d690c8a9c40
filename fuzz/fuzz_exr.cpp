// libFuzzer target: the EXR streak-set reader (read_exr_streaks through read_capture's format
// detection, exr_file.h). Byte 0 picks how the input becomes a directory of frame_<n>.exr:
//   even: the rest is the bytes of frame_0.exr (OpenEXR's parser and our header checks);
//   odd:  structure-aware, the rest describes a streak set (rows, size, channels and their
//         pixel types, which ellipsis_* attributes exist with which values and types, a missing
//         or mis-sized row, a shifted data window) that OpenEXR's writer builds, so that
//         mutations reach our reader's logic (streak_values, the time axis, the mode) instead of
//         dying in OpenEXR's own parser.
// Bad input must be an InputError; anything else is a bug.
#include <ImfChannelList.h>
#include <ImfDoubleAttribute.h>
#include <ImfFloatAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "ellipsis/core/error.h"
#include "ellipsis/io/capture_format.h"
#include "temp_file.h"

namespace {

namespace fs = std::filesystem;

// Reads bytes off the input; past its end, zeros.
struct Bytes {
  const std::uint8_t* data;
  std::size_t size, pos = 0;
  std::uint8_t next() { return pos < size ? data[pos++] : 0; }
  void fill(void* out, std::size_t n) {
    auto* o = static_cast<std::uint8_t*>(out);
    for (std::size_t i = 0; i < n; ++i) o[i] = next();
  }
};

const char* const kChannels[] = {"Y", "R", "G", "B", "A", "Z"};
const char* const kNumbers[] = {"ellipsis_delta_t", "ellipsis_t_start", "ellipsis_extent_x",
                                "ellipsis_extent_y", "ellipsis_t_accounts_first_and_last_bounces",
                                "ellipsis_laser_x", "ellipsis_sensor_z", "ellipsis_laser_spot_x"};
const char* const kModes[] = {"confocal", "single", "exhaustive", ""};
constexpr int kRowsMax = 3, kWidthMax = 16, kHeightMax = 32;

// A value for a number attribute: mostly sensible, sometimes raw bits (NaN, Inf, negative).
double number_value(Bytes& in) {
  const std::uint8_t pick = in.next();
  if (pick % 4 != 0) return 0.005 * (pick % 64);
  double v;
  in.fill(&v, sizeof v);
  return v;
}

// Conversions without undefined behaviour (a double beyond float's or int's range).
float to_float(double v) {
  if (std::isfinite(v) && std::fabs(v) > FLT_MAX) return v > 0 ? INFINITY : -INFINITY;
  return float(v);
}
int to_int(double v) { return std::isfinite(v) && std::fabs(v) < 1e6 ? int(v * 100) % 1000 : 7; }

void write_frame(Bytes& in, const fs::path& file, int width, int height, std::uint8_t channels,
                 std::uint8_t attributes, const std::string& mode) {
  const Imath::Box2i display({0, 0}, {width - 1, height - 1});
  const int shift = std::int8_t(in.next()) % 4;
  const Imath::Box2i window({shift, shift}, {shift + width - 1, shift + height - 1});
  Imf::Header header(display, window);
  header.compression() = Imf::ZIP_COMPRESSION;
  for (int a = 0; a < 8; ++a) {
    if (!(attributes >> a & 1)) continue;
    const double v = number_value(in);
    switch (in.next() % 3) {
      case 0: header.insert(kNumbers[a], Imf::DoubleAttribute(v)); break;
      case 1: header.insert(kNumbers[a], Imf::FloatAttribute(to_float(v))); break;
      default: header.insert(kNumbers[a], Imf::IntAttribute(to_int(v))); break;
    }
  }
  if (!mode.empty()) header.insert("ellipsis_mode", Imf::StringAttribute(mode));
  const std::size_t pixels = std::size_t(width) * height;
  std::vector<std::vector<std::uint32_t>> planes;  // 4 bytes per pixel holds every type
  Imf::FrameBuffer frame;
  for (int ch = 0; ch < 6; ++ch) {
    if (!(channels >> ch & 1)) continue;
    const auto type = Imf::PixelType(in.next() % Imf::NUM_PIXELTYPES);
    header.channels().insert(kChannels[ch], Imf::Channel(type));
    planes.emplace_back(pixels);
    in.fill(planes.back().data(), std::min<std::size_t>(pixels * 4, 256));
    const std::size_t bytes = type == Imf::HALF ? 2 : 4;
    frame.insert(kChannels[ch],
                 Imf::Slice::Make(type, planes.back().data(), window, bytes, bytes * width));
  }
  Imf::OutputFile out(file.c_str(), header);
  out.setFrameBuffer(frame);
  out.writePixels(height);
}

// The streak set the structure-aware input describes, in `dir`; false if it describes none.
bool build_streak_set(Bytes in, const fs::path& dir) {
  const int rows = 1 + in.next() % kRowsMax;
  const int width = 1 + in.next() % kWidthMax, height = 1 + in.next() % kHeightMax;
  const std::uint8_t channels = in.next() & 0x3f, attributes = in.next();
  const std::string mode = kModes[in.next() % 4];
  const std::uint8_t faults = in.next();  // bit 0: row 1 mis-sized, bit 1: row 1 missing
  if (channels == 0) return false;
  for (int row = 0; row < rows; ++row) {
    if (row == 1 && (faults & 2)) continue;
    const int w = row == 1 && (faults & 1) ? width + 1 : width;
    write_frame(in, dir / ("frame_" + std::to_string(row) + ".exr"), w, height, channels,
                attributes, mode);
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // A header may claim a huge image: the reader must refuse it against this budget, well inside
  // libFuzzer's -rss_limit_mb.
  setenv("ELLIPSIS_MEMORY_BUDGET", "256M", 1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ellipsis;
  if (size == 0) return 0;
  const fs::path dir = fuzz::scratch_path("streaks");
  fs::remove_all(dir);
  fs::create_directories(dir);
  if (data[0] % 2 == 0) {
    fuzz::write_bytes(dir / "frame_0.exr", data + 1, size - 1);
  } else {
    try {
      if (!build_streak_set(Bytes{data + 1, size - 1}, dir)) return 0;
    } catch (const std::exception&) {
      return 0;  // OpenEXR's writer refused the description: nothing to read
    }
  }
  // Half the inputs give the time axis and extent as options (foreign streak sets need them).
  CaptureReadOptions options;
  if (data[0] & 2) {
    options.delta_t = 0.01;
    options.extent = std::array<double, 2>{1.0, 1.0};
  }
  try {
    (void)read_capture(dir, options);
  } catch (const InputError&) {
  }
  return 0;
}

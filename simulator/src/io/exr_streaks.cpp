// x-t streak sets (exr_file.h): a directory of frame_<iy>.exr, one streak image per scan row,
// x along the width and time along the height. That is the per-row layout transient renderers
// write (a streak camera images one scan line against time); the directory and file names follow
// the Mitsuba 2 transient-NLOS renderer (frame_<n>.exr, n numbered from 0).
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>

#include "capture_formats.h"
#include "ellipsis/core/error.h"
#include "ellipsis/core/memory_budget.h"
#include "ellipsis/io/atomic_file.h"
#include "ellipsis/io/exr_file.h"

namespace ellipsis {

namespace {

// Header attribute names of our streak files.
constexpr const char* kDeltaT = "ellipsis_delta_t";
constexpr const char* kTStart = "ellipsis_t_start";
constexpr const char* kExtentX = "ellipsis_extent_x";
constexpr const char* kExtentY = "ellipsis_extent_y";
constexpr const char* kDeviceLegs = "ellipsis_t_accounts_first_and_last_bounces";
constexpr const char* kMode = "ellipsis_mode";
constexpr const char* kSceneInfo = "ellipsis_scene_info";
const char* const kLaserXyz[3] = {"ellipsis_laser_x", "ellipsis_laser_y", "ellipsis_laser_z"};
const char* const kSensorXyz[3] = {"ellipsis_sensor_x", "ellipsis_sensor_y", "ellipsis_sensor_z"};
const char* const kSpotXyz[3] = {"ellipsis_laser_spot_x", "ellipsis_laser_spot_y",
                                 "ellipsis_laser_spot_z"};

std::filesystem::path frame_path(const std::filesystem::path& dir, int row) {
  return dir / fmt::format("frame_{}.exr", row);
}

// n of "frame_<n>.exr", or -1.
int frame_number(const std::filesystem::path& file) {
  const std::string name = file.filename().string();
  const std::string prefix = "frame_", suffix = ".exr";
  if (name.size() <= prefix.size() + suffix.size() || name.rfind(prefix, 0) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
    return -1;
  int n = -1;
  const char* first = name.data() + prefix.size();
  const char* last = name.data() + name.size() - suffix.size();
  const auto [end, ec] = std::from_chars(first, last, n);
  return ec == std::errc() && end == last ? n : -1;
}

std::vector<std::pair<int, std::filesystem::path>> list_frames(const std::filesystem::path& dir) {
  std::vector<std::pair<int, std::filesystem::path>> frames;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return frames;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
    if (const int n = frame_number(entry.path()); n >= 0 && entry.is_regular_file(ec))
      frames.emplace_back(n, entry.path());
  std::sort(frames.begin(), frames.end());
  return frames;
}

// The one value per pixel of a streak file: Y, else R + G + B (a renderer's colour channels;
// alpha is not light), else its only channel.
std::vector<float> streak_values(const ExrImage& image, const std::filesystem::path& file) {
  if (const auto* y = image.channel("Y")) return *y;
  const auto *r = image.channel("R"), *g = image.channel("G"), *b = image.channel("B");
  if (r && g && b) {
    std::vector<float> sum(r->size());
    for (std::size_t i = 0; i < sum.size(); ++i) sum[i] = (*r)[i] + (*g)[i] + (*b)[i];
    return sum;
  }
  if (image.channels.size() == 1) return image.planes.front();
  std::string names;
  for (const std::string& n : image.channels) names += (names.empty() ? "" : ", ") + n;
  throw InputError(SourceLocation{file.string()},
                   fmt::format("no streak channel: expected Y, R/G/B or a single channel, "
                               "found [{}]",
                               names));
}

}  // namespace

std::vector<std::string> exr_streaks_unrepresentable(const Capture& c) {
  std::vector<std::string> out;
  if (c.mode == CaptureMode::Exhaustive)
    out.push_back(detail::mode_refusal(
        c, "a streak set holds one histogram per sensor spot (confocal or single)"));
  double ex = 0, ey = 0;
  if (!detail::planar_grid_extent(c, ex, ey))
    out.push_back(
        "a scan grid that is not the default wall's cell-centre grid (z = 0, centred on the "
        "origin, normal +z): a streak set stores only the extent");
  return out;
}

void write_exr_streaks(const Capture& c, const std::filesystem::path& dir) {
  detail::check_capture_for_writing(c, dir);
  if (const auto refused = exr_streaks_unrepresentable(c); !refused.empty())
    throw RuntimeError(
        fmt::format("cannot write streak set '{}': {}", dir.string(), refused.front()));
  double ex = 0, ey = 0;
  detail::planar_grid_extent(c, ex, ey);
  AtomicDirectory out(dir);
  ExrImage streak;
  streak.width = c.nx;
  streak.height = c.bins;
  streak.channels = {"Y"};
  streak.numbers = {{kDeltaT, c.delta_t},
                    {kTStart, c.t_start},
                    {kExtentX, ex},
                    {kExtentY, ey},
                    {kDeviceLegs, c.t_accounts_first_and_last_bounces ? 1.0 : 0.0}};
  for (int k = 0; k < 3; ++k) {
    streak.numbers[kLaserXyz[k]] = c.laser_xyz[k];
    streak.numbers[kSensorXyz[k]] = c.sensor_xyz[k];
    if (c.mode == CaptureMode::Single) streak.numbers[kSpotXyz[k]] = c.laser_grid_xyz.at(0)[k];
  }
  streak.texts[kMode] = to_string(c.mode);
  for (int iy = 0; iy < c.ny; ++iy) {
    std::vector<float> plane(std::size_t(c.nx) * c.bins);
    for (int ix = 0; ix < c.nx; ++ix)
      for (int k = 0; k < c.bins; ++k) plane[std::size_t(k) * c.nx + ix] = c.histogram(ix, iy)[k];
    streak.planes = {std::move(plane)};
    if (iy == 0 && !c.scene_info.empty()) streak.texts[kSceneInfo] = c.scene_info;
    if (iy == 1) streak.texts.erase(kSceneInfo);
    write_exr(streak, frame_path(out.temp_path(), iy));
  }
  write_exr_steady(c, out.temp_path() / "steady.exr");
  out.commit();
}

bool is_exr_streak_set(const std::filesystem::path& dir) {
  return !list_frames(dir).empty();
}

Capture read_exr_streaks(const std::filesystem::path& dir, const CaptureReadOptions& options) {
  const SourceLocation where{dir.string()};
  const auto frames = list_frames(dir);
  if (frames.empty()) throw InputError(where, "no frame_<row>.exr streak images in the directory");
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (frames[i].first != int(i))
      throw InputError(where, fmt::format("streak rows must be frame_0.exr .. frame_{}.exr; "
                                          "frame_{}.exr is missing",
                                          frames.size() - 1, i));
  const ExrImage first = read_exr(frames.front().second);
  auto stored = [&](const char* key) -> std::optional<double> {
    if (auto it = first.numbers.find(key); it != first.numbers.end()) return it->second;
    return std::nullopt;
  };
  auto required = [&](std::optional<double> given, const char* key, const char* option) {
    if (given) return *given;
    if (const auto v = stored(key)) return *v;
    throw InputError(
        SourceLocation{frames.front().second.string()},
        fmt::format("the streak images do not store {}: give it with {}", key + 9, option));
  };
  const double delta_t = required(options.delta_t, kDeltaT, "--delta-t");
  const double t_start = options.t_start ? *options.t_start : stored(kTStart).value_or(0.0);
  const double ex = options.extent ? (*options.extent)[0] : required({}, kExtentX, "--extent");
  const double ey = options.extent ? (*options.extent)[1] : required({}, kExtentY, "--extent");
  if (!(delta_t > 0) || !std::isfinite(delta_t))
    throw InputError(where, fmt::format("delta_t must be positive, is {}", delta_t));
  if (!std::isfinite(t_start)) throw InputError(where, "t_start is not finite");
  if (!(ex >= 0 && ey >= 0 && std::isfinite(ex) && std::isfinite(ey)))
    throw InputError(where,
                     fmt::format("the scan extent must be finite and >= 0, is [{}, {}]", ex, ey));

  const int nx = first.width, bins = first.height, ny = int(frames.size());
  const std::string mode = first.texts.count(kMode) ? first.texts.at(kMode) : "confocal";
  // Sized before anything is allocated: the first frame's width claims the scan's rows.
  MemoryEstimate need;
  add_capture_arrays(need, mode == "single" ? CaptureMode::Single : CaptureMode::Confocal, 1, 1, nx,
                     ny, bins);
  require_memory(need, "reading this streak set",
                 "its first frame's header claims more than this machine can hold (set "
                 "ELLIPSIS_MEMORY_BUDGET to allow it)",
                 SourceLocation{frames.front().second.string()});
  Capture c;
  if (mode == "single")
    c.resize(CaptureMode::Single, 1, 1, nx, ny, bins);
  else if (mode == "confocal")
    c.resize(nx, ny, bins);
  else
    throw InputError(SourceLocation{frames.front().second.string()},
                     fmt::format("mode '{}' is not one a streak set holds", mode));
  set_planar_grid(c, ex, ey);
  for (int k = 0; k < 3; ++k) {
    c.laser_xyz[k] = stored(kLaserXyz[k]).value_or(0.0);
    c.sensor_xyz[k] = stored(kSensorXyz[k]).value_or(0.0);
    if (c.mode == CaptureMode::Single) c.laser_grid_xyz[0][k] = stored(kSpotXyz[k]).value_or(0.0);
  }
  c.delta_t = delta_t;
  c.t_start = t_start;
  c.t_accounts_first_and_last_bounces = stored(kDeviceLegs).value_or(0.0) != 0.0;
  c.source_format = "exr";
  if (first.texts.count(kSceneInfo)) c.scene_info = first.texts.at(kSceneInfo);

  for (int iy = 0; iy < ny; ++iy) {
    const std::filesystem::path& file = frames[iy].second;
    const ExrImage image = iy == 0 ? first : read_exr(file);
    if (image.width != nx || image.height != bins)
      throw InputError(SourceLocation{file.string()},
                       fmt::format("streak image is {} x {}, frame_0.exr is {} x {} (x by t)",
                                   image.width, image.height, nx, bins));
    const std::vector<float> values = streak_values(image, file);
    std::size_t bad = 0;
    for (int ix = 0; ix < nx; ++ix)
      for (int k = 0; k < bins; ++k) {
        const float v = values[std::size_t(k) * nx + ix];
        bad += std::isfinite(v) ? 0 : 1;
        c.histogram(ix, iy)[k] = v;
      }
    if (bad)
      throw InputError(SourceLocation{file.string()},
                       fmt::format("streak image holds {} non-finite values", bad));
  }
  return c;
}

namespace detail {

CaptureFormatInfo exr_format_info() {
  CaptureFormatInfo f;
  f.name = "exr";
  f.description = "OpenEXR x-t streak set (directory of frame_<row>.exr, float32)";
  f.extensions = {""};
  f.detect = is_exr_streak_set;
  f.read = read_exr_streaks;
  f.write = write_exr_streaks;
  f.unrepresentable = exr_streaks_unrepresentable;
  f.changes = [](const Capture&) { return std::vector<std::string>{}; };
  return f;
}

}  // namespace detail
}  // namespace ellipsis

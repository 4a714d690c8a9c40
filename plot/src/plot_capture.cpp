// The capture views of `ellipsis plot` (plot.h). Times are metres of optical path; the
// picosecond scale (t / c) is for display only.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "ellipsis/core/error.h"
#include "ellipsis/io/chart.h"
#include "ellipsis/plot/plot.h"

namespace ellipsis {

namespace {

constexpr double kLightSpeed = 299792458.0;  // m/s: metres of path -> picoseconds (display)
constexpr double kVideoFps = 20.0;           // a 200-bin transient plays in 10 s

std::string titled(const std::string& label, const std::string& title) {
  return label.empty() ? title : label + ": " + title;
}

double picoseconds(double metres) {
  return metres / kLightSpeed * 1e12;
}

// The picture axes of the sensor grid (wall_view_image orientation: +x on the left, +y up), from
// the grid's cell centres plus half a spacing on each side.
std::pair<AxisSpec, AxisSpec> picture_axes(const Capture& c) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const Vec3& p : c.grid_xyz)
    x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x()), y0 = std::min(y0, p.y()),
    y1 = std::max(y1, p.y());
  const double dx = c.nx > 1 ? (x1 - x0) / (c.nx - 1) : 0.0;
  const double dy = c.ny > 1 ? (y1 - y0) / (c.ny - 1) : 0.0;
  return {AxisSpec{x1 + dx / 2, x0 - dx / 2, "x [m] (view along +z, +x to the left)"},
          AxisSpec{y0 - dy / 2, y1 + dy / 2, "y [m]"}};
}

struct Selection {
  std::string label;      // prefix of every title (PlotOptions::label)
  std::size_t laser = 0;  // laser spot index (exhaustive); 0 otherwise
  int ix = 0, iy = 0, row = 0, begin = 0, end = 0;
};

const float* histogram(const Capture& c, std::size_t laser, int ix, int iy) {
  const std::size_t s = c.point_index(ix, iy);
  return c.pair_histogram(c.mode == CaptureMode::Exhaustive ? laser * c.sensor_points() + s : s);
}

// Per-sensor-spot values of bins [k0, k1) summed, for the selected laser spot.
std::vector<double> bin_sum(const Capture& c, std::size_t laser, int k0, int k1) {
  std::vector<double> v(c.sensor_points(), 0.0);
  for (int ix = 0; ix < c.nx; ++ix)
    for (int iy = 0; iy < c.ny; ++iy) {
      const float* h = histogram(c, laser, ix, iy);
      double s = 0.0;
      for (int k = k0; k < k1; ++k) s += h[k];
      v[c.point_index(ix, iy)] = s;
    }
  return v;
}

Selection select(const Capture& c, const PlotOptions& o) {
  Selection s;
  s.label = o.label;
  if (c.nx <= 0 || c.ny <= 0 || c.bins <= 0) throw InputError("plot: the capture is empty");
  if (c.mode == CaptureMode::Exhaustive) {
    const int lx = o.laser ? (*o.laser)[0] : c.laser_nx / 2,
              ly = o.laser ? (*o.laser)[1] : c.laser_ny / 2;
    if (lx < 0 || lx >= c.laser_nx || ly < 0 || ly >= c.laser_ny)
      throw InputError(fmt::format("--laser {},{}: outside the {} x {} laser grid", lx, ly,
                                   c.laser_nx, c.laser_ny));
    s.laser = std::size_t(lx) * c.laser_ny + ly;
  } else if (o.laser) {
    throw InputError(
        fmt::format("--laser: a {} capture has one laser spot per pair", to_string(c.mode)));
  }
  const std::vector<double> steady = bin_sum(c, s.laser, 0, c.bins);
  if (o.point) {
    s.ix = (*o.point)[0], s.iy = (*o.point)[1];
    if (s.ix < 0 || s.ix >= c.nx || s.iy < 0 || s.iy >= c.ny)
      throw InputError(
          fmt::format("--point {},{}: outside the {} x {} scan grid", s.ix, s.iy, c.nx, c.ny));
  } else {
    const std::size_t best =
        std::size_t(std::max_element(steady.begin(), steady.end()) - steady.begin());
    s.ix = int(best / c.ny), s.iy = int(best % c.ny);
  }
  s.row = o.row ? *o.row : s.iy;
  if (s.row < 0 || s.row >= c.ny)
    throw InputError(fmt::format("--row {}: outside rows 0..{}", s.row, c.ny - 1));
  if (o.bins) {
    s.begin = (*o.bins)[0], s.end = (*o.bins)[1];
    if (s.begin < 0 || s.end > c.bins || s.begin >= s.end)
      throw InputError(fmt::format("--bins {}:{}: need 0 <= a < b <= {}", s.begin, s.end, c.bins));
  } else {
    s.begin = c.bins, s.end = 0;
    for (int ix = 0; ix < c.nx; ++ix)
      for (int iy = 0; iy < c.ny; ++iy) {
        const float* h = histogram(c, s.laser, ix, iy);
        for (int k = 0; k < c.bins; ++k)
          if (h[k] != 0.0f) s.begin = std::min(s.begin, k), s.end = std::max(s.end, k + 1);
      }
    if (s.begin >= s.end) s.begin = 0, s.end = c.bins;  // an empty capture: show all of it
  }
  return s;
}

std::string laser_note(const Capture& c, const Selection& s) {
  if (c.mode != CaptureMode::Exhaustive) return "";
  return fmt::format(", laser spot ({}, {})", s.laser / c.laser_ny, s.laser % c.laser_ny);
}

std::filesystem::path transient_view(const Capture& c, const Selection& s,
                                     const std::string& prefix) {
  const float* h = histogram(c, s.laser, s.ix, s.iy);
  std::vector<double> t(c.bins), y(c.bins);
  for (int k = 0; k < c.bins; ++k) t[k] = c.t_start + (k + 0.5) * c.delta_t, y[k] = h[k];
  const double t0 = c.t_start, t1 = c.t_start + c.bins * c.delta_t;
  const Vec3& p = c.grid_xyz[c.point_index(s.ix, s.iy)];
  ChartSpec spec;
  spec.title =
      titled(s.label, fmt::format("transient at scan point ({}, {}) = ({:.3f}, {:.3f}) m{}", s.ix,
                                  s.iy, p.x(), p.y(), laser_note(c, s)));
  spec.x = {t0, t1,
            c.t_accounts_first_and_last_bounces ? "path length incl. device legs [m]"
                                                : "path length, wall to wall [m]"};
  spec.y = {0, 0, "bin value (signal per bin)"};
  spec.x_top = AxisSpec{picoseconds(t0), picoseconds(t1), "time [ps]"};
  const std::filesystem::path path = prefix + "_transient.png";
  write_png_chart(t, y, spec, path);
  return path;
}

std::filesystem::path streak_view(const Capture& c, const Selection& s, const std::string& prefix) {
  // x along the width (ix ascending), time down the height (bin 0 at the top), as streak images.
  GrayImage img{c.nx, c.bins, std::vector<float>(std::size_t(c.nx) * c.bins)};
  for (int ix = 0; ix < c.nx; ++ix) {
    const float* h = histogram(c, s.laser, ix, s.row);
    for (int k = 0; k < c.bins; ++k) img.at(k, ix) = h[k];
  }
  const auto [px, py] = picture_axes(c);
  HeatmapSpec spec;
  const double y = c.grid_xyz[c.point_index(0, s.row)].y();
  spec.title = titled(s.label, fmt::format("x-t streak of scan row {} (y = {:.3f} m){}", s.row, y,
                                           laser_note(c, s)));
  spec.x = {px.hi, px.lo, "x [m]"};
  spec.y = {c.t_start + c.bins * c.delta_t, c.t_start, "path length [m]"};
  spec.value_label = "bin value";
  spec.min_size = 400;
  spec.min_width = 320;  // a narrow scan row against many bins stays readable
  const std::filesystem::path path = prefix + "_streak.png";
  write_png_heatmap(img, spec, path);
  return path;
}

std::filesystem::path steady_view(const Capture& c, const Selection& s, const std::string& prefix) {
  const auto [px, py] = picture_axes(c);
  HeatmapSpec spec;
  spec.title = titled(
      s.label, fmt::format("steady-state image (sum over {} bins){}", c.bins, laser_note(c, s)));
  spec.x = px;
  spec.y = py;
  spec.value_label = "sum of bins";
  const std::filesystem::path path = prefix + "_steady.png";
  write_png_heatmap(wall_view_image(bin_sum(c, s.laser, 0, c.bins), c.nx, c.ny), spec, path);
  return path;
}

// Pads pictures to the largest width and height (white), so that they tile or make a video.
void pad_to_common_size(std::vector<RgbImage>& images) {
  int w = 0, h = 0;
  for (const RgbImage& im : images) w = std::max(w, im.width), h = std::max(h, im.height);
  for (RgbImage& im : images) {
    if (im.width == w && im.height == h) continue;
    RgbImage padded{w, h, std::vector<std::uint8_t>(std::size_t(w) * h * 3, 255)};
    for (int r = 0; r < im.height; ++r)
      std::copy_n(im.bgr.data() + std::size_t(r) * im.width * 3, std::size_t(im.width) * 3,
                  padded.bgr.data() + std::size_t(r) * w * 3);
    im = std::move(padded);
  }
}

std::filesystem::path slices_view(const Capture& c, const Selection& s, const std::string& prefix,
                                  int slices) {
  const int span = s.end - s.begin;
  const int n = std::clamp(slices, 1, span);
  std::vector<std::vector<double>> sums;
  double peak = 0.0;
  for (int i = 0; i < n; ++i) {
    const int k0 = s.begin + int(std::int64_t(span) * i / n),
              k1 = s.begin + int(std::int64_t(span) * (i + 1) / n);
    sums.push_back(bin_sum(c, s.laser, k0, k1));
    for (double v : sums.back()) peak = std::max(peak, v);
  }
  const auto [px, py] = picture_axes(c);
  std::vector<RgbImage> tiles;
  for (int i = 0; i < n; ++i) {
    const int k0 = s.begin + int(std::int64_t(span) * i / n),
              k1 = s.begin + int(std::int64_t(span) * (i + 1) / n);
    HeatmapSpec spec;
    spec.title = titled(s.label, fmt::format("t in [{:.3f}, {:.3f}) m", c.t_start + k0 * c.delta_t,
                                             c.t_start + k1 * c.delta_t));
    spec.x = {px.lo, px.hi, "x [m]"};
    spec.y = py;
    spec.value_label = fmt::format("sum of bins {}..{}", k0, k1 - 1);
    spec.lo = 0.0f;
    spec.hi = float(peak > 0 ? peak : 1.0);  // one colour scale for every slice
    spec.min_size = 200;
    tiles.push_back(render_heatmap(wall_view_image(sums[i], c.nx, c.ny), spec));
  }
  pad_to_common_size(tiles);
  const int cols = std::min(n, 4), rows = (n + cols - 1) / cols;
  const int tw = tiles.front().width, th = tiles.front().height;
  RgbImage mosaic{cols * tw, rows * th,
                  std::vector<std::uint8_t>(std::size_t(cols * tw) * rows * th * 3, 255)};
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < th; ++r)
      std::copy_n(tiles[i].bgr.data() + std::size_t(r) * tw * 3, std::size_t(tw) * 3,
                  mosaic.bgr.data() +
                      (std::size_t((i / cols) * th + r) * mosaic.width + (i % cols) * tw) * 3);
  const std::filesystem::path path = prefix + "_slices.png";
  write_png_rgb(mosaic, path);
  return path;
}

std::pair<std::filesystem::path, std::string> flight_video(const Capture& c, const Selection& s,
                                                           const std::string& prefix) {
  float peak = 0.0f;
  for (int ix = 0; ix < c.nx; ++ix)
    for (int iy = 0; iy < c.ny; ++iy) {
      const float* h = histogram(c, s.laser, ix, iy);
      for (int k = s.begin; k < s.end; ++k) peak = std::max(peak, h[k]);
    }
  // A pair, not a structured binding: clang 14 (the sanitized build) cannot capture bindings.
  const std::pair<AxisSpec, AxisSpec> axes = picture_axes(c);
  auto frame = [&](int i) {
    const int k = s.begin + i;
    HeatmapSpec spec;
    const double t = c.t_start + (k + 0.5) * c.delta_t;
    spec.title = titled(s.label, fmt::format("light in flight: bin {}, t = {:.3f} m ({:.0f} ps){}",
                                             k, t, picoseconds(t), laser_note(c, s)));
    spec.x = axes.first;
    spec.y = axes.second;
    spec.value_label = "bin value";
    spec.lo = 0.0f;
    spec.hi = peak > 0.0f ? peak : 1.0f;  // one scale for the whole video
    return render_heatmap(wall_view_image(bin_sum(c, s.laser, k, k + 1), c.nx, c.ny), spec);
  };
  const std::filesystem::path path = prefix + "_flight.mp4";
  return {path, write_video(s.end - s.begin, frame, kVideoFps, path)};
}

}  // namespace

PlotReport plot_capture(const Capture& c, const std::string& prefix, const PlotOptions& o) {
  const Selection s = select(c, o);
  PlotReport r;
  r.point_ix = s.ix, r.point_iy = s.iy, r.row = s.row, r.bin_begin = s.begin, r.bin_end = s.end;
  r.written.push_back(transient_view(c, s, prefix));
  r.written.push_back(streak_view(c, s, prefix));
  r.written.push_back(slices_view(c, s, prefix, o.slices));
  r.written.push_back(steady_view(c, s, prefix));
  if (o.video) {
    auto [path, codec] = flight_video(c, s, prefix);
    r.written.push_back(path);
    r.video_codec = codec;
  }
  return r;
}

}  // namespace ellipsis

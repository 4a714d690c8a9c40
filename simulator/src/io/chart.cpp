// Labelled charts and heat maps through OpenCV drawing. Layout constants are pixels of the output
// image, chosen so that labels in the Hershey simplex font at scale 0.45 stay legible and clear
// of each other. Non-finite values never reach a pixel.
#include "ellipsis/io/chart.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "canvas_draw.h"
#include "ellipsis/core/error.h"

namespace ellipsis {

namespace {

const cv::Scalar kBlack(0, 0, 0), kWhite(255, 255, 255), kGrid(225, 225, 225);
const cv::Scalar kLine(180, 90, 20);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.45;
constexpr int kTick = 5;     // tick length
constexpr int kTextH = 14;   // height of one line of text
constexpr int kMargin = 12;  // outer margin

cv::Size text_size(const std::string& s) {
  int baseline = 0;
  return cv::getTextSize(s, kFont, kFontScale, 1, &baseline);
}
void text(cv::Mat& m, const std::string& s, int x, int y) {
  cv::putText(m, s, cv::Point(x, y), kFont, kFontScale, kBlack, 1, cv::LINE_AA);
}
// Text rotated by 90 degrees (reading upwards), its centre at (cx, cy).
void vertical_text(cv::Mat& m, const std::string& s, int cx, int cy) {
  const cv::Size sz = text_size(s);
  cv::Mat strip(sz.height + 6, sz.width + 4, CV_8UC3, kWhite);
  text(strip, s, 2, sz.height + 2);
  cv::Mat turned;
  cv::rotate(strip, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int x = std::clamp(cx - turned.cols / 2, 0, std::max(0, m.cols - turned.cols));
  const int y = std::clamp(cy - turned.rows / 2, 0, std::max(0, m.rows - turned.rows));
  if (turned.cols <= m.cols && turned.rows <= m.rows)
    turned.copyTo(m(cv::Rect(x, y, turned.cols, turned.rows)));
}

std::string tick_label(double v, double step) {
  if (std::abs(v) < step * 1e-6) v = 0.0;  // -0 and rounding residue print as 0
  const double mag = std::max(std::abs(v), std::abs(step));
  if (mag >= 1e5 || mag < 1e-3) return fmt::format("{:.2g}", v);
  const int decimals = std::max(0, int(std::ceil(-std::log10(step) - 1e-9)));
  return fmt::format("{:.{}f}", v, decimals);
}

double tick_step(double lo, double hi, int target) {
  const double span = std::abs(hi - lo);
  if (!(span > 0) || !std::isfinite(span)) return 0.0;
  const double raw = span / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double f : {1.0, 2.0, 5.0, 10.0})
    if (f * mag >= raw) return f * mag;
  return 10.0 * mag;
}

// Pixel of value v on an axis from p0 (value lo) to p1 (value hi).
double to_pixel(double v, const AxisSpec& a, double p0, double p1) {
  return p0 + (v - a.lo) / (a.hi - a.lo) * (p1 - p0);
}

// Horizontal axis along y = y_line from x0 to x1; labels below (or above when `above`).
void draw_x_axis(cv::Mat& m, const AxisSpec& a, int x0, int x1, int y_line, bool above,
                 int grid_to = -1) {
  const std::vector<double> ticks = nice_ticks(a.lo, a.hi);
  const double step = ticks.size() > 1 ? std::abs(ticks[1] - ticks[0]) : 1.0;
  for (double t : ticks) {
    const int px = int(std::lround(to_pixel(t, a, x0, x1)));
    if (grid_to >= 0) cv::line(m, {px, y_line}, {px, grid_to}, kGrid, 1);
    cv::line(m, {px, y_line}, {px, y_line + (above ? -kTick : kTick)}, kBlack, 1);
    const std::string s = tick_label(t, step);
    const cv::Size sz = text_size(s);
    text(m, s, px - sz.width / 2, above ? y_line - kTick - 3 : y_line + kTick + sz.height + 3);
  }
  const cv::Size sz = text_size(a.label);
  const int ly = above ? y_line - kTick - kTextH - 8 : y_line + kTick + kTextH + sz.height + 8;
  text(m, a.label, (x0 + x1) / 2 - sz.width / 2, ly);
}

// Vertical axis along x = x_line from y0 (value lo, bottom) to y1 (value hi, top); labels on the
// left (or right when `right`). Returns the widest tick label.
int draw_y_axis(cv::Mat& m, const AxisSpec& a, int y0, int y1, int x_line, bool right,
                int grid_to = -1) {
  const std::vector<double> ticks = nice_ticks(a.lo, a.hi);
  const double step = ticks.size() > 1 ? std::abs(ticks[1] - ticks[0]) : 1.0;
  int widest = 0;
  for (double t : ticks) {
    const int py = int(std::lround(to_pixel(t, a, y0, y1)));
    if (grid_to >= 0) cv::line(m, {x_line, py}, {grid_to, py}, kGrid, 1);
    cv::line(m, {x_line, py}, {x_line + (right ? kTick : -kTick), py}, kBlack, 1);
    const std::string s = tick_label(t, step);
    const cv::Size sz = text_size(s);
    widest = std::max(widest, sz.width);
    text(m, s, right ? x_line + kTick + 3 : x_line - kTick - 3 - sz.width, py + sz.height / 2);
  }
  return widest;
}

int widest_tick_label(const AxisSpec& a) {
  const std::vector<double> ticks = nice_ticks(a.lo, a.hi);
  const double step = ticks.size() > 1 ? std::abs(ticks[1] - ticks[0]) : 1.0;
  int w = 0;
  for (double t : ticks) w = std::max(w, text_size(tick_label(t, step)).width);
  return w;
}

RgbImage to_rgb(const cv::Mat& m) {
  RgbImage out{m.cols, m.rows, std::vector<std::uint8_t>(std::size_t(m.cols) * m.rows * 3)};
  for (int r = 0; r < m.rows; ++r)
    std::copy_n(m.ptr<std::uint8_t>(r), std::size_t(m.cols) * 3,
                out.bgr.data() + std::size_t(r) * m.cols * 3);
  return out;
}

// A non-degenerate axis: lo == hi (or non-finite) becomes [lo, lo + 1].
AxisSpec usable(AxisSpec a) {
  if (!std::isfinite(a.lo)) a.lo = 0.0;
  if (!std::isfinite(a.hi) || a.hi == a.lo) a.hi = a.lo + 1.0;
  return a;
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  const double step = tick_step(lo, hi, target);
  std::vector<double> ticks;
  if (step == 0.0) return ticks;
  const double a = std::min(lo, hi), b = std::max(lo, hi);
  const double eps = step * 1e-9;
  for (double k = std::ceil((a - eps) / step); k * step <= b + eps; k += 1.0)
    ticks.push_back(k * step);
  return ticks;
}

void write_png_chart(const std::vector<double>& x, const std::vector<double>& y,
                     const ChartSpec& spec, const std::filesystem::path& path) {
  if (x.size() != y.size())
    throw RuntimeError(fmt::format("cannot write chart '{}': {} x values for {} y values",
                                   path.string(), x.size(), y.size()));
  AxisSpec ax = spec.x, ay = spec.y;
  if (ay.lo == ay.hi) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t i = 0; i < y.size(); ++i)
      if (std::isfinite(x[i]) && std::isfinite(y[i]))
        lo = std::min(lo, y[i]), hi = std::max(hi, y[i]);
    ay.lo = std::isfinite(lo) ? std::min(lo, 0.0) : 0.0;
    ay.hi = std::isfinite(hi) ? hi + 0.05 * (hi - ay.lo) : 1.0;
  }
  ax = usable(ax);
  ay = usable(ay);
  const int w = std::max(spec.width, 240), h = std::max(spec.height, 200);
  cv::Mat m(h, w, CV_8UC3, kWhite);
  const int left = kMargin + kTextH + 8 + widest_tick_label(ay) + kTick + 4;
  const int top =
      kMargin + (spec.title.empty() ? 0 : kTextH + 8) + (spec.x_top ? 2 * kTextH + kTick + 14 : 0);
  const int bottom = h - (kMargin + 2 * kTextH + kTick + 14);
  const int right = w - kMargin - 8;
  if (!spec.title.empty()) {
    const cv::Size sz = text_size(spec.title);
    text(m, spec.title, w / 2 - sz.width / 2, kMargin + sz.height);
  }
  draw_x_axis(m, ax, left, right, bottom, false, top);
  draw_y_axis(m, ay, bottom, top, left, false, right);
  vertical_text(m, ay.label, kMargin + kTextH / 2, (top + bottom) / 2);
  if (spec.x_top) draw_x_axis(m, usable(*spec.x_top), left, right, top, true);
  cv::rectangle(m, cv::Point(left, top), cv::Point(right, bottom), kBlack, 1);

  detail::draw_polyline(
      m, x, y,
      [&](double u, double v) {
        return cv::Point2d(std::clamp(to_pixel(u, ax, left, right), double(left), double(right)),
                           std::clamp(to_pixel(v, ay, bottom, top), double(top), double(bottom)));
      },
      kLine, false);
  write_png_rgb(to_rgb(m), path);
}

RgbImage render_heatmap(const GrayImage& image, const HeatmapSpec& spec) {
  const std::size_t n = image.data.size();
  if (image.width <= 0 || image.height <= 0 || n != std::size_t(image.width) * image.height)
    throw RuntimeError(
        fmt::format("heat map: {} x {} image holds {} values", image.width, image.height, n));
  if (!spec.mask.empty() && spec.mask.size() != n)
    throw RuntimeError(
        fmt::format("heat map: mask has {} entries for {} pixels", spec.mask.size(), n));
  auto visible = [&](std::size_t i) {
    return (spec.mask.empty() || spec.mask[i]) && std::isfinite(image.data[i]);
  };
  float lo = spec.lo, hi = spec.hi;
  if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi)) {
    lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (std::size_t i = 0; i < n; ++i)
      if (visible(i)) lo = std::min(lo, image.data[i]), hi = std::max(hi, image.data[i]);
    if (!(lo <= hi)) lo = 0.0f, hi = 1.0f;
    if (!(hi > lo)) hi = lo + 1.0f;  // constant image: any non-empty range shows it
  }
  cv::Mat gray(image.height, image.width, CV_8UC1);
  for (std::size_t i = 0; i < n; ++i) {
    const double u = visible(i) ? (double(image.data[i]) - lo) / (double(hi) - lo) : 0.0;
    gray.at<std::uint8_t>(int(i / image.width), int(i % image.width)) =
        std::uint8_t(std::lround(std::clamp(u, 0.0, 1.0) * 255.0));
  }
  cv::Mat colour;
  cv::applyColorMap(gray, colour, cv::COLORMAP_VIRIDIS);
  for (std::size_t i = 0; i < n; ++i)
    if (!visible(i))
      colour.at<cv::Vec3b>(int(i / image.width), int(i % image.width)) = cv::Vec3b(0, 0, 0);
  // Integer enlargement, nearest neighbour: each cell stays a crisp rectangle.
  const int scale = std::max(1, spec.min_size / std::max(image.width, image.height));
  const int scale_x = std::max(scale, (spec.min_width + image.width - 1) / image.width);
  cv::Mat big;
  cv::resize(colour, big, cv::Size(image.width * scale_x, image.height * scale), 0, 0,
             cv::INTER_NEAREST);

  const AxisSpec ax = usable(spec.x), ay = usable(spec.y);
  const AxisSpec bar_axis{lo, hi, spec.value_label};
  const int bar_w = 16;
  const int left = kMargin + kTextH + 8 + widest_tick_label(ay) + kTick + 4;
  const int top = kMargin + (spec.title.empty() ? 0 : kTextH + 8) + 6;
  const int map_right = left + big.cols, map_bottom = top + big.rows;
  const int bar_x = map_right + 24;
  const int width = bar_x + bar_w + kTick + 6 + widest_tick_label(bar_axis) + kTextH + 14 + kMargin;
  const int height = map_bottom + kTick + 2 * kTextH + 14 + kMargin;
  cv::Mat m(height, std::max(width, text_size(spec.title).width + 2 * kMargin), CV_8UC3, kWhite);
  big.copyTo(m(cv::Rect(left, top, big.cols, big.rows)));
  cv::rectangle(m, cv::Point(left - 1, top - 1), cv::Point(map_right, map_bottom), kBlack, 1);
  if (!spec.title.empty()) {
    const cv::Size sz = text_size(spec.title);
    text(m, spec.title, m.cols / 2 - sz.width / 2, kMargin + sz.height);
  }
  draw_x_axis(m, ax, left, map_right, map_bottom, false);
  draw_y_axis(m, ay, map_bottom, top, left - 1, false);
  vertical_text(m, ay.label, kMargin + kTextH / 2, (top + map_bottom) / 2);

  // Colour bar: lo at the bottom, hi at the top, with ticks in the value's unit.
  detail::draw_colour_bar(m, bar_x, top, bar_w, big.rows);
  const int labels_w = draw_y_axis(m, bar_axis, map_bottom, top, bar_x + bar_w, true);
  vertical_text(m, spec.value_label, bar_x + bar_w + kTick + 10 + labels_w + kTextH / 2,
                (top + map_bottom) / 2);
  return to_rgb(m);
}

void write_png_heatmap(const GrayImage& image, const HeatmapSpec& spec,
                       const std::filesystem::path& path) {
  write_png_rgb(render_heatmap(image, spec), path);
}

}  // namespace ellipsis

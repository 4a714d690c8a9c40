// DIR/speed_vs_error.png: relative L2 error against render seconds, log-log, one curve per
// method, decade ticks (labelled) with minor ticks at 2..9, a dashed line at the 1 % target and
// a dotted one at the reference's own estimated error (the floor under which errors cannot be
// told). Drawn with OpenCV (core, imgproc, imgcodecs), written atomically.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "ellipsis/io/png_canvas.h"
#include "ellipsis/bench/speed_bench.h"

namespace ellipsis {

namespace {

constexpr int kW = 820, kH = 560, kLeft = 86, kRight = 24, kTop = 44, kBottom = 64;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kBlack(0, 0, 0), kGrid(225, 225, 225), kWhite(255, 255, 255);

// BGR: blue for the baseline (path tracing), orange for the first other estimator
// (ellipsoidal connections), then green, red and purple for any further ones.
cv::Scalar method_colour(const std::vector<std::string>& methods, const std::string& m) {
  static const cv::Scalar kPalette[] = {{14, 127, 255}, {44, 160, 44}, {40, 39, 214},
                                        {189, 103, 148}};
  if (m == kBaselineMethod) return {180, 119, 31};
  std::size_t k = 0;
  for (const std::string& other : methods) {
    if (other == m) break;
    if (other != kBaselineMethod) ++k;
  }
  return kPalette[k % std::size(kPalette)];
}

std::string decade_label(int k) {
  if (k >= -3 && k <= 3) return fmt::format("{:g}", std::pow(10.0, k));
  return fmt::format("1e{}", k);
}

void put(cv::Mat& img, const std::string& s, cv::Point p, double scale = 0.45, int thick = 1) {
  cv::putText(img, s, p, kFont, scale, kBlack, thick, cv::LINE_AA);
}
cv::Size text_size(const std::string& s, double scale = 0.45, int thick = 1) {
  int base = 0;
  return cv::getTextSize(s, kFont, scale, thick, &base);
}

void dashed(cv::Mat& img, cv::Point a, cv::Point b, const cv::Scalar& c, int on, int off) {
  const double len = std::hypot(double(b.x - a.x), double(b.y - a.y));
  if (len <= 0) return;
  for (double s = 0; s < len; s += on + off) {
    const double e = std::min(len, s + on);
    const cv::Point p(int(a.x + (b.x - a.x) * s / len), int(a.y + (b.y - a.y) * s / len));
    const cv::Point q(int(a.x + (b.x - a.x) * e / len), int(a.y + (b.y - a.y) * e / len));
    cv::line(img, p, q, c, 1, cv::LINE_AA);
  }
}

struct Axis {
  int lo, hi;  // decades
  double to_unit(double v) const { return (std::log10(v) - lo) / double(hi - lo); }
};

Axis decades(double vmin, double vmax) {
  Axis a{int(std::floor(std::log10(vmin) + 1e-9)), int(std::ceil(std::log10(vmax) - 1e-9))};
  if (a.hi <= a.lo) a.hi = a.lo + 1;
  return a;
}

}  // namespace

void write_speed_plot(const BenchReport& report, const std::filesystem::path& path) {
  double tmin = 1e300, tmax = 0, emin = 1e300, emax = 0;
  for (const auto& r : report.runs) {
    if (!(r.seconds > 0) || !(r.rel_l2 > 0)) continue;
    tmin = std::min(tmin, r.seconds);
    tmax = std::max(tmax, r.seconds);
    emin = std::min(emin, r.rel_l2);
    emax = std::max(emax, r.rel_l2);
  }
  if (!(tmax > 0)) tmin = 0.1, tmax = 1, emin = 0.01, emax = 0.1;
  emin = std::min(emin, 0.01);
  emax = std::max(emax, 0.01 * 1.0001);
  const double ref_err = report.reference.rel_l2_error;
  if (ref_err > 0) emin = std::min(emin, ref_err);
  const Axis ax = decades(tmin, tmax), ay = decades(emin, emax);

  cv::Mat img(kH, kW, CV_8UC3, kWhite);
  const int pw = kW - kLeft - kRight, ph = kH - kTop - kBottom;
  auto px = [&](double t) { return kLeft + int(std::lround(ax.to_unit(t) * pw)); };
  auto py = [&](double e) { return kTop + ph - int(std::lround(ay.to_unit(e) * ph)); };

  // Grid, ticks and tick labels.
  for (int k = ax.lo; k <= ax.hi; ++k) {
    const int x = px(std::pow(10.0, k));
    cv::line(img, {x, kTop}, {x, kTop + ph}, kGrid, 1);
    cv::line(img, {x, kTop + ph}, {x, kTop + ph + 6}, kBlack, 1);
    const std::string s = decade_label(k);
    put(img, s, {x - text_size(s).width / 2, kTop + ph + 22});
    for (int m = 2; m <= 9 && k < ax.hi; ++m) {
      const int xm = px(m * std::pow(10.0, k));
      cv::line(img, {xm, kTop + ph}, {xm, kTop + ph + 3}, kBlack, 1);
    }
  }
  for (int k = ay.lo; k <= ay.hi; ++k) {
    const int y = py(std::pow(10.0, k));
    cv::line(img, {kLeft, y}, {kLeft + pw, y}, kGrid, 1);
    cv::line(img, {kLeft - 6, y}, {kLeft, y}, kBlack, 1);
    const std::string s = decade_label(k);
    put(img, s, {kLeft - 10 - text_size(s).width, y + 5});
    for (int m = 2; m <= 9 && k < ay.hi; ++m) {
      const int ym = py(m * std::pow(10.0, k));
      cv::line(img, {kLeft - 3, ym}, {kLeft, ym}, kBlack, 1);
    }
  }
  cv::rectangle(img, cv::Rect(kLeft, kTop, pw, ph), kBlack, 1);

  // Targets: 1 % (dashed) and the reference's own error (dotted).
  dashed(img, {kLeft, py(0.01)}, {kLeft + pw, py(0.01)}, cv::Scalar(60, 60, 60), 8, 5);
  put(img, "1 %", {kLeft + pw - 34, py(0.01) - 5}, 0.4);
  if (ref_err > 0 && ref_err >= std::pow(10.0, ay.lo)) {
    dashed(img, {kLeft, py(ref_err)}, {kLeft + pw, py(ref_err)}, cv::Scalar(150, 150, 150), 2, 4);
    put(img, "reference error", {kLeft + 6, py(ref_err) - 5}, 0.4);
  }

  // Curves in ladder order (coarse to fine, as run), with markers: one curve per method and
  // ladder, the time-budget ladder's thinner with hollow markers (joined to the sample ladder it
  // would zig-zag back across it).
  std::vector<std::string> methods;
  for (const auto& r : report.runs)
    if (std::find(methods.begin(), methods.end(), r.method) == methods.end())
      methods.push_back(r.method);
  bool any_budget = false;
  for (const std::string& m : methods) {
    for (const BudgetKind kind : {BudgetKind::Samples, BudgetKind::Seconds}) {
      std::vector<std::pair<double, double>> pts;
      for (const auto& r : report.runs)
        if (r.method == m && r.kind == kind && r.seconds > 0 && r.rel_l2 > 0)
          pts.push_back({r.seconds, r.rel_l2});
      const bool budget = kind == BudgetKind::Seconds;
      any_budget |= budget && !pts.empty();
      const cv::Scalar c = method_colour(methods, m);
      for (std::size_t i = 1; i < pts.size(); ++i)
        cv::line(img, {px(pts[i - 1].first), py(pts[i - 1].second)},
                 {px(pts[i].first), py(pts[i].second)}, c, budget ? 1 : 2, cv::LINE_AA);
      const int fill = budget ? 2 : cv::FILLED;
      for (const auto& [t, e] : pts) {
        if (m == kBaselineMethod)
          cv::circle(img, {px(t), py(e)}, 4, c, fill, cv::LINE_AA);
        else
          cv::rectangle(img, cv::Rect(px(t) - 4, py(e) - 4, 9, 9), c, fill);
      }
    }
  }

  // Legend (top right), with a line for the hollow markers when there are time budgets.
  const int lx = kLeft + pw - 170, ly = kTop + 10;
  const int rows = int(methods.size()) + (any_budget ? 1 : 0);
  cv::rectangle(img, cv::Rect(lx, ly, 160, 12 + 20 * rows), kWhite, cv::FILLED);
  cv::rectangle(img, cv::Rect(lx, ly, 160, 12 + 20 * rows), kBlack, 1);
  if (any_budget) {
    const int y = ly + 16 + 20 * int(methods.size());
    cv::rectangle(img, cv::Rect(lx + 19, y - 4, 9, 9), kBlack, 1);
    put(img, "time budget", {lx + 46, y + 5});
  }
  for (std::size_t i = 0; i < methods.size(); ++i) {
    const int y = ly + 16 + 20 * int(i);
    const cv::Scalar c = method_colour(methods, methods[i]);
    cv::line(img, {lx + 8, y}, {lx + 38, y}, c, 2, cv::LINE_AA);
    if (methods[i] == kBaselineMethod)
      cv::circle(img, {lx + 23, y}, 4, c, cv::FILLED, cv::LINE_AA);
    else
      cv::rectangle(img, cv::Rect(lx + 19, y - 4, 9, 9), c, cv::FILLED);
    put(img, methods[i], {lx + 46, y + 5});
  }

  // Title and axis labels (the y label rotated a quarter turn).
  const std::string title = fmt::format("{}: relative L2 error against render time", report.name);
  put(img, title, {kLeft + (pw - text_size(title, 0.55).width) / 2, 28}, 0.55, 1);
  const std::string xl =
      fmt::format("render time [s] ({} thread{})", report.threads, report.threads == 1 ? "" : "s");
  put(img, xl, {kLeft + (pw - text_size(xl, 0.5).width) / 2, kH - 16}, 0.5);
  const std::string yl = "relative L2 error";
  const cv::Size ys = text_size(yl, 0.5);
  cv::Mat label(ys.height + 10, ys.width + 4, CV_8UC3, kWhite);
  cv::putText(label, yl, {2, ys.height + 3}, kFont, 0.5, kBlack, 1, cv::LINE_AA);
  cv::Mat rotated;
  cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int ry = std::max(0, kTop + (ph - rotated.rows) / 2);
  if (ry + rotated.rows <= kH) rotated.copyTo(img(cv::Rect(6, ry, rotated.cols, rotated.rows)));

  write_png_canvas(img, path, "plot");
}

}  // namespace ellipsis

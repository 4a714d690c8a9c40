// evaluation.png: two panels, the mean over scenes of the median depth error (cm) and the mean
// IoU, one bar per method in each group (dataset_evaluation.h). Drawn with OpenCV, written
// atomically.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "ellipsis/io/png_canvas.h"
#include "ellipsis/recon/dataset_evaluation.h"

namespace ellipsis {

namespace {

constexpr int kPanelH = 250, kLeft = 70, kRight = 130, kTop = 40, kGap = 70, kBottom = 70;
constexpr int kGroupW = 90;  // pixels per group on the x axis
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kBlack(0, 0, 0), kGrid(225, 225, 225), kWhite(255, 255, 255);

// BGR, one per method in the options' order (cycled).
cv::Scalar method_colour(std::size_t i) {
  static const cv::Scalar colours[] = {
      {180, 119, 31}, {14, 127, 255}, {44, 160, 44}, {40, 39, 214}, {189, 103, 148}};
  return colours[i % 5];
}

void put(cv::Mat& img, const std::string& s, cv::Point p, double scale = 0.42) {
  cv::putText(img, s, p, kFont, scale, kBlack, 1, cv::LINE_AA);
}
int text_width(const std::string& s, double scale = 0.42) {
  int base = 0;
  return cv::getTextSize(s, kFont, scale, 1, &base).width;
}

// A "nice" axis maximum (1, 2 or 5 times a power of ten) at or above v.
double nice_ceiling(double v) {
  if (!(v > 0)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= v * (1 - 1e-12)) return m * p;
  return 10 * p;
}

struct Panel {
  int top;
  double vmax;
  std::string label;
};

}  // namespace

void write_dataset_evaluation_plot(const DatasetEvaluation& ev, const std::filesystem::path& path) {
  std::vector<std::string> groups;
  for (const GroupRow& g : ev.groups)
    if (groups.empty() || groups.back() != g.group) groups.push_back(g.group);
  const std::size_t nm = ev.options.methods.size();
  const int width = kLeft + kRight + kGroupW * int(std::max<std::size_t>(groups.size(), 1));
  const int height = kTop + 2 * kPanelH + kGap + kBottom;
  cv::Mat img(height, width, CV_8UC3, kWhite);

  double depth_max = 0.0;
  for (const GroupRow& g : ev.groups) depth_max = std::max(depth_max, 100 * g.mean_depth_median);
  const Panel panels[2] = {{kTop, nice_ceiling(depth_max), "median depth error [cm]"},
                           {kTop + kPanelH + kGap, 1.0, "IoU"}};
  const int pw = kGroupW * int(groups.size());
  for (int p = 0; p < 2; ++p) {
    const Panel& P = panels[p];
    for (int t = 0; t <= 5; ++t) {  // 5 grid intervals
      const double v = P.vmax * t / 5;
      const int y = P.top + kPanelH - int(std::lround(kPanelH * double(t) / 5));
      cv::line(img, {kLeft, y}, {kLeft + pw, y}, kGrid, 1);
      const std::string s = fmt::format("{:g}", v);
      put(img, s, {kLeft - 8 - text_width(s), y + 4});
    }
    cv::rectangle(img, cv::Rect(kLeft, P.top, pw, kPanelH), kBlack, 1);
    put(img, P.label, {kLeft, P.top - 10}, 0.5);
    const int bar = std::max(2, (kGroupW - 20) / int(std::max<std::size_t>(nm, 1)));
    for (const GroupRow& g : ev.groups) {
      const int gi = int(std::find(groups.begin(), groups.end(), g.group) - groups.begin());
      const std::size_t mi =
          std::size_t(std::find(ev.options.methods.begin(), ev.options.methods.end(), g.method) -
                      ev.options.methods.begin());
      const double v = p == 0 ? 100 * g.mean_depth_median : g.mean_iou;
      const int h = int(std::lround(kPanelH * std::clamp(v / P.vmax, 0.0, 1.0)));
      const int x = kLeft + gi * kGroupW + 10 + int(mi) * bar;
      if (h > 0)
        cv::rectangle(img, cv::Rect(x, P.top + kPanelH - h, bar - 1, h), method_colour(mi),
                      cv::FILLED);
    }
  }
  // Group names under the lower panel (with scene counts), legend on the right.
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    int n = 0;
    for (const GroupRow& g : ev.groups)
      if (g.group == groups[gi]) n = g.scenes;
    const int cx = kLeft + int(gi) * kGroupW + kGroupW / 2;
    const int y = kTop + 2 * kPanelH + kGap + 18;
    put(img, groups[gi], {cx - text_width(groups[gi], 0.38) / 2, y}, 0.38);
    const std::string count = fmt::format("n={}", n);
    put(img, count, {cx - text_width(count, 0.38) / 2, y + 16}, 0.38);
  }
  for (std::size_t mi = 0; mi < nm; ++mi) {
    const int y = kTop + 10 + 20 * int(mi);
    cv::rectangle(img, cv::Rect(kLeft + pw + 16, y - 9, 14, 12), method_colour(mi), cv::FILLED);
    put(img, method_name(ev.options.methods[mi]), {kLeft + pw + 36, y + 2}, 0.45);
  }
  put(img, fmt::format("{} scenes", ev.scenes.size()), {kLeft + pw + 16, kTop + 20 * int(nm) + 24},
      0.4);

  write_png_canvas(img, path, "plot");
}

}  // namespace ellipsis

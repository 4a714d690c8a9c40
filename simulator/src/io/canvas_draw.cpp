#include "canvas_draw.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>

namespace ellipsis::detail {

void draw_colour_bar(cv::Mat& canvas, int x, int top, int width, int height) {
  cv::Mat ramp(height, 1, CV_8UC1);
  for (int r = 0; r < height; ++r)
    ramp.at<std::uint8_t>(r, 0) =
        std::uint8_t(std::lround(255.0 * (height - 1 - r) / std::max(1, height - 1)));
  cv::Mat ramp_colour, bar;
  cv::applyColorMap(ramp, ramp_colour, cv::COLORMAP_VIRIDIS);
  cv::resize(ramp_colour, bar, cv::Size(width, height), 0, 0, cv::INTER_NEAREST);
  bar.copyTo(canvas(cv::Rect(x, top, width, height)));
  cv::rectangle(canvas, cv::Rect(x, top, width, height), cv::Scalar(0, 0, 0), 1);
}

void draw_polyline(cv::Mat& canvas, const std::vector<double>& x, const std::vector<double>& y,
                   const std::function<cv::Point2d(double, double)>& to_pixel,
                   const cv::Scalar& colour, bool mark_single) {
  constexpr int kShift = 4;  // sub-pixel coordinates for cv::line
  bool have_prev = false;
  cv::Point prev;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      have_prev = false;
      continue;
    }
    const cv::Point2d q = to_pixel(x[i], y[i]);
    const cv::Point p(int(std::lround(q.x * (1 << kShift))), int(std::lround(q.y * (1 << kShift))));
    if (have_prev)
      cv::line(canvas, prev, p, colour, 1, cv::LINE_AA, kShift);
    else if (mark_single && x.size() == 1)
      cv::circle(canvas, p, 2 << kShift, colour, 1, cv::LINE_AA, kShift);
    prev = p;
    have_prev = true;
  }
}

}  // namespace ellipsis::detail

// Private to the image writers (image.cpp, chart.cpp): what both draw, written once: the
// viridis colour bar beside a heat map and the polyline of a series.
#pragma once

#include <functional>
#include <opencv2/core.hpp>
#include <vector>

namespace ellipsis::detail {

// Draws a `width` x `height` viridis ramp at (x, top) of `canvas` (BGR), the map's low end at
// the bottom and its high end at the top, framed in black.
void draw_colour_bar(cv::Mat& canvas, int x, int top, int width, int height);

// Joins the points (x[i], y[i]), mapped to pixel coordinates by `to_pixel`, anti-aliased at
// sub-pixel precision; a non-finite point breaks the line. With `mark_single`, a series of one
// point is drawn as a small circle.
void draw_polyline(cv::Mat& canvas, const std::vector<double>& x, const std::vector<double>& y,
                   const std::function<cv::Point2d(double, double)>& to_pixel,
                   const cv::Scalar& colour, bool mark_single);

}  // namespace ellipsis::detail

#include "ellipsis/io/image.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "io_test_util.h"

namespace ellipsis {
namespace {

using ImageTest = test::ScratchDir;

GrayImage ramp(int w, int h) {
  GrayImage img;
  img.width = w, img.height = h;
  img.data.resize(std::size_t(w) * h);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) img.at(r, c) = float(r * w + c);
  return img;
}

TEST_F(ImageTest, GrayMapsRangeAndNonFinite) {
  GrayImage img = ramp(5, 3);  // 0 .. 14
  img.at(1, 1) = std::nanf("");
  img.at(1, 2) = INFINITY;
  const auto path = dir() / "g.png";
  write_png_gray(img, path);  // own range: [0, 14]
  const cv::Mat m = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(m.cols, 5);
  EXPECT_EQ(m.rows, 3);
  EXPECT_EQ(m.type(), CV_8UC1);
  EXPECT_EQ(m.at<std::uint8_t>(0, 0), 0);
  EXPECT_EQ(m.at<std::uint8_t>(2, 4), 255);
  EXPECT_EQ(m.at<std::uint8_t>(0, 2), std::uint8_t(std::lround(2.0 / 14 * 255)));
  EXPECT_EQ(m.at<std::uint8_t>(1, 1), 0);
  EXPECT_EQ(m.at<std::uint8_t>(1, 2), 0);
  write_png_gray(img, path, 0.0f, 7.0f);  // explicit range, clamped above
  const cv::Mat m2 = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(m2.at<std::uint8_t>(0, 2), std::uint8_t(std::lround(2.0 / 7 * 255)));
  EXPECT_EQ(m2.at<std::uint8_t>(2, 0), 255);
  EXPECT_EQ(entries(), 1u);  // no temporary left
}

TEST_F(ImageTest, ColormapHasBarAndBlackMask) {
  GrayImage img = ramp(64, 32);
  std::vector<bool> mask(img.data.size(), true);
  mask[0] = false;  // pixel (0, 0)
  img.at(5, 5) = std::nanf("");
  const auto path = dir() / "c.png";
  write_png_colormap(img, path, 0.0f, 2047.0f, mask, "depth [m]");
  const cv::Mat m = cv::imread(path.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(m.empty());
  // 64 wide -> enlarged x4 = 256 px, plus margins and the colour bar with labels on the right.
  EXPECT_GT(m.cols, 256 + 16);
  EXPECT_GE(m.rows, 128);
  // Find the map's top-left corner: the first non-white pixel row/col of the map area.
  const int margin = 12, top = 12 + 16;
  EXPECT_EQ(m.at<cv::Vec3b>(top + 1, margin + 1), cv::Vec3b(0, 0, 0));                  // masked
  EXPECT_EQ(m.at<cv::Vec3b>(top + 5 * 4 + 1, margin + 5 * 4 + 1), cv::Vec3b(0, 0, 0));  // NaN
  EXPECT_NE(m.at<cv::Vec3b>(top + 4 * 4 + 1, margin + 4 * 4 + 1), cv::Vec3b(0, 0, 0));
}

TEST_F(ImageTest, RobustToEmptyAndAllNaN) {
  GrayImage empty;
  write_png_gray(empty, dir() / "e.png");
  EXPECT_FALSE(cv::imread((dir() / "e.png").string()).empty());
  GrayImage nan = ramp(8, 8);
  for (float& v : nan.data) v = std::nanf("");
  write_png_colormap(nan, dir() / "n.png", 0.0f, 0.0f);
  EXPECT_FALSE(cv::imread((dir() / "n.png").string()).empty());
  write_png_plot({}, {}, dir() / "p.png", "t [m]", "H");
  const cv::Mat p = cv::imread((dir() / "p.png").string());
  EXPECT_EQ(p.cols, 640);
  EXPECT_EQ(p.rows, 400);
}

TEST_F(ImageTest, PlotHasRequestedSizeAndDrawsTheCurve) {
  std::vector<double> x(100), y(100);
  for (int i = 0; i < 100; ++i) x[i] = i * 0.01, y[i] = std::sin(i * 0.1);
  y[50] = NAN;
  const auto path = dir() / "plot.png";
  write_png_plot(x, y, path, "t [m]", "H", 500, 300);
  const cv::Mat m = cv::imread(path.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(m.cols, 500);
  EXPECT_EQ(m.rows, 300);
  int coloured = 0;  // the curve's colour (blue-ish, BGR 180, 90, 20) appears
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) {
      const cv::Vec3b v = m.at<cv::Vec3b>(r, c);
      coloured += v[0] > v[2] + 60;
    }
  EXPECT_GT(coloured, 200);
}

}  // namespace
}  // namespace ellipsis

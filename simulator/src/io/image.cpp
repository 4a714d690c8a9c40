// PNG output through OpenCV: encode into the AtomicFile's temporary (which keeps the ".png"
// extension that cv::imwrite picks the encoder from), then rename. Non-finite values never reach
// a pixel: they are drawn as 0 / black, and ranges are taken over finite values only.
#include "ellipsis/io/image.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "canvas_draw.h"
#include "ellipsis/core/error.h"
#include "ellipsis/io/atomic_file.h"
#include "ellipsis/io/png_canvas.h"

namespace ellipsis {

void write_png_canvas(const cv::Mat& canvas, const std::filesystem::path& path, const char* what) {
  AtomicFile file(path);
  bool ok = false;
  try {
    ok = cv::imwrite(file.temp_path().string(), canvas);
  } catch (const cv::Exception& e) {
    throw RuntimeError(fmt::format("cannot write {} '{}': {}", what, path.string(), e.what()));
  }
  if (!ok) throw RuntimeError(fmt::format("cannot write {} '{}'", what, path.string()));
  file.commit();
}

namespace {

void save_png(const cv::Mat& image, const std::filesystem::path& path) {
  write_png_canvas(image, path, "image");
}

void check_image(const GrayImage& image, const std::filesystem::path& path) {
  if (image.width < 0 || image.height < 0 ||
      image.data.size() != std::size_t(image.width) * std::size_t(image.height))
    throw RuntimeError(fmt::format("cannot write image '{}': {} x {} image holds {} values",
                                   path.string(), image.width, image.height, image.data.size()));
}

// Finite range of the pixels where `use(i)` holds; {0, 0} when there is none.
template <typename Use>
std::pair<float, float> finite_range(const std::vector<float>& data, Use use) {
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < data.size(); ++i)
    if (use(i) && std::isfinite(data[i])) {
      lo = std::min(lo, data[i]);
      hi = std::max(hi, data[i]);
    }
  if (!(lo <= hi)) return {0.0f, 0.0f};
  return {lo, hi};
}

// Maps v in [lo, hi] to 0..255 (clamped); non-finite -> 0.
std::uint8_t to_byte(float v, float lo, float hi) {
  if (!std::isfinite(v) || !(hi > lo)) return 0;
  const double u = (double(v) - lo) / (double(hi) - lo);
  return std::uint8_t(std::lround(std::clamp(u, 0.0, 1.0) * 255.0));
}

std::string number(double v) {
  return fmt::format("{:.4g}", v);
}

const cv::Scalar kBlack(0, 0, 0), kWhite(255, 255, 255), kGrey(200, 200, 200);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.4;

void text(cv::Mat& canvas, const std::string& s, int x, int y) {
  cv::putText(canvas, s, cv::Point(x, y), kFont, kFontScale, kBlack, 1, cv::LINE_AA);
}
int text_width(const std::string& s) {
  int baseline = 0;
  return cv::getTextSize(s, kFont, kFontScale, 1, &baseline).width;
}

}  // namespace

void write_png_rgb(const RgbImage& image, const std::filesystem::path& path) {
  if (image.width <= 0 || image.height <= 0 ||
      image.bgr.size() != std::size_t(image.width) * image.height * 3)
    throw RuntimeError(fmt::format("cannot write image '{}': {} x {} picture holds {} bytes",
                                   path.string(), image.width, image.height, image.bgr.size()));
  const cv::Mat view(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.bgr.data()));
  save_png(view, path);
}

void write_png_gray(const GrayImage& image, const std::filesystem::path& path, float lo, float hi) {
  check_image(image, path);
  if (image.width == 0 || image.height == 0) {
    save_png(cv::Mat(1, 1, CV_8UC1, cv::Scalar(0)), path);
    return;
  }
  if (lo == hi || !std::isfinite(lo) || !std::isfinite(hi))
    std::tie(lo, hi) = finite_range(image.data, [](std::size_t) { return true; });
  cv::Mat out(image.height, image.width, CV_8UC1);
  for (int r = 0; r < image.height; ++r)
    for (int c = 0; c < image.width; ++c)
      out.at<std::uint8_t>(r, c) = to_byte(image.at(r, c), lo, hi);
  save_png(out, path);
}

void write_png_colormap(const GrayImage& image, const std::filesystem::path& path, float lo,
                        float hi, const std::vector<bool>& mask, const std::string& label) {
  check_image(image, path);
  const std::size_t n = image.data.size();
  if (!mask.empty() && mask.size() != n)
    throw RuntimeError(fmt::format("cannot write image '{}': mask has {} entries for {} pixels",
                                   path.string(), mask.size(), n));
  auto visible = [&](std::size_t i) {
    return (mask.empty() || mask[i]) && std::isfinite(image.data[i]);
  };
  if (lo == hi || !std::isfinite(lo) || !std::isfinite(hi))
    std::tie(lo, hi) = finite_range(image.data, visible);
  if (!(hi > lo)) hi = lo + 1.0f;  // constant image: any non-empty range shows it

  const int w = std::max(image.width, 1), h = std::max(image.height, 1);
  cv::Mat gray(h, w, CV_8UC1, cv::Scalar(0));
  for (std::size_t i = 0; i < n; ++i)
    gray.at<std::uint8_t>(int(i / image.width), int(i % image.width)) =
        to_byte(image.data[i], lo, hi);
  cv::Mat colour;
  cv::applyColorMap(gray, colour, cv::COLORMAP_VIRIDIS);
  for (std::size_t i = 0; i < n; ++i)
    if (!visible(i))
      colour.at<cv::Vec3b>(int(i / image.width), int(i % image.width)) = cv::Vec3b(0, 0, 0);
  if (n == 0) colour.setTo(cv::Scalar(0, 0, 0));

  // Small maps (64 x 64 scans) are enlarged by an integer factor, nearest neighbour, so that
  // each cell stays a crisp square and the labels stay legible.
  const int scale = std::max(1, 256 / std::max(w, h));
  cv::Mat big;
  cv::resize(colour, big, cv::Size(w * scale, h * scale), 0, 0, cv::INTER_NEAREST);

  const int margin = 12, bar_w = 16, top = label.empty() ? margin : margin + 16;
  const std::string hi_s = number(hi), lo_s = number(lo);
  const int labels_w = std::max(text_width(hi_s), text_width(lo_s)) + 6;
  const int canvas_w = std::max(margin + big.cols + margin + bar_w + labels_w + margin,
                                text_width(label) + 2 * margin);
  const int canvas_h = top + big.rows + margin;
  cv::Mat canvas(canvas_h, canvas_w, CV_8UC3, kWhite);
  big.copyTo(canvas(cv::Rect(margin, top, big.cols, big.rows)));
  if (!label.empty()) text(canvas, label, margin, top - 6);

  // Colour bar: hi at the top, lo at the bottom.
  const int bar_x = margin + big.cols + margin;
  detail::draw_colour_bar(canvas, bar_x, top, bar_w, big.rows);
  text(canvas, hi_s, bar_x + bar_w + 4, top + 10);
  text(canvas, lo_s, bar_x + bar_w + 4, top + big.rows);
  save_png(canvas, path);
}

void write_png_plot(const std::vector<double>& x, const std::vector<double>& y,
                    const std::filesystem::path& path, const std::string& xlabel,
                    const std::string& ylabel, int width, int height) {
  if (x.size() != y.size())
    throw RuntimeError(fmt::format("cannot write plot '{}': {} x values for {} y values",
                                   path.string(), x.size(), y.size()));
  width = std::max(width, 160);
  height = std::max(height, 120);
  cv::Mat canvas(height, width, CV_8UC3, kWhite);
  const int left = 64, right = 16, top = 16, bottom = 44;
  const cv::Rect frame(left, top, width - left - right, height - top - bottom);

  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i])) {
      x0 = std::min(x0, x[i]), x1 = std::max(x1, x[i]);
      y0 = std::min(y0, y[i]), y1 = std::max(y1, y[i]);
    }
  const bool any = x0 <= x1;
  if (!any) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (!(x1 > x0)) x1 = x0 + 1;
  if (!(y1 > y0)) y1 = y0 + 1;

  cv::rectangle(canvas, frame, kGrey, 1);
  auto px = [&](double v) { return frame.x + (v - x0) / (x1 - x0) * (frame.width - 1); };
  auto py = [&](double v) {
    return frame.y + frame.height - 1 - (v - y0) / (y1 - y0) * (frame.height - 1);
  };
  // Polyline through the finite points; a non-finite point breaks the line.
  detail::draw_polyline(
      canvas, x, y, [&](double u, double v) { return cv::Point2d(px(u), py(v)); },
      cv::Scalar(180, 90, 20), true);
  if (!any) text(canvas, "no data", frame.x + frame.width / 2 - 24, frame.y + frame.height / 2);

  text(canvas, number(x0), frame.x, frame.y + frame.height + 14);
  text(canvas, number(x1), frame.x + frame.width - text_width(number(x1)),
       frame.y + frame.height + 14);
  text(canvas, xlabel, frame.x + frame.width / 2 - text_width(xlabel) / 2, height - 8);
  text(canvas, number(y1), std::max(2, left - 4 - text_width(number(y1))), frame.y + 10);
  text(canvas, number(y0), std::max(2, left - 4 - text_width(number(y0))), frame.y + frame.height);
  text(canvas, ylabel, 4, frame.y + frame.height / 2);
  save_png(canvas, path);
}

}  // namespace ellipsis

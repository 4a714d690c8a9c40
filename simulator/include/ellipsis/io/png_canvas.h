// The one atomic PNG writer for an OpenCV canvas (io/image.cpp). The figures that draw with
// OpenCV themselves (bench/src/speed_bench_plot.cpp, reconstruction/src/dataset_evaluation_plot.cpp)
// write through it, as the image writers of io do.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>

namespace ellipsis {

// Writes `canvas` (8-bit BGR or grey) to `path` through a temporary file and a rename
// (io/atomic_file.h); RuntimeError "cannot write <what> 'PATH'" when the encoder fails.
void write_png_canvas(const cv::Mat& canvas, const std::filesystem::path& path,
                      const char* what = "image");

}  // namespace ellipsis

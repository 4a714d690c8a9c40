// PNG previews of a rendered capture, written beside it: the summed-over-time image, a mosaic of
// time slices, and the transient of the centre scan point. Image orientation (README): the view
// from the wall into the hidden scene along +z with +y up, so col = nx-1-ix and row = ny-1-iy.
#pragma once

#include <filesystem>
#include <vector>

#include "ellipsis/io/capture.h"

namespace ellipsis {

// Returns the paths written: <stem>_sum.png, <stem>_slices.png, <stem>_transient.png.
std::vector<std::filesystem::path> write_previews(const Capture& capture,
                                                  const std::filesystem::path& capture_path);

}  // namespace ellipsis

// Per-order sibling captures (docs/path_orders.md "What is written"): `ellipsis render` with
// `output.per_order: true` writes order n of OUT.h5 to OUT.order<n>.h5, and `ellipsis convert`
// gathers them again for the Zaragoza layout's bounce axis (io/capture_file.h CaptureOrders).
#pragma once

#include <filesystem>
#include <vector>

#include "ellipsis/io/capture.h"
#include "ellipsis/io/capture_file.h"

namespace ellipsis {

// OUT.order<n>.h5 beside OUT.h5 (the extension of `capture` kept).
std::filesystem::path order_capture_path(const std::filesystem::path& capture, int order);

struct SiblingOrders {
  CaptureOrders orders;                      // empty when the capture has no siblings
  std::vector<std::filesystem::path> files;  // orders.first + i read from files[i]
};

// The per-order siblings of the capture read from `path` (files named as order_capture_path
// names them, in the same directory), checked against it: consecutive orders from 3 up, each a
// capture of the same mode, grids, normals, devices, bins and times, with a stored `order`
// (scene_info) equal to the one in its name when it has one, and their sum equal to the
// capture in every bin within float32 rounding (each file rounds its own value). Without
// siblings: empty. A sibling that fails a check is an InputError naming it (the sum: naming the
// capture and the first bin that differs); an unreadable one, read_capture's InputError.
SiblingOrders read_sibling_orders(const Capture& capture, const std::filesystem::path& path);

}  // namespace ellipsis

// `ellipsis convert IN OUT`: a capture from any format into any other (capture_format.h), exact
// where both formats hold the data, refused (InputError, exit status 2, nothing written) where
// the output format cannot represent it, with what a write changes reported (docs/formats.md
// "convert": the matrix of what is lossless, changed or refused). A tal capture converted to
// the Zaragoza layout takes its per-order siblings OUT.order<n>.h5 along, when it has them, onto
// the bounce axis (docs/path_orders.md); siblings that do not belong to it are refused.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "ellipsis/io/capture_format.h"

namespace ellipsis {

struct ConvertOptions {
  std::string to;           // output format name; empty: from OUT's extension
  CaptureReadOptions read;  // time axis and extent for inputs that do not store them
  bool strict = false;      // refuse a conversion that changes anything (InputError)
  bool exr_frames = false;  // EXR output: also transient.exr, every bin as a frame
};

struct ConvertReport {
  std::string from, to;              // format names
  std::vector<std::string> changes;  // what the write changed (empty: exact)
  std::vector<std::filesystem::path> written;
  // Zaragoza output of a tal capture with per-order siblings (io/capture_orders.h): the files
  // whose orders went to the bounce axis, order first_order + i from order_files[i].
  int first_order = 0;
  std::vector<std::filesystem::path> order_files;
};

ConvertReport convert_capture(const std::filesystem::path& in, const std::filesystem::path& out,
                              const ConvertOptions& options);

}  // namespace ellipsis

// convert_capture: read, ask the output format what it cannot hold (refuse before anything is
// written) and what it would change (report, or refuse with `strict`), write atomically. An EXR
// streak set also gets the capture's ground-truth sidecar as depth.exr / normal.exr when one
// exists beside the input.
#include "ellipsis/io/capture_convert.h"

#include <fmt/format.h>

#include "ellipsis/core/error.h"
#include "ellipsis/io/capture_file.h"
#include "ellipsis/io/capture_orders.h"
#include "ellipsis/io/exr_file.h"
#include "ellipsis/io/ground_truth.h"

namespace ellipsis {

namespace {

std::string joined(const std::vector<std::string>& items) {
  std::string s;
  for (const std::string& item : items) s += (s.empty() ? "" : "; ") + item;
  return s;
}

std::string format_names() {
  std::string s;
  for (const CaptureFormatInfo& f : capture_formats()) s += (s.empty() ? "" : ", ") + f.name;
  return s;
}

bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code ec;
  return std::filesystem::exists(b, ec) && std::filesystem::equivalent(a, b, ec);
}

// A tal capture's per-order siblings for the Zaragoza layout's bounce axis (empty for any
// other pair of formats, and without siblings); refused before anything is written when they
// do not belong to the capture or the layout cannot hold their orders.
SiblingOrders zaragoza_orders(const CaptureFormatInfo& from, const CaptureFormatInfo& to,
                              const Capture& capture, const std::filesystem::path& in) {
  if (from.name != "tal" || to.name != "zaragoza") return {};
  SiblingOrders s = read_sibling_orders(capture, in);
  const int last = s.orders.first + int(s.files.size()) - 1;
  if (!s.orders.empty() && !capture.confocal() && last > kZaragozaRank7MaxOrder)
    throw InputError(SourceLocation{s.files.back().string()},
                     fmt::format("order {}: the {} Zaragoza layout holds orders up to {} (six "
                                 "bounce slices, the length tal recognises)",
                                 last, to_string(capture.mode), kZaragozaRank7MaxOrder));
  return s;
}

}  // namespace

ConvertReport convert_capture(const std::filesystem::path& in, const std::filesystem::path& out,
                              const ConvertOptions& options) {
  const SourceLocation out_where{out.string()};
  const CaptureFormatInfo& from = detect_capture_format(in);
  const CaptureFormatInfo* to =
      options.to.empty() ? capture_format_for_output(out) : &capture_format(options.to);
  if (!to)
    throw InputError(out_where,
                     fmt::format("cannot tell the output format from the name (.h5 tal, .hdf5 "
                                 "Zaragoza, .mat Stanford, a directory ending in '/' for EXR "
                                 "streaks): give --to ({})",
                                 format_names()));
  if (same_file(in, out)) throw InputError(out_where, "the output is the input file");
  if (options.exr_frames && to->name != "exr")
    throw InputError(out_where, "--exr-frames needs EXR output (--to exr)");

  const Capture capture = from.read(in, options.read);
  if (const auto refused = to->unrepresentable(capture); !refused.empty())
    throw InputError(SourceLocation{in.string()},
                     fmt::format("cannot convert this {} capture to {} ({}): {}", from.name,
                                 to->name, out.string(), joined(refused)));
  const SiblingOrders siblings = zaragoza_orders(from, *to, capture, in);
  ConvertReport report{from.name, to->name, to->changes(capture), {}};
  if (options.strict && !report.changes.empty())
    throw InputError(SourceLocation{in.string()},
                     fmt::format("--strict: converting to {} would change the capture: {}",
                                 to->name, joined(report.changes)));
  if (siblings.orders.empty()) {
    to->write(capture, out);
  } else {
    write_zaragoza_capture(capture, out, siblings.orders);
    report.first_order = siblings.orders.first;
    report.order_files = siblings.files;
  }
  report.written.push_back(out);

  if (to->name == "exr") {
    if (options.exr_frames) {
      report.written.push_back(out / "transient.exr");
      write_exr_frames(capture, report.written.back());
    }
    const std::filesystem::path gt = ground_truth_path(in);
    std::error_code ec;
    if (std::filesystem::is_regular_file(gt, ec)) {
      report.written.push_back(out / "depth.exr");
      report.written.push_back(out / "normal.exr");
      write_exr_ground_truth(read_ground_truth(gt), out / "depth.exr", out / "normal.exr");
    }
  }
  return report;
}

}  // namespace ellipsis

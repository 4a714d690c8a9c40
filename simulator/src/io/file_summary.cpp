#include "ellipsis/io/file_summary.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "ellipsis/core/error.h"
#include "ellipsis/io/capture_file.h"
#include "ellipsis/io/ground_truth.h"
#include "hdf5_file.h"

namespace ellipsis {

namespace {

struct Stats {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, sum = 0;
  std::size_t finite = 0, bad = 0;
  void add(double v) {
    if (!std::isfinite(v)) {
      ++bad;
      return;
    }
    lo = std::min(lo, v), hi = std::max(hi, v), sum += v, ++finite;
  }
  std::string range() const {
    return finite ? fmt::format("[{:.6g}, {:.6g}]", lo, hi) : std::string("(no finite values)");
  }
};

std::string axis_summary(const h5::Reader& r, const std::string& key) {
  h5::Shape s;
  const std::vector<double> v = r.doubles(key, &s);
  if (s.dims.size() != 1 || v.empty())
    r.fail(key, fmt::format("expected a 1-D axis, found {}", s.str()));
  const double step = v.size() > 1 ? (v.back() - v.front()) / double(v.size() - 1) : 0.0;
  return fmt::format("{} [{:.6g}, {:.6g}] m ({} centres, step {:.6g} m)", key, v.front(), v.back(),
                     v.size(), step);
}

std::string reconstruction_summary(const h5::Reader& r) {
  h5::Shape vs, ms, ds;
  const std::vector<float> volume = r.floats("volume", &vs);
  if (vs.dims.size() != 3) r.fail("volume", fmt::format("expected (X, Y, Z), found {}", vs.str()));
  const std::vector<float> mip = r.floats("mip", &ms);
  const std::vector<float> depth = r.floats("depth", &ds);
  const std::vector<hsize_t> xy = {vs.dims[0], vs.dims[1]};
  if (ms.dims != xy) r.fail("mip", fmt::format("expected (X, Y) like volume, found {}", ms.str()));
  if (ds.dims != xy)
    r.fail("depth", fmt::format("expected (X, Y) like volume, found {}", ds.str()));
  Stats v, m, d;
  for (float x : volume) v.add(x);
  for (float x : mip) m.add(x);
  for (float x : depth) d.add(x);
  std::string s;
  s += "format:       ellipsis reconstruction (HDF5)\n";
  s += fmt::format("volume:       (X, Y, Z) = {}, values {}, non-finite {}\n", vs.str(), v.range(),
                   v.bad);
  s += fmt::format("axes:         {}\n              {}\n              {}\n", axis_summary(r, "x"),
                   axis_summary(r, "y"), axis_summary(r, "z"));
  s += fmt::format("mip:          {}\n", m.range());
  s += fmt::format("depth:        {} m\n", d.range());
  return s;
}

std::string ground_truth_summary(const std::filesystem::path& path) {
  const GroundTruth gt = read_ground_truth(path);
  Stats hit;
  std::size_t hits = 0;
  for (float z : gt.depth)
    if (z >= 0) ++hits, hit.add(z);
  std::string s;
  s += "format:       ellipsis ground truth (HDF5 sidecar)\n";
  s += fmt::format("grid:         {} x {} over {:.6g} m x {:.6g} m (cell centres, z = 0)\n", gt.nx,
                   gt.ny, gt.extent_x, gt.extent_y);
  s += fmt::format("hit:          {} of {} cells ({:.1f}%)\n", hits, gt.depth.size(),
                   100.0 * double(hits) / double(std::max<std::size_t>(1, gt.depth.size())));
  s += fmt::format("depth:        {} m over hit cells\n", hit.range());
  return s;
}

bool has_all(const std::vector<std::string>& keys, std::initializer_list<const char*> wanted) {
  return std::all_of(wanted.begin(), wanted.end(), [&](const char* k) {
    return std::find(keys.begin(), keys.end(), k) != keys.end();
  });
}

}  // namespace

std::vector<std::string> hdf5_root_keys(const std::filesystem::path& path) {
  return h5::Reader(path).keys();
}

std::string file_summary(const std::filesystem::path& path) {
  const SourceLocation where{path.string()};
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(where, "no such file");
  if (h5::has_hdf5_signature(path)) {
    std::vector<std::string> keys;
    {
      h5::Reader r(path);
      keys = r.keys();
      if (has_all(keys, {"volume", "x", "y", "z", "mip", "depth"}))
        return fmt::format("file:         {}\n", path.string()) + reconstruction_summary(r);
    }
    if (!has_all(keys, {"H"}) && !has_all(keys, {"data"}) && has_all(keys, {"depth", "normal"}))
      return fmt::format("file:         {}\n", path.string()) + ground_truth_summary(path);
  }
  // Captures of every format (and the error naming the file for anything else).
  const Capture capture = read_capture(path);
  return fmt::format("file:         {}\n", path.string()) + capture_summary(capture);
}

}  // namespace ellipsis

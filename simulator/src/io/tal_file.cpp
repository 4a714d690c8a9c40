// The tal capture layout (docs/conventions.md "Output: capture file"), as read by diegoroyo/tal's
// `tal.io.read_capture` through h5py. The writer is CaptureStreamWriter (capture_stream.cpp);
// this file holds write_tal_capture, which streams a whole in-memory capture through it, and
// the reader, which infers the capture mode:
// - H_format 1 (T_Sx_Sy), laser grid equal to the sensor grid (numpy.allclose, as tal's
//   is_confocal) or absent: confocal;
// - H_format 1 with one laser spot (a 1 x 1 grid, or any grid of one point that is not the
//   sensor grid): single;
// - H_format 2 (T_Lx_Ly_Sx_Sy), H (T, Lx, Ly, Sx, Sy): exhaustive, read one laser spot at a time.
// Files written by tal itself differ in types (float64 scalars, integer normals, a null
// volume_format, laser grids of shape (N, 3) or (3,)); the reader accepts them.
#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "capture_formats.h"
#include "ellipsis/core/error.h"
#include "ellipsis/core/memory_budget.h"
#include "ellipsis/io/capture_file.h"
#include "ellipsis/io/capture_stream.h"
#include "ellipsis/io/hdf5_file.h"
#include "ellipsis/io/scene_info.h"
#include "tal_layout.h"

namespace ellipsis {

namespace {

std::vector<Vec3> floats_to_points(const std::vector<double>& v) {
  std::vector<Vec3> out(v.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = Vec3(v[i * 3], v[i * 3 + 1], v[i * 3 + 2]);
  return out;
}

bool all_finite(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

// numpy.allclose tolerances (tal's is_confocal): |a - b| <= 1e-8 + 1e-5 |b|.
bool all_close(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::abs(a[i] - b[i]) > 1e-8 + 1e-5 * std::abs(b[i])) return false;
  return true;
}

// A grid's (X, Y) from its shape: (X, Y, 3), (N, 3) = N x 1, (3,) = 1 x 1; nullopt otherwise.
std::optional<std::pair<int, int>> grid_extent(const h5::Shape& s) {
  if (s.null) return std::nullopt;
  if (s.dims.size() == 3 && s.dims[2] == 3) return std::pair{int(s.dims[0]), int(s.dims[1])};
  if (s.dims.size() == 2 && s.dims[1] == 3) return std::pair{int(s.dims[0]), 1};
  if (s.dims.size() == 1 && s.dims[0] == 3) return std::pair{1, 1};
  return std::nullopt;
}

}  // namespace

void write_tal_capture(const Capture& capture, const std::filesystem::path& path) {
  detail::check_capture_for_writing(capture, path);
  CaptureStreamWriter out(capture, path);
  const std::size_t slab = capture.sensor_points() * std::size_t(capture.bins);
  for (std::size_t l = 0; l < out.slabs(); ++l)
    out.write_laser_slab(l, capture.H.data() + l * slab);
  out.commit();
}

namespace detail {

constexpr double kMaxEnumCode = 1 << 20;  // beyond any format code tal defines

Capture read_tal_capture(const std::filesystem::path& path) {
  h5::Reader r(path);
  if (!r.has("H")) r.fail("H", "missing (not a tal capture file)");

  // Enum codes are stored as numbers; one that is not a small integer (NaN, 2.3e18, 1.5: found by
  // fuzzing, docs/reliability.md) is reported as stored, not cast to int (undefined behaviour).
  auto enum_code = [&](const std::string& key) {
    const double v = r.scalar(key);
    if (!(std::fabs(v) <= kMaxEnumCode && v == std::floor(v)))
      r.fail(key, fmt::format("value {} is not an integer format code", v));
    return int(v);
  };
  const int h_format = enum_code("H_format");
  if (h_format != tal::kHFormatTSxSy && h_format != tal::kHFormatTLxLySxSy)
    r.fail("H_format", fmt::format("value {} is not supported (expected 1 = T_Sx_Sy or "
                                   "2 = T_Lx_Ly_Sx_Sy)",
                                   h_format));
  const bool exhaustive = h_format == tal::kHFormatTLxLySxSy;
  const h5::Shape hs = r.shape("H");
  const std::size_t rank = exhaustive ? 5 : 3;
  if (hs.null || hs.dims.size() != rank || hs.count() == 0)
    r.fail("H",
           fmt::format("expected a non-empty {} array (H_format {}), found shape {}",
                       exhaustive ? "(T, Lx, Ly, Sx, Sy)" : "(T, Sx, Sy)", h_format, hs.str()));
  // Sized before anything is allocated: a header may claim any H (docs/reliability.md).
  for (hsize_t d : hs.dims)
    if (d > hsize_t(std::numeric_limits<int>::max()))
      r.fail("H", fmt::format("shape {} has an axis beyond {} elements", hs.str(),
                              std::numeric_limits<int>::max()));
  {
    const std::uint64_t bytes = buffer_bytes({hs.count()}, sizeof(float));
    MemoryEstimate need;
    need.add(fmt::format("H {} float32 as stored", hs.str()), bytes);
    // The capture it fills: H again (pair, t) and the grids' positions and normals.
    const long long t = (long long)hs.dims[0], sx = (long long)hs.dims[rank - 2],
                    sy = (long long)hs.dims[rank - 1];
    if (exhaustive)
      add_capture_arrays(need, CaptureMode::Exhaustive, (long long)hs.dims[1],
                         (long long)hs.dims[2], sx, sy, t);
    else
      add_capture_arrays(need, CaptureMode::Confocal, sx, sy, sx, sy, t);
    require_memory(need, "reading this capture",
                   "the file's header claims more than this machine can hold (set "
                   "ELLIPSIS_MEMORY_BUDGET to allow it)",
                   SourceLocation{path.string()});
  }
  const int bins = int(hs.dims[0]);
  const int nx = int(hs.dims[rank - 2]), ny = int(hs.dims[rank - 1]);

  auto check_grid_format = [&](const std::string& key, bool allow_n3) {
    if (!r.has(key) || r.shape(key).null) return;
    const int f = enum_code(key);
    if (f != tal::kGridFormatXY3 && !(allow_n3 && f == tal::kGridFormatN3))
      r.fail(key, fmt::format("value {} is not supported (expected 2 = X_Y_3)", f));
  };
  // Every array's shape is checked before it is read: a small file may declare any size
  // (reading first allocated what it declared: found by fuzzing, docs/reliability.md).
  auto read_grid = [&](const std::string& key, int gx, int gy) {
    const h5::Shape s = r.shape(key);
    const auto e = grid_extent(s);
    if (!e || e->first != gx || e->second != gy)
      r.fail(key, fmt::format("expected shape ({}, {}, 3) to match H {}, found {}", gx, gy,
                              hs.str(), s.str()));
    std::vector<double> v = r.doubles(key);
    if (!all_finite(v)) r.fail(key, "holds non-finite values");
    return v;
  };
  auto read_point = [&](const std::string& key) -> Vec3 {
    if (!r.has(key) || r.shape(key).null) return Vec3::Zero();
    const h5::Shape s = r.shape(key);
    if (s.count() != 3) r.fail(key, fmt::format("expected 3 values, found shape {}", s.str()));
    const std::vector<double> v = r.doubles(key);
    if (!all_finite(v)) r.fail(key, "holds non-finite values");
    return Vec3(v[0], v[1], v[2]);
  };

  check_grid_format("sensor_grid_format", false);
  check_grid_format("laser_grid_format", true);
  const std::vector<double> sensor_grid = read_grid("sensor_grid_xyz", nx, ny);

  // The laser grid's extent, and from it (with H_format) the capture mode.
  CaptureMode mode = CaptureMode::Confocal;
  int lnx = nx, lny = ny;
  const bool has_laser_grid = r.has("laser_grid_xyz") && !r.shape("laser_grid_xyz").null;
  if (has_laser_grid) {
    const h5::Shape ls = r.shape("laser_grid_xyz");
    const auto e = grid_extent(ls);
    if (!e) r.fail("laser_grid_xyz", fmt::format("expected shape (Lx, Ly, 3), found {}", ls.str()));
    lnx = e->first;
    lny = e->second;
  }
  if (exhaustive) {
    mode = CaptureMode::Exhaustive;
    if (!has_laser_grid) r.fail("laser_grid_xyz", "missing (an exhaustive capture needs it)");
    if (lnx != int(hs.dims[1]) || lny != int(hs.dims[2]))
      r.fail("laser_grid_xyz", fmt::format("a {} x {} grid does not match H (T, Lx, Ly, Sx, Sy) "
                                           "= {}",
                                           lnx, lny, hs.str()));
  } else if (has_laser_grid) {
    const bool same =
        lnx == nx && lny == ny && all_close(r.doubles("laser_grid_xyz"), sensor_grid);
    if (!same && std::size_t(lnx) * lny == 1) {
      mode = CaptureMode::Single;
    } else if (!same) {
      r.fail("laser_grid_xyz",
             fmt::format("a {} x {} laser grid that differs from the {} x {} sensor grid, with "
                         "H_format T_Sx_Sy: neither confocal (laser grid = sensor grid) nor "
                         "single-laser (one laser spot)",
                         lnx, lny, nx, ny));
    }
  }
  if (mode == CaptureMode::Confocal) lnx = nx, lny = ny;

  Capture c;
  c.resize(mode, mode == CaptureMode::Single ? 1 : lnx, mode == CaptureMode::Single ? 1 : lny, nx,
           ny, bins);
  c.source_format = "ellipsis";
  c.grid_xyz = floats_to_points(sensor_grid);
  if (r.has("sensor_grid_normals") && !r.shape("sensor_grid_normals").null)
    c.grid_normals = floats_to_points(read_grid("sensor_grid_normals", nx, ny));
  if (mode == CaptureMode::Confocal) {
    c.laser_grid_xyz = c.grid_xyz;  // the laser spots are the sensor spots
    c.laser_grid_normals = c.grid_normals;
  } else {
    c.laser_grid_xyz = floats_to_points(read_grid("laser_grid_xyz", lnx, lny));
    if (r.has("laser_grid_normals") && !r.shape("laser_grid_normals").null)
      c.laser_grid_normals = floats_to_points(read_grid("laser_grid_normals", lnx, lny));
  }
  c.laser_xyz = read_point("laser_xyz");
  c.sensor_xyz = read_point("sensor_xyz");

  c.delta_t = r.scalar("delta_t");
  if (!std::isfinite(c.delta_t) || c.delta_t <= 0)
    r.fail("delta_t", fmt::format("must be a positive finite bin width, found {}", c.delta_t));
  if (r.shape("t_start").null) r.fail("t_start", "is empty (None)");
  c.t_start = r.scalar("t_start");
  if (!std::isfinite(c.t_start)) r.fail("t_start", "is not finite");
  if (r.has("t_accounts_first_and_last_bounces") &&
      !r.shape("t_accounts_first_and_last_bounces").null)
    c.t_accounts_first_and_last_bounces = r.scalar("t_accounts_first_and_last_bounces") != 0;
  if (r.has("scene_info") && r.type_class("scene_info") == H5T_STRING)
    c.scene_info = r.string("scene_info");

  // Disk (t, [Lx, Ly,] Sx, Sy) -> memory (pair, t), one laser spot's slab at a time.
  const std::size_t points = c.sensor_points(), T = std::size_t(bins);
  const std::size_t slabs = exhaustive ? c.laser_points() : 1;
  std::size_t bad = 0;
  for (std::size_t l = 0; l < slabs; ++l) {
    const std::vector<float> disk =
        exhaustive ? r.floats_hyperslab("H", {0, hsize_t(l / lny), hsize_t(l % lny), 0, 0},
                                        {hsize_t(T), 1, 1, hsize_t(nx), hsize_t(ny)})
                   : r.floats("H");
    float* dst = c.H.data() + l * points * T;
    for (std::size_t t = 0; t < T; ++t)
      for (std::size_t p = 0; p < points; ++p) {
        const float v = disk[t * points + p];
        bad += std::isfinite(v) ? 0 : 1;
        dst[p * T + t] = v;
      }
  }
  if (bad) r.fail("H", fmt::format("holds {} non-finite values", bad));
  return c;
}

}  // namespace detail
}  // namespace ellipsis

namespace ellipsis::detail {

bool hdf5_with_root_key(const std::filesystem::path& path, const std::string& key) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec) || !h5::has_hdf5_signature(path)) return false;
  try {
    return h5::Reader(path).has(key);
  } catch (const InputError&) {
    return false;
  }
}

CaptureFormatInfo tal_format_info() {
  CaptureFormatInfo f;
  f.name = "tal";
  f.description = "HDF5, tal layout (H, *_grid_xyz, delta_t, t_start, scene_info)";
  f.extensions = {".h5"};
  f.detect = [](const std::filesystem::path& p) { return hdf5_with_root_key(p, "H"); };
  f.read = [](const std::filesystem::path& p, const CaptureReadOptions&) {
    return read_tal_capture(p);
  };
  f.write = write_tal_capture;
  // Every mode: confocal and single as (T, Sx, Sy), exhaustive with its laser axes.
  f.unrepresentable = [](const Capture&) { return std::vector<std::string>{}; };
  f.changes = [](const Capture& c) {
    std::vector<std::string> out = float32_roundings(c, true, true, true);
    if (!tal_scene_info_problem(c.scene_info).empty())
      out.push_back("scene_info rewritten so that tal reads it (" +
                    tal_scene_info_problem(c.scene_info) + ")");
    return out;
  };
  return f;
}

}  // namespace ellipsis::detail

// CaptureStreamWriter: the one writer of the tal layout (write_tal_capture streams through it).
// Root keys, exactly (tal rejects unknown ones): H, H_format, sensor_xyz, laser_xyz,
// sensor_grid_xyz, laser_grid_xyz, sensor_grid_normals, laser_grid_normals, sensor_grid_format,
// laser_grid_format, volume_format, delta_t, t_start, t_accounts_first_and_last_bounces,
// scene_info. HDF5 types as tal/h5py expect them:
// - enums (H_format, *_grid_format, volume_format) are h5py enum dtypes over a native int,
//   1-element datasets; the bool is h5py's numpy bool (an enum over int8 {FALSE 0, TRUE 1});
// - scene_info is a scalar variable-length UTF-8 string;
// - delta_t, t_start float32 scalars; H float32 in C order.
// H: confocal and single (T, Sx, Sy), H_format 1, contiguous; exhaustive (T, Lx, Ly, Sx, Sy),
// H_format 2, chunked (Tc, 1, 1, Sx, Sy) so that one laser spot's slab covers whole chunks.
#include "ellipsis/io/capture_stream.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <system_error>
#include <vector>

#include "capture_formats.h"
#include "ellipsis/core/error.h"
#include "ellipsis/io/atomic_file.h"
#include "ellipsis/io/scene_info.h"
#include "ellipsis/io/hdf5_file.h"
#include "tal_layout.h"

namespace ellipsis {

namespace {

// Target chunk size of an exhaustive H. Chunks of a few MiB keep HDF5's per-chunk overhead
// negligible while one chunk stays far below HDF5's 4 GiB chunk limit.
constexpr std::size_t kChunkBytes = std::size_t(4) << 20;

}  // namespace

struct CaptureStreamWriter::Impl {
  std::filesystem::path target;
  CaptureMode mode;
  int lnx, lny, nx, ny, bins;
  std::size_t sensor_points;
  std::vector<bool> written;
  std::vector<float> buffer;  // one slab in disk order (t, sensor)
  AtomicFile file;            // declared before the writer: the file closes before removal
  std::optional<h5::Writer> writer;
  h5::Id H;
  bool finished = false;  // closed, complete; not yet renamed unless committed
  bool committed = false;

  Impl(const Capture& c, const std::filesystem::path& path)
      : target(path),
        mode(c.mode),
        lnx(c.laser_nx),
        lny(c.laser_ny),
        nx(c.nx),
        ny(c.ny),
        bins(c.bins),
        sensor_points(c.sensor_points()),
        file(path) {
    written.assign(mode == CaptureMode::Exhaustive ? c.laser_points() : 1, false);
    writer.emplace(file);
    h5::Writer& w = *writer;
    const hsize_t T = hsize_t(bins), Sx = hsize_t(nx), Sy = hsize_t(ny);
    if (mode == CaptureMode::Exhaustive) {
      const std::size_t slab_bytes = sensor_points * sizeof(float);
      const hsize_t tc = hsize_t(std::clamp<std::size_t>(kChunkBytes / slab_bytes, 1, bins));
      H = w.create_floats("H", {T, hsize_t(lnx), hsize_t(lny), Sx, Sy}, {tc, 1, 1, Sx, Sy});
      w.enumeration("H_format", tal::kHFormat, tal::kHFormatTLxLySxSy, {1});
    } else {
      H = w.create_floats("H", {T, Sx, Sy}, {});
      w.enumeration("H_format", tal::kHFormat, tal::kHFormatTSxSy, {1});
    }
    const float laser[3] = {float(c.laser_xyz.x()), float(c.laser_xyz.y()), float(c.laser_xyz.z())};
    const float sensor[3] = {float(c.sensor_xyz.x()), float(c.sensor_xyz.y()),
                             float(c.sensor_xyz.z())};
    w.floats("sensor_xyz", {3}, sensor);
    w.floats("laser_xyz", {3}, laser);
    // Confocal: the laser grid is the sensor grid, written from the sensor grid so that the
    // reader recognises it exactly.
    const bool confocal = mode == CaptureMode::Confocal;
    const std::vector<hsize_t> sensor_dims = {Sx, Sy, 3};
    const std::vector<hsize_t> laser_dims = {hsize_t(lnx), hsize_t(lny), 3};
    const std::vector<float> grid = tal::points_to_floats(c.grid_xyz);
    const std::vector<float> normals = tal::points_to_floats(c.grid_normals);
    const std::vector<float> laser_grid = confocal ? grid : tal::points_to_floats(c.laser_grid_xyz);
    const std::vector<float> laser_normals =
        confocal ? normals : tal::points_to_floats(c.laser_grid_normals);
    w.floats("sensor_grid_xyz", sensor_dims, grid.data());
    w.floats("laser_grid_xyz", laser_dims, laser_grid.data());
    w.floats("sensor_grid_normals", sensor_dims, normals.data());
    w.floats("laser_grid_normals", laser_dims, laser_normals.data());
    w.enumeration("sensor_grid_format", tal::kGridFormat, tal::kGridFormatXY3, {1});
    w.enumeration("laser_grid_format", tal::kGridFormat, tal::kGridFormatXY3, {1});
    w.enumeration("volume_format", tal::kVolumeFormat, tal::kVolumeFormatXYZ3, {1});
    w.scalar_float("delta_t", float(c.delta_t));
    w.scalar_float("t_start", float(c.t_start));
    w.boolean("t_accounts_first_and_last_bounces", c.t_accounts_first_and_last_bounces);
    w.string("scene_info", tal_readable_scene_info(c.scene_info));
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw RuntimeError(fmt::format("cannot write capture '{}': {}", target.string(), what));
  }

  void write_slab(std::size_t laser, const float* slab) {
    if (finished) fail("write_laser_slab after finish or commit");
    if (laser >= written.size())
      fail(fmt::format("laser spot {} is outside the capture's {} slab(s) ({})", laser,
                       written.size(), to_string(mode)));
    if (written[laser]) fail(fmt::format("laser spot {} written twice", laser));
    const std::size_t points = sensor_points, T = std::size_t(bins);
    // Non-finite values are refused by the writer with their location (io/finite_check.h).
    // Memory (sensor, t) time-fastest -> disk (t, sensor): a blocked transpose, so that both
    // sides stay in cache for large slabs.
    buffer.resize(points * T);
    constexpr std::size_t kBlock = 64;
    for (std::size_t p0 = 0; p0 < points; p0 += kBlock)
      for (std::size_t t0 = 0; t0 < T; t0 += kBlock)
        for (std::size_t p = p0; p < std::min(points, p0 + kBlock); ++p)
          for (std::size_t t = t0; t < std::min(T, t0 + kBlock); ++t)
            buffer[t * points + p] = slab[p * T + t];
    const hsize_t Sx = hsize_t(nx), Sy = hsize_t(ny);
    if (mode == CaptureMode::Exhaustive) {
      const hsize_t lx = hsize_t(laser / std::size_t(lny)), ly = hsize_t(laser % std::size_t(lny));
      writer->write_hyperslab(H, "H", {0, lx, ly, 0, 0}, {hsize_t(T), 1, 1, Sx, Sy}, buffer.data());
    } else {
      writer->write_hyperslab(H, "H", {0, 0, 0}, {hsize_t(T), Sx, Sy}, buffer.data());
    }
    written[laser] = true;
  }

  void finish() {
    if (finished) return;
    const std::size_t missing = std::size_t(std::count(written.begin(), written.end(), false));
    if (missing)
      fail(fmt::format("{} of {} laser spot slabs were never written", missing, written.size()));
    buffer = {};
    if (H.reset() < 0) fail("cannot close dataset 'H'");
    writer->close();
    finished = true;
  }

  void commit() {
    if (committed) return;
    finish();
    file.commit();
    committed = true;
  }
};

CaptureStreamWriter::CaptureStreamWriter(const Capture& header, const std::filesystem::path& path)
    // The header is checked before anything (a directory, a temporary file) is created.
    : m_impl((detail::check_capture_header(header, path), std::make_unique<Impl>(header, path))) {}

CaptureStreamWriter::~CaptureStreamWriter() {
  // Close H and the file before AtomicFile removes the temporary (when not committed).
  if (m_impl) {
    m_impl->H.reset();
    m_impl->writer.reset();
  }
}

std::size_t CaptureStreamWriter::slabs() const {
  return m_impl->written.size();
}

void CaptureStreamWriter::write_laser_slab(std::size_t laser, const float* slab) {
  m_impl->write_slab(laser, slab);
}

void CaptureStreamWriter::finish() {
  m_impl->finish();
}

void CaptureStreamWriter::commit() {
  m_impl->commit();
}

const std::filesystem::path& CaptureStreamWriter::path() const {
  return m_impl->target;
}

void commit_together(const std::vector<CaptureStreamWriter*>& writers) {
  for (CaptureStreamWriter* w : writers) w->finish();
  std::size_t done = 0;
  try {
    for (; done < writers.size(); ++done) writers[done]->commit();
  } catch (...) {
    std::error_code ec;  // best effort: the first error is the one reported
    for (std::size_t i = 0; i < done; ++i) std::filesystem::remove(writers[i]->path(), ec);
    throw;
  }
}

}  // namespace ellipsis

// The Zaragoza NLOS dataset layout (Galindo et al. 2019, graphics.unizar.es/nlos_dataset), as
// read by diegoroyo/tal (tal/io/format.py, HDF5_ZNLOS). Root datasets: data, deltaT, t0, t,
// cameraPosition, cameraGridPositions, cameraGridNormals, cameraGridPoints, cameraGridSize, the
// same five for the laser, isConfocal, hiddenVolumePosition, hiddenVolumeRotation,
// hiddenVolumeSize. Times are optical path lengths in metres and include the device legs.
//
// Confocal `data` is rank 5 and comes in two orientations (the files are written from MATLAB,
// whose column-major arrays h5py sees reversed):
//   C order:      (Sx, Sy, bounces, T, colours)   grid (Sx, Sy, 3)
//   MATLAB order: (colours, T, bounces, Sy, Sx)   grid (3, Sy, Sx)
// tal maps both to (T, Sx, Sy) and sums colours and bounces; so do we. We write the MATLAB
// order with one colour and one bounce channel.
//
// Single-laser and exhaustive `data` is rank 7 (isConfocal 0), again in two orientations, as
// tal's HDF5_ZNLOS reader maps them:
//   MATLAB order: (colours, T, bounces, Sy, Sx, Ly, Lx)   laser grid (3, Ly, Lx)
//   C order:      (Ly, Lx, Sy, Sx, bounces, T, colours)   laser grid (Lx, Ly, 3)
// A 1 x 1 laser grid is a single-laser capture. tal tells the two orientations apart by a bounce
// axis of length 6 (at index 2 or 4), so we write six bounce slices: slice 1 (the three-bounce
// slot) holds the capture, the others are never-written chunks (zero, no space on disk). Our
// reader tells the orientations apart by the grid sizes instead, and sums every slice.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

#include "capture_formats.h"
#include "ellipsis/core/error.h"
#include "ellipsis/core/memory_budget.h"
#include "ellipsis/io/atomic_file.h"
#include "ellipsis/io/bin_shift.h"
#include "ellipsis/io/capture_file.h"
#include "ellipsis/io/hdf5_file.h"

namespace ellipsis {

namespace {

// Grid positions or normals in either orientation -> our point order (ix * ny + iy).
std::vector<Vec3> read_zaragoza_grid(const h5::Reader& r, const std::string& key, int nx, int ny,
                                     bool matlab_order) {
  // The shape before the data: a small file may declare any size.
  const h5::Shape s = r.shape(key);
  const std::vector<hsize_t> want = matlab_order
                                        ? std::vector<hsize_t>{3, hsize_t(ny), hsize_t(nx)}
                                        : std::vector<hsize_t>{hsize_t(nx), hsize_t(ny), 3};
  if (s.dims != want)
    r.fail(key, fmt::format("expected shape {} like cameraGridPositions, found {}",
                            h5::Shape{want}.str(), s.str()));
  const std::vector<double> v = r.doubles(key);
  std::vector<Vec3> out(std::size_t(nx) * ny);
  for (int ix = 0; ix < nx; ++ix)
    for (int iy = 0; iy < ny; ++iy) {
      Vec3 p;
      for (int k = 0; k < 3; ++k)
        p[k] = matlab_order ? v[(std::size_t(k) * ny + iy) * nx + ix]
                            : v[(std::size_t(ix) * ny + iy) * 3 + k];
      if (!p.allFinite()) r.fail(key, "holds non-finite values");
      out[std::size_t(ix) * ny + iy] = p;
    }
  return out;
}

Vec3 read_zaragoza_point(const h5::Reader& r, const std::string& key) {
  const h5::Shape s = r.shape(key);
  if (s.count() != 3) r.fail(key, fmt::format("expected 3 values, found shape {}", s.str()));
  const std::vector<double> v = r.doubles(key);  // 3 values: the shape said so
  const Vec3 p(v[0], v[1], v[2]);
  if (!p.allFinite()) r.fail(key, "holds non-finite values");
  return p;
}

std::string yaml_list(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += fmt::format("{}{:.9g}", i ? ", " : "", v[i]);
  return s + "]";
}

// A grid's (X, Y) and orientation (true: MATLAB (3, Y, X)) from its shape; `hint` decides a
// (3, n, 3) shape, which fits both.
std::pair<std::pair<int, int>, bool> zaragoza_grid_shape(const h5::Reader& r,
                                                         const std::string& key, bool hint) {
  const h5::Shape g = r.shape(key);
  if (g.dims.size() != 3 || (g.dims[0] != 3 && g.dims[2] != 3))
    r.fail(key, fmt::format("expected shape (X, Y, 3) or (3, Y, X), found {}", g.str()));
  const bool matlab = g.dims[0] == 3 && (g.dims[2] != 3 || hint);
  return {matlab ? std::pair{int(g.dims[2]), int(g.dims[1])}
                 : std::pair{int(g.dims[0]), int(g.dims[1])},
          matlab};
}

void read_zaragoza_common(const h5::Reader& r, Capture& c) {
  c.source_format = "zaragoza";
  c.t_accounts_first_and_last_bounces = true;  // the dataset's times include the device legs
  c.sensor_xyz = read_zaragoza_point(r, "cameraPosition");
  c.laser_xyz = read_zaragoza_point(r, "laserPosition");
  c.delta_t = r.scalar("deltaT");
  if (!std::isfinite(c.delta_t) || c.delta_t <= 0)
    r.fail("deltaT",
           fmt::format("must be a positive finite bin width (metres), found {}", c.delta_t));
  c.t_start = r.scalar("t0");
  if (!std::isfinite(c.t_start)) r.fail("t0", "is not finite");
  c.scene_info = "original_format: HDF5_ZNLOS\n";
  if (r.has("hiddenVolumePosition") && r.has("hiddenVolumeRotation") && r.has("hiddenVolumeSize"))
    c.scene_info += fmt::format("volume:\n  center: {}\n  rotation: {}\n  size: {}\n",
                                yaml_list(r.doubles("hiddenVolumePosition")),
                                yaml_list(r.doubles("hiddenVolumeRotation")),
                                yaml_list(r.doubles("hiddenVolumeSize")));
}

// Rank-7 data: a single-laser (1 x 1 laser grid) or exhaustive capture.
Capture read_zaragoza_non_confocal(const h5::Reader& r, const h5::Shape& d) {
  // A (3, n, 3) camera grid fits both orientations: the data decide (MATLAB order when its
  // (Sy, Sx) axes match the grid's (n, 3)).
  const h5::Shape g = r.shape("cameraGridPositions");
  const bool hint = g.dims.size() == 3 && d.dims[3] == g.dims[1] && d.dims[4] == g.dims[2];
  const auto [sensor, grid_matlab] = zaragoza_grid_shape(r, "cameraGridPositions", hint);
  const auto [laser, laser_matlab] = zaragoza_grid_shape(r, "laserGridPositions", grid_matlab);
  // Plain ints, not structured bindings: clang 14 (the sanitized build, .ci/fuzz) cannot capture
  // bindings in the lambdas below.
  const int nx = sensor.first, ny = sensor.second;
  const int lnx = laser.first, lny = laser.second;
  const bool m_fits = int(d.dims[3]) == ny && int(d.dims[4]) == nx && int(d.dims[5]) == lny &&
                      int(d.dims[6]) == lnx;
  const bool c_fits = int(d.dims[0]) == lny && int(d.dims[1]) == lnx && int(d.dims[2]) == ny &&
                      int(d.dims[3]) == nx;
  if (!m_fits && !c_fits)
    r.fail("data", fmt::format("shape {} matches neither (colours, T, bounces, Sy, Sx, Ly, Lx) "
                               "nor (Ly, Lx, Sy, Sx, bounces, T, colours) for the {} x {} camera "
                               "grid and the {} x {} laser grid",
                               d.str(), nx, ny, lnx, lny));
  const bool data_matlab = m_fits && (!c_fits || grid_matlab);
  const int bins = int(data_matlab ? d.dims[1] : d.dims[5]);
  const int bounces = int(data_matlab ? d.dims[2] : d.dims[4]);
  const int colours = int(data_matlab ? d.dims[0] : d.dims[6]);
  if (bins <= 0 || bounces <= 0 || colours <= 0 || nx <= 0 || ny <= 0 || lnx <= 0 || lny <= 0)
    r.fail("data", fmt::format("empty array, shape {}", d.str()));

  const bool single = lnx == 1 && lny == 1;
  Capture c;
  c.resize(single ? CaptureMode::Single : CaptureMode::Exhaustive, lnx, lny, nx, ny, bins);
  c.grid_xyz = read_zaragoza_grid(r, "cameraGridPositions", nx, ny, grid_matlab);
  if (r.has("cameraGridNormals"))
    c.grid_normals = read_zaragoza_grid(r, "cameraGridNormals", nx, ny, grid_matlab);
  c.laser_grid_xyz = read_zaragoza_grid(r, "laserGridPositions", lnx, lny, laser_matlab);
  if (r.has("laserGridNormals"))
    c.laser_grid_normals = read_zaragoza_grid(r, "laserGridNormals", lnx, lny, laser_matlab);
  read_zaragoza_common(r, c);

  // Sum colours and bounces, one slab at a time: MATLAB order per (colour, t), a
  // (bounces, Sy, Sx, Ly, Lx) block; C order per laser spot, a (Sy, Sx, bounces, T, colours) one.
  const std::size_t S = c.sensor_points(), T = std::size_t(bins);
  auto pair_of = [&](int lx, int ly, int sx, int sy) {
    const std::size_t l = std::size_t(lx) * lny + ly, s = std::size_t(sx) * ny + sy;
    return single ? s : l * S + s;
  };
  std::size_t bad = 0;
  auto add = [&](std::size_t pair, int t, float v) {
    if (!std::isfinite(v))
      ++bad;
    else
      c.H[pair * T + std::size_t(t)] += v;
  };
  if (data_matlab) {
    for (int col = 0; col < colours; ++col)
      for (int t = 0; t < bins; ++t) {
        const std::vector<float> slab = r.floats_slab("data", {hsize_t(col), hsize_t(t)});
        std::size_t i = 0;
        for (int b = 0; b < bounces; ++b)
          for (int sy = 0; sy < ny; ++sy)
            for (int sx = 0; sx < nx; ++sx)
              for (int ly = 0; ly < lny; ++ly)
                for (int lx = 0; lx < lnx; ++lx) add(pair_of(lx, ly, sx, sy), t, slab[i++]);
      }
  } else {
    for (int ly = 0; ly < lny; ++ly)
      for (int lx = 0; lx < lnx; ++lx) {
        const std::vector<float> slab = r.floats_slab("data", {hsize_t(ly), hsize_t(lx)});
        std::size_t i = 0;
        for (int sy = 0; sy < ny; ++sy)
          for (int sx = 0; sx < nx; ++sx)
            for (int b = 0; b < bounces; ++b)
              for (int t = 0; t < bins; ++t)
                for (int col = 0; col < colours; ++col) add(pair_of(lx, ly, sx, sy), t, slab[i++]);
      }
  }
  if (bad) r.fail("data", fmt::format("holds {} non-finite values", bad));
  return c;
}

}  // namespace

namespace detail {

Capture read_zaragoza_capture(const std::filesystem::path& path) {
  h5::Reader r(path);
  const h5::Shape d = r.shape("data");
  if (d.dims.size() == 7) return read_zaragoza_non_confocal(r, d);
  const h5::Shape g = r.shape("cameraGridPositions");
  if (g.dims.size() != 3 || (g.dims[0] != 3 && g.dims[2] != 3))
    r.fail("cameraGridPositions",
           fmt::format("expected shape (Sx, Sy, 3) or (3, Sy, Sx), found {}", g.str()));
  if (d.dims.size() != 5)
    r.fail("data", fmt::format("expected a rank-5 confocal array (Sx, Sy, bounces, T, colours) "
                               "or (colours, T, bounces, Sy, Sx), or a rank-7 single-laser or "
                               "exhaustive one, found {}",
                               d.str()));
  if (r.has("isConfocal") && r.scalar("isConfocal") == 0)
    r.fail("isConfocal", "is 0, but data is rank 5 (the confocal layout)");

  // Grid orientation from its shape; when both ends are 3 (a 3-point axis), the data decide.
  bool grid_matlab = g.dims[0] == 3 && g.dims[2] != 3;
  if (g.dims[0] == 3 && g.dims[2] == 3)
    grid_matlab = d.dims[3] == g.dims[1] && d.dims[4] == g.dims[2];
  const int nx = int(grid_matlab ? g.dims[2] : g.dims[0]);
  const int ny = int(g.dims[1]);  // (Sx, Sy, 3) and (3, Sy, Sx) alike
  const bool c_fits = int(d.dims[0]) == nx && int(d.dims[1]) == ny;
  const bool m_fits = int(d.dims[4]) == nx && int(d.dims[3]) == ny;
  if (!c_fits && !m_fits)
    r.fail("data", fmt::format("shape {} does not match the {} x {} camera grid (shape {})",
                               d.str(), nx, ny, g.str()));
  const bool data_matlab = m_fits && (!c_fits || grid_matlab);
  const int bins = int(data_matlab ? d.dims[1] : d.dims[3]);
  const int bounces = int(d.dims[2]);
  const int colours = int(data_matlab ? d.dims[0] : d.dims[4]);
  if (bins <= 0 || bounces <= 0 || colours <= 0 || nx <= 0 || ny <= 0)
    r.fail("data", fmt::format("empty array, shape {}", d.str()));

  // Sized before anything is allocated: a header may claim any data (docs/reliability.md).
  MemoryEstimate need;
  add_capture_arrays(need, CaptureMode::Confocal, nx, ny, nx, ny, bins);
  need.add("one slab of data", data_matlab
                                   ? buffer_bytes({d.dims[2], d.dims[3], d.dims[4]}, 4)
                                   : buffer_bytes({d.dims[1], d.dims[2], d.dims[3], d.dims[4]}, 4));
  require_memory(need, "reading this capture",
                 "the file's header claims more than this machine can hold (set "
                 "ELLIPSIS_MEMORY_BUDGET to allow it)",
                 SourceLocation{path.string()});

  Capture c;
  c.resize(nx, ny, bins);
  read_zaragoza_common(r, c);
  c.grid_xyz = read_zaragoza_grid(r, "cameraGridPositions", nx, ny, grid_matlab);
  if (r.has("cameraGridNormals"))
    c.grid_normals = read_zaragoza_grid(r, "cameraGridNormals", nx, ny, grid_matlab);
  c.laser_grid_xyz = c.grid_xyz;  // confocal: the laser spots are the sensor spots
  c.laser_grid_normals = c.grid_normals;
  if (!r.has("isConfocal") && r.has("laserGridPositions")) {
    const std::vector<Vec3> laser =
        read_zaragoza_grid(r, "laserGridPositions", nx, ny, grid_matlab);
    for (std::size_t i = 0; i < laser.size(); ++i)
      if ((laser[i] - c.grid_xyz[i]).norm() > 1e-6)
        r.fail("laserGridPositions", "differs from cameraGridPositions: not a confocal capture");
  }
  // Sum colours and bounces, one slab at a time (real files reach several GB).
  std::size_t bad = 0;
  if (data_matlab) {
    for (int col = 0; col < colours; ++col)
      for (int t = 0; t < bins; ++t) {
        const std::vector<float> slab = r.floats_slab("data", {hsize_t(col), hsize_t(t)});
        for (int b = 0; b < bounces; ++b)
          for (int iy = 0; iy < ny; ++iy)
            for (int ix = 0; ix < nx; ++ix) {
              const float v = slab[(std::size_t(b) * ny + iy) * nx + ix];
              if (!std::isfinite(v))
                ++bad;
              else
                c.at(ix, iy, t) += v;
            }
      }
  } else {
    for (int ix = 0; ix < nx; ++ix) {
      const std::vector<float> slab = r.floats_slab("data", {hsize_t(ix)});
      for (int iy = 0; iy < ny; ++iy)
        for (int b = 0; b < bounces; ++b)
          for (int t = 0; t < bins; ++t)
            for (int col = 0; col < colours; ++col) {
              const float v = slab[((std::size_t(iy) * bounces + b) * bins + t) * colours + col];
              if (!std::isfinite(v))
                ++bad;
              else
                c.at(ix, iy, t) += v;
            }
    }
  }
  if (bad) r.fail("data", fmt::format("holds {} non-finite values", bad));
  return c;
}

}  // namespace detail

namespace {

// The Zaragoza layout's times include the device legs L = |laser - l| + |s - sensor| of every
// (laser spot l, sensor spot s) pair; when the capture's do not, each pair's histogram moves
// later by (L - min L) / delta_t bins (io/bin_shift.h: the integral over time is kept exactly,
// as is the first moment, which moves by exactly L) and t0 carries min L.
struct LegShifts {
  std::vector<BinShift> shift;  // per pair
  double t0 = 0.0;
  int extra_bins = 0;  // bins added so that nothing is cut off

  // Bin j of pair p's shifted histogram h (`bins` long): add_shifted's rule read from the
  // output side, (1 - f) h[j - n] + f h[j - n - 1], so that one time bin of every pair can be
  // written at a time.
  float at(const float* h, int bins, std::size_t p, int j) const {
    const long long k = j - shift[p].whole;
    const double f = shift[p].fraction;
    const double a = (k >= 0 && k < bins) ? h[k] : 0.0;
    if (f == 0.0) return float(a);
    const double b = (k - 1 >= 0 && k - 1 < bins) ? h[k - 1] : 0.0;
    return float((1.0 - f) * a + f * b);
  }
};

LegShifts device_leg_shifts(const Capture& c) {
  const std::size_t pairs = c.pairs();
  LegShifts s;
  s.shift.assign(pairs, BinShift{});
  s.t0 = c.t_start;
  if (c.t_accounts_first_and_last_bounces) return s;
  std::vector<double> legs(pairs);
  for (std::size_t p = 0; p < pairs; ++p) legs[p] = c.device_legs(p);
  const double lmin = *std::min_element(legs.begin(), legs.end());
  s.t0 = c.t_start + lmin;
  long long extra = 0;
  for (std::size_t p = 0; p < pairs; ++p) {
    s.shift[p] = bin_shift((legs[p] - lmin) / c.delta_t);
    extra = std::max(extra, s.shift[p].reach());
  }
  s.extra_bins = int(extra);
  return s;
}

// A grid (index ix * ny + iy) in MATLAB order (3, ny, nx), positions and normals, and its
// side lengths (cell-centre span plus one spacing).
struct ZaragozaGrid {
  std::vector<float> xyz, normals;
  Vec3 lo, hi;
  double size[2];
  double points[2];
};

ZaragozaGrid zaragoza_grid(const std::vector<Vec3>& xyz, const std::vector<Vec3>& normals, int nx,
                           int ny) {
  ZaragozaGrid g;
  const std::size_t n = std::size_t(nx) * ny;
  g.xyz.resize(n * 3);
  g.normals.resize(n * 3);
  g.lo = Vec3::Constant(1e300), g.hi = -g.lo;
  for (int ix = 0; ix < nx; ++ix)
    for (int iy = 0; iy < ny; ++iy) {
      const std::size_t p = std::size_t(ix) * ny + iy;
      g.lo = g.lo.cwiseMin(xyz[p]);
      g.hi = g.hi.cwiseMax(xyz[p]);
      for (int k = 0; k < 3; ++k) {
        g.xyz[(std::size_t(k) * ny + iy) * nx + ix] = float(xyz[p][k]);
        g.normals[(std::size_t(k) * ny + iy) * nx + ix] = float(normals[p][k]);
      }
    }
  g.size[0] = nx > 1 ? (g.hi.x() - g.lo.x()) * nx / (nx - 1) : 0.0;
  g.size[1] = ny > 1 ? (g.hi.y() - g.lo.y()) * ny / (ny - 1) : 0.0;
  g.points[0] = nx;
  g.points[1] = ny;
  return g;
}

// Bounce slices of rank-7 data: six, the length tal's HDF5_ZNLOS reader recognises; slice 1 (one
// hidden-scene vertex, the three-bounce paths) holds the capture.
constexpr hsize_t kBounceSlices = 6;
constexpr hsize_t kCaptureSlice = 1;
static_assert(kZaragozaRank7MaxOrder == int(kBounceSlices) + 1, "slice k holds order k + 2");
// Target chunk size of rank-7 data (one time bin of one slice, split along Sy if larger).
constexpr std::size_t kChunkBytes = std::size_t(4) << 20;

}  // namespace

namespace {

// The bounce slices to write and which array fills each (null: an empty slice): without
// per-order data the capture alone, in slice 0 (confocal) or kCaptureSlice of six (rank 7).
std::vector<const float*> bounce_slices(const Capture& c, const CaptureOrders& orders,
                                        const std::filesystem::path& path) {
  if (orders.empty()) {
    std::vector<const float*> s(c.confocal() ? 1 : kBounceSlices, nullptr);
    s[c.confocal() ? 0 : kCaptureSlice] = c.H.data();
    return s;
  }
  const int last = orders.first + int(orders.H.size()) - 1;
  if (orders.first < 3)
    throw RuntimeError(
        fmt::format("{}: path orders start at 3, not {}", path.string(), orders.first));
  if (!c.confocal() && last - 2 >= int(kBounceSlices))
    throw RuntimeError(fmt::format(
        "{}: the rank-7 Zaragoza layout holds orders up to {} ({} bounce slices, the length tal "
        "recognises), not {}",
        path.string(), kBounceSlices + 1, kBounceSlices, last));
  std::vector<const float*> s(c.confocal() ? std::size_t(last - 1) : kBounceSlices, nullptr);
  for (std::size_t i = 0; i < orders.H.size(); ++i) {
    const std::vector<float>& h = orders.H[i];
    if (h.size() != c.H.size())
      throw RuntimeError(fmt::format("{}: order {} holds {} values, the capture {}", path.string(),
                                     orders.first + int(i), h.size(), c.H.size()));
    for (std::size_t j = 0; j < h.size(); ++j)
      if (!std::isfinite(h[j]))
        throw RuntimeError(fmt::format("{}: order {} holds a non-finite value at index {}",
                                       path.string(), orders.first + int(i), j));
    s[std::size_t(orders.first + int(i) - 2)] = h.data();
  }
  return s;
}

}  // namespace

void write_zaragoza_capture(const Capture& c, const std::filesystem::path& path,
                            const CaptureOrders& orders) {
  detail::check_capture_for_writing(c, path);
  const std::vector<const float*> slices = bounce_slices(c, orders, path);
  const hsize_t nslices = hsize_t(slices.size());
  const int nx = c.nx, ny = c.ny, lnx = c.laser_nx, lny = c.laser_ny;
  const std::size_t S = c.sensor_points();
  const LegShifts shifts = device_leg_shifts(c);
  const int bins = c.bins + shifts.extra_bins;
  const bool confocal = c.confocal();

  const ZaragozaGrid sensor = zaragoza_grid(c.grid_xyz, c.grid_normals, nx, ny);
  const ZaragozaGrid laser =
      confocal ? sensor : zaragoza_grid(c.laser_grid_xyz, c.laser_grid_normals, lnx, lny);
  const double laser_xyz[3] = {c.laser_xyz.x(), c.laser_xyz.y(), c.laser_xyz.z()};
  const double sensor_xyz[3] = {c.sensor_xyz.x(), c.sensor_xyz.y(), c.sensor_xyz.z()};
  // We do not know the hidden volume: write a nominal cube in front of the sensor grid (centred
  // on it, side = its larger side, from the wall to that depth), as tal expects the keys.
  const double side = std::max({sensor.size[0], sensor.size[1], 1e-3});
  const Vec3 centre = 0.5 * (sensor.lo + sensor.hi) + Vec3(0, 0, side / 2);
  const double volume_position[3] = {centre.x(), centre.y(), centre.z()};
  const double volume_rotation[3] = {0, 0, 0};
  const std::int32_t is_confocal = confocal ? 1 : 0, nbins = bins;

  AtomicFile file(path);
  {
    h5::Writer w(file);
    if (confocal) {
      // data (colours = 1, T, bounces B, Sy, Sx): bin j of slice b of point (ix, iy) at
      // ((j * B + b) * ny + iy) * nx + ix.
      std::vector<float> data(std::size_t(bins) * nslices * S, 0.0f);
      for (hsize_t b = 0; b < nslices; ++b) {
        if (!slices[b]) continue;
        for (int ix = 0; ix < nx; ++ix)
          for (int iy = 0; iy < ny; ++iy) {
            const std::size_t p = c.point_index(ix, iy);
            add_shifted(slices[b] + p * std::size_t(c.bins), c.bins, shifts.shift[p],
                        &data[(b * ny + std::size_t(iy)) * nx + ix], bins,
                        (long long)(nslices * ny * nx));
          }
      }
      w.floats("data", {1, hsize_t(bins), nslices, hsize_t(ny), hsize_t(nx)}, data.data());
    } else {
      // data (colours = 1, T, bounces = 6, Sy, Sx, Ly, Lx), written one time bin at a time.
      const std::vector<hsize_t> dims = {1,           hsize_t(bins), kBounceSlices, hsize_t(ny),
                                         hsize_t(nx), hsize_t(lny),  hsize_t(lnx)};
      const std::size_t row = std::size_t(nx) * lny * lnx * sizeof(float);
      const hsize_t rows = hsize_t(std::clamp<std::size_t>(kChunkBytes / row, 1, std::size_t(ny)));
      h5::Id data =
          w.create_floats("data", dims, {1, 1, 1, rows, hsize_t(nx), hsize_t(lny), hsize_t(lnx)});
      std::vector<float> slice(S * c.laser_points());
      for (hsize_t b = 0; b < nslices; ++b) {
        if (!slices[b]) continue;  // never written: zero, no space on disk
        for (int j = 0; j < bins; ++j) {
          for (std::size_t p = 0; p < c.pairs(); ++p) {
            const std::size_t l = c.laser_of_pair(p), s = c.sensor_of_pair(p);
            const std::size_t lx = l / lny, ly = l % lny, sx = s / ny, sy = s % ny;
            slice[((sy * nx + sx) * lny + ly) * lnx + lx] =
                shifts.at(slices[b] + p * std::size_t(c.bins), c.bins, p, j);
          }
          w.write_hyperslab(data, "data", {0, hsize_t(j), b, 0, 0, 0, 0},
                            {1, 1, 1, hsize_t(ny), hsize_t(nx), hsize_t(lny), hsize_t(lnx)},
                            slice.data());
        }
      }
    }
    w.scalar_double("deltaT", c.delta_t);
    w.scalar_double("t0", shifts.t0);
    w.ints("t", {1}, &nbins);
    w.ints("isConfocal", {1}, &is_confocal);
    for (const auto& [who, g, gx, gy] :
         {std::tuple{"camera", &sensor, nx, ny}, std::tuple{"laser", &laser, lnx, lny}}) {
      const std::string k(who);
      const std::vector<hsize_t> grid_dims = {3, hsize_t(gy), hsize_t(gx)};
      w.floats(k + "GridPositions", grid_dims, g->xyz.data());
      w.floats(k + "GridNormals", grid_dims, g->normals.data());
      w.doubles(k + "GridPoints", {2}, g->points);
      w.doubles(k + "GridSize", {2}, g->size);
    }
    w.doubles("cameraPosition", {3}, sensor_xyz);
    w.doubles("laserPosition", {3}, laser_xyz);
    w.doubles("hiddenVolumePosition", {3}, volume_position);
    w.doubles("hiddenVolumeRotation", {3}, volume_rotation);
    w.doubles("hiddenVolumeSize", {1}, &side);
    w.close();
  }
  file.commit();
}

}  // namespace ellipsis

namespace ellipsis::detail {

CaptureFormatInfo zaragoza_format_info() {
  CaptureFormatInfo f;
  f.name = "zaragoza";
  f.description = "HDF5, Zaragoza NLOS dataset layout (data, deltaT, t0, camera/laser grids)";
  f.extensions = {".hdf5"};
  f.detect = [](const std::filesystem::path& p) { return hdf5_with_root_key(p, "data"); };
  f.read = [](const std::filesystem::path& p, const CaptureReadOptions&) {
    return read_zaragoza_capture(p);
  };
  f.write = [](const Capture& c, const std::filesystem::path& p) { write_zaragoza_capture(c, p); };
  // Every mode: confocal and single as (T, Sx, Sy), exhaustive with its laser axes.
  f.unrepresentable = [](const Capture&) { return std::vector<std::string>{}; };
  f.changes = [](const Capture& c) {
    std::vector<std::string> out;
    if (!c.t_accounts_first_and_last_bounces)
      out.push_back(
          "times gain the device legs (Zaragoza times always include them): t0 = t_start + the "
          "shortest leg, each histogram shifted later by its extra leg length (whole bins moved, "
          "a fractional bin split between two), so H changes but every histogram's integral and "
          "mean time (+ its leg) are kept");
    for (std::string& s : float32_roundings(c, false, false, true)) out.push_back(std::move(s));
    if (!c.scene_info.empty()) out.push_back("scene_info is not stored");
    return out;
  };
  return f;
}

}  // namespace ellipsis::detail

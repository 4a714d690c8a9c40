// Single-laser and exhaustive captures through every file layout: tal (ours and tal's own
// types), Zaragoza (rank-7 data, both orientations, device legs added per pair), the Stanford
// refusal, and what `ellipsis info` says about each mode.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "ellipsis/core/error.h"
#include "ellipsis/io/capture_file.h"
#include "ellipsis/io/capture_format.h"
#include "io_test_util.h"
#include "raw_hdf5.h"

namespace ellipsis {
namespace {

using CaptureModesTest = test::ScratchDir;

bool contains(const std::string& s, const std::string& what) {
  return s.find(what) != std::string::npos;
}

using test::expect_input_error;

void expect_same_geometry(const Capture& r, const Capture& c) {
  ASSERT_EQ(r.mode, c.mode);
  ASSERT_EQ(r.nx, c.nx);
  ASSERT_EQ(r.ny, c.ny);
  ASSERT_EQ(r.laser_nx, c.laser_nx);
  ASSERT_EQ(r.laser_ny, c.laser_ny);
  ASSERT_EQ(r.laser_grid_xyz.size(), c.laser_grid_xyz.size());
  for (std::size_t p = 0; p < c.grid_xyz.size(); ++p)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(r.grid_xyz[p][k], double(float(c.grid_xyz[p][k])));
  for (std::size_t l = 0; l < c.laser_grid_xyz.size(); ++l)
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(r.laser_grid_xyz[l][k], double(float(c.laser_grid_xyz[l][k])));
      EXPECT_EQ(r.laser_grid_normals[l][k], double(float(c.laser_grid_normals[l][k])));
    }
}

TEST_F(CaptureModesTest, TalRoundTripIsBitExactInEveryMode) {
  for (CaptureMode mode : {CaptureMode::Confocal, CaptureMode::Single, CaptureMode::Exhaustive}) {
    const bool ex = mode == CaptureMode::Exhaustive;
    const Capture c =
        test::make_mode_capture(mode, ex ? 3 : (mode == CaptureMode::Single ? 1 : 5),
                                ex ? 2 : (mode == CaptureMode::Single ? 1 : 4), 5, 4, 7);
    const auto path = dir() / (std::string(to_string(mode)) + ".h5");
    write_tal_capture(c, path);
    const Capture r = read_capture(path);
    expect_same_geometry(r, c);
    ASSERT_EQ(r.H.size(), c.H.size()) << to_string(mode);
    EXPECT_EQ(std::memcmp(r.H.data(), c.H.data(), c.H.size() * sizeof(float)), 0);
    const test::RawH5 f = test::RawH5::open(path);
    using Dims = std::vector<hsize_t>;
    const Dims want_h = ex ? Dims{7, 3, 2, 5, 4} : Dims{7, 5, 4};
    const Dims want_laser =
        ex ? Dims{3, 2, 3} : (mode == CaptureMode::Single ? Dims{1, 1, 3} : Dims{5, 4, 3});
    EXPECT_EQ(f.dims("H"), want_h);
    EXPECT_EQ(f.dims("laser_grid_xyz"), want_laser);
  }
}

// An exhaustive file as tal writes it (h5py from numpy): float64 H and scalars, integer
// normals, H_format an int enum, a null volume_format.
TEST_F(CaptureModesTest, ReadsTalsOwnExhaustiveLayout) {
  const int T = 4, LX = 2, LY = 3, SX = 3, SY = 2;
  auto value = [](int t, int lx, int ly, int sx, int sy) {
    return 10000.0 * t + 1000 * lx + 100 * ly + 10 * sx + sy;
  };
  std::vector<double> H(std::size_t(T) * LX * LY * SX * SY);
  for (int t = 0; t < T; ++t)
    for (int lx = 0; lx < LX; ++lx)
      for (int ly = 0; ly < LY; ++ly)
        for (int sx = 0; sx < SX; ++sx)
          for (int sy = 0; sy < SY; ++sy)
            H[((((std::size_t(t) * LX + lx) * LY + ly) * SX + sx) * SY) + sy] =
                value(t, lx, ly, sx, sy);
  auto grid = [](int nx, int ny, double z) {
    std::vector<double> g;
    for (int ix = 0; ix < nx; ++ix)
      for (int iy = 0; iy < ny; ++iy) g.insert(g.end(), {0.1 * ix, 0.2 * iy, z});
    return g;
  };
  auto int_normals = [](int n) {
    std::vector<std::int64_t> v;
    for (int i = 0; i < n; ++i) v.insert(v.end(), {0, 0, 1});
    return v;
  };
  const auto path = dir() / "tal_exhaustive.hdf5";
  {
    test::RawH5 f = test::RawH5::create(path);
    f.doubles("H", {hsize_t(T), LX, LY, SX, SY}, H);
    f.enum_int("H_format", {{"UNKNOWN", 0}, {"T_Sx_Sy", 1}, {"T_Lx_Ly_Sx_Sy", 2}}, 2, {});
    f.doubles("sensor_xyz", {3}, {-0.5, 0, 0.25});
    f.doubles("laser_xyz", {3}, {-0.4, 0, 0.25});
    f.doubles("sensor_grid_xyz", {SX, SY, 3}, grid(SX, SY, 0.0));
    f.doubles("laser_grid_xyz", {LX, LY, 3}, grid(LX, LY, 0.0));
    f.int64s("sensor_grid_normals", {SX, SY, 3}, int_normals(SX * SY));
    f.int64s("laser_grid_normals", {LX, LY, 3}, int_normals(LX * LY));
    f.enum_int("sensor_grid_format", {{"UNKNOWN", 0}, {"N_3", 1}, {"X_Y_3", 2}}, 2, {});
    f.enum_int("laser_grid_format", {{"UNKNOWN", 0}, {"N_3", 1}, {"X_Y_3", 2}}, 2, {});
    f.empty("volume_format");
    f.doubles("delta_t", {}, {0.003});
    f.doubles("t_start", {}, {0.5});
    f.boolean("t_accounts_first_and_last_bounces", true);
    f.vlen_string("scene_info", "original_format: HDF5_TAL\n");
  }
  const Capture r = read_capture(path);
  ASSERT_EQ(r.mode, CaptureMode::Exhaustive);
  ASSERT_EQ(r.laser_nx, LX);
  ASSERT_EQ(r.laser_ny, LY);
  ASSERT_EQ(r.nx, SX);
  ASSERT_EQ(r.ny, SY);
  ASSERT_EQ(r.bins, T);
  for (std::size_t p = 0; p < r.pairs(); ++p) {
    const std::size_t l = r.laser_of_pair(p), s = r.sensor_of_pair(p);
    for (int t = 0; t < T; ++t)
      ASSERT_EQ(r.pair_histogram(p)[t],
                float(value(t, int(l / LY), int(l % LY), int(s / SY), int(s % SY))));
  }
  EXPECT_NEAR(r.laser_grid_xyz[1 * LY + 2].y(), 0.4, 1e-12);
  EXPECT_EQ(r.laser_grid_normals[3], Vec3(0, 0, 1));
  EXPECT_EQ(r.delta_t, 0.003);
  EXPECT_TRUE(r.t_accounts_first_and_last_bounces);
}

// H_format 1 with a laser grid that is not the sensor grid: one spot is a single-laser capture
// ((1, 1, 3), or (3,) as an N_3 grid); more spots are refused with the reason.
TEST_F(CaptureModesTest, TalReaderInfersSingleFromTheLaserGrid) {
  const Capture c = test::make_capture(4, 3, 5);
  const auto base = dir() / "confocal.h5";
  write_tal_capture(c, base);
  auto with_laser_grid = [&](const std::string& name, const std::vector<hsize_t>& dims,
                             const std::vector<float>& values) {
    const auto p = dir() / name;
    std::filesystem::copy_file(base, p);
    hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    H5Ldelete(f, "laser_grid_xyz", H5P_DEFAULT);
    H5Ldelete(f, "laser_grid_normals", H5P_DEFAULT);
    hid_t s = H5Screate_simple(int(dims.size()), dims.data(), nullptr);
    hid_t d =
        H5Dcreate2(f, "laser_grid_xyz", H5T_NATIVE_FLOAT, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    H5Dclose(d);
    H5Sclose(s);
    H5Fclose(f);
    return p;
  };
  const Capture s1 = read_capture(with_laser_grid("s1.h5", {1, 1, 3}, {0.25f, -0.1f, 0.0f}));
  EXPECT_EQ(s1.mode, CaptureMode::Single);
  EXPECT_EQ(s1.laser_points(), 1u);
  EXPECT_NEAR(s1.laser_grid_xyz[0].x(), 0.25, 1e-7);
  EXPECT_EQ(s1.laser_grid_normals[0], Vec3(0, 0, 1));
  EXPECT_EQ(s1.H, c.H);
  const Capture s2 = read_capture(with_laser_grid("s2.h5", {3}, {0.25f, -0.1f, 0.0f}));
  EXPECT_EQ(s2.mode, CaptureMode::Single);
  const auto many = with_laser_grid("many.h5", {2, 2, 3}, std::vector<float>(12, 0.1f));
  expect_input_error([&] { read_capture(many); }, many, "neither confocal");
}

TEST_F(CaptureModesTest, ZaragozaRoundTripWithLegsIncludedIsExact) {
  for (CaptureMode mode : {CaptureMode::Single, CaptureMode::Exhaustive}) {
    const bool ex = mode == CaptureMode::Exhaustive;
    Capture c = test::make_mode_capture(mode, ex ? 3 : 1, ex ? 2 : 1, 4, 3, 6);
    c.t_accounts_first_and_last_bounces = true;
    const auto path = dir() / (std::string(to_string(mode)) + ".hdf5");
    write_zaragoza_capture(c, path);
    EXPECT_EQ(detect_capture_format(path).name, "zaragoza");
    const Capture r = read_capture(path);
    expect_same_geometry(r, c);
    ASSERT_EQ(r.bins, c.bins);
    EXPECT_EQ(std::memcmp(r.H.data(), c.H.data(), c.H.size() * sizeof(float)), 0);
    EXPECT_EQ(r.t_start, c.t_start);
    EXPECT_EQ(r.source_format, "zaragoza");

    // On disk: MATLAB order (colours, T, bounces, Sy, Sx, Ly, Lx), six bounce slices (tal's
    // orientation test), the capture in slice 1, isConfocal 0.
    const test::RawH5 f = test::RawH5::open(path);
    const std::vector<hsize_t> dims = f.dims("data");
    ASSERT_EQ(dims,
              (std::vector<hsize_t>{1, 6, 6, 3, 4, hsize_t(c.laser_ny), hsize_t(c.laser_nx)}));
    EXPECT_EQ(f.dims("laserGridPositions"),
              (std::vector<hsize_t>{3, hsize_t(c.laser_ny), hsize_t(c.laser_nx)}));
    const std::vector<float> data = f.read_floats("data");
    const std::size_t slice = 3 * 4 * c.laser_points();
    for (int t = 0; t < 6; ++t)
      for (int b = 0; b < 6; ++b)
        for (std::size_t i = 0; i < slice; ++i) {
          const float v = data[(std::size_t(t) * 6 + b) * slice + i];
          if (b != 1) {
            ASSERT_EQ(v, 0.0f);
          }
        }
    const std::size_t lx = 2 % c.laser_nx, ly = 1 % c.laser_ny, sx = 3, sy = 1;
    const std::size_t pair = ex ? (lx * c.laser_ny + ly) * 12 + sx * 3 + sy : sx * 3 + sy;
    const std::size_t at = ((sy * 4 + sx) * c.laser_ny + ly) * c.laser_nx + lx;
    EXPECT_EQ(data[(4 * 6 + 1) * slice + at], c.pair_histogram(pair)[4]);
    hid_t d = H5Dopen2(f.id(), "isConfocal", H5P_DEFAULT);
    int is_confocal = -1;
    H5Dread(d, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, &is_confocal);
    H5Dclose(d);
    EXPECT_EQ(is_confocal, 0);
  }
}

// Wall-to-wall times: the writer adds each pair's legs |laser - l| + |s - sensor|; per pair the
// integral is kept and the mean time moves by exactly that pair's legs.
TEST_F(CaptureModesTest, ZaragozaWriterAddsDeviceLegsPerPair) {
  const Capture c = test::make_mode_capture(CaptureMode::Exhaustive, 2, 3, 3, 2, 10);
  const auto path = dir() / "legs.hdf5";
  write_zaragoza_capture(c, path);
  const Capture r = read_capture(path);
  ASSERT_EQ(r.pairs(), c.pairs());
  auto legs = [&](std::size_t p) {
    return (c.laser_xyz - c.laser_grid_xyz[c.laser_of_pair(p)]).norm() +
           (c.grid_xyz[c.sensor_of_pair(p)] - c.sensor_xyz).norm();
  };
  double lmin = 1e9;
  for (std::size_t p = 0; p < c.pairs(); ++p) lmin = std::min(lmin, legs(p));
  EXPECT_NEAR(r.t_start, c.t_start + lmin, 1e-12);
  for (std::size_t p = 0; p < c.pairs(); ++p) {
    double s0 = 0, m0 = 0, s1 = 0, m1 = 0;
    for (int k = 0; k < c.bins; ++k) {
      const double t = c.t_start + (k + 0.5) * c.delta_t;
      s0 += c.pair_histogram(p)[k];
      m0 += t * c.pair_histogram(p)[k];
    }
    for (int k = 0; k < r.bins; ++k) {
      const double t = r.t_start + (k + 0.5) * r.delta_t;
      s1 += r.pair_histogram(p)[k];
      m1 += t * r.pair_histogram(p)[k];
    }
    EXPECT_NEAR(s1, s0, 1e-6 * s0);
    EXPECT_NEAR(m1 / s1, m0 / s0 + legs(p), 1e-5);
  }
}

// tal's other orientation: data (Ly, Lx, Sy, Sx, bounces, T, colours), grids (X, Y, 3);
// colours and bounces are summed.
TEST_F(CaptureModesTest, ReadsHandBuiltZaragozaCOrderExhaustive) {
  const int LY = 2, LX = 3, SY = 2, SX = 4, B = 6, T = 3, C = 2;
  auto value = [](int ly, int lx, int sy, int sx, int b, int t, int c) {
    return float(100000 * ly + 10000 * lx + 1000 * sy + 100 * sx + 10 * t + b + 0.5 * c);
  };
  std::vector<float> data(std::size_t(LY) * LX * SY * SX * B * T * C);
  std::size_t i = 0;
  for (int ly = 0; ly < LY; ++ly)
    for (int lx = 0; lx < LX; ++lx)
      for (int sy = 0; sy < SY; ++sy)
        for (int sx = 0; sx < SX; ++sx)
          for (int b = 0; b < B; ++b)
            for (int t = 0; t < T; ++t)
              for (int c = 0; c < C; ++c) data[i++] = value(ly, lx, sy, sx, b, t, c);
  auto grid = [](int nx, int ny) {
    std::vector<float> g;
    for (int ix = 0; ix < nx; ++ix)
      for (int iy = 0; iy < ny; ++iy) g.insert(g.end(), {0.1f * ix, 0.2f * iy, 0.0f});
    return g;
  };
  const auto path = dir() / "c_order7.hdf5";
  {
    test::RawH5 f = test::RawH5::create(path);
    f.floats("data", {LY, LX, SY, SX, B, T, C}, data);
    f.floats("cameraGridPositions", {SX, SY, 3}, grid(SX, SY));
    f.floats("laserGridPositions", {LX, LY, 3}, grid(LX, LY));
    f.doubles("cameraPosition", {1, 3}, {0.0, 0.2, 1.0});
    f.doubles("laserPosition", {1, 3}, {0.1, 0.2, 1.0});
    f.doubles("deltaT", {1, 1}, {0.001});
    f.doubles("t0", {1, 1}, {0.75});
    f.doubles("isConfocal", {1, 1}, {0.0});
  }
  const Capture r = read_capture(path);
  ASSERT_EQ(r.mode, CaptureMode::Exhaustive);
  ASSERT_EQ(r.laser_nx, LX);
  ASSERT_EQ(r.laser_ny, LY);
  ASSERT_EQ(r.nx, SX);
  ASSERT_EQ(r.ny, SY);
  for (std::size_t p = 0; p < r.pairs(); ++p) {
    const int l = int(r.laser_of_pair(p)), s = int(r.sensor_of_pair(p));
    for (int t = 0; t < T; ++t) {
      float want = 0;
      for (int b = 0; b < B; ++b)
        for (int c = 0; c < C; ++c) want += value(l % LY, l / LY, s % SY, s / SY, b, t, c);
      ASSERT_FLOAT_EQ(r.pair_histogram(p)[t], want);
    }
  }
  EXPECT_NEAR(r.laser_grid_xyz[2 * LY + 1].x(), 0.2, 1e-7);
  EXPECT_NEAR(r.laser_grid_xyz[2 * LY + 1].y(), 0.2, 1e-7);
}

TEST_F(CaptureModesTest, StanfordRefusesNonConfocalCaptures) {
  const Capture c = test::make_mode_capture(CaptureMode::Single, 1, 1, 4, 4, 5);
  const auto path = dir() / "s.mat";
  try {
    write_stanford_capture(c, path);
    ADD_FAILURE() << "wrote a single-laser capture as Stanford .mat";
  } catch (const RuntimeError& e) {
    EXPECT_TRUE(contains(e.what(), "confocal captures only")) << e.what();
    EXPECT_TRUE(contains(e.what(), "single")) << e.what();
  }
  EXPECT_EQ(entries(), 0u);
}

TEST_F(CaptureModesTest, InfoDescribesModeLaserGridAndSensorGrid) {
  Capture ex = test::make_mode_capture(CaptureMode::Exhaustive, 3, 2, 4, 5, 6);
  const std::string e = capture_summary(ex);
  EXPECT_TRUE(contains(e, "mode:         exhaustive")) << e;
  EXPECT_TRUE(contains(e, "(T, Lx, Ly, Sx, Sy) = (6, 3, 2, 4, 5)")) << e;
  EXPECT_TRUE(contains(e, "sensor grid:  4 x 5, x [-0.375, 0.375] m")) << e;
  EXPECT_TRUE(contains(e, "laser grid:   3 x 2, x [-0.266667, 0.266667] m")) << e;
  EXPECT_TRUE(contains(e, "0.266667 m along Lx, 0.2 m along Ly")) << e;

  Capture s = test::make_mode_capture(CaptureMode::Single, 1, 1, 4, 5, 6);
  std::fill(s.H.begin(), s.H.end(), 0.0f);
  s.H[(2 * 5 + 3) * 6 + 4] = 7.0f;
  const std::string t = capture_summary(s);
  EXPECT_TRUE(contains(t, "mode:         single")) << t;
  EXPECT_TRUE(contains(t, "(T, Sx, Sy) = (6, 4, 5)")) << t;
  EXPECT_TRUE(contains(t, "laser spot:   (0.15, -0.05, 0) m")) << t;
  EXPECT_TRUE(contains(t, "max:          7 at (ix 2, iy 3, t 4)")) << t;

  const std::string c = capture_summary(test::make_capture(4, 3, 5));
  EXPECT_TRUE(contains(c, "mode:         confocal")) << c;
  EXPECT_TRUE(contains(c, "laser grid:   the sensor grid")) << c;

  std::fill(ex.H.begin(), ex.H.end(), 0.0f);
  Capture ex2 = ex;
  ex2.H[((1 * 2 + 1) * 20 + 2 * 5 + 3) * 6 + 2] = 3.0f;  // laser (1, 1), sensor (2, 3), t 2
  EXPECT_TRUE(contains(capture_summary(ex2), "max:          3 at (lx 1, ly 1, ix 2, iy 3, t 2)"))
      << capture_summary(ex2);
}

}  // namespace
}  // namespace ellipsis

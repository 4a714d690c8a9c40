// The Zaragoza NLOS dataset layout: round trips through our writer (with and without device
// legs in the times) and files built by hand in both on-disk orientations.
#include <gtest/gtest.h>

#include <hdf5.h>

#include <cstring>

#include "ellipsis/core/error.h"
#include "ellipsis/io/capture_file.h"
#include "ellipsis/io/capture_format.h"
#include "io_test_util.h"
#include "raw_hdf5.h"

namespace ellipsis {
namespace {

using ZaragozaFileTest = test::ScratchDir;

double leg(const Capture& c, std::size_t p) {
  return (c.laser_xyz - c.grid_xyz[p]).norm() + (c.grid_xyz[p] - c.sensor_xyz).norm();
}

TEST_F(ZaragozaFileTest, RoundTripOfTimesWithLegsIsExact) {
  Capture c = test::make_capture(4, 3, 9);
  c.t_accounts_first_and_last_bounces = true;
  const auto path = dir() / "z.hdf5";
  write_zaragoza_capture(c, path);
  EXPECT_EQ(detect_capture_format(path).name, "zaragoza");
  const Capture r = read_capture(path);
  ASSERT_EQ(r.nx, 4);
  ASSERT_EQ(r.ny, 3);
  ASSERT_EQ(r.bins, 9);
  EXPECT_EQ(std::memcmp(r.H.data(), c.H.data(), c.H.size() * sizeof(float)), 0);
  EXPECT_EQ(r.delta_t, c.delta_t);  // float64 on disk
  EXPECT_EQ(r.t_start, c.t_start);
  EXPECT_TRUE(r.t_accounts_first_and_last_bounces);
  EXPECT_EQ(r.source_format, "zaragoza");
  for (std::size_t p = 0; p < c.grid_xyz.size(); ++p)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(r.grid_xyz[p][k], double(float(c.grid_xyz[p][k])));
  EXPECT_EQ(r.laser_xyz, c.laser_xyz);
  EXPECT_EQ(r.sensor_xyz, c.sensor_xyz);
}

// `data` as stored (float32, C order as h5py sees it) and its shape.
std::vector<float> raw_data(const std::filesystem::path& path, std::vector<hsize_t>* dims) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, "data", H5P_DEFAULT);
  const hid_t space = H5Dget_space(d);
  dims->assign(std::size_t(H5Sget_simple_extent_ndims(space)), 0);
  H5Sget_simple_extent_dims(space, dims->data(), nullptr);
  std::size_t n = 1;
  for (hsize_t v : *dims) n *= v;
  std::vector<float> out(n);
  H5Dread(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
  return out;
}

// Per-order captures of orders 3..5 (values differing per order) and their sum as the header.
CaptureOrders three_orders(Capture& c) {
  CaptureOrders o;
  o.first = 3;
  for (int i = 0; i < 3; ++i) {
    std::vector<float> h = c.H;
    for (std::size_t j = 0; j < h.size(); ++j) h[j] *= float(1.0 / (1 << (2 * i))) * (1 + j % 3);
    o.H.push_back(h);
  }
  for (std::size_t j = 0; j < c.H.size(); ++j) c.H[j] = o.H[0][j] + o.H[1][j] + o.H[2][j];
  return o;
}

// One bounce slice per path order: slice k holds the paths with k hidden vertices (slice 0
// empty, slice 1 = order 3, slice 2 = order 4); the reader sums the slices back to the total.
TEST_F(ZaragozaFileTest, PerOrderSlicesOnTheBounceAxis) {
  Capture c = test::make_capture(4, 3, 9);
  c.t_accounts_first_and_last_bounces = true;  // no leg shifts: slices compare exactly
  const CaptureOrders o = three_orders(c);
  const auto path = dir() / "orders.hdf5";
  write_zaragoza_capture(c, path, o);
  std::vector<hsize_t> dims;
  const std::vector<float> data = raw_data(path, &dims);
  // (colours, T, bounces, Sy, Sx): four slices for orders up to 5.
  ASSERT_EQ(dims, (std::vector<hsize_t>{1, 9, 4, 3, 4}));
  for (int ix = 0; ix < 4; ++ix)
    for (int iy = 0; iy < 3; ++iy)
      for (int t = 0; t < 9; ++t) {
        auto at = [&](int b) { return data[((std::size_t(t) * 4 + b) * 3 + iy) * 4 + ix]; };
        const std::size_t h = std::size_t(c.point_index(ix, iy)) * 9 + t;
        ASSERT_EQ(at(0), 0.0f);
        for (int n = 3; n <= 5; ++n) ASSERT_EQ(at(n - 2), o.H[std::size_t(n - 3)][h]) << n;
      }
  const Capture r = read_capture(path);
  for (std::size_t j = 0; j < c.H.size(); ++j) ASSERT_NEAR(r.H[j], c.H[j], 1e-6f * c.H[j]) << j;

  // Exhaustive: six slices (tal's rule), orders in slices 1..3, the rest empty; with device legs
  // every order gets its pair's shift, and the reader's sum keeps the total.
  Capture e = test::make_mode_capture(CaptureMode::Exhaustive, 2, 2, 3, 2, 8);
  const CaptureOrders oe = three_orders(e);
  const auto epath = dir() / "orders7.hdf5";
  write_zaragoza_capture(e, epath, oe);
  const std::vector<float> edata = raw_data(epath, &dims);
  ASSERT_EQ(dims.size(), 7u);
  EXPECT_EQ(dims[2], 6u);
  const std::size_t per_slice = std::size_t(dims[3] * dims[4] * dims[5] * dims[6]);
  std::vector<double> slice_sum(6, 0.0);
  for (std::size_t i = 0; i < edata.size(); ++i) slice_sum[(i / per_slice) % 6] += edata[i];
  double want[3] = {0, 0, 0};
  for (int i = 0; i < 3; ++i)
    for (float v : oe.H[std::size_t(i)]) want[i] += v;
  EXPECT_EQ(slice_sum[0], 0.0);
  for (int n = 3; n <= 5; ++n) EXPECT_NEAR(slice_sum[std::size_t(n - 2)], want[n - 3], 1e-5 * want[n - 3]);
  EXPECT_EQ(slice_sum[4], 0.0);
  EXPECT_EQ(slice_sum[5], 0.0);
  const Capture re = read_capture(epath);
  double total = 0, total_read = 0;
  for (float v : e.H) total += v;
  for (float v : re.H) total_read += v;
  EXPECT_NEAR(total_read, total, 1e-5 * total);

  // Orders beyond the rank-7 layout's six slices, and a wrong size, are refused.
  CaptureOrders high = oe;
  high.first = 6;
  EXPECT_THROW(write_zaragoza_capture(e, dir() / "high.hdf5", high), RuntimeError);
  CaptureOrders bad = o;
  bad.H[1].pop_back();
  EXPECT_THROW(write_zaragoza_capture(c, dir() / "bad.hdf5", bad), RuntimeError);
}

TEST_F(ZaragozaFileTest, WriterAddsDeviceLegsPerPoint) {
  const Capture c = test::make_capture(5, 4, 12);
  const auto path = dir() / "z.hdf5";
  write_zaragoza_capture(c, path);
  const Capture r = read_capture(path);
  ASSERT_EQ(r.nx, c.nx);
  ASSERT_EQ(r.ny, c.ny);
  ASSERT_TRUE(r.t_accounts_first_and_last_bounces);
  double lmin = 1e9, lmax = 0;
  for (std::size_t p = 0; p < c.grid_xyz.size(); ++p)
    lmin = std::min(lmin, leg(c, p)), lmax = std::max(lmax, leg(c, p));
  EXPECT_NEAR(r.t_start, c.t_start + lmin, 1e-12);
  EXPECT_EQ(r.bins, c.bins + int(std::ceil((lmax - lmin) / c.delta_t)));
  for (int ix = 0; ix < c.nx; ++ix)
    for (int iy = 0; iy < c.ny; ++iy) {
      double s0 = 0, m0 = 0, s1 = 0, m1 = 0;
      for (int t = 0; t < c.bins; ++t) {
        s0 += c.at(ix, iy, t);
        m0 += c.at(ix, iy, t) * (c.t_start + (t + 0.5) * c.delta_t);
      }
      for (int t = 0; t < r.bins; ++t) {
        s1 += r.at(ix, iy, t);
        m1 += r.at(ix, iy, t) * (r.t_start + (t + 0.5) * r.delta_t);
      }
      EXPECT_NEAR(s1, s0, 1e-6 * s0);
      // Float rounding of the split values bounds the error: well below 1e-4 bin.
      EXPECT_NEAR(m1 / s1 - m0 / s0, leg(c, c.point_index(ix, iy)), 1e-4 * c.delta_t)
          << ix << "," << iy;
    }
}

// Builds the rest of a confocal Zaragoza file around `data`.
void write_common(test::RawH5& f, const std::vector<hsize_t>& grid_dims,
                  const std::vector<float>& grid, const std::vector<float>& normals) {
  f.floats("cameraGridPositions", grid_dims, grid);
  f.floats("laserGridPositions", grid_dims, grid);
  f.floats("cameraGridNormals", grid_dims, normals);
  f.floats("laserGridNormals", grid_dims, normals);
  f.doubles("cameraPosition", {1, 3}, {0.0, 0.2, 1.0});
  f.doubles("laserPosition", {1, 3}, {0.1, 0.2, 1.0});
  f.doubles("deltaT", {1, 1}, {0.001});
  f.doubles("t0", {1, 1}, {0.75});
  f.doubles("isConfocal", {1, 1}, {1.0});
  f.doubles("hiddenVolumePosition", {1, 3}, {0.0, 0.0, 0.5});
  f.doubles("hiddenVolumeRotation", {1, 3}, {0.0, 0.0, 0.0});
  f.doubles("hiddenVolumeSize", {1, 1}, {0.4});
}

// C order: data (Sx, Sy, bounces, T, colours), grid (Sx, Sy, 3); colours and bounces summed.
TEST_F(ZaragozaFileTest, ReadsHandBuiltCOrderLayout) {
  const int X = 3, Y = 2, B = 2, T = 4, C = 2;
  std::vector<float> data(X * Y * B * T * C);
  auto value = [](int ix, int iy, int b, int t, int c) {
    return float(1000 * ix + 100 * iy + 10 * t + b + 0.25 * c);
  };
  for (int ix = 0; ix < X; ++ix)
    for (int iy = 0; iy < Y; ++iy)
      for (int b = 0; b < B; ++b)
        for (int t = 0; t < T; ++t)
          for (int c = 0; c < C; ++c)
            data[(((ix * Y + iy) * B + b) * T + t) * C + c] = value(ix, iy, b, t, c);
  std::vector<float> grid(X * Y * 3), normals(X * Y * 3);
  for (int ix = 0; ix < X; ++ix)
    for (int iy = 0; iy < Y; ++iy) {
      grid[(ix * Y + iy) * 3 + 0] = 0.1f * ix;
      grid[(ix * Y + iy) * 3 + 1] = 0.2f * iy;
      normals[(ix * Y + iy) * 3 + 2] = 1.0f;
    }
  const auto path = dir() / "c_order.hdf5";
  {
    test::RawH5 f = test::RawH5::create(path);
    f.floats("data", {hsize_t(X), hsize_t(Y), hsize_t(B), hsize_t(T), hsize_t(C)}, data);
    write_common(f, {hsize_t(X), hsize_t(Y), 3}, grid, normals);
  }
  const Capture r = read_capture(path);
  ASSERT_EQ(r.nx, X);
  ASSERT_EQ(r.ny, Y);
  ASSERT_EQ(r.bins, T);
  for (int ix = 0; ix < X; ++ix)
    for (int iy = 0; iy < Y; ++iy) {
      EXPECT_NEAR(r.grid_xyz[r.point_index(ix, iy)].x(), 0.1 * ix, 1e-7);
      EXPECT_NEAR(r.grid_xyz[r.point_index(ix, iy)].y(), 0.2 * iy, 1e-7);
      EXPECT_EQ(r.grid_normals[r.point_index(ix, iy)], Vec3(0, 0, 1));
      for (int t = 0; t < T; ++t) {
        float want = 0;
        for (int b = 0; b < B; ++b)
          for (int c = 0; c < C; ++c) want += value(ix, iy, b, t, c);
        EXPECT_FLOAT_EQ(r.at(ix, iy, t), want);
      }
    }
  EXPECT_EQ(r.delta_t, 0.001);
  EXPECT_EQ(r.t_start, 0.75);
  EXPECT_TRUE(r.t_accounts_first_and_last_bounces);
  EXPECT_EQ(r.sensor_xyz, Vec3(0.0, 0.2, 1.0));
  EXPECT_EQ(r.laser_xyz, Vec3(0.1, 0.2, 1.0));
  EXPECT_NE(r.scene_info.find("HDF5_ZNLOS"), std::string::npos);
  EXPECT_NE(r.scene_info.find("size: [0.4]"), std::string::npos);
}

// MATLAB order as h5py sees it: data (colours, T, bounces, Sy, Sx), grid (3, Sy, Sx).
TEST_F(ZaragozaFileTest, ReadsHandBuiltMatlabOrderLayout) {
  const int X = 4, Y = 3, B = 3, T = 5, C = 1;
  std::vector<float> data(C * T * B * Y * X);
  for (int t = 0; t < T; ++t)
    for (int b = 0; b < B; ++b)
      for (int iy = 0; iy < Y; ++iy)
        for (int ix = 0; ix < X; ++ix)
          data[((t * B + b) * Y + iy) * X + ix] = float(100 * ix + 10 * iy + t + 0.5 * b);
  std::vector<float> grid(3 * Y * X), normals(3 * Y * X);
  for (int iy = 0; iy < Y; ++iy)
    for (int ix = 0; ix < X; ++ix) {
      grid[(0 * Y + iy) * X + ix] = 0.1f * ix;
      grid[(1 * Y + iy) * X + ix] = 0.2f * iy;
      normals[(2 * Y + iy) * X + ix] = 1.0f;
    }
  const auto path = dir() / "matlab_order.hdf5";
  {
    test::RawH5 f = test::RawH5::create(path);
    f.floats("data", {hsize_t(C), hsize_t(T), hsize_t(B), hsize_t(Y), hsize_t(X)}, data);
    write_common(f, {3, hsize_t(Y), hsize_t(X)}, grid, normals);
  }
  const Capture r = read_capture(path);
  ASSERT_EQ(r.nx, X);
  ASSERT_EQ(r.ny, Y);
  ASSERT_EQ(r.bins, T);
  for (int ix = 0; ix < X; ++ix)
    for (int iy = 0; iy < Y; ++iy) {
      EXPECT_NEAR(r.grid_xyz[r.point_index(ix, iy)].x(), 0.1 * ix, 1e-7);
      EXPECT_NEAR(r.grid_xyz[r.point_index(ix, iy)].y(), 0.2 * iy, 1e-7);
      for (int t = 0; t < T; ++t)
        EXPECT_FLOAT_EQ(r.at(ix, iy, t), float(3 * (100 * ix + 10 * iy + t) + 0.5 * (0 + 1 + 2)));
    }
}

TEST_F(ZaragozaFileTest, MalformedFilesAreInputErrors) {
  Capture c = test::make_capture(3, 2, 4);
  c.t_accounts_first_and_last_bounces = true;
  const auto ok = dir() / "ok.hdf5";
  write_zaragoza_capture(c, ok);
  auto variant = [&](const std::string& name, const std::string& drop,
                     const std::vector<hsize_t>& dims = {}, std::vector<float> values = {}) {
    const auto p = dir() / name;
    std::filesystem::copy_file(ok, p);
    hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    H5Ldelete(f, drop.c_str(), H5P_DEFAULT);
    H5Fclose(f);
    if (!dims.empty()) {
      hid_t g = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
      hid_t s = H5Screate_simple(int(dims.size()), dims.data(), nullptr);
      hid_t d =
          H5Dcreate2(g, drop.c_str(), H5T_IEEE_F32LE, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      H5Dwrite(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
      H5Dclose(d);
      H5Sclose(s);
      H5Fclose(g);
    }
    return p;
  };
  auto expect_error = [](const std::filesystem::path& p, const std::string& what) {
    try {
      read_capture(p);
      ADD_FAILURE() << "no InputError for " << p;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_error(variant("no_dt.hdf5", "deltaT"), "deltaT");
  expect_error(variant("no_cam.hdf5", "cameraPosition"), "cameraPosition");
  expect_error(variant("bad_shape.hdf5", "data", {1, 4, 1, 5, 3}, std::vector<float>(60, 1.f)),
               "does not match");
  std::vector<float> nan_data(1 * 4 * 1 * 2 * 3, 1.0f);
  nan_data[2] = std::nanf("");
  expect_error(variant("nan.hdf5", "data", {1, 4, 1, 2, 3}, nan_data), "1 non-finite");
  expect_error(variant("not_confocal.hdf5", "isConfocal", {1}, {0.0f}), "confocal");
}

}  // namespace
}  // namespace ellipsis

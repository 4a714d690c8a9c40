// The tal-layout capture file: bit-exact round trip, the exact root key set and the HDF5 types
// tal/h5py expect, tal-written files, malformed inputs and atomic writes.
#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <set>

#include "ellipsis/core/error.h"
#include "ellipsis/io/capture_file.h"
#include "ellipsis/io/capture_format.h"
#include "ellipsis/io/file_summary.h"
#include "io_test_util.h"
#include "raw_hdf5.h"

namespace ellipsis {
namespace {

using TalFileTest = test::ScratchDir;

using test::expect_input_error;

TEST_F(TalFileTest, RoundTripIsBitExact) {
  Capture c = test::make_capture(5, 3, 7);
  c.t_accounts_first_and_last_bounces = true;
  const auto path = dir() / "cap.h5";
  write_tal_capture(c, path);
  EXPECT_EQ(detect_capture_format(path).name, "tal");
  const Capture r = read_capture(path);
  ASSERT_EQ(r.nx, 5);
  ASSERT_EQ(r.ny, 3);
  ASSERT_EQ(r.bins, 7);
  ASSERT_EQ(r.H.size(), c.H.size());
  EXPECT_EQ(std::memcmp(r.H.data(), c.H.data(), c.H.size() * sizeof(float)), 0);
  // The contract stores positions and times as float32: they come back float-rounded, exactly.
  for (std::size_t p = 0; p < c.grid_xyz.size(); ++p)
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(r.grid_xyz[p][k], double(float(c.grid_xyz[p][k])));
      EXPECT_EQ(r.grid_normals[p][k], double(float(c.grid_normals[p][k])));
    }
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(r.laser_xyz[k], double(float(c.laser_xyz[k])));
    EXPECT_EQ(r.sensor_xyz[k], double(float(c.sensor_xyz[k])));
  }
  EXPECT_EQ(r.delta_t, double(float(c.delta_t)));
  EXPECT_EQ(r.t_start, double(float(c.t_start)));
  EXPECT_TRUE(r.t_accounts_first_and_last_bounces);
  EXPECT_EQ(r.scene_info, c.scene_info);
  EXPECT_EQ(r.source_format, "ellipsis");

  // Written again from what was read: the file's content is a fixed point.
  const auto again = dir() / "again.h5";
  write_tal_capture(r, again);
  const Capture r2 = read_capture(again);
  EXPECT_EQ(std::memcmp(r2.H.data(), r.H.data(), r.H.size() * sizeof(float)), 0);
  EXPECT_EQ(r2.grid_xyz, r.grid_xyz);
  EXPECT_EQ(r2.delta_t, r.delta_t);
}

TEST_F(TalFileTest, DiskLayoutIsTSxSyRowMajor) {
  const Capture c = test::make_capture(4, 3, 6);
  const auto path = dir() / "cap.h5";
  write_tal_capture(c, path);
  const test::RawH5 f = test::RawH5::open(path);
  EXPECT_EQ(f.dims("H"), (std::vector<hsize_t>{6, 4, 3}));
  const std::vector<float> h = f.read_floats("H");
  for (int t = 0; t < 6; ++t)
    for (int ix = 0; ix < 4; ++ix)
      for (int iy = 0; iy < 3; ++iy) EXPECT_EQ(h[(t * 4 + ix) * 3 + iy], c.at(ix, iy, t));
  const std::vector<float> g = f.read_floats("sensor_grid_xyz");
  EXPECT_EQ(f.dims("sensor_grid_xyz"), (std::vector<hsize_t>{4, 3, 3}));
  // (ix, iy, c): x varies with ix, y with iy, cell centres of the 1.0 x 0.6 m scan.
  EXPECT_FLOAT_EQ(g[(0 * 3 + 0) * 3 + 0], -0.375f);
  EXPECT_FLOAT_EQ(g[(3 * 3 + 0) * 3 + 0], 0.375f);
  EXPECT_FLOAT_EQ(g[(0 * 3 + 2) * 3 + 1], 0.2f);
}

TEST_F(TalFileTest, RootHoldsExactlyTheContractKeys) {
  const auto path = dir() / "cap.h5";
  write_tal_capture(test::make_capture(), path);
  const std::vector<std::string> keys = hdf5_root_keys(path);
  const std::set<std::string> got(keys.begin(), keys.end());
  const std::set<std::string>& want = test::kTalKeys;
  EXPECT_EQ(keys.size(), want.size());
  EXPECT_EQ(got, want);
}

// The member name of an enum dataset's value, and checks that it is an enum over `base_size`
// signed bytes with `count` elements.
std::string enum_value_name(const test::RawH5& f, const std::string& key, std::size_t base_size,
                            hsize_t count) {
  hid_t t = f.type(key);
  EXPECT_EQ(H5Tget_class(t), H5T_ENUM) << key;
  hid_t base = H5Tget_super(t);
  EXPECT_EQ(H5Tget_size(base), base_size) << key;
  EXPECT_EQ(H5Tget_sign(base), H5T_SGN_2) << key;
  H5Tclose(base);
  const std::vector<hsize_t> dims = f.dims(key);
  hsize_t n = 1;
  for (hsize_t d : dims) n *= d;
  EXPECT_EQ(n, count) << key;
  hid_t d = H5Dopen2(f.id(), key.c_str(), H5P_DEFAULT);
  std::vector<unsigned char> raw(H5Tget_size(t) * n);
  hid_t mem = H5Tget_native_type(t, H5T_DIR_ASCEND);
  H5Dread(d, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data());
  char name[64] = {};
  H5Tenum_nameof(mem, raw.data(), name, sizeof name);
  H5Tclose(mem);
  H5Dclose(d);
  H5Tclose(t);
  return name;
}

TEST_F(TalFileTest, KeyTypesAreWhatTalAndH5pyRead) {
  const auto path = dir() / "cap.h5";
  Capture c = test::make_capture();
  c.t_accounts_first_and_last_bounces = true;
  write_tal_capture(c, path);
  const test::RawH5 f = test::RawH5::open(path);
  auto is_f32 = [&](const std::string& key) {
    hid_t t = f.type(key);
    const bool ok = H5Tget_class(t) == H5T_FLOAT && H5Tget_size(t) == 4;
    H5Tclose(t);
    return ok;
  };
  for (const char* k : {"H", "sensor_xyz", "laser_xyz", "sensor_grid_xyz", "laser_grid_xyz",
                        "sensor_grid_normals", "laser_grid_normals", "delta_t", "t_start"})
    EXPECT_TRUE(is_f32(k)) << k;
  EXPECT_EQ(f.dims("sensor_xyz"), (std::vector<hsize_t>{3}));
  EXPECT_EQ(f.dims("laser_grid_normals"), (std::vector<hsize_t>{5, 3, 3}));
  EXPECT_EQ(f.space_class("delta_t"), H5S_SCALAR);
  EXPECT_EQ(f.space_class("t_start"), H5S_SCALAR);
  // Enums over a 4-byte int, 1 element, tal's member names.
  EXPECT_EQ(enum_value_name(f, "H_format", 4, 1), "T_Sx_Sy");
  EXPECT_EQ(enum_value_name(f, "sensor_grid_format", 4, 1), "X_Y_3");
  EXPECT_EQ(enum_value_name(f, "laser_grid_format", 4, 1), "X_Y_3");
  EXPECT_EQ(enum_value_name(f, "volume_format", 4, 1), "X_Y_Z_3");
  // numpy bool as h5py writes it: enum over int8 {FALSE, TRUE}, scalar.
  EXPECT_EQ(enum_value_name(f, "t_accounts_first_and_last_bounces", 1, 1), "TRUE");
  EXPECT_EQ(f.space_class("t_accounts_first_and_last_bounces"), H5S_SCALAR);
  // scene_info: scalar variable-length UTF-8 string.
  hid_t st = f.type("scene_info");
  EXPECT_EQ(H5Tget_class(st), H5T_STRING);
  EXPECT_GT(H5Tis_variable_str(st), 0);
  EXPECT_EQ(H5Tget_cset(st), H5T_CSET_UTF8);
  H5Tclose(st);
  EXPECT_EQ(f.space_class("scene_info"), H5S_SCALAR);
}

// A file as tal itself writes it (h5py): float64 scalars, integer normals, volume_format None
// (null dataspace), extra precision; our reader takes it unchanged.
TEST_F(TalFileTest, ReadsFileWrittenLikeTal) {
  const auto path = dir() / "tal.hdf5";
  const int T = 4, X = 3, Y = 2;
  std::vector<float> h(T * X * Y);
  for (std::size_t i = 0; i < h.size(); ++i) h[i] = float(i) + 0.5f;
  std::vector<float> grid(X * Y * 3);
  std::vector<std::int64_t> normals(X * Y * 3);
  for (int ix = 0; ix < X; ++ix)
    for (int iy = 0; iy < Y; ++iy) {
      const int p = ix * Y + iy;
      grid[p * 3 + 0] = -0.5f + 0.25f * ix;
      grid[p * 3 + 1] = 0.1f * iy;
      grid[p * 3 + 2] = 0.0f;
      normals[p * 3 + 2] = 1;
    }
  {
    test::RawH5 f = test::RawH5::create(path);
    f.floats("H", {hsize_t(T), hsize_t(X), hsize_t(Y)}, h);
    f.enum_int("H_format", {{"UNKNOWN", 0}, {"T_Sx_Sy", 1}, {"T_Lx_Ly_Sx_Sy", 2}}, 1, {1});
    f.floats("sensor_xyz", {3}, {-0.5f, 0.0f, 0.25f});
    f.floats("laser_xyz", {3}, {-0.5f, 0.0f, 0.25f});
    f.floats("sensor_grid_xyz", {hsize_t(X), hsize_t(Y), 3}, grid);
    f.floats("laser_grid_xyz", {hsize_t(X), hsize_t(Y), 3}, grid);
    f.int64s("sensor_grid_normals", {hsize_t(X), hsize_t(Y), 3}, normals);
    f.int64s("laser_grid_normals", {hsize_t(X), hsize_t(Y), 3}, normals);
    f.enum_int("sensor_grid_format", {{"UNKNOWN", 0}, {"N_3", 1}, {"X_Y_3", 2}}, 2, {1});
    f.enum_int("laser_grid_format", {{"UNKNOWN", 0}, {"N_3", 1}, {"X_Y_3", 2}}, 2, {1});
    f.empty("volume_format");
    f.doubles("delta_t", {}, {0.003});
    f.doubles("t_start", {}, {1.25});
    f.boolean("t_accounts_first_and_last_bounces", true);
    f.vlen_string("scene_info", "config:\n  name: test\n");
  }
  const Capture c = read_capture(path);
  ASSERT_EQ(c.bins, T);
  ASSERT_EQ(c.nx, X);
  ASSERT_EQ(c.ny, Y);
  for (int t = 0; t < T; ++t)
    for (int ix = 0; ix < X; ++ix)
      for (int iy = 0; iy < Y; ++iy) EXPECT_EQ(c.at(ix, iy, t), h[(t * X + ix) * Y + iy]);
  EXPECT_EQ(c.delta_t, 0.003);
  EXPECT_EQ(c.t_start, 1.25);
  EXPECT_TRUE(c.t_accounts_first_and_last_bounces);
  EXPECT_EQ(c.grid_normals[4], Vec3(0, 0, 1));
  EXPECT_NEAR(c.grid_xyz[c.point_index(2, 1)].x(), 0.0, 1e-7);
  EXPECT_NEAR(c.grid_xyz[c.point_index(2, 1)].y(), 0.1, 1e-7);
  EXPECT_EQ(c.scene_info, "config:\n  name: test\n");
}

// Rewrites a key in place with the raw C API.
void replace_floats(const std::filesystem::path& p, const std::string& key,
                    const std::vector<hsize_t>& dims, const std::vector<float>& v) {
  hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (H5Lexists(f, key.c_str(), H5P_DEFAULT) > 0) H5Ldelete(f, key.c_str(), H5P_DEFAULT);
  hid_t s = H5Screate_simple(int(dims.size()), dims.data(), nullptr);
  hid_t d = H5Dcreate2(f, key.c_str(), H5T_IEEE_F32LE, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(d);
  H5Sclose(s);
  H5Fclose(f);
}

void drop_key(const std::filesystem::path& p, const std::string& key) {
  hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  H5Ldelete(f, key.c_str(), H5P_DEFAULT);
  H5Fclose(f);
}

TEST_F(TalFileTest, MalformedInputsAreInputErrorsNamingFileAndProblem) {
  const auto ok = dir() / "ok.h5";
  write_tal_capture(test::make_capture(3, 2, 4), ok);
  auto copy = [&](const std::string& name) {
    const auto p = dir() / name;
    std::filesystem::copy_file(ok, p);
    return p;
  };

  const auto no_format = copy("no_format.h5");
  drop_key(no_format, "H_format");
  expect_input_error([&] { read_capture(no_format); }, no_format, "H_format");

  const auto no_dt = copy("no_dt.h5");
  drop_key(no_dt, "delta_t");
  expect_input_error([&] { read_capture(no_dt); }, no_dt, "delta_t");

  const auto bad_grid = copy("bad_grid.h5");
  replace_floats(bad_grid, "sensor_grid_xyz", {2, 3, 3}, std::vector<float>(18, 0.0f));
  expect_input_error([&] { read_capture(bad_grid); }, bad_grid, "sensor_grid_xyz");

  const auto nan_h = copy("nan_h.h5");
  std::vector<float> h(4 * 3 * 2, 1.0f);
  h[5] = std::nanf("");
  h[7] = INFINITY;
  replace_floats(nan_h, "H", {4, 3, 2}, h);
  expect_input_error([&] { read_capture(nan_h); }, nan_h, "2 non-finite");

  const auto bad_rank = copy("bad_rank.h5");
  replace_floats(bad_rank, "H", {24}, std::vector<float>(24, 1.0f));
  expect_input_error([&] { read_capture(bad_rank); }, bad_rank, "(T, Sx, Sy)");

  const auto zero_dt = copy("zero_dt.h5");
  replace_floats(zero_dt, "delta_t", {1}, {0.0f});
  expect_input_error([&] { read_capture(zero_dt); }, zero_dt, "delta_t");

  const auto not_confocal = copy("not_confocal.h5");
  std::vector<float> lg(3 * 2 * 3, 0.0f);
  lg[0] = 0.3f;
  replace_floats(not_confocal, "laser_grid_xyz", {3, 2, 3}, lg);
  expect_input_error([&] { read_capture(not_confocal); }, not_confocal, "confocal");

  const auto exhaustive = copy("exhaustive.h5");
  drop_key(exhaustive, "H_format");
  hid_t fe = H5Fopen(exhaustive.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  {
    hid_t t = H5Tenum_create(H5T_NATIVE_INT);
    for (int v : {0, 1, 2}) {
      const char* names[] = {"UNKNOWN", "T_Sx_Sy", "T_Lx_Ly_Sx_Sy"};
      H5Tenum_insert(t, names[v], &v);
    }
    const hsize_t one = 1;
    hid_t s = H5Screate_simple(1, &one, nullptr);
    hid_t d = H5Dcreate2(fe, "H_format", t, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const int two = 2;
    H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, &two);
    H5Dclose(d);
    H5Sclose(s);
    H5Tclose(t);
  }
  H5Fclose(fe);
  expect_input_error([&] { read_capture(exhaustive); }, exhaustive, "(T, Lx, Ly, Sx, Sy) array");

  const auto text = dir() / "notes.h5";
  test::write_text(text, "this is not HDF5\n");
  expect_input_error([&] { read_capture(text); }, text, "unrecognised");

  const auto truncated = dir() / "truncated.h5";
  const std::string bytes = test::read_text(ok);
  test::write_text(truncated, bytes.substr(0, bytes.size() / 3));
  expect_input_error([&] { read_capture(truncated); }, truncated, "");

  const auto missing = dir() / "missing.h5";
  expect_input_error([&] { read_capture(missing); }, missing, "no such file");

  const auto other = dir() / "other.h5";
  {
    test::RawH5 f = test::RawH5::create(other);
    f.floats("something", {2}, {1.0f, 2.0f});
  }
  expect_input_error([&] { read_capture(other); }, other, "something");
}

TEST_F(TalFileTest, FailedWritesLeaveNoFileAndDoNotClobber) {
  const Capture good = test::make_capture();
  // Parent is a regular file: nothing can be created.
  test::write_text(dir() / "blocker", "x");
  EXPECT_THROW(write_tal_capture(good, dir() / "blocker" / "cap.h5"), RuntimeError);
  EXPECT_EQ(entries(), 1u);

  // An existing target is not clobbered by a write that fails (non-finite H is refused).
  const auto target = dir() / "cap.h5";
  write_tal_capture(good, target);
  const std::string before = test::read_text(target);
  Capture bad = good;
  bad.H[3] = std::nanf("");
  EXPECT_THROW(write_tal_capture(bad, target), RuntimeError);
  EXPECT_EQ(test::read_text(target), before);
  Capture inconsistent = good;
  inconsistent.H.pop_back();
  EXPECT_THROW(write_tal_capture(inconsistent, target), RuntimeError);
  EXPECT_EQ(test::read_text(target), before);
  EXPECT_EQ(entries(), 2u);  // blocker + cap.h5: no temporary left

  // The whole file is written, then the final rename fails (target is a directory): the
  // temporary is removed and the directory survives.
  const auto dir_target = dir() / "taken";
  std::filesystem::create_directories(dir_target / "inside");
  EXPECT_THROW(write_tal_capture(good, dir_target), RuntimeError);
  EXPECT_TRUE(std::filesystem::is_directory(dir_target / "inside"));
  EXPECT_EQ(entries(), 3u);
}

}  // namespace
}  // namespace ellipsis

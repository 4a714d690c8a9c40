// Regressions found by fuzz/fuzz_capture (docs/reliability.md "Fuzzing"): a tal file whose
// H_format (or grid format) is a number outside int's range was cast to int, which is undefined
// behaviour (UBSan: "2.30584e+18 is outside the range of representable values of type 'int'");
// any code that is not a small integer is an InputError naming the file and the key. And a
// single value declared as a huge dataset is refused by its shape before it is read.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/resource.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "ellipsis/core/error.h"
#include "ellipsis/io/capture_file.h"
#include "io_test_util.h"

namespace ellipsis {
namespace {

using CaptureFuzzRegression = test::ScratchDir;

// Replaces `key` of the HDF5 file by a scalar double dataset holding `value`.
void set_double(const std::filesystem::path& p, const std::string& key, double value) {
  const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  H5Ldelete(f, key.c_str(), H5P_DEFAULT);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t d =
      H5Dcreate2(f, key.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &value);
  H5Dclose(d);
  H5Sclose(space);
  H5Fclose(f);
}

long peak_rss_kb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;  // kilobytes on Linux
}

void expect_refused(const std::filesystem::path& p, const std::string& key) {
  test::expect_input_error([&] { (void)read_capture(p); },
                           {p.string(), key, "not an integer format code"});
}

TEST_F(CaptureFuzzRegression, FormatCodesOutsideIntAreInputErrors) {
  const auto ok = dir() / "ok.h5";
  write_tal_capture(test::make_capture(3, 2, 4), ok);
  int n = 0;
  for (const std::string key : {"H_format", "sensor_grid_format"})
    for (double value : {2.30584e18, -1e300, std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::infinity(), 1.5}) {
      const auto p = dir() / ("bad" + std::to_string(n++) + ".h5");
      std::filesystem::copy_file(ok, p);
      set_double(p, key, value);
      expect_refused(p, key);
    }
  // A well-formed code stored as a double still reads (tal writes enums; others may not).
  const auto p = dir() / "double_code.h5";
  std::filesystem::copy_file(ok, p);
  set_double(p, "H_format", 1.0);
  EXPECT_EQ(read_capture(p).bins, 4);
}

// Found by fuzz/fuzz_capture: a format code declared as a 2^28-element dataset (chunked, never
// written: the file stays small) was read whole before its shape was checked, a 2 GB allocation.
// It is refused by its shape, naming the file and the key, without reading it.
TEST_F(CaptureFuzzRegression, AHugeDatasetWhereOneValueBelongsIsRefusedByItsShape) {
  const auto p = dir() / "huge_code.h5";
  write_tal_capture(test::make_capture(3, 2, 4), p);
  const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  H5Ldelete(f, "H_format", H5P_DEFAULT);
  const hsize_t dims[1] = {hsize_t(1) << 28}, chunk[1] = {1024};
  const hid_t space = H5Screate_simple(1, dims, nullptr);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, 1, chunk);
  const hid_t d = H5Dcreate2(f, "H_format", H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  H5Dclose(d);
  H5Pclose(dcpl);
  H5Sclose(space);
  H5Fclose(f);
  ASSERT_LT(std::filesystem::file_size(p), 1u << 20);
  const long before = peak_rss_kb();
  test::expect_input_error([&] { (void)read_capture(p); },
                           {p.string(), "H_format", "expected a single value", "268435456"});
  // Read whole, the 2 GB of fill values would have raised the peak by as much.
  EXPECT_LT(peak_rss_kb() - before, 256L * 1024);
}

}  // namespace
}  // namespace ellipsis

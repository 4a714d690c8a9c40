// Regressions found by fuzz/fuzz_capture (docs/reliability.md "Fuzzing"): a tal file whose
// H_format (or grid format) is a number outside int's range was cast to int, which is undefined
// behaviour (UBSan: "2.30584e+18 is outside the range of representable values of type 'int'");
// any code that is not a small integer is an InputError naming the file and the key.
#include <gtest/gtest.h>
#include <hdf5.h>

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

}  // namespace
}  // namespace ellipsis

// Resource limits as a user meets them: a command that would need more memory than the budget
// (core/memory_budget.h) refuses before allocating, exit status 2, naming the size and the key
// to change, instead of std::bad_alloc or the OOM killer.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "apps/cli_runner.h"
#include "ellipsis/io/capture_file.h"
#include "io/io_test_util.h"

namespace ellipsis {
namespace {

namespace fs = std::filesystem;
using test::run_ellipsis;

using CliLimits = test::ScratchDir;

// A tal-layout file whose H claims (4096, 4096, 4096) float32 = 256 GiB: chunked and never
// written, so the file itself is a few kilobytes.
void write_huge_header(const fs::path& path) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t dims[3] = {4096, 4096, 4096}, chunk[3] = {1, 64, 64};
  const hid_t space = H5Screate_simple(3, dims, nullptr);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, 3, chunk);
  H5Dclose(H5Dcreate2(file, "H", H5T_IEEE_F32LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT));
  H5Pclose(dcpl);
  H5Sclose(space);
  const hsize_t one = 1;
  const int t_sx_sy = 1;
  const hid_t s1 = H5Screate_simple(1, &one, nullptr);
  const hid_t d =
      H5Dcreate2(file, "H_format", H5T_STD_I32LE, s1, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(d, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, &t_sx_sy);
  H5Dclose(d);
  H5Sclose(s1);
  H5Fclose(file);
}

TEST_F(CliLimits, HeaderClaimingAHugeHIsRefusedBeforeReading) {
  const fs::path cap = dir() / "huge.h5";
  write_huge_header(cap);
  ASSERT_LT(fs::file_size(cap), 100000u);
  for (const std::string cmd : {"info", "reconstruct"}) {
    const auto r =
        run_ellipsis(cmd + " '" + cap.string() + "'" + (cmd == "reconstruct" ? " --quiet" : ""));
    EXPECT_EQ(r.status, 2) << cmd << ": " << r.err;
    EXPECT_NE(r.err.find(cap.string()), std::string::npos) << r.err;
    // H stored and in memory (2 x 256 GiB) and the sensor grid (768 MiB of positions, normals)
    EXPECT_NE(r.err.find("513 GiB"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("sensor grid 4096 x 4096"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("(4096, 4096, 4096)"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("memory budget"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("bad_alloc"), std::string::npos) << r.err;
  }
}

TEST_F(CliLimits, ReconstructRefusesAnImpossibleVoxelGrid) {
  const fs::path cap = dir() / "cap.h5";
  write_tal_capture(test::make_capture(8, 8, 32), cap);
  const auto r = run_ellipsis("reconstruct '" + cap.string() + "' -o '" + (dir() / "rec").string() +
                              "' --quiet --set volume.resolution=[4096,4096,4096]");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("volume 4096 x 4096 x 4096 float32 (256 GiB)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("volume.resolution"), std::string::npos) << r.err;
  EXPECT_EQ(entries(), 1u);  // nothing written
}

// The budget override: a small budget refuses the FFT methods' padded volumes with the keys
// that shrink them; a sufficient one lets the same run through.
TEST_F(CliLimits, FourierMethodsNameTheirPaddedVolumeAndKeys) {
  const fs::path cap = dir() / "cap.h5";
  write_tal_capture(test::make_capture(32, 32, 256), cap);
  setenv("ELLIPSIS_MEMORY_BUDGET", "4M", 1);
  const auto r = run_ellipsis("reconstruct '" + cap.string() + "' -o '" + (dir() / "rec").string() +
                              "' --quiet --method lct");
  unsetenv("ELLIPSIS_MEMORY_BUDGET");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("padded spectrum 64 x 64"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("preprocess.bin_sum"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("set by ELLIPSIS_MEMORY_BUDGET"), std::string::npos) << r.err;
  setenv("ELLIPSIS_MEMORY_BUDGET", "1G", 1);
  const auto ok = run_ellipsis("reconstruct '" + cap.string() + "' -o '" +
                               (dir() / "rec").string() + "' --quiet --method lct");
  unsetenv("ELLIPSIS_MEMORY_BUDGET");
  EXPECT_EQ(ok.status, 0) << ok.err;
}

TEST_F(CliLimits, BenchRefusesAnImpossibleCapture) {
  std::ofstream(dir() / "big.yaml") << "scene: {objects: [{shape: quad}]}\n"
                                       "capture: {grid: [4096, 4096]}\n"
                                       "time: {bins: 4096, bin_width: 0.01}\n"
                                       "bench:\n  ladder: {pathtrace: [4]}\n";
  const auto r = run_ellipsis("bench '" + (dir() / "big.yaml").string() + "' -o '" +
                              (dir() / "out").string() + "' --no-cache --quiet");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("256 GiB"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("capture.grid"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir() / "out" / "results.csv"));
}

}  // namespace
}  // namespace ellipsis

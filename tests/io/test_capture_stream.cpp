// CaptureStreamWriter: a capture streamed one laser spot at a time reads back equal to what was
// streamed, lands on disk in the tal layout (H chunked per laser spot), and is atomic (nothing
// appears without commit; a missing slab, a repeated slab or a non-finite value is refused).
#include "ellipsis/io/capture_stream.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <set>

#include "ellipsis/core/error.h"
#include "ellipsis/io/capture_file.h"
#include "io_test_util.h"
#include "raw_hdf5.h"

namespace ellipsis {
namespace {

using CaptureStreamTest = test::ScratchDir;

// The header of `c`: every field but H.
Capture header_of(const Capture& c) {
  Capture h = c;
  h.H.clear();
  return h;
}

const float* slab_of(const Capture& c, std::size_t laser) {
  return c.H.data() + laser * c.sensor_points() * std::size_t(c.bins);
}

std::set<std::string> root_keys(const std::filesystem::path& p) {
  const test::RawH5 f = test::RawH5::open(p);
  std::set<std::string> keys;
  H5G_info_t info;
  H5Gget_info(f.id(), &info);
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    char name[256] = {};
    H5Lget_name_by_idx(f.id(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof name, H5P_DEFAULT);
    keys.insert(name);
  }
  return keys;
}

TEST_F(CaptureStreamTest, ExhaustiveRoundTripEqualsWhatWasStreamed) {
  const Capture c = test::make_mode_capture(CaptureMode::Exhaustive, 3, 2, 4, 5, 6);
  const auto path = dir() / "stream.h5";
  {
    CaptureStreamWriter out(header_of(c), path);
    ASSERT_EQ(out.slabs(), 6u);
    // Any order: last laser spot first.
    for (std::size_t l = out.slabs(); l-- > 0;) out.write_laser_slab(l, slab_of(c, l));
    EXPECT_FALSE(std::filesystem::exists(path));  // not before commit
    out.commit();
  }
  EXPECT_EQ(entries(), 1u);  // the capture, no temporary left
  const Capture r = read_capture(path);
  EXPECT_EQ(r.mode, CaptureMode::Exhaustive);
  ASSERT_EQ(r.laser_nx, 3);
  ASSERT_EQ(r.laser_ny, 2);
  ASSERT_EQ(r.nx, 4);
  ASSERT_EQ(r.ny, 5);
  ASSERT_EQ(r.bins, 6);
  ASSERT_EQ(r.H.size(), c.H.size());
  EXPECT_EQ(std::memcmp(r.H.data(), c.H.data(), c.H.size() * sizeof(float)), 0);
  for (std::size_t l = 0; l < c.laser_points(); ++l)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(r.laser_grid_xyz[l][k], double(float(c.laser_grid_xyz[l][k])));

  // Disk: H (T, Lx, Ly, Sx, Sy), C order, H_format 2, chunks of whole laser spots.
  const test::RawH5 f = test::RawH5::open(path);
  EXPECT_EQ(f.dims("H"), (std::vector<hsize_t>{6, 3, 2, 4, 5}));
  EXPECT_EQ(f.dims("laser_grid_xyz"), (std::vector<hsize_t>{3, 2, 3}));
  const std::vector<float> h = f.read_floats("H");
  for (int t = 0; t < 6; ++t)
    for (int lx = 0; lx < 3; ++lx)
      for (int ly = 0; ly < 2; ++ly)
        for (int sx = 0; sx < 4; ++sx)
          for (int sy = 0; sy < 5; ++sy) {
            const std::size_t pair = std::size_t(lx * 2 + ly) * 20 + std::size_t(sx * 5 + sy);
            ASSERT_EQ(h[((((t * 3 + lx) * 2 + ly) * 4 + sx) * 5) + sy], c.H[pair * 6 + t]);
          }
  hid_t d = H5Dopen2(f.id(), "H", H5P_DEFAULT);
  hid_t plist = H5Dget_create_plist(d);
  ASSERT_EQ(H5Pget_layout(plist), H5D_CHUNKED);
  hsize_t chunk[5] = {};
  ASSERT_EQ(H5Pget_chunk(plist, 5, chunk), 5);
  EXPECT_EQ(chunk[1], 1u);
  EXPECT_EQ(chunk[2], 1u);
  EXPECT_EQ(chunk[3], 4u);
  EXPECT_EQ(chunk[4], 5u);
  H5Pclose(plist);
  H5Dclose(d);
  int h_format = 0;
  hid_t hf = H5Dopen2(f.id(), "H_format", H5P_DEFAULT);
  H5Dread(hf, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, &h_format);
  H5Dclose(hf);
  EXPECT_EQ(h_format, 2);
}

TEST_F(CaptureStreamTest, SameKeySetAsTheInMemoryWriterInEveryMode) {
  const std::set<std::string>& tal_keys = test::kTalKeys;
  for (CaptureMode mode : {CaptureMode::Confocal, CaptureMode::Single, CaptureMode::Exhaustive}) {
    const int l = mode == CaptureMode::Exhaustive ? 2 : (mode == CaptureMode::Single ? 1 : 4);
    const Capture c =
        test::make_mode_capture(mode, l, mode == CaptureMode::Confocal ? 3 : l, 4, 3, 5);
    const auto streamed = dir() / (std::string("s_") + to_string(mode) + ".h5");
    const auto whole = dir() / (std::string("w_") + to_string(mode) + ".h5");
    CaptureStreamWriter out(header_of(c), streamed);
    for (std::size_t i = 0; i < out.slabs(); ++i) out.write_laser_slab(i, slab_of(c, i));
    out.commit();
    write_tal_capture(c, whole);
    EXPECT_EQ(root_keys(streamed), tal_keys) << to_string(mode);
    EXPECT_EQ(root_keys(whole), tal_keys) << to_string(mode);
    const Capture a = read_capture(streamed), b = read_capture(whole);
    EXPECT_EQ(a.mode, mode);
    EXPECT_EQ(a.H, c.H) << to_string(mode);
    EXPECT_EQ(b.H, c.H) << to_string(mode);
  }
}

TEST_F(CaptureStreamTest, DestroyedWithoutCommitLeavesNothing) {
  const Capture c = test::make_mode_capture(CaptureMode::Exhaustive, 2, 2, 3, 3, 4);
  const auto path = dir() / "sub" / "never.h5";
  {
    CaptureStreamWriter out(header_of(c), path);
    out.write_laser_slab(0, slab_of(c, 0));
    out.write_laser_slab(1, slab_of(c, 1));
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_EQ(entries(dir() / "sub"), 0u);
  {
    CaptureStreamWriter out(header_of(c), path);  // nothing written at all
  }
  EXPECT_EQ(entries(dir() / "sub"), 0u);
}

TEST_F(CaptureStreamTest, CommitRefusesAMissingSlab) {
  const Capture c = test::make_mode_capture(CaptureMode::Exhaustive, 2, 2, 3, 3, 4);
  const auto path = dir() / "partial.h5";
  {
    CaptureStreamWriter out(header_of(c), path);
    for (std::size_t l = 0; l + 1 < out.slabs(); ++l) out.write_laser_slab(l, slab_of(c, l));
    try {
      out.commit();
      ADD_FAILURE() << "commit with a missing slab succeeded";
    } catch (const RuntimeError& e) {
      EXPECT_NE(std::string(e.what()).find("1 of 4 laser spot slabs"), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos);
    }
  }
  EXPECT_EQ(entries(), 0u);
}

TEST_F(CaptureStreamTest, RefusesBadSlabs) {
  Capture c = test::make_mode_capture(CaptureMode::Exhaustive, 2, 1, 3, 2, 4);
  const auto path = dir() / "bad.h5";
  {
    CaptureStreamWriter out(header_of(c), path);
    EXPECT_THROW(out.write_laser_slab(2, slab_of(c, 0)), RuntimeError);  // outside the grid
    out.write_laser_slab(0, slab_of(c, 0));
    EXPECT_THROW(out.write_laser_slab(0, slab_of(c, 0)), RuntimeError);  // twice
    c.H[c.sensor_points() * 4 + 3] = std::numeric_limits<float>::quiet_NaN();
    EXPECT_THROW(out.write_laser_slab(1, slab_of(c, 1)), RuntimeError);  // NaN
  }
  EXPECT_EQ(entries(), 0u);
  // A single-laser capture has exactly one slab.
  const Capture s = test::make_mode_capture(CaptureMode::Single, 1, 1, 3, 2, 4);
  CaptureStreamWriter out(header_of(s), path);
  EXPECT_EQ(out.slabs(), 1u);
  EXPECT_THROW(out.write_laser_slab(1, slab_of(s, 0)), RuntimeError);
}

TEST_F(CaptureStreamTest, RefusesAnInconsistentHeaderBeforeCreatingAnything) {
  Capture c = test::make_mode_capture(CaptureMode::Exhaustive, 2, 2, 3, 3, 4);
  c.laser_grid_xyz.pop_back();
  EXPECT_THROW(CaptureStreamWriter(header_of(c), dir() / "new" / "x.h5"), RuntimeError);
  EXPECT_FALSE(std::filesystem::exists(dir() / "new"));
}

// A capture and its per-order siblings commit together: all appear, or (a missing slab in one,
// a rename that fails after another was renamed) none does and no temporary is left.
TEST_F(CaptureStreamTest, CommitTogetherIsAllOrNone) {
  const Capture c = test::make_mode_capture(CaptureMode::Exhaustive, 2, 1, 3, 2, 4);
  const auto a = dir() / "a.h5", b = dir() / "a.order3.h5";
  {
    CaptureStreamWriter wa(header_of(c), a), wb(header_of(c), b);
    for (std::size_t l = 0; l < 2; ++l) wa.write_laser_slab(l, slab_of(c, l));
    wb.write_laser_slab(0, slab_of(c, 0));  // laser 1 missing
    EXPECT_THROW(commit_together({&wa, &wb}), RuntimeError);
    EXPECT_FALSE(std::filesystem::exists(a));
    EXPECT_FALSE(std::filesystem::exists(b));
  }
  EXPECT_EQ(entries(), 0u);

  // b's target is a non-empty directory: its rename fails after a's succeeded, and a goes again.
  std::filesystem::create_directories(b / "keep");
  {
    CaptureStreamWriter wa(header_of(c), a), wb(header_of(c), b);
    for (std::size_t l = 0; l < 2; ++l) {
      wa.write_laser_slab(l, slab_of(c, l));
      wb.write_laser_slab(l, slab_of(c, l));
    }
    EXPECT_THROW(commit_together({&wa, &wb}), RuntimeError);
    EXPECT_FALSE(std::filesystem::exists(a));
    EXPECT_TRUE(std::filesystem::is_directory(b / "keep"));
  }
  EXPECT_EQ(entries(), 1u);  // the directory only
  std::filesystem::remove_all(b);

  {
    CaptureStreamWriter wa(header_of(c), a), wb(header_of(c), b);
    for (std::size_t l = 0; l < 2; ++l) {
      wa.write_laser_slab(l, slab_of(c, l));
      wb.write_laser_slab(l, slab_of(c, l));
    }
    commit_together({&wa, &wb});
    EXPECT_EQ(wb.path(), b);
  }
  EXPECT_EQ(entries(), 2u);
  EXPECT_EQ(read_capture(a).H, c.H);
  EXPECT_EQ(read_capture(b).H, c.H);
}

}  // namespace
}  // namespace ellipsis

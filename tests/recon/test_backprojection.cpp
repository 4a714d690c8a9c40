// Backprojection and filtered backprojection: brute-force twin, point-scatterer localisation,
// default voxel grid, falloff weights.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "../../reconstruction/src/backprojection_kernel.h"
#include "ellipsis/recon/backprojection.h"
#include "ellipsis/recon/laplacian_filter.h"
#include "ellipsis/recon/preprocess.h"
#include "ellipsis/recon/reconstruct.h"
#include "synthetic_capture.h"

namespace ellipsis {
namespace {

struct Peak {
  int ix, iy, iz;
};

Peak argmax(const Volume& v) {
  const auto it = std::max_element(v.data.begin(), v.data.end());
  const std::size_t i = std::size_t(it - v.data.begin());
  return {int(i / (std::size_t(v.ny()) * v.nz())), int(i / v.nz() % v.ny()), int(i % v.nz())};
}

double step(const std::vector<double>& a) {
  return (a.back() - a.front()) / double(a.size() - 1);
}

// The definition, in double precision: v = sum_s w(r) h_s(2r + legs), h = H / dt linearly
// interpolated between bin centres t_start + (k + 0.5) dt and 0 beyond the first/last centre;
// with window > 1, H is first averaged over `window` bins centred on each bin (zeros outside).
double brute_force_voxel(const Capture& c, const Vec3& v, int falloff, int window = 1) {
  double sum = 0.0;
  for (int p = 0; p < c.nx * c.ny; ++p) {
    const Vec3& s = c.grid_xyz[p];
    const double r = (v - s).norm();
    double path = 2.0 * r;
    if (c.t_accounts_first_and_last_bounces)
      path += (c.laser_xyz - s).norm() + (s - c.sensor_xyz).norm();
    const double u = (path - c.t_start) / c.delta_t - 0.5;
    const int k = int(std::floor(u));
    const double f = u - k;
    auto raw = [&](int b) { return b >= 0 && b < c.bins ? c.H[std::size_t(p) * c.bins + b] : 0.0; };
    auto h = [&](int b) {
      if (b < 0 || b >= c.bins) return 0.0;
      double acc = 0.0;
      for (int d = -window / 2; d <= window / 2; ++d) acc += raw(b + d);
      return acc / window;
    };
    const double w = falloff == 4 ? std::pow(r, 4) : falloff == 2 ? r * r : 1.0;
    sum += w * ((1.0 - f) * h(k) + f * h(k + 1)) / c.delta_t;
  }
  return sum;
}

// Every instruction-set path of the kernel (scalar, AVX2, AVX-512 where the CPU has them).
class BackprojectionIsa : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    m_before = detail::backprojection_isa();
    if (!detail::set_backprojection_isa(GetParam())) GTEST_SKIP() << GetParam() << " unsupported";
  }
  void TearDown() override { detail::set_backprojection_isa(m_before); }
  std::string m_before;
};

INSTANTIATE_TEST_SUITE_P(Kernels, BackprojectionIsa, ::testing::Values("scalar", "avx2", "avx512"));

TEST_P(BackprojectionIsa, MatchesBruteForceOnRandomCapture) {
  Capture c = test::empty_capture(6, 0.8, 96, 0.013, 0.05);
  c.t_accounts_first_and_last_bounces = true;  // per-point time offsets exercised too
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> uni(0.0f, 1.0f);
  for (float& h : c.H) h = uni(rng);
  VolumeGridOptions grid;
  grid.resolution = {5, 7, 19};
  grid.x = {-0.6, 0.5};
  grid.y = {-0.4, 0.45};
  grid.z = {0.0, 1.2};  // also voxels whose paths fall before/after the bins
  for (int variant = 0; variant < 4; ++variant) {
    // falloff none, r2, r4 without anti-aliasing, then r4 with it (2 dz / dt = 9.7: 9 bins).
    const Falloff falloff = variant == 0 ? Falloff::None : variant == 1 ? Falloff::R2 : Falloff::R4;
    const bool antialias = variant == 3;
    Volume v = make_volume_grid(c, grid);
    const BackprojectionOptions bp{falloff, antialias};
    const int window = antialias_window(c, bp, v);
    ASSERT_EQ(window, antialias ? 9 : 1);
    backproject(c, bp, v);
    const int fo = falloff == Falloff::R4 ? 4 : falloff == Falloff::R2 ? 2 : 0;
    double max_ref = 0.0;
    for (int ix = 0; ix < v.nx(); ++ix)
      for (int iy = 0; iy < v.ny(); ++iy)
        for (int iz = 0; iz < v.nz(); ++iz)
          max_ref =
              std::max(max_ref, brute_force_voxel(c, Vec3(v.x[ix], v.y[iy], v.z[iz]), fo, window));
    ASSERT_GT(max_ref, 0.0);
    for (int ix = 0; ix < v.nx(); ++ix)
      for (int iy = 0; iy < v.ny(); ++iy)
        for (int iz = 0; iz < v.nz(); ++iz) {
          const double ref = brute_force_voxel(c, Vec3(v.x[ix], v.y[iy], v.z[iz]), fo, window);
          // float arithmetic in the kernel: path coordinates to ~1e-6 relative.
          EXPECT_NEAR(v.at(ix, iy, iz), ref, 2e-4 * max_ref) << ix << " " << iy << " " << iz;
        }
  }
}

TEST(Backprojection, DefaultGridIsScanExtentAndBinDepths) {
  const Capture c = test::empty_capture(32, 1.0, 200, 0.01, 0.2);
  const Volume v = make_volume_grid(c, VolumeGridOptions{});
  ASSERT_EQ(v.nx(), 64);
  ASSERT_EQ(v.nz(), 64);
  EXPECT_NEAR(v.x.front(), -0.5 + 0.5 / 64, 1e-12);
  EXPECT_NEAR(v.y.back(), 0.5 - 0.5 / 64, 1e-12);
  // Depths covered by paths [0.2, 2.2] m: z in [0.1, 1.1].
  EXPECT_NEAR(v.z.front(), 0.1 + 0.5 / 64, 1e-12);
  EXPECT_NEAR(v.z.back(), 1.1 - 0.5 / 64, 1e-12);
}

class PointScatterer : public ::testing::TestWithParam<Method> {};

TEST_P(PointScatterer, ReconstructsWithinOneVoxel) {
  Capture c = test::empty_capture(32, 1.0, 256, 0.01);
  const Vec3 p(0.13, -0.21, 0.57);
  test::add_point(c, p);
  ReconstructionOptions opts = default_reconstruction_options(GetParam(), c.source_format);
  const Volume v = reconstruct(c, opts);
  const Peak k = argmax(v);
  EXPECT_LE(std::abs(v.x[k.ix] - p.x()), step(v.x)) << v.x[k.ix];
  EXPECT_LE(std::abs(v.y[k.iy] - p.y()), step(v.y)) << v.y[k.iy];
  EXPECT_LE(std::abs(v.z[k.iz] - p.z()), step(v.z)) << v.z[k.iz];
  for (float x : v.data) ASSERT_TRUE(std::isfinite(x));
}

INSTANTIATE_TEST_SUITE_P(BpAndFbp, PointScatterer,
                         ::testing::Values(Method::Backprojection, Method::FilteredBackprojection),
                         [](const auto& param_info) { return method_name(param_info.param); });

TEST(Backprojection, DeviceLegsInTimesGiveTheSameVolume) {
  // Times including the device legs, handled by BP's per-point offsets or removed first by
  // preprocessing, reconstruct what the wall-to-wall capture does. A Gaussian pulse (sigma 2
  // bins) keeps the signal smooth in time, so that re-binning by fractional shifts and linear
  // interpolation cost well under a percent; a delta pulse would make each scan point's
  // contribution depend on its sub-bin phase.
  Capture plain = test::empty_capture(16, 1.0, 400, 0.01);  // legs + paths < 4 m
  Capture legs = plain;
  legs.t_accounts_first_and_last_bounces = true;
  const Vec3 p(-0.1, 0.05, 0.4);
  test::add_point(plain, p, 1.0, 0.02);
  test::add_point(legs, p, 1.0, 0.02);
  VolumeGridOptions grid;
  grid.resolution = {16, 16, 32};
  grid.z = {0.2, 0.6};
  Volume a = make_volume_grid(plain, grid), b = make_volume_grid(legs, grid);
  Volume c = make_volume_grid(plain, grid);
  backproject(plain, {}, a);
  backproject(legs, {}, b);
  backproject(preprocess(legs, PreprocessOptions{}), {}, c);
  auto rel_l2 = [&](const Volume& u) {
    double d = 0, n = 0;
    for (std::size_t i = 0; i < a.data.size(); ++i) {
      d += std::pow(double(u.data[i]) - a.data[i], 2);
      n += std::pow(double(a.data[i]), 2);
    }
    return std::sqrt(d / n);
  };
  EXPECT_LT(rel_l2(b), 0.01);
  EXPECT_LT(rel_l2(c), 0.01);
  const Peak pa = argmax(a), pb = argmax(b), pc = argmax(c);
  EXPECT_EQ(pa.ix * 10000 + pa.iy * 100 + pa.iz, pb.ix * 10000 + pb.iy * 100 + pb.iz);
  EXPECT_EQ(pa.ix * 10000 + pa.iy * 100 + pa.iz, pc.ix * 10000 + pc.iy * 100 + pc.iz);
}

Volume cube(int n, float value) {
  Volume v;
  v.x = Volume::cell_centres(0, 1, n);
  v.y = Volume::cell_centres(0, 1, n);
  v.z = Volume::cell_centres(0, 1, n);
  v.data.assign(std::size_t(n) * n * n, value);
  return v;
}

TEST(LaplacianFilter, ImpulseStaysTheNormalisedPeak) {
  for (FilterKind kind : {FilterKind::Laplacian, FilterKind::LaplacianOfGaussian}) {
    Volume v = cube(12, 0.0f);
    v.at(6, 5, 4) = 10.0f;
    LaplacianFilterOptions opts;
    opts.kind = kind;
    laplacian_filter(v, opts);
    EXPECT_FLOAT_EQ(v.at(6, 5, 4), 1.0f);
    for (float x : v.data) ASSERT_GE(x, 0.0f);
    // The negated Laplacian of a peak is negative around it (beyond the LoG's main lobe,
    // radius sqrt(3) sigma): clamped to 0 there.
    EXPECT_EQ(v.at(kind == FilterKind::Laplacian ? 7 : 8, 5, 4), 0.0f);
  }
}

TEST(LaplacianFilter, ZeroSumKernelRemovesConstantsAndLinearRamps) {
  for (FilterKind kind : {FilterKind::Laplacian, FilterKind::LaplacianOfGaussian}) {
    Volume v = cube(12, 0.0f);
    for (int ix = 0; ix < 12; ++ix)
      for (int iy = 0; iy < 12; ++iy)
        for (int iz = 0; iz < 12; ++iz) v.at(ix, iy, iz) = 3.0f + 0.5f * ix - 0.25f * iz;
    v.at(6, 6, 6) += 1.0f;  // something positive inside, so the normalisation is well defined
    Volume ramp_only = v;
    LaplacianFilterOptions opts;
    opts.kind = kind;
    laplacian_filter(v, opts);
    // Away from the impulse and the (edge-replicated) borders the ramp filters to exactly 0 (a
    // symmetric zero-sum kernel annihilates affine functions).
    EXPECT_NEAR(v.at(3, 3, 9), 0.0f, 1e-5f);
    EXPECT_NEAR(v.at(9, 2, 3), 0.0f, 1e-5f);
  }
}

}  // namespace
}  // namespace ellipsis

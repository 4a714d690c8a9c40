#include "ellipsis/recon/evaluate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "ellipsis/core/error.h"

namespace ellipsis {

namespace {

// Index of the axis value nearest to `v`, or -1 when v lies outside the axis' cells (half a
// spacing beyond the first and last centres). The axis is increasing and uniform.
int nearest(const std::vector<double>& axis, double v) {
  if (axis.empty()) return -1;
  const double step =
      axis.size() > 1 ? (axis.back() - axis.front()) / double(axis.size() - 1) : 1.0;
  const double u = (v - axis.front()) / step;
  const long long i = std::llround(u);
  if (u < -0.5 - 1e-9 || u > double(axis.size()) - 0.5 + 1e-9) return -1;
  return int(std::clamp<long long>(i, 0, (long long)axis.size() - 1));
}

}  // namespace

EvaluationResult evaluate(const ReconstructionFile& recon, const GroundTruth& gt,
                          const EvaluationOptions& opts) {
  const Volume& vol = recon.volume;
  const DepthMaps& maps = recon.maps;
  if (gt.nx <= 0 || gt.ny <= 0 || gt.depth.size() != std::size_t(gt.nx) * gt.ny)
    throw InputError("ground truth has no pixels");
  const float peak = maps.mip.empty() ? 0.0f : *std::max_element(maps.mip.begin(), maps.mip.end());
  const float threshold = float(opts.mip_threshold) * peak;

  EvaluationResult r;
  r.mip_threshold = opts.mip_threshold;
  r.voxel_z = vol.nz() > 1 ? (vol.z.back() - vol.z.front()) / (vol.nz() - 1) : 0.0;
  std::vector<double> errors;
  int intersection = 0, uni = 0;
  double sum = 0.0, sum_sq = 0.0, sum_signed = 0.0;
  for (int gx = 0; gx < gt.nx; ++gx) {
    const int ix = nearest(vol.x, gt.x(gx));
    if (ix < 0) continue;
    for (int gy = 0; gy < gt.ny; ++gy) {
      const int iy = nearest(vol.y, gt.y(gy));
      if (iy < 0) continue;
      const float d_gt = gt.depth[std::size_t(gx) * gt.ny + gy];
      const std::size_t m = std::size_t(ix) * maps.ny + iy;
      const bool in_gt = d_gt >= 0.0f;
      const bool in_recon = peak > 0.0f && maps.mip[m] >= threshold;
      intersection += in_gt && in_recon;
      uni += in_gt || in_recon;
      r.recon_pixels += in_recon;
      if (!in_gt) continue;
      const double e = double(maps.depth[m]) - double(d_gt);
      errors.push_back(std::abs(e));
      sum += std::abs(e);
      sum_sq += e * e;
      sum_signed += e;
    }
  }
  r.object_pixels = int(errors.size());
  r.iou = uni > 0 ? double(intersection) / double(uni) : 1.0;
  if (!errors.empty()) {
    const std::size_t n = errors.size();
    std::sort(errors.begin(), errors.end());
    r.depth_median = n % 2 ? errors[n / 2] : 0.5 * (errors[n / 2 - 1] + errors[n / 2]);
    r.depth_mean = sum / double(n);
    r.depth_rmse = std::sqrt(sum_sq / double(n));
    r.depth_bias = sum_signed / double(n);
  }
  return r;
}

std::string evaluation_json(const EvaluationResult& r) {
  return fmt::format(
      "{{\n  \"object_pixels\": {},\n  \"recon_pixels\": {},\n  \"depth_median_m\": {:.9g},\n"
      "  \"depth_mean_m\": {:.9g},\n  \"depth_rmse_m\": {:.9g},\n  \"depth_bias_m\": {:.9g},\n"
      "  \"iou\": {:.9g},\n  \"mip_threshold\": {:.9g},\n  \"voxel_z_m\": {:.9g}\n}}\n",
      r.object_pixels, r.recon_pixels, r.depth_median, r.depth_mean, r.depth_rmse, r.depth_bias,
      r.iou, r.mip_threshold, r.voxel_z);
}

std::string evaluation_text(const EvaluationResult& r) {
  return fmt::format(
      "object pixels (ground truth): {}\nreconstructed pixels (MIP >= {:.2f} max): {}\n"
      "depth error |recon - gt| over the object: median {:.4f} m, mean {:.4f} m, RMSE {:.4f} m "
      "(bias {:+.4f} m; voxel depth {:.4f} m)\nIoU of MIP mask with ground-truth mask: {:.3f}\n",
      r.object_pixels, r.mip_threshold, r.recon_pixels, r.depth_median, r.depth_mean, r.depth_rmse,
      r.depth_bias, r.voxel_z, r.iou);
}

}  // namespace ellipsis

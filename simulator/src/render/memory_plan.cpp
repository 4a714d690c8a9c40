#include "ellipsis/render/memory_plan.h"

#include <fmt/format.h>

#include <system_error>

#include "ellipsis/core/memory_budget.h"

namespace ellipsis {

namespace {

// Bytes per (pair, bin): the double film, and the float slab handed to the writer.
constexpr std::uint64_t kFilmBytes = sizeof(double);
constexpr std::uint64_t kFloatBytes = sizeof(float);
// Upper bound of the visibility guides' bits (visibility_guide.h caps its rays at 5e7, one
// byte each, per spot grid; two grids for non-confocal captures, and on meshes above
// render.cluster_above the clusters' own guides beside the triangles').
constexpr std::uint64_t kGuideBytes = 4 * 50'000'000ull;

// Sizes are multiplied in double (grids up to 4096^2 x 4096^2 x 2^20 bins overflow 64 bits)
// and saturated when converted back.
std::uint64_t saturate(double bytes) {
  return bytes >= 1.8e19 ? ~0ull : std::uint64_t(bytes);
}

std::string keys_hint(const RenderConfig& c) {
  std::string keys = "capture.grid, time.bins";
  if (c.capture.mode == CapturePairing::Exhaustive)
    keys = "capture.grid, capture.laser_grid, time.bins";
  if (c.render.orders() > 1) keys += ", render.bounces";
  return keys;
}

}  // namespace

MemoryPlan plan_render_memory(const RenderConfig& c, bool streamed) {
  MemoryPlan plan;
  const double sensors = double(c.capture.grid[0]) * double(c.capture.grid[1]);
  const double lasers = c.capture.mode == CapturePairing::Exhaustive
                            ? double(c.capture.laser_grid[0]) * double(c.capture.laser_grid[1])
                            : 1.0;
  const double bins = double(c.time.bins);
  const double output = sensors * lasers * bins * kFloatBytes;
  const double slab_pairs = streamed ? sensors : sensors * lasers;
  // Film of the slab in flight and its float copy; without streaming also the capture's H
  // (the slabs gathered) and the tal writer's (T, ...) transposition of it.
  // More than one path order: the film holds each order, and (without streaming) so do the
  // per-order captures beside H.
  const double orders = double(c.render.orders());
  double working =
      slab_pairs * bins * double(kFilmBytes * orders + kFloatBytes) + double(kGuideBytes);
  if (!streamed) working += 2 * output;
  if (!streamed && orders > 1) working += orders * output;
  // Streamed per-order files: each order's float slab and its writer's transposition buffer.
  if (streamed && c.output.per_order) working += 2 * orders * slab_pairs * bins * kFloatBytes;
  plan.streamed = streamed;
  plan.output_bytes = saturate(output);
  plan.working_bytes = saturate(working);
  plan.limit_bytes = memory_budget_bytes();
  return plan;
}

void check_render_fits(const RenderConfig& c, bool streamed, const std::filesystem::path& output) {
  const MemoryPlan plan = plan_render_memory(c, streamed);
  if (plan.working_bytes > plan.limit_bytes)
    throw InputError(fmt::format(
        "{}: the render needs about {} of memory ({} of output, {}), more than the memory budget "
        "of {} ({:.0f} % of usable memory, or ELLIPSIS_MEMORY_BUDGET); reduce {}",
        c.source, format_bytes(plan.working_bytes), format_bytes(plan.output_bytes),
        streamed ? "one laser spot's slab in memory at a time" : "held in memory",
        format_bytes(plan.limit_bytes), kMemoryBudgetFraction * 100, keys_hint(c)));
  if (!output.empty()) {
    std::error_code ec;
    auto dir = std::filesystem::absolute(output, ec).parent_path();
    while (!dir.empty() && !std::filesystem::exists(dir, ec) && dir != dir.parent_path())
      dir = dir.parent_path();
    const auto space = std::filesystem::space(dir, ec);
    // per_order: every order's file beside the sum.
    const std::uint64_t files = c.output.per_order ? 1 + std::uint64_t(c.render.orders()) : 1;
    const std::uint64_t disk = saturate(double(plan.output_bytes) * double(files));
    if (!ec && disk > space.available)
      throw InputError(fmt::format("{}: the capture would take {}{}, but {} has {} free; reduce {}",
                                   output.string(), format_bytes(disk),
                                   files > 1 ? " with its per-order files" : "", dir.string(),
                                   format_bytes(space.available), keys_hint(c)));
  }
}

}  // namespace ellipsis

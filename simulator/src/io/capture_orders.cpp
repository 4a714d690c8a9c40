// Per-order siblings of a capture: found by name, read, and checked to be the parts of the
// capture they claim to be before a writer puts them on the Zaragoza bounce axis.
#include "ellipsis/io/capture_orders.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <system_error>

#include "ellipsis/core/error.h"
#include "ellipsis/io/scene_info.h"

namespace ellipsis {

namespace {

namespace fs = std::filesystem;

// The order n of a file named <stem>.order<n><ext> beside a capture <stem><ext>; nullopt for
// any other name.
std::optional<int> sibling_order(const fs::path& capture, const fs::path& candidate) {
  const std::string prefix = capture.stem().string() + ".order";
  const std::string ext = capture.extension().string();
  const std::string name = candidate.filename().string();
  if (name.size() <= prefix.size() + ext.size() || name.compare(0, prefix.size(), prefix) != 0 ||
      name.compare(name.size() - ext.size(), ext.size(), ext) != 0)
    return std::nullopt;
  const char* first = name.data() + prefix.size();
  const char* last = name.data() + name.size() - ext.size();
  int n = 0;
  const auto [end, ec] = std::from_chars(first, last, n);
  if (ec != std::errc() || end != last || *first == '0') return std::nullopt;
  return n;
}

// What differs between the capture's header and a sibling's (mode, grids, devices, time axis),
// or "" when nothing does. Both come from float32 files through one reader, so equal means equal.
std::string header_difference(const Capture& c, const Capture& s) {
  if (s.mode != c.mode)
    return fmt::format("a {} capture beside a {} one", to_string(s.mode), to_string(c.mode));
  if (s.nx != c.nx || s.ny != c.ny || s.laser_nx != c.laser_nx || s.laser_ny != c.laser_ny)
    return fmt::format("grids {}x{} (laser {}x{}), the capture's {}x{} (laser {}x{})", s.nx, s.ny,
                       s.laser_nx, s.laser_ny, c.nx, c.ny, c.laser_nx, c.laser_ny);
  if (s.bins != c.bins || s.delta_t != c.delta_t || s.t_start != c.t_start ||
      s.t_accounts_first_and_last_bounces != c.t_accounts_first_and_last_bounces)
    return fmt::format(
        "time axis {} bins of {} m from {} m, the capture's {} bins of {} m from {} m", s.bins,
        s.delta_t, s.t_start, c.bins, c.delta_t, c.t_start);
  if (s.grid_xyz != c.grid_xyz || s.grid_normals != c.grid_normals ||
      s.laser_grid_xyz != c.laser_grid_xyz || s.laser_grid_normals != c.laser_grid_normals)
    return "other grid positions or normals than the capture's";
  if (s.laser_xyz != c.laser_xyz || s.sensor_xyz != c.sensor_xyz)
    return "other device positions than the capture's";
  return {};
}

// Each file rounds its own value to float32 (the capture rounds the double sum, each sibling its
// order), so |sum of siblings - capture| <= 2^-24 (|capture| + sum |order|) plus a subnormal's
// step per file; the bound used is twice that.
void check_sum(const Capture& c, const fs::path& path, const SiblingOrders& s) {
  const double eps = std::numeric_limits<float>::epsilon();
  const double floor = std::numeric_limits<float>::denorm_min() * double(s.files.size() + 1);
  for (std::size_t j = 0; j < c.H.size(); ++j) {
    double sum = 0.0, magnitude = std::fabs(double(c.H[j]));
    for (const std::vector<float>& h : s.orders.H) {
      sum += h[j];
      magnitude += std::fabs(double(h[j]));
    }
    if (std::fabs(sum - double(c.H[j])) > eps * magnitude + 2 * floor)
      throw InputError(
          SourceLocation{path.string()},
          fmt::format("its per-order files (orders {}-{}, {} ...) do not sum to it: pair {} bin {} "
                      "holds {:.9g}, the orders {:.9g} (a sibling from another render, or an "
                      "order missing)",
                      s.orders.first, s.orders.first + int(s.files.size()) - 1,
                      s.files.front().filename().string(), j / std::size_t(c.bins),
                      j % std::size_t(c.bins), c.H[j], sum));
  }
}

}  // namespace

fs::path order_capture_path(const fs::path& capture, int order) {
  fs::path p = capture;
  p.replace_filename(
      fmt::format("{}.order{}{}", capture.stem().string(), order, capture.extension().string()));
  return p;
}

SiblingOrders read_sibling_orders(const Capture& capture, const fs::path& path) {
  std::map<int, fs::path> found;
  std::error_code ec;
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec))
    if (const auto n = sibling_order(path, e.path()); n && e.is_regular_file(ec))
      found[*n] = e.path();
  SiblingOrders s;
  if (found.empty()) return s;

  s.orders.first = found.begin()->first;
  if (s.orders.first < 3)
    throw InputError(SourceLocation{found.begin()->second.string()},
                     fmt::format("path orders start at 3 (l -> x -> s), not {}", s.orders.first));
  for (const auto& [n, file] : found) {
    const int expected = s.orders.first + int(s.files.size());
    if (n != expected)
      throw InputError(
          SourceLocation{order_capture_path(path, expected).string()},
          fmt::format("missing: the per-order files of {} run from order {} to {} "
                      "with order {} absent",
                      path.filename().string(), s.orders.first, found.rbegin()->first, expected));
    Capture o = read_capture(file);
    const SourceLocation where{file.string()};
    if (const std::string d = header_difference(capture, o); !d.empty())
      throw InputError(where, fmt::format("not a per-order part of {}: {}", path.string(), d));
    if (const auto stored = stored_order(o.scene_info); stored && *stored != n)
      throw InputError(where,
                       fmt::format("its scene_info says order {}, its name order {}", *stored, n));
    s.orders.H.push_back(std::move(o.H));
    s.files.push_back(file);
  }
  check_sum(capture, path, s);
  return s;
}

}  // namespace ellipsis

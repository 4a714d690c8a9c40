// The dataset config (every key's default is written where it is read, below) and the scene
// sampler. Scene i uses its own generator Pcg32(seed, i), so scenes can be drawn in any order,
// on any machine, and scene i never changes when N grows.
#include "ellipsis/datasets/dataset_sampler.h"

#include "ellipsis/scene/glyph_font.h"
#include "ellipsis/scene/shape_table.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "ellipsis/core/rng.h"

namespace ellipsis {
namespace {

constexpr double kDepthMargin = 1e-3;  // metres between the wall and the closest bounding sphere

Range get_range(const ConfigNode& n, std::string_view key, Range fallback, double lo, double hi) {
  const Range r = n.get_doubles<2>(key, fallback);
  if (!(r[0] <= r[1])) n.child(key).fail("a range [lo, hi] needs lo <= hi");
  if (r[0] < lo || r[1] > hi) n.child(key).fail(fmt::format("range must lie in [{}, {}]", lo, hi));
  return r;
}

LibraryEntry parse_entry(const ConfigNode& n) {
  LibraryEntry e;
  ObjectConfig& o = e.shape;
  o.where = n.location();
  // shape: defaults to mesh when a `mesh` file is given, else required.
  if (!n.has("shape") && !n.has("mesh")) n.fail("a library entry needs 'shape' or 'mesh'");
  o.shape = shape_kind(n.get_choice("shape", "mesh", shape_names()));
  // size: the shape's proportions (the library defaults of scene/shape_table.cpp); the sampled
  // `size` range then sets the scale.
  parse_shape_size(n, SizeDefaults::Library,
                   "a mesh has no 'size'; the dataset's size range scales it", o);
  require_shape_keys(n, o);
  // Absolute, so the sampled configs work wherever they are written.
  if (o.shape == ShapeKind::Mesh)
    o.mesh = std::filesystem::absolute(n.get_path("mesh", {})).lexically_normal();
  if (o.shape == ShapeKind::Mesh) {
    ObjectConfig asked = o;  // a broken mesh file is reported at the entry's `mesh` key
    asked.where = n.child("mesh").location();
    e.box = shape_type(o.shape).box(asked);
    if (!(std::max({e.box[0], e.box[1], e.box[2]}) > 0))
      n.child("mesh").fail("the mesh has an empty bounding box");
  } else {
    e.box = shape_type(o.shape).box(o);
  }
  // text (glyph only): the characters to draw from, uniformly (default: every digit and letter).
  if (o.shape == ShapeKind::Glyph) {
    o.text = n.get_string("text", std::string(glyph_characters()));
    if (o.text.empty()) n.child("text").fail("'text' needs at least one character");
    for (char c : o.text)
      if (!is_glyph_character(c))
        n.child("text").fail(fmt::format("no glyph for '{}'; glyphs: {}", c, glyph_characters()));
  }
  // tessellation: as in a render config (scene/shape_table.cpp).
  parse_tessellation(n, o);
  // weight (default 1): relative probability of drawing this entry.
  e.weight = n.get_double("weight", 1.0, 0.0, 1e9);
  n.reject_unread_keys();
  return e;
}

// A built-in library entry of a procedural shape (weight 1).
LibraryEntry library_entry(ShapeKind kind, std::vector<double> size, int tessellation = 0) {
  LibraryEntry e;
  e.shape.shape = kind;
  e.shape.size = std::move(size);
  e.shape.tessellation = tessellation;
  e.box = shape_type(kind).box(e.shape);
  return e;
}

// `fallback` supplies the defaults: the built-in prior for objects, the objects' prior (with
// count [0, 0], small dark procedural shapes) for distractors.
ObjectPrior parse_prior(const ConfigNode& n, const ObjectPrior& fallback, long long max_count_lo) {
  ObjectPrior p = fallback;
  const ConfigNode lib = n.child("library");
  if (lib.defined()) {
    if (!lib.is_sequence() || lib.size() == 0) lib.fail("expected a non-empty list of entries");
    p.library.clear();
    double total = 0;
    for (std::size_t i = 0; i < lib.size(); ++i) {
      p.library.push_back(parse_entry(lib.element(i)));
      total += p.library.back().weight;
    }
    if (!(total > 0)) lib.fail("the weights sum to 0");
  }
  p.count = n.get_ints<2>("count", fallback.count, max_count_lo, 64);
  if (p.count[0] > p.count[1]) n.child("count").fail("a range [lo, hi] needs lo <= hi");
  p.size = get_range(n, "size", fallback.size, 1e-4, 100);
  p.albedo = get_range(n, "albedo", fallback.albedo, 0.0, 1.0);
  p.depth = get_range(n, "depth", fallback.depth, 0.0, 1e3);
  p.lateral = get_range(n, "lateral", fallback.lateral, -1e3, 1e3);
  const ConfigNode rot = n.child("rotation");
  p.rotation[0] = get_range(rot, "x", fallback.rotation[0], -360, 360);
  p.rotation[1] = get_range(rot, "y", fallback.rotation[1], -360, 360);
  p.rotation[2] = get_range(rot, "z", fallback.rotation[2], -360, 360);
  rot.reject_unread_keys();
  n.reject_unread_keys();
  return p;
}

double uniform(Pcg32& rng, const Range& r) {
  return r[0] + (r[1] - r[0]) * rng.next_double();
}

const LibraryEntry& pick(Pcg32& rng, const std::vector<LibraryEntry>& library) {
  double total = 0;
  for (const auto& e : library) total += e.weight;
  double u = rng.next_double() * total;
  for (const auto& e : library) {
    if (u < e.weight) return e;
    u -= e.weight;
  }
  return library.back();
}

// Draws `count` objects of one prior into `out`; false if a path would leave the time bins.
bool draw_objects(Pcg32& rng, const ObjectPrior& p, const RenderConfig& base,
                  std::vector<ObjectConfig>& out) {
  if (p.library.empty()) return true;
  const double span = double(p.count[1] - p.count[0] + 1);
  const long long count = std::min(p.count[1], p.count[0] + (long long)(rng.next_double() * span));
  const double t_lo = base.time.start;
  const double t_hi = base.time.start + base.time.bins * base.time.bin_width;
  for (long long k = 0; k < count; ++k) {
    const LibraryEntry& e = pick(rng, p.library);
    ObjectConfig o = e.shape;
    if (o.shape == ShapeKind::Glyph) {  // one of the entry's characters, uniformly
      const std::size_t n = o.text.size();
      o.text = std::string(1, o.text[std::min(n - 1, std::size_t(rng.next_double() * double(n)))]);
    }
    const double longest = std::max({e.box[0], e.box[1], e.box[2]});
    o.scale = uniform(rng, p.size) / longest;
    o.albedo = uniform(rng, p.albedo);
    for (int a = 0; a < 3; ++a) o.rotation[a] = uniform(rng, p.rotation[a]);
    o.position[0] = uniform(rng, p.lateral);
    o.position[1] = uniform(rng, p.lateral);
    const double r = bounding_radius(o, e.box);
    // Every vertex at z > 0: the bounding sphere stays clear of the wall.
    o.position[2] = std::max(uniform(rng, p.depth), r + kDepthMargin);
    const auto bounds = path_length_bounds(base, o.position, r);
    if (bounds[0] < t_lo || bounds[1] >= t_hi) return false;
    out.push_back(std::move(o));
  }
  return true;
}

}  // namespace

std::array<double, 2> path_length_bounds(const RenderConfig& c, const std::array<double, 3>& p,
                                         double radius) {
  // Scan spots fill the rectangle |x| <= Ex/2, |y| <= Ey/2 at z = 0. The distance from a point
  // q to spots in it is smallest at the clamped point and largest at a corner.
  const double hx = 0.5 * c.capture.extent[0], hy = 0.5 * c.capture.extent[1];
  auto dist_range = [&](const std::array<double, 3>& q) {
    const double cx = std::clamp(q[0], -hx, hx), cy = std::clamp(q[1], -hy, hy);
    const double lo = std::hypot(q[0] - cx, q[1] - cy, q[2]);
    const double fx = std::abs(q[0]) + hx, fy = std::abs(q[1]) + hy;
    return std::array<double, 2>{lo, std::hypot(fx, fy, q[2])};
  };
  // Confocal three-bounce path: spot -> x -> same spot, 2 |x - s|, |x - p| <= radius.
  const auto d = dist_range(p);
  std::array<double, 2> b{2 * std::max(0.0, d[0] - radius), 2 * (d[1] + radius)};
  if (c.time.include_device_legs) {
    const auto l = dist_range(c.capture.laser_position);
    const auto s = dist_range(c.capture.sensor_position);
    b[0] += l[0] + s[0];
    b[1] += l[1] + s[1];
  }
  return b;
}

DatasetConfig parse_dataset_config(const ConfigNode& root) {
  DatasetConfig d;
  d.source = root.document().name();
  // seed (default 0): with the scene index, the only source of randomness.
  d.seed = std::uint64_t(root.get_int("seed", 0, 0, (1LL << 62)));
  // max_attempts (default 1000): redraws of one scene before giving up (ranges incompatible
  // with the time window).
  d.max_attempts = int(root.get_int("max_attempts", 1000, 1, 1 << 24));

  // objects: library (default: one unit quad), count [1, 1], size [0.2, 0.5] m, albedo
  // [0.5, 1], depth [0.5, 1] m, lateral [-0.3, 0.3] m, rotation x [-20, 20], y [-180, 180],
  // z [-180, 180] degrees (see ObjectPrior).
  ObjectPrior objects;
  objects.library = {library_entry(ShapeKind::Quad, {1, 1})};
  const ConfigNode on = root.child("objects");
  d.objects = parse_prior(on, objects, 1);

  // distractors: the objects' ranges with count [0, 0], size [0.05, 0.15] m, albedo [0.1, 0.5]
  // and a library of a unit box and a sphere.
  ObjectPrior distract = d.objects;
  distract.count = {0, 0};
  distract.size = {0.05, 0.15};
  distract.albedo = {0.1, 0.5};
  distract.library = {library_entry(ShapeKind::Box, {1, 1, 1}),
                      library_entry(ShapeKind::Sphere, {0.5}, 3)};
  d.distractors = parse_prior(root.child("distractors"), distract, 0);

  // base: a render config without `scene` (wall, capture, time, render, output, ground_truth),
  // parsed and validated exactly as `ellipsis render` does; every scene inherits it.
  const ConfigNode base = root.child("base");
  if (base.has("scene")) base.child("scene").fail("the scene is sampled; 'base' takes no scene");
  d.base = parse_render_config(base);
  d.time_location = base.child("time").location();

  // sensor (optional): ranges of the SPAD parameters, peak [100, 1000] counts (log-uniform),
  // ambient [0, 1] counts per bin, fwhm [0.015, 0.025] m (SensorPrior).
  const ConfigNode sn = root.child("sensor");
  if (sn.defined()) {
    d.sensor.enabled = true;
    d.sensor.peak = get_range(sn, "peak", d.sensor.peak, 1e-3, 1e12);
    d.sensor.ambient = get_range(sn, "ambient", d.sensor.ambient, 0.0, 1e12);
    d.sensor.fwhm = get_range(sn, "fwhm", d.sensor.fwhm, 0.0, 10.0);
    if (d.base.sensor.temporal_response.shape == ResponseShape::File)
      sn.fail("a drawn fwhm needs base.sensor.temporal_response.shape gaussian or gaussian_exp");
  }
  sn.reject_unread_keys();
  root.reject_unread_keys();
  return d;
}

DatasetConfig load_dataset_config(const std::filesystem::path& path,
                                  const std::vector<std::string>& overrides) {
  auto doc = ConfigDocument::load_file(path, overrides);
  return parse_dataset_config(ConfigNode::root(doc));
}

namespace {

// Stream ids of the sensor draws: the scene's index with the top bit set, apart from the
// geometry's streams (the index itself).
constexpr std::uint64_t kSensorStream = 1ULL << 63;

void draw_sensor(const DatasetConfig& d, std::uint64_t index, SensorConfig& s) {
  Pcg32 rng(d.seed, kSensorStream | index);
  s.model = SensorModelKind::Spad;
  s.photons.kind = PhotonScaleKind::Peak;
  // Log-uniform photon budget: datasets span orders of magnitude of signal.
  const double lo = std::log(d.sensor.peak[0]), hi = std::log(d.sensor.peak[1]);
  s.photons.peak = std::exp(lo + (hi - lo) * rng.next_double());
  s.ambient = uniform(rng, d.sensor.ambient);
  s.temporal_response.fwhm = uniform(rng, d.sensor.fwhm);
  s.seed = rng.next_u32();
}

}  // namespace

RenderConfig sample_scene(const DatasetConfig& d, std::uint64_t index,
                          const std::filesystem::path& output) {
  Pcg32 rng(d.seed, index);
  for (int attempt = 0; attempt < d.max_attempts; ++attempt) {
    RenderConfig c = d.base;
    c.objects.clear();
    c.render.seed = rng.next_u32();
    if (!draw_objects(rng, d.objects, c, c.objects)) continue;
    if (!draw_objects(rng, d.distractors, c, c.objects)) continue;
    if (d.sensor.enabled) draw_sensor(d, index, c.sensor);
    c.output.path = output;
    c.source = fmt::format("{} (scene {})", d.source, index);
    return c;
  }
  const double t0 = d.base.time.start;
  throw ConfigError(
      d.time_location,
      fmt::format("scene {}: no draw in {} fits the time window [{}, {}) m; widen "
                  "time.bins or start, or narrow the depth/lateral/size ranges",
                  index, d.max_attempts, t0, t0 + d.base.time.bins * d.base.time.bin_width));
}

std::string sample_scene_yaml(const DatasetConfig& d, std::uint64_t index,
                              const std::filesystem::path& output) {
  const RenderConfig c = sample_scene(d, index, output);
  return fmt::format(
      "# sampled by `ellipsis dataset sample` from {}\n# seed: {}\n# index: {}\n{}\n",
      std::filesystem::path(d.source).filename().string(), d.seed, index, to_yaml(c));
}

}  // namespace ellipsis

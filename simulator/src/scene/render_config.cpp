// Parsing of the render config: every key's default and valid range is written here, next to
// where it is read (docs/conventions.md "Configuration" lists the contract keys).
#include "ellipsis/scene/render_config.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <cstdlib>

#include "ellipsis/scene/glyph_font.h"
#include "ellipsis/scene/shape_table.h"

namespace ellipsis {

const char* to_string(ShapeKind kind) {
  return shape_type(kind).name.data();
}

const char* to_string(CapturePairing mode) {
  switch (mode) {
    case CapturePairing::Confocal: return "confocal";
    case CapturePairing::Single: return "single";
    case CapturePairing::Exhaustive: return "exhaustive";
  }
  return "?";
}

namespace {

constexpr double kHuge = 1e6;
// Highest path order accepted: beyond ~16 bounces Lambertian albedos < 1 leave nothing
// measurable, and the per-order film grows with the order count.
constexpr long long kMaxOrder = 16;  // metres: bound on any length, to reject typos like 1e30

ObjectConfig parse_object(const ConfigNode& n) {
  ObjectConfig o;
  o.where = n.location();
  if (!n.has("shape"))
    n.fail(fmt::format("missing key 'shape' ({})", fmt::join(shape_names(), " | ")));
  o.shape = shape_kind(n.get_choice("shape", "quad", shape_names()));
  // size: the shape's defaults (scene/shape_table.cpp); meshes take `scale` instead.
  parse_shape_size(n, SizeDefaults::Render, "a mesh takes 'scale', not 'size'", o);
  require_shape_keys(n, o);
  if (o.shape == ShapeKind::Mesh) o.mesh = n.get_path("mesh", {});
  // text (glyph only, required): one character of scene/glyph_font.h, 0-9 or A-Z.
  if (o.shape == ShapeKind::Glyph) {
    if (!n.has("text")) n.fail("shape 'glyph' needs a 'text' (one character, 0-9 or A-Z)");
    o.text = n.get_string("text", "");
    if (o.text.size() != 1 || !is_glyph_character(o.text[0]))
      n.child("text").fail(fmt::format("'text' must be one character of {}", glyph_characters()));
  }
  o.position = n.get_doubles<3>("position", {0.0, 0.0, 0.5});
  for (double p : o.position)
    if (std::abs(p) > kHuge) n.child("position").fail("position out of range");
  o.rotation = n.get_doubles<3>("rotation", {0.0, 0.0, 0.0});
  o.scale = n.get_double("scale", 1.0, 1e-9, kHuge);
  if (!(o.scale > 0)) n.child("scale").fail("scale must be > 0");
  o.albedo = n.get_double("albedo", 0.8, 0.0, 1.0);
  // tessellation: disk rim segments, sphere subdivision level or mesh midpoint subdivisions
  // (scene/shape_table.cpp).
  parse_tessellation(n, o);
  n.reject_unread_keys();
  return o;
}

// render.max_bounces (default 3, or bounces[1] when only `bounces` is given): the highest path
// order traced. render.bounces: [min, max] (default [3, max_bounces]): the exact orders recorded,
// 3 <= min <= max <= max_bounces. Orders count surface interactions: l -> x -> s is order 3.
void parse_orders(const ConfigNode& render, RenderSettings& r) {
  const bool has_max = render.has("max_bounces"), has_range = render.has("bounces");
  const long long max_bounces = render.get_int("max_bounces", 3, 3, kMaxOrder);
  std::array<long long, 2> range{3, max_bounces};
  if (has_range) {
    range = render.get_ints<2>("bounces", {3, max_bounces}, 3, kMaxOrder);
    if (range[0] > range[1])
      render.child("bounces").fail(fmt::format("bounces [{}, {}]: min exceeds max", range[0], range[1]));
    if (has_max && range[1] > max_bounces)
      render.child("bounces").fail(fmt::format("bounces [{}, {}] exceed max_bounces ({})", range[0],
                                               range[1], max_bounces));
  }
  r.min_order = int(range[0]);
  r.max_order = int(range[1]);
  if (r.max_order > 3 && !r.visibility)
    render.child(has_max ? "max_bounces" : "bounces")
        .fail("paths beyond order 3 need render.visibility: true (without occlusion a ray has no "
              "single next vertex)");
}

}  // namespace

RenderConfig parse_render_config(const ConfigNode& root) {
  RenderConfig c;
  c.source = root.document().name();

  const ConfigNode scene = root.child("scene");
  const ConfigNode objects = scene.child("objects");
  if (objects.defined()) {
    if (!objects.is_sequence()) objects.fail("expected a list of objects");
    for (std::size_t i = 0; i < objects.size(); ++i) c.objects.push_back(parse_object(objects.element(i)));
  }
  scene.reject_unread_keys();

  const ConfigNode wall = root.child("wall");
  c.wall.size = wall.get_doubles<2>("size", {2.0, 2.0});
  for (double s : c.wall.size)
    if (!(s > 0 && s < kHuge)) wall.child("size").fail("wall sizes must be > 0");
  c.wall.albedo = wall.get_double("albedo", 1.0, 0.0, 1.0);
  // interreflect (default false): inner vertices of paths of order > 3 may lie on the wall.
  c.wall.interreflect = wall.get_bool("interreflect", false);
  wall.reject_unread_keys();

  const ConfigNode cap = root.child("capture");
  // mode (default confocal): which (laser spot, sensor spot) pairs are recorded.
  const std::string mode = cap.get_choice("mode", "confocal", {"confocal", "single", "exhaustive"});
  c.capture.mode = mode == "single"       ? CapturePairing::Single
                   : mode == "exhaustive" ? CapturePairing::Exhaustive
                                          : CapturePairing::Confocal;
  // grid / extent: the sensor grid, cell centres over the extent (confocal: also the laser's).
  const auto grid = cap.get_ints<2>("grid", {64, 64}, 1, 4096);
  c.capture.grid = {int(grid[0]), int(grid[1])};
  c.capture.extent = cap.get_doubles<2>("extent", {1.0, 1.0});
  auto check_extent = [&](const char* key, const std::array<double, 2>& extent) {
    for (int i = 0; i < 2; ++i) {
      if (!(extent[i] > 0)) cap.child(key).fail(fmt::format("{} must be > 0", key));
      if (extent[i] > c.wall.size[i] * (1 + 1e-12))
        cap.child(key).fail(fmt::format("the {} ({} m) exceeds the wall ({} m)", key, extent[i],
                                        c.wall.size[i]));
    }
  };
  check_extent("extent", c.capture.extent);
  // laser_grid / laser_extent (exhaustive only; default: grid / extent).
  const bool exhaustive = c.capture.mode == CapturePairing::Exhaustive;
  for (const char* key : {"laser_grid", "laser_extent"})
    if (cap.has(key) && !exhaustive)
      cap.child(key).fail(fmt::format("'{}' is only valid with mode: exhaustive", key));
  const auto lgrid = cap.get_ints<2>("laser_grid", grid, 1, 4096);
  c.capture.laser_grid = {int(lgrid[0]), int(lgrid[1])};
  c.capture.laser_extent = cap.get_doubles<2>("laser_extent", c.capture.extent);
  check_extent("laser_extent", c.capture.laser_extent);
  // laser_spot (single only; default [0, 0], the wall centre): wall coordinates in metres, on
  // the wall.
  if (cap.has("laser_spot") && c.capture.mode != CapturePairing::Single)
    cap.child("laser_spot").fail("'laser_spot' is only valid with mode: single");
  c.capture.laser_spot = cap.get_doubles<2>("laser_spot", {0.0, 0.0});
  for (int i = 0; i < 2; ++i)
    if (!(std::abs(c.capture.laser_spot[i]) <= 0.5 * c.wall.size[i] * (1 + 1e-12)))
      cap.child("laser_spot").fail(fmt::format("the laser spot ({}, {}) lies off the wall ({} x {} m)",
                                               c.capture.laser_spot[0], c.capture.laser_spot[1],
                                               c.wall.size[0], c.wall.size[1]));
  c.capture.laser_position = cap.get_doubles<3>("laser_position", {-0.5, 0.0, 0.25});
  c.capture.sensor_position = cap.get_doubles<3>("sensor_position", {-0.5, 0.0, 0.25});
  cap.reject_unread_keys();

  const ConfigNode time = root.child("time");
  c.time.bins = int(time.get_int("bins", 512, 1, 1 << 20));
  c.time.bin_width = time.get_double("bin_width", 0.01, 0.0, 1e3);
  if (!(c.time.bin_width > 0)) time.child("bin_width").fail("bin_width must be > 0");
  c.time.start = time.get_double("start", 0.0, 0.0, kHuge);
  c.time.include_device_legs = time.get_bool("include_device_legs", false);
  time.reject_unread_keys();

  const ConfigNode render = root.child("render");
  c.render.method = render.get_string("method", "ellipsoidal");
  c.render.method_location = render.child("method").location();
  c.render.samples = render.get_int("samples", 64, 1, 1LL << 40);
  c.render.time_budget = render.get_double("time_budget", 0.0, 0.0, 1e7);
  c.render.seed = (unsigned long long)render.get_int("seed", 0, 0, (1LL << 62));
  c.render.visibility = render.get_bool("visibility", true);
  // The estimators' own keys, read by their units (render/ellipsoidal_options.cpp).
  for (const EstimatorOptionsEntry& e : estimator_options_registry())
    c.render.estimator_options[e.estimator] = e.parse(render);
  parse_orders(render, c.render);
  render.reject_unread_keys();

  const ConfigNode output = root.child("output");
  c.output.path = output.get_path("path", "out/render.h5");
  c.output.previews = output.get_bool("previews", true);
  // per_order (default false): order n also goes to OUT.order<n>.h5 (more than one order only).
  c.output.per_order = output.get_bool("per_order", false);
  if (c.output.per_order && c.render.orders() < 2)
    output.child("per_order").fail(fmt::format(
        "per_order needs more than one rendered order (render.bounces is [{}, {}])",
        c.render.min_order, c.render.max_order));
  output.reject_unread_keys();

  const ConfigNode gt = root.child("ground_truth");
  c.ground_truth.enabled = gt.get_bool("enabled", true);
  const auto res = gt.get_ints<2>("resolution", {256, 256}, 1, 8192);
  c.ground_truth.resolution = {int(res[0]), int(res[1])};
  c.ground_truth.extent = gt.get_doubles<2>("extent", {c.capture.extent[0], c.capture.extent[1]});
  for (double e : c.ground_truth.extent)
    if (!(e > 0)) gt.child("extent").fail("extent must be > 0");
  gt.reject_unread_keys();

  c.sensor = parse_sensor_config(root.child("sensor"));  // sensor_config.cpp
  root.reject_unread_keys();
  return c;
}

RenderConfig load_render_config(const std::filesystem::path& path,
                                const std::vector<std::string>& overrides) {
  auto doc = ConfigDocument::load_file(path, overrides);
  return parse_render_config(ConfigNode::root(doc));
}

std::filesystem::path default_config_path() {
  if (const char* dir = std::getenv("ELLIPSIS_CONFIG_DIR")) return std::filesystem::path(dir) / "default.yaml";
  return std::filesystem::path(ELLIPSIS_CONFIG_DIR) / "default.yaml";
}

RenderConfig default_render_config(const std::vector<std::string>& overrides) {
  const auto path = default_config_path();
  auto doc = ConfigDocument::load_file(path, overrides);
  // Meshes resolve against the config's directory; the output against the working directory.
  const ConfigNode root = ConfigNode::root(doc);
  RenderConfig c = parse_render_config(root);
  const ConfigNode out = root.child("output").child("path");
  c.output.path = out.defined() ? std::filesystem::path(out.as_string()) : "out/render.h5";
  if (c.output.path.is_relative()) c.output.path = std::filesystem::current_path() / c.output.path;
  c.source = "<built-in default: " + path.string() + ">";
  return c;
}

void write_render_config(YamlWriter& w, const RenderConfig& c) {
  w.begin_map();
  w.key("scene").begin_map().key("objects").begin_seq();
  for (const auto& o : c.objects) {
    w.begin_map();
    w.key("shape").value(to_string(o.shape));
    if (o.shape == ShapeKind::Mesh) {
      w.key("mesh").value(o.mesh.string());
    } else {
      w.key("size").flow(o.size);
      if (o.shape == ShapeKind::Glyph) w.key("text").value(o.text);
    }
    w.key("position").flow(o.position);
    w.key("rotation").flow(o.rotation);
    w.key("scale").value(o.scale);
    w.key("albedo").value(o.albedo);
    if (o.tessellation > 0) w.key("tessellation").value(o.tessellation);
    w.end_map();
  }
  w.end_seq().end_map();
  w.key("wall").begin_map().key("size").flow(c.wall.size);
  w.key("albedo").value(c.wall.albedo);
  w.key("interreflect").value(c.wall.interreflect).end_map();
  w.key("capture").begin_map();
  w.key("mode").value(to_string(c.capture.mode));
  w.key("grid").flow(c.capture.grid);
  w.key("extent").flow(c.capture.extent);
  if (c.capture.mode == CapturePairing::Exhaustive) {
    w.key("laser_grid").flow(c.capture.laser_grid);
    w.key("laser_extent").flow(c.capture.laser_extent);
  }
  if (c.capture.mode == CapturePairing::Single) {
    w.key("laser_spot").flow(c.capture.laser_spot);
  }
  w.key("laser_position").flow(c.capture.laser_position);
  w.key("sensor_position").flow(c.capture.sensor_position);
  w.end_map();
  w.key("time").begin_map();
  w.key("bins").value(c.time.bins);
  w.key("bin_width").value(c.time.bin_width);
  w.key("start").value(c.time.start);
  w.key("include_device_legs").value(c.time.include_device_legs);
  w.end_map();
  w.key("render").begin_map();
  w.key("method").value(c.render.method);
  w.key("samples").value(c.render.samples);
  w.key("time_budget").value(c.render.time_budget);
  w.key("seed").value(c.render.seed);
  w.key("visibility").value(c.render.visibility);
  for (const auto& [estimator, options] : c.render.estimator_options) options->write(w);
  w.key("max_bounces").value(c.render.max_order);
  w.key("bounces").begin_flow_seq().value(c.render.min_order).value(c.render.max_order).end_seq();
  w.end_map();
  w.key("output").begin_map();
  w.key("path").value(c.output.path.string());
  w.key("previews").value(c.output.previews);
  w.key("per_order").value(c.output.per_order).end_map();
  w.key("ground_truth").begin_map();
  w.key("enabled").value(c.ground_truth.enabled);
  w.key("resolution").flow(c.ground_truth.resolution);
  w.key("extent").flow(c.ground_truth.extent);
  w.end_map();
  w.key("sensor");
  write_sensor_config(w, c.sensor);
  w.end_map();
}

std::string to_yaml(const RenderConfig& c) {
  YamlWriter w(kExactDigits);
  write_render_config(w, c);
  return w.str();
}

}  // namespace ellipsis

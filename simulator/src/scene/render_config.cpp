// Parsing of the render config: every key's default and valid range is written here, next to
// where it is read (docs/conventions.md "Configuration" lists the contract keys).
#include "ellipsis/scene/render_config.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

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

const char* to_string(RenderMethod method) {
  switch (method) {
    case RenderMethod::Ellipsoidal: return "ellipsoidal";
    case RenderMethod::Pathtrace: return "pathtrace";
  }
  return "?";
}

namespace {

constexpr double kHuge = 1e6;
// Highest path order accepted: beyond ~16 bounces Lambertian albedos < 1 leave nothing
// measurable, and the per-order film grows with the order count.
constexpr long long kMaxOrder = 16;  // metres: bound on any length, to reject typos like 1e30

ObjectConfig parse_object(const ConfigNode& n) {
  n.expect_keys({"shape", "size", "mesh", "text", "position", "rotation", "scale", "albedo",
                 "tessellation"});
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
  // tessellation: disk rim segments or sphere subdivision level (scene/shape_table.cpp).
  parse_tessellation(n, o);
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
  root.expect_keys(
      {"scene", "wall", "capture", "time", "render", "output", "ground_truth", "sensor"});
  RenderConfig c;
  c.source = root.document().name();

  const ConfigNode scene = root.child("scene");
  scene.expect_keys({"objects"});
  const ConfigNode objects = scene.child("objects");
  if (objects.defined()) {
    if (!objects.is_sequence()) objects.fail("expected a list of objects");
    for (std::size_t i = 0; i < objects.size(); ++i) c.objects.push_back(parse_object(objects.element(i)));
  }

  const ConfigNode wall = root.child("wall");
  wall.expect_keys({"size", "albedo", "interreflect"});
  c.wall.size = wall.get_doubles<2>("size", {2.0, 2.0});
  for (double s : c.wall.size)
    if (!(s > 0 && s < kHuge)) wall.child("size").fail("wall sizes must be > 0");
  c.wall.albedo = wall.get_double("albedo", 1.0, 0.0, 1.0);
  // interreflect (default false): inner vertices of paths of order > 3 may lie on the wall.
  c.wall.interreflect = wall.get_bool("interreflect", false);

  const ConfigNode cap = root.child("capture");
  cap.expect_keys({"mode", "grid", "extent", "laser_grid", "laser_extent", "laser_spot",
                   "laser_position", "sensor_position"});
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

  const ConfigNode time = root.child("time");
  time.expect_keys({"bins", "bin_width", "start", "include_device_legs"});
  c.time.bins = int(time.get_int("bins", 512, 1, 1 << 20));
  c.time.bin_width = time.get_double("bin_width", 0.01, 0.0, 1e3);
  if (!(c.time.bin_width > 0)) time.child("bin_width").fail("bin_width must be > 0");
  c.time.start = time.get_double("start", 0.0, 0.0, kHuge);
  c.time.include_device_legs = time.get_bool("include_device_legs", false);

  const ConfigNode render = root.child("render");
  render.expect_keys({"method", "samples", "time_budget", "seed", "visibility", "visibility_shortcuts",
                      "allocation", "guide_rays", "max_bounces", "bounces"});
  c.render.method = render.get_choice("method", "ellipsoidal", {"ellipsoidal", "pathtrace"}) ==
                            "pathtrace"
                        ? RenderMethod::Pathtrace
                        : RenderMethod::Ellipsoidal;
  c.render.samples = render.get_int("samples", 64, 1, 1LL << 40);
  c.render.time_budget = render.get_double("time_budget", 0.0, 0.0, 1e7);
  c.render.seed = (unsigned long long)render.get_int("seed", 0, 0, (1LL << 62));
  c.render.visibility = render.get_bool("visibility", true);
  // visibility_shortcuts (default true): exact shortcuts for occlusion, see ellipsoidal.cpp.
  c.render.visibility_shortcuts = render.get_bool("visibility_shortcuts", true);
  // allocation (default proportional): how the ellipsoidal samples of a scan point are spread
  // over its bins; `samples` is then the mean per bin (see RenderSettings).
  c.render.proportional_allocation =
      render.get_choice("allocation", "proportional", {"proportional", "uniform"}) == "proportional";
  // guide_rays (default 1.5e6, 0 = off): budget of the visibility guide (RenderSettings).
  c.render.guide_rays = render.get_int("guide_rays", 1500000, 0, 1LL << 40);
  parse_orders(render, c.render);

  const ConfigNode output = root.child("output");
  output.expect_keys({"path", "previews", "per_order"});
  c.output.path = output.get_path("path", "out/render.h5");
  c.output.previews = output.get_bool("previews", true);
  // per_order (default false): order n also goes to OUT.order<n>.h5 (more than one order only).
  c.output.per_order = output.get_bool("per_order", false);
  if (c.output.per_order && c.render.orders() < 2)
    output.child("per_order").fail(fmt::format(
        "per_order needs more than one rendered order (render.bounces is [{}, {}])",
        c.render.min_order, c.render.max_order));

  const ConfigNode gt = root.child("ground_truth");
  gt.expect_keys({"enabled", "resolution", "extent"});
  c.ground_truth.enabled = gt.get_bool("enabled", true);
  const auto res = gt.get_ints<2>("resolution", {256, 256}, 1, 8192);
  c.ground_truth.resolution = {int(res[0]), int(res[1])};
  c.ground_truth.extent = gt.get_doubles<2>("extent", {c.capture.extent[0], c.capture.extent[1]});
  for (double e : c.ground_truth.extent)
    if (!(e > 0)) gt.child("extent").fail("extent must be > 0");

  c.sensor = parse_sensor_config(root.child("sensor"));  // sensor_config.cpp
  return c;
}

RenderConfig load_render_config(const std::filesystem::path& path,
                                const std::vector<std::string>& overrides) {
  auto doc = ConfigDocument::load_file(path);
  for (const auto& o : overrides) doc->apply_override(o);
  return parse_render_config(ConfigNode::root(doc));
}

std::filesystem::path default_config_path() {
  if (const char* dir = std::getenv("ELLIPSIS_CONFIG_DIR")) return std::filesystem::path(dir) / "default.yaml";
  return std::filesystem::path(ELLIPSIS_CONFIG_DIR) / "default.yaml";
}

RenderConfig default_render_config(const std::vector<std::string>& overrides) {
  const auto path = default_config_path();
  auto doc = ConfigDocument::load_file(path);
  for (const auto& o : overrides) doc->apply_override(o);
  // Meshes resolve against the config's directory; the output against the working directory.
  const ConfigNode root = ConfigNode::root(doc);
  RenderConfig c = parse_render_config(root);
  const ConfigNode out = root.child("output").child("path");
  c.output.path = out.defined() ? std::filesystem::path(out.as_string()) : "out/render.h5";
  if (c.output.path.is_relative()) c.output.path = std::filesystem::current_path() / c.output.path;
  c.source = "<built-in default: " + path.string() + ">";
  return c;
}

namespace {
template <class T, std::size_t N>
void emit_seq(YAML::Emitter& e, const std::array<T, N>& a) {
  e << YAML::Flow << YAML::BeginSeq;
  for (const T& v : a) e << v;
  e << YAML::EndSeq;
}
}  // namespace

std::string to_yaml(const RenderConfig& c) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  e << YAML::Key << "scene" << YAML::Value << YAML::BeginMap << YAML::Key << "objects"
    << YAML::Value << YAML::BeginSeq;
  for (const auto& o : c.objects) {
    e << YAML::BeginMap;
    e << YAML::Key << "shape" << YAML::Value << to_string(o.shape);
    if (o.shape == ShapeKind::Mesh) {
      e << YAML::Key << "mesh" << YAML::Value << o.mesh.string();
    } else {
      e << YAML::Key << "size" << YAML::Value << YAML::Flow << o.size;
      if (o.shape == ShapeKind::Glyph) e << YAML::Key << "text" << YAML::Value << o.text;
    }
    e << YAML::Key << "position" << YAML::Value;
    emit_seq(e, o.position);
    e << YAML::Key << "rotation" << YAML::Value;
    emit_seq(e, o.rotation);
    e << YAML::Key << "scale" << YAML::Value << o.scale;
    e << YAML::Key << "albedo" << YAML::Value << o.albedo;
    if (o.tessellation > 0) e << YAML::Key << "tessellation" << YAML::Value << o.tessellation;
    e << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  e << YAML::Key << "wall" << YAML::Value << YAML::BeginMap << YAML::Key << "size" << YAML::Value;
  emit_seq(e, c.wall.size);
  e << YAML::Key << "albedo" << YAML::Value << c.wall.albedo;
  e << YAML::Key << "interreflect" << YAML::Value << c.wall.interreflect << YAML::EndMap;
  e << YAML::Key << "capture" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "mode" << YAML::Value << to_string(c.capture.mode);
  e << YAML::Key << "grid" << YAML::Value;
  emit_seq(e, c.capture.grid);
  e << YAML::Key << "extent" << YAML::Value;
  emit_seq(e, c.capture.extent);
  if (c.capture.mode == CapturePairing::Exhaustive) {
    e << YAML::Key << "laser_grid" << YAML::Value;
    emit_seq(e, c.capture.laser_grid);
    e << YAML::Key << "laser_extent" << YAML::Value;
    emit_seq(e, c.capture.laser_extent);
  }
  if (c.capture.mode == CapturePairing::Single) {
    e << YAML::Key << "laser_spot" << YAML::Value;
    emit_seq(e, c.capture.laser_spot);
  }
  e << YAML::Key << "laser_position" << YAML::Value;
  emit_seq(e, c.capture.laser_position);
  e << YAML::Key << "sensor_position" << YAML::Value;
  emit_seq(e, c.capture.sensor_position);
  e << YAML::EndMap;
  e << YAML::Key << "time" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "bins" << YAML::Value << c.time.bins;
  e << YAML::Key << "bin_width" << YAML::Value << c.time.bin_width;
  e << YAML::Key << "start" << YAML::Value << c.time.start;
  e << YAML::Key << "include_device_legs" << YAML::Value << c.time.include_device_legs;
  e << YAML::EndMap;
  e << YAML::Key << "render" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "method" << YAML::Value << to_string(c.render.method);
  e << YAML::Key << "samples" << YAML::Value << c.render.samples;
  e << YAML::Key << "time_budget" << YAML::Value << c.render.time_budget;
  e << YAML::Key << "seed" << YAML::Value << c.render.seed;
  e << YAML::Key << "visibility" << YAML::Value << c.render.visibility;
  e << YAML::Key << "visibility_shortcuts" << YAML::Value << c.render.visibility_shortcuts;
  e << YAML::Key << "allocation" << YAML::Value
    << (c.render.proportional_allocation ? "proportional" : "uniform");
  e << YAML::Key << "guide_rays" << YAML::Value << c.render.guide_rays;
  e << YAML::Key << "max_bounces" << YAML::Value << c.render.max_order;
  e << YAML::Key << "bounces" << YAML::Value << YAML::Flow << YAML::BeginSeq << c.render.min_order
    << c.render.max_order << YAML::EndSeq;
  e << YAML::EndMap;
  e << YAML::Key << "output" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "path" << YAML::Value << c.output.path.string();
  e << YAML::Key << "previews" << YAML::Value << c.output.previews;
  e << YAML::Key << "per_order" << YAML::Value << c.output.per_order << YAML::EndMap;
  e << YAML::Key << "ground_truth" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "enabled" << YAML::Value << c.ground_truth.enabled;
  e << YAML::Key << "resolution" << YAML::Value;
  emit_seq(e, c.ground_truth.resolution);
  e << YAML::Key << "extent" << YAML::Value;
  emit_seq(e, c.ground_truth.extent);
  e << YAML::EndMap;
  e << YAML::Key << "sensor" << YAML::Value;
  emit_sensor_config(e, c.sensor);
  e << YAML::EndMap;
  return e.c_str();
}

}  // namespace ellipsis

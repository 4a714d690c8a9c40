// Parsing of the `sensor:` section: every key's default, unit and valid range is written here,
// next to where it is read (docs/sensor.md is the user's list).
#include "ellipsis/core/sensor_config.h"

#include <fmt/format.h>

#include <cmath>

namespace ellipsis {

const char* to_string(SensorModelKind kind) {
  return kind == SensorModelKind::Spad ? "spad" : "ideal";
}

const char* to_string(ResponseShape shape) {
  switch (shape) {
    case ResponseShape::Gaussian:
      return "gaussian";
    case ResponseShape::GaussianExp:
      return "gaussian_exp";
    case ResponseShape::File:
      return "file";
  }
  return "?";
}

namespace {

constexpr double kMaxPath = 1e3;    // metres: bound on any width or delay (rejects 1e30 typos)
constexpr double kMaxCount = 1e15;  // expected counts or pulses: far beyond any exposure

const char* to_string(ResponseAlign a) {
  return a == ResponseAlign::Peak ? "peak" : a == ResponseAlign::Mean ? "mean" : "start";
}

TemporalResponseConfig parse_response(const ConfigNode& n) {
  TemporalResponseConfig r;
  r.where = n.location();
  const std::string shape = n.get_choice("shape", "gaussian", {"gaussian", "gaussian_exp", "file"});
  r.shape = shape == "gaussian"       ? ResponseShape::Gaussian
            : shape == "gaussian_exp" ? ResponseShape::GaussianExp
                                      : ResponseShape::File;
  const bool analytic = r.shape != ResponseShape::File;
  const auto only = [&](std::string_view key, bool allowed, const char* which) {
    if (!allowed && n.has(key)) n.child(key).fail(fmt::format("only valid with shape: {}", which));
  };
  only("fwhm", analytic, "gaussian or gaussian_exp");
  only("tail", r.shape == ResponseShape::GaussianExp, "gaussian_exp");
  only("tail_fraction", r.shape == ResponseShape::GaussianExp, "gaussian_exp");
  for (const char* key : {"file", "dataset", "bin_width", "align", "start"})
    only(key, !analytic, "file");

  // fwhm (default 0.02 m, about 67 ps): FWHM of the gaussian (jitter) part. 0 is a delta.
  r.fwhm = n.get_double("fwhm", 0.02, 0.0, kMaxPath);
  // tail (default 0.01 m): mean of the exponential diffusion tail; tail_fraction (default 1):
  // share of the response convolved with it (1: an exponentially modified gaussian).
  r.tail = n.get_double("tail", 0.01, 0.0, kMaxPath);
  r.tail_fraction = n.get_double("tail_fraction", 1.0, 0.0, 1.0);
  if (!analytic) {
    if (!n.has("file")) n.fail("shape 'file' needs a 'file' (text column or HDF5)");
    r.file = n.get_path("file", {});
    r.dataset = n.get_string("dataset", "irf");
    // bin_width (metres, > 0): width of one sample; may come from the HDF5 attribute instead.
    r.bin_width = n.get_double("bin_width", 0.0, 0.0, kMaxPath);
    if (n.has("bin_width") && !(r.bin_width > 0)) n.child("bin_width").fail("must be > 0");
    const std::string align = n.get_choice("align", "peak", {"peak", "mean", "start"});
    r.align = align == "peak"   ? ResponseAlign::Peak
              : align == "mean" ? ResponseAlign::Mean
                                : ResponseAlign::Start;
    if (n.has("start") && r.align != ResponseAlign::Start)
      n.child("start").fail("'start' needs align: start");
    r.start = n.get_double("start", 0.0, -kMaxPath, kMaxPath);
  }
  n.reject_unread_keys();
  return r;
}

PhotonsConfig parse_photons(const ConfigNode& n) {
  PhotonsConfig p;
  const int given = int(n.has("peak")) + int(n.has("per_point")) + int(n.has("pulse_energy"));
  if (given > 1) n.fail("give one of 'peak', 'per_point' or 'pulse_energy'");
  // peak (default 1000): expected signal counts in the brightest bin of the whole capture.
  p.peak = n.get_double("peak", 1000.0, 0.0, kMaxCount);
  p.per_point = n.get_double("per_point", 0.0, 0.0, kMaxCount);
  p.pulse_energy = n.get_double("pulse_energy", 0.0, 0.0, 1e3);
  p.kind = n.has("per_point")      ? PhotonScaleKind::PerPoint
           : n.has("pulse_energy") ? PhotonScaleKind::Laser
                                   : PhotonScaleKind::Peak;
  const bool laser = p.kind == PhotonScaleKind::Laser;
  for (const char* key : {"wavelength", "efficiency", "aperture_area", "spot_area"})
    if (!laser && n.has(key)) n.child(key).fail("only valid with 'pulse_energy'");
  p.wavelength = n.get_double("wavelength", 532e-9, 1e-8, 1e-3);    // m
  p.efficiency = n.get_double("efficiency", 0.3, 0.0, 1.0);         // PDE x optics
  p.aperture_area = n.get_double("aperture_area", 5e-4, 0.0, 1e2);  // m^2
  p.spot_area = n.get_double("spot_area", 1e-6, 0.0, 1e2);          // m^2
  n.reject_unread_keys();
  return p;
}

PulsesConfig parse_pulses(const ConfigNode& n) {
  PulsesConfig p;
  p.repetition_rate = n.get_double("repetition_rate", 10e6, 1.0, 1e12);  // Hz
  p.exposure = n.get_double("exposure", 0.0, 0.0, 1e7);                  // s per pair
  p.count = n.get_double("count", 0.0, 0.0, kMaxCount);
  if (n.has("count") && n.has("exposure")) n.fail("give 'count' or 'exposure', not both");
  if (p.count > 0 && p.count != std::floor(p.count))
    n.child("count").fail("must be a whole number");
  n.reject_unread_keys();
  return p;
}

}  // namespace

SensorConfig parse_sensor_config(const ConfigNode& node) {
  // `sensor: FILE.yaml` reads the `sensor` section of that file (what `ellipsis sensor fit`
  // writes), relative to this config; its errors name that file.
  if (node.is_scalar()) {
    const std::filesystem::path file = node.document().base_dir() / node.as_string();
    if (!std::filesystem::exists(file)) node.fail("no such sensor file: " + file.string());
    const auto doc = ConfigDocument::load_file(file);
    const ConfigNode root = ConfigNode::root(doc);
    if (!root.child("sensor").is_map()) root.fail("a sensor file holds a 'sensor:' map");
    SensorConfig s = parse_sensor_config(root.child("sensor"));
    root.reject_unread_keys();
    return s;
  }
  const ConfigNode& n = node;
  SensorConfig s;
  s.model = n.get_choice("model", "ideal", {"ideal", "spad"}) == "spad" ? SensorModelKind::Spad
                                                                        : SensorModelKind::Ideal;
  if (!s.spad()) {
    // The ideal sensor has no parameters: a spad key under it is a mistake worth naming.
    for (const char* key : {"temporal_response", "photons", "pulses", "ambient", "dark_count_rate",
                            "dead_time", "afterpulsing", "seed"})
      if (n.has(key)) n.child(key).fail("only valid with sensor.model: spad");
    n.reject_unread_keys();
    return s;
  }
  s.temporal_response = parse_response(n.child("temporal_response"));
  s.photons = parse_photons(n.child("photons"));
  s.pulses = parse_pulses(n.child("pulses"));
  // ambient (default 0): expected background counts per bin and pair (ambient light + dark).
  s.ambient = n.get_double("ambient", 0.0, 0.0, kMaxCount);
  // dark_count_rate (Hz, default 0): adds rate x pulses x (bin width / c) per bin.
  s.dark_count_rate = n.get_double("dark_count_rate", 0.0, 0.0, 1e9);
  // dead_time (m of path, default 0 = ideal counter, Poisson counts without pile-up).
  s.dead_time = n.get_double("dead_time", 0.0, 0.0, 1e9);
  const ConfigNode ap = n.child("afterpulsing");
  s.afterpulsing.probability = ap.get_double("probability", 0.0, 0.0, 0.5);
  s.afterpulsing.delay_mean = ap.get_double("delay_mean", 0.3, 1e-9, kMaxPath);
  s.seed = std::uint64_t(n.get_int("seed", 0, 0, 1LL << 62));
  ap.reject_unread_keys();

  const bool need_pulses =
      s.dead_time > 0 || s.dark_count_rate > 0 || s.photons.kind == PhotonScaleKind::Laser;
  if (need_pulses && !(s.pulses.pulses() >= 1)) {
    const char* why = s.dead_time > 0         ? "dead_time (per-pulse detection)"
                      : s.dark_count_rate > 0 ? "dark_count_rate"
                                              : "photons.pulse_energy";
    n.child("pulses").fail(fmt::format(
        "{} needs the number of laser pulses: pulses.count, or pulses.exposure (s) with "
        "pulses.repetition_rate (Hz)",
        why));
  }
  if (s.afterpulsing.probability > 0 && !(s.dead_time > 0))
    ap.child("probability").fail("afterpulsing needs per-pulse detection: set dead_time > 0");
  n.reject_unread_keys();
  return s;
}

void write_sensor_config_keys(YamlWriter& w, const SensorConfig& s) {
  w.key("model").value(to_string(s.model));
  if (!s.spad()) return;
  const TemporalResponseConfig& r = s.temporal_response;
  w.key("temporal_response").begin_map();
  w.key("shape").value(to_string(r.shape));
  if (r.shape != ResponseShape::File) {
    w.key("fwhm").value(r.fwhm);
    if (r.shape == ResponseShape::GaussianExp) {
      w.key("tail").value(r.tail);
      w.key("tail_fraction").value(r.tail_fraction);
    }
  } else {
    w.key("file").value(r.file.string());
    w.key("dataset").value(r.dataset);
    if (r.bin_width > 0) w.key("bin_width").value(r.bin_width);
    w.key("align").value(to_string(r.align));
    if (r.align == ResponseAlign::Start) w.key("start").value(r.start);
  }
  w.end_map();
  const PhotonsConfig& p = s.photons;
  w.key("photons").begin_map();
  switch (p.kind) {
    case PhotonScaleKind::Peak:
      w.key("peak").value(p.peak);
      break;
    case PhotonScaleKind::PerPoint:
      w.key("per_point").value(p.per_point);
      break;
    case PhotonScaleKind::Laser:
      w.key("pulse_energy").value(p.pulse_energy);
      w.key("wavelength").value(p.wavelength);
      w.key("efficiency").value(p.efficiency);
      w.key("aperture_area").value(p.aperture_area);
      w.key("spot_area").value(p.spot_area);
      break;
  }
  w.end_map();
  w.key("pulses").begin_map();
  w.key("repetition_rate").value(s.pulses.repetition_rate);
  if (s.pulses.count > 0)
    w.key("count").value(s.pulses.count);
  else
    w.key("exposure").value(s.pulses.exposure);
  w.end_map();
  w.key("ambient").value(s.ambient);
  w.key("dark_count_rate").value(s.dark_count_rate);
  w.key("dead_time").value(s.dead_time);
  w.key("afterpulsing").begin_map();
  w.key("probability").value(s.afterpulsing.probability);
  w.key("delay_mean").value(s.afterpulsing.delay_mean).end_map();
  w.key("seed").value(s.seed);
}

void write_sensor_config(YamlWriter& w, const SensorConfig& s) {
  w.begin_map();
  write_sensor_config_keys(w, s);
  w.end_map();
}

}  // namespace ellipsis

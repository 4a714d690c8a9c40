// ellipsis sensor fit CAPTURE [-o OUT.yaml] [--direct-bins N] [--max-pairs N]: calibrates the
// SPAD model from a measured capture (render/sensor_fit.h) and writes the `sensor:` block a
// render config can include (`sensor: OUT.yaml`).
#include <fmt/format.h>

#include <fstream>
#include <memory>

#include "command.h"
#include "ellipsis/core/error.h"
#include "ellipsis/io/atomic_file.h"
#include "ellipsis/io/capture_file.h"
#include "ellipsis/render/sensor_fit.h"

namespace ellipsis::app {
namespace {

constexpr double kPicosecondsPerMetre = 1e12 / 299792458.0;

struct FitArgs {
  std::string capture;
  std::string output;
  int direct_bins = -1;  // -1: the format's default
  int max_pairs = 0;     // 0: the default
};

int run_fit(const FitArgs& a) {
  const Capture capture = read_capture(a.capture);
  SensorFitOptions options = default_sensor_fit_options(capture.source_format);
  if (a.direct_bins >= 0) options.direct_bins = a.direct_bins;
  if (a.max_pairs > 0) options.max_pairs = a.max_pairs;
  const SensorFit fit = fit_sensor(capture, options);
  const auto ps = [](const FitValue& v) {
    return fmt::format("{:.4g} +- {:.2g} m ({:.1f} +- {:.1f} ps)", v.value, v.error,
                       v.value * kPicosecondsPerMetre, v.error * kPicosecondsPerMetre);
  };
  fmt::print("capture:     {} ({}, {} of {} brightest scan points fitted)\n", a.capture,
             capture.source_format, fit.pairs_fitted, fit.pairs_tried);
  fmt::print("fwhm:        {}\n", ps(fit.fwhm));
  fmt::print("tail:        {}\n", ps(fit.tail));
  fmt::print("response:    {} FWHM of the whole response\n", ps(fit.response_fwhm));
  fmt::print("ambient:     {:.4g} +- {:.2g} counts per bin and scan point\n", fit.ambient.value,
             fit.ambient.error);
  fmt::print("peak:        {:.4g} +- {:.2g} counts (brightest expected signal bin)\n",
             fit.peak.value, fit.peak.error);
  fmt::print("per point:   {:.4g} +- {:.2g} signal counts per scan point\n", fit.per_point.value,
             fit.per_point.error);
  const std::string yaml = sensor_fit_yaml(fit, a.capture);
  if (a.output.empty()) {
    fmt::print("\n{}", yaml);
  } else {
    write_text_atomically(a.output, yaml);
    fmt::print("{}\n", a.output);
  }
  return 0;
}

CommandRun setup_sensor(CLI::App& sub) {
  sub.require_subcommand(1);
  CLI::App* fit = sub.add_subcommand(
      "fit", "Fit the temporal response (width, tail), background and photon scale to a capture");
  auto args = std::make_shared<FitArgs>();
  fit->add_option("CAPTURE", args->capture, "measured capture (Stanford .mat, tal .h5, Zaragoza)")
      ->required()
      ->check(CLI::ExistingFile);
  fit->add_option("-o,--output", args->output, "write the sensor: block here (default: stdout)");
  fit->add_option("--direct-bins", args->direct_bins,
                  "bins of the direct wall return to ignore (default: stanford 600, else 0)")
      ->check(CLI::NonNegativeNumber);
  fit->add_option("--max-pairs", args->max_pairs, "brightest scan points fitted (default 400)")
      ->check(CLI::PositiveNumber);
  return [args, fit] { return fit->parsed() ? run_fit(*args) : 2; };
}

const CommandRegistrar registrar("sensor", "Calibrate the SPAD sensor model from a capture", 45,
                                 setup_sensor);

}  // namespace
}  // namespace ellipsis::app

// The `sensor:` section: defaults (ideal), the contract's keys, located errors, the round trip
// through the resolved YAML, and `sensor: FILE.yaml`.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>

#include "ellipsis/scene/render_config.h"
#include "scene/config_test_util.h"

namespace ellipsis {
namespace {

RenderConfig parse(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return test::parse_config(text, overrides);
}

std::string config_error(const std::string& text) { return test::config_error_of(text); }

TEST(SensorConfig, DefaultIsTheIdealSensor) {
  EXPECT_FALSE(parse("").sensor.spad());
  EXPECT_FALSE(parse("sensor: {model: ideal}").sensor.spad());
}

TEST(SensorConfig, ContractKeys) {
  const RenderConfig c = parse(R"(
sensor:
  model: spad
  temporal_response:
    shape: gaussian
    fwhm: 0.02
  photons: {peak: 1000}
  ambient: 0.5
  seed: 7
)");
  ASSERT_TRUE(c.sensor.spad());
  EXPECT_EQ(c.sensor.temporal_response.shape, ResponseShape::Gaussian);
  EXPECT_DOUBLE_EQ(c.sensor.temporal_response.fwhm, 0.02);
  EXPECT_EQ(c.sensor.photons.kind, PhotonScaleKind::Peak);
  EXPECT_DOUBLE_EQ(c.sensor.photons.peak, 1000);
  EXPECT_DOUBLE_EQ(c.sensor.ambient, 0.5);
  EXPECT_EQ(c.sensor.seed, 7u);
  EXPECT_DOUBLE_EQ(c.sensor.dead_time, 0.0);  // an ideal counter unless configured
}

TEST(SensorConfig, ErrorsAreLocated) {
  EXPECT_NE(config_error("sensor:\n  model: spad\n  jitter: 3\n").find("test.yaml:3:3"),
            std::string::npos);
  EXPECT_NE(
      config_error("sensor: {model: ideal, ambient: 2}").find("only valid with sensor.model: spad"),
      std::string::npos);
  EXPECT_NE(config_error("sensor: {model: spad, temporal_response: {shape: gaussian, tail: 0.1}}")
                .find("gaussian_exp"),
            std::string::npos);
  EXPECT_NE(config_error("sensor: {model: spad, photons: {peak: 10, per_point: 3}}").find("one of"),
            std::string::npos);
  const std::string pulses = config_error("sensor:\n  model: spad\n  dead_time: 30\n");
  EXPECT_NE(pulses.find("pulses.count"), std::string::npos) << pulses;
  EXPECT_NE(
      config_error("sensor: {model: spad, afterpulsing: {probability: 0.1}}").find("dead_time"),
      std::string::npos);
  EXPECT_NE(config_error("sensor: {model: spad, ambient: -1}").find("out of range"),
            std::string::npos);
}

TEST(SensorConfig, ResolvedYamlRoundTrips) {
  const RenderConfig c = parse(R"(
sensor:
  model: spad
  temporal_response: {shape: gaussian_exp, fwhm: 0.018, tail: 0.007, tail_fraction: 0.6}
  photons: {pulse_energy: 1e-11, wavelength: 6.7e-7, efficiency: 0.2}
  pulses: {repetition_rate: 1e7, exposure: 0.005}
  ambient: 0.1
  dark_count_rate: 300
  dead_time: 15
  afterpulsing: {probability: 0.01, delay_mean: 0.4}
  seed: 3
)");
  const RenderConfig back = parse(to_yaml(c));
  const SensorConfig &a = c.sensor, &b = back.sensor;
  EXPECT_EQ(b.temporal_response.shape, ResponseShape::GaussianExp);
  EXPECT_DOUBLE_EQ(b.temporal_response.tail_fraction, a.temporal_response.tail_fraction);
  EXPECT_EQ(b.photons.kind, PhotonScaleKind::Laser);
  EXPECT_DOUBLE_EQ(b.photons.pulse_energy, a.photons.pulse_energy);
  EXPECT_DOUBLE_EQ(b.photons.wavelength, a.photons.wavelength);
  EXPECT_DOUBLE_EQ(b.pulses.pulses(), 5e4);
  EXPECT_DOUBLE_EQ(b.dark_count_rate, 300);
  EXPECT_DOUBLE_EQ(b.dead_time, 15);
  EXPECT_DOUBLE_EQ(b.afterpulsing.delay_mean, 0.4);
  EXPECT_EQ(b.seed, 3u);
  // --set reaches the section like any other.
  EXPECT_DOUBLE_EQ(parse(to_yaml(c), {"sensor.ambient=2.5"}).sensor.ambient, 2.5);
}

TEST(SensorConfig, SensorFileIsIncluded) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("ellipsis_sensor_cfg_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir / "fitted.yaml");
    f << "sensor:\n  model: spad\n  temporal_response: {shape: gaussian_exp, fwhm: 0.014, tail: "
         "0.004}\n"
         "  ambient: 0.06\n";
  }
  {
    std::ofstream f(dir / "scene.yaml");
    f << "sensor: fitted.yaml\n";
  }
  const RenderConfig c = load_render_config(dir / "scene.yaml");
  EXPECT_TRUE(c.sensor.spad());
  EXPECT_DOUBLE_EQ(c.sensor.temporal_response.fwhm, 0.014);
  EXPECT_DOUBLE_EQ(c.sensor.ambient, 0.06);
  {
    std::ofstream f(dir / "bad.yaml");
    f << "sensor:\n  model: spad\n  ambiant: 1\n";
  }
  {
    std::ofstream f(dir / "scene.yaml");
    f << "sensor: bad.yaml\n";
  }
  try {
    (void)load_render_config(dir / "scene.yaml");
    ADD_FAILURE() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:3:3"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ellipsis

// The estimator interface and registry. An estimator is one unit (one .cpp) that registers
// itself by name, as the CLI's subcommands do (apps/ellipsis/command.h): render.method picks it
// from the registry, and its factory builds it from the typed config. Keys only it reads are
// parsed by its own options unit, registered in scene/estimator_options.h (the ellipsoidal
// estimator's: render/ellipsoidal_options.h). It sees a scene, the capture geometry and film
// rows; it never parses YAML.
//
// The unit of work is a block of consecutive pairs that share one laser spot (confocal: one
// pair; single and exhaustive: a run of sensor spots of one laser), so an estimator may reuse
// what it traces from the laser spot for every sensor spot of the block. `render_block` adds
// the SUM of `samples` independent estimates of every bin's integral (docs/conventions.md: bin
// k holds the integral of the signal over its interval) of each pair to its row; the renderer
// divides by the total sample count. All randomness comes from `streams`, which depend on the
// seed, the pass and the pair only (never on threads or scheduling).
//
// Path orders (render.bounces [min, max], docs/path_orders.md): each pair's row holds
// `orders = max - min + 1` consecutive histograms of `bins` doubles, order min first, so pair j
// of a block and order n is at rows + (j * orders + n - min) * bins. One order: the plain row.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ellipsis/core/rng.h"
#include "ellipsis/render/capture_geometry.h"
#include "ellipsis/scene/render_config.h"

namespace ellipsis {

struct Scene;
class EmbreeScene;

// Revision of the estimators' sampling: bump it whenever a change alters what an estimator
// produces for a given seed (its noise, not only its mean). Cached bench references carry it in
// their identity, so a reference rendered by an older sampler is not reused.
inline constexpr int kEstimatorRevision = 29;

// Consecutive pairs [first_pair, first_pair + count) with one laser spot; rows of the film for
// them are contiguous, `bins` doubles each.
struct PairBlock {
  std::size_t first_pair = 0;
  std::size_t count = 0;
};

// The random streams of one pass: one independent PCG32 stream per pair.
struct RandomStreams {
  std::uint64_t seed = 0;
  std::uint64_t pass = 0;
  std::size_t pairs = 0;
  Pcg32 for_pair(std::size_t pair) const { return Pcg32(seed, pass * pairs + pair); }
  // An independent stream per path `path` of the pair, for what the path does beyond its first
  // part (e.g. beyond order 3): what one path draws there never shifts the numbers of the pair's
  // main stream or of the pair's other paths, so orders and filters stay comparable number for
  // number. The path index enters through the seed (Pcg32 scrambles it with SplitMix64).
  Pcg32 for_path_extension(std::size_t pair, std::uint64_t path) const {
    return Pcg32(seed + (path + 1) * kPathSeedStep, kExtensionStreams + pass * pairs + pair);
  }
  // The pair's stream for the choice's own random decisions (the ellipsoidal roulette), apart
  // from its main stream so that they shift none of the samples' numbers.
  Pcg32 for_choice(std::size_t pair) const {
    return Pcg32(seed, kChoiceStreams + pass * pairs + pair);
  }
  static constexpr std::uint64_t kChoiceStreams = 1ull << 61;
  static constexpr std::uint64_t kExtensionStreams = 1ull << 62;
  static constexpr std::uint64_t kPathSeedStep = 0x9e3779b97f4a7c15ULL;  // 2^64 / golden ratio
};

class Estimator {
 public:
  virtual ~Estimator() = default;
  virtual const char* name() const = 0;
  virtual void render_block(const PairBlock& block, long long samples, const RandomStreams& streams,
                            double* rows) const = 0;
};

// What a factory builds an estimator from. All references outlive the estimator.
struct EstimatorInputs {
  const Scene& scene;
  const EmbreeScene& rays;
  const CaptureGeometry& geometry;
  const RenderConfig& config;
};

using EstimatorFactory = std::function<std::unique_ptr<Estimator>(const EstimatorInputs&)>;

struct EstimatorEntry {
  std::string name;
  std::string description;
  EstimatorFactory make;
};

// Every registered estimator (static registration order; sorted by name on lookup listings).
std::vector<EstimatorEntry>& estimator_registry();

struct EstimatorRegistrar {
  EstimatorRegistrar(std::string name, std::string description, EstimatorFactory make) {
    estimator_registry().push_back({std::move(name), std::move(description), std::move(make)});
  }
};

// The estimator registered as `name`; InputError listing the registered names otherwise.
std::unique_ptr<Estimator> make_estimator(const std::string& name, const EstimatorInputs& in);
std::vector<std::string> estimator_names();
// ConfigError at render.method's location when no estimator registered that name; the render
// calls it before building anything.
void require_estimator(const RenderSettings& render);

}  // namespace ellipsis

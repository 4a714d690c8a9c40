// ellipsis dataset sample DATASET.yaml (--index I -o SCENE.yaml | --count N [--first F] -o DIR)
//   [--set key.path=value]...
// Draws hidden scenes from a dataset config (datasets/dataset_sampler.h) and writes each as an
// ordinary render config. With --count, DIR/scene_NNNNN.yaml for indices F .. F+N-1. Each
// config's output.path is its own name with .h5, beside it.
#include <fmt/format.h>

#include <fstream>
#include <memory>

#include "command.h"
#include "ellipsis/datasets/dataset_sampler.h"
#include "ellipsis/io/atomic_file.h"

namespace ellipsis::app {
namespace {

struct SampleArgs {
  std::string config;
  std::string output;
  std::vector<std::string> overrides;
  long long index = -1;
  long long count = -1;
  long long first = 0;
};

void write_scene(const DatasetConfig& d, std::uint64_t index, const std::filesystem::path& path) {
  const std::filesystem::path capture = path.filename().replace_extension(".h5");
  const std::string text = sample_scene_yaml(d, index, capture);
  write_text_atomically(path, text);
  fmt::print("{}\n", path.string());
}

int run_sample(const SampleArgs& a) {
  if ((a.index >= 0) == (a.count >= 0))
    throw InputError("dataset sample: give exactly one of --index I or --count N");
  const DatasetConfig d = load_dataset_config(a.config, a.overrides);
  if (a.index >= 0) {
    write_scene(d, std::uint64_t(a.index), a.output);
    return 0;
  }
  const std::filesystem::path dir = a.output;
  std::filesystem::create_directories(dir);
  for (long long i = a.first; i < a.first + a.count; ++i)
    write_scene(d, std::uint64_t(i), dir / fmt::format("scene_{:05d}.yaml", i));
  return 0;
}

const CommandRegistrar registrar{
    "dataset", "Synthetic datasets: sample random hidden scenes as render configs", 60,
    [](CLI::App& sub) -> CommandRun {
      sub.require_subcommand(1);
      CLI::App* sample = sub.add_subcommand("sample", "Write sampled scenes as render configs");
      auto args = std::make_shared<SampleArgs>();
      sample->add_option("config", args->config, "dataset config (YAML)")
          ->required()
          ->check(CLI::ExistingFile);
      sample
          ->add_option("-o,--output", args->output,
                       "scene config (with --index) or directory (with --count)")
          ->required();
      sample->add_option("--index", args->index, "the one scene index to write")
          ->check(CLI::NonNegativeNumber);
      sample->add_option("--count", args->count, "number of scenes to write")
          ->check(CLI::NonNegativeNumber);
      sample->add_option("--first", args->first, "first index with --count (default 0)")
          ->check(CLI::NonNegativeNumber);
      sample->add_option("--set", args->overrides, "override a dataset key: key.path=value")
          ->allow_extra_args(false);
      return [args] { return run_sample(*args); };
    }};

}  // namespace
}  // namespace ellipsis::app

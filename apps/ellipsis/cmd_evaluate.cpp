// ellipsis evaluate RECON.h5 GROUND_TRUTH [-o OUT.json] [--threshold F]
// ellipsis evaluate --dataset MANIFEST.jsonl [-o DIR] [--methods bp,fbp,lct,fk,pf]
//                   [--set key=value]... [--threshold F] [--threads N] [--quiet]
// One reconstruction: depth error statistics over the ground-truth object mask and IoU of the
// thresholded MIP mask, printed and written as JSON (default: RECON with .h5 replaced by
// .eval.json). A dataset: every scene of a datasets_gen manifest reconstructed with every
// method and scored the same way, per method and scene class (recon/dataset_evaluation.h),
// written to DIR (default: evaluation/ beside the manifest).
#include <fmt/format.h>

#include <fstream>
#include <memory>
#include <sstream>

#include "command.h"
#include "ellipsis/core/error.h"
#include "ellipsis/core/parallel.h"
#include "ellipsis/io/atomic_file.h"
#include "ellipsis/io/ground_truth.h"
#include "ellipsis/recon/dataset_evaluation.h"
#include "ellipsis/recon/evaluate.h"

namespace ellipsis::app {
namespace {

struct EvaluateArgs {
  std::string recon;
  std::string ground_truth;
  std::string output;
  double threshold = 0.25;
  std::string dataset;
  std::string methods = "bp,fbp,lct,fk,pf";
  std::vector<std::string> overrides;
  int threads = 0;
  bool quiet = false;
};

int run_evaluate_one(const EvaluateArgs& a) {
  const ReconstructionFile recon = read_reconstruction(a.recon);
  const GroundTruth gt = read_ground_truth(a.ground_truth);
  EvaluationOptions opts;
  opts.mip_threshold = a.threshold;
  const EvaluationResult r = evaluate(recon, gt, opts);

  std::filesystem::path out = a.output;
  if (out.empty()) out = std::filesystem::path(a.recon).replace_extension(".eval.json");
  write_text_atomically(out, evaluation_json(r));
  fmt::print("{}", evaluation_text(r));
  fmt::print(stderr, "ellipsis evaluate: {} vs {} -> {}\n", a.recon, a.ground_truth, out.string());
  return 0;
}

int run_evaluate_dataset(const EvaluateArgs& a) {
  DatasetEvaluationOptions opts;
  opts.methods.clear();
  std::stringstream list(a.methods);
  for (std::string name; std::getline(list, name, ',');)
    if (!name.empty()) opts.methods.push_back(parse_method(name));
  opts.sets = a.overrides;
  opts.evaluation.mip_threshold = a.threshold;
  const ThreadLimit limit(a.threads);
  const bool show = progress_allowed(a.quiet);
  const DatasetEvaluation ev = evaluate_dataset(a.dataset, opts, [&](int done, int total) {
    if (show) fmt::print(stderr, "\revaluate: scene {}/{}", done, total);
  });
  if (show) fmt::print(stderr, "\n");
  const std::filesystem::path dir =
      a.output.empty() ? std::filesystem::path(a.dataset).parent_path() / "evaluation"
                       : std::filesystem::path(a.output);
  const auto written = write_dataset_evaluation(ev, dir);
  double seconds = 0.0;
  for (const SceneEvaluation& s : ev.scenes)
    for (const MethodScore& m : s.scores) seconds += m.seconds;
  fmt::print(stderr,
             "ellipsis evaluate: {} scenes x {} methods of {} in {:.1f} s ({} thread{}) -> {}\n",
             ev.scenes.size(), opts.methods.size(), a.dataset, seconds, limit.threads(),
             limit.threads() > 1 ? "s" : "", dir.string());
  for (const auto& p : written) fmt::print("{}\n", p.string());
  return 0;
}

int run_evaluate(const EvaluateArgs& a) {
  if (!a.dataset.empty()) {
    if (!a.recon.empty() || !a.ground_truth.empty())
      throw InputError("evaluate: give either RECON GROUND_TRUTH or --dataset MANIFEST, not both");
    return run_evaluate_dataset(a);
  }
  if (a.recon.empty() || a.ground_truth.empty())
    throw InputError("evaluate: needs RECON.h5 GROUND_TRUTH (or --dataset MANIFEST.jsonl)");
  return run_evaluate_one(a);
}

const CommandRegistrar registrar{
    "evaluate",
    "Compare a reconstruction (or a whole dataset, every method) with the renderer's ground truth",
    30, [](CLI::App& sub) -> CommandRun {
      auto args = std::make_shared<EvaluateArgs>();
      sub.add_option("recon", args->recon, "reconstruction file (PREFIX.h5 of reconstruct)")
          ->check(CLI::ExistingFile);
      sub.add_option("ground_truth", args->ground_truth,
                     "ground-truth file of the capture (render.gt.h5 beside render.h5)")
          ->check(CLI::ExistingFile);
      sub.add_option("--dataset", args->dataset,
                     "manifest.jsonl of a datasets_gen dataset: reconstruct and score every scene")
          ->check(CLI::ExistingFile);
      sub.add_option("-o,--output", args->output,
                     "JSON output (default: RECON.eval.json); with --dataset the output "
                     "directory (default: evaluation/ beside the manifest)");
      sub.add_option("--methods", args->methods,
                     "with --dataset: comma-separated methods (default bp,fbp,lct,fk,pf)");
      sub.add_option("--set", args->overrides,
                     "with --dataset: reconstruction option key=value for every method")
          ->allow_extra_args(false);
      sub.add_option("--threshold", args->threshold,
                     "MIP mask threshold as a fraction of the MIP maximum (default 0.25)")
          ->check(CLI::Range(0.0, 1.0));
      sub.add_option("--threads", args->threads, "with --dataset: worker threads (0 = all)")
          ->check(CLI::NonNegativeNumber);
      sub.add_flag("--quiet", args->quiet, "no progress output (the one-line summary remains)");
      return [args] { return run_evaluate(*args); };
    }};

}  // namespace
}  // namespace ellipsis::app

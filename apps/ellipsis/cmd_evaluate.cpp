// ellipsis evaluate RECON.h5 GROUND_TRUTH [-o OUT.json] [--threshold F]
// Depth error statistics over the ground-truth object mask and IoU of the thresholded MIP mask,
// printed and written as JSON (default: RECON with .h5 replaced by .eval.json).
#include <fmt/format.h>

#include <fstream>
#include <memory>

#include "command.h"
#include "ellipsis/core/error.h"
#include "ellipsis/io/atomic_file.h"
#include "ellipsis/io/ground_truth.h"
#include "ellipsis/recon/evaluate.h"

namespace ellipsis::app {
namespace {

struct EvaluateArgs {
  std::string recon;
  std::string ground_truth;
  std::string output;
  double threshold = 0.25;
};

int run_evaluate(const EvaluateArgs& a) {
  const ReconstructionFile recon = read_reconstruction(a.recon);
  const GroundTruth gt = read_ground_truth(a.ground_truth);
  EvaluationOptions opts;
  opts.mip_threshold = a.threshold;
  const EvaluationResult r = evaluate(recon, gt, opts);

  std::filesystem::path out = a.output;
  if (out.empty()) out = std::filesystem::path(a.recon).replace_extension(".eval.json");
  {
    AtomicFile file(out);
    std::ofstream f(file.temp_path());
    f << evaluation_json(r);
    f.close();
    if (!f) throw RuntimeError("cannot write " + out.string());
    file.commit();
  }
  fmt::print("{}", evaluation_text(r));
  fmt::print(stderr, "ellipsis evaluate: {} vs {} -> {}\n", a.recon, a.ground_truth, out.string());
  return 0;
}

const CommandRegistrar registrar{
    "evaluate", "Compare a reconstruction with the renderer's ground truth (depth error, IoU)", 30,
    [](CLI::App& sub) -> CommandRun {
      auto args = std::make_shared<EvaluateArgs>();
      sub.add_option("recon", args->recon, "reconstruction file (PREFIX.h5 of reconstruct)")
          ->required()
          ->check(CLI::ExistingFile);
      sub.add_option("ground_truth", args->ground_truth,
                     "ground-truth file of the capture (render.gt.h5 beside render.h5)")
          ->required()
          ->check(CLI::ExistingFile);
      sub.add_option("-o,--output", args->output, "JSON output (default: RECON.eval.json)");
      sub.add_option("--threshold", args->threshold,
                     "MIP mask threshold as a fraction of the MIP maximum (default 0.25)")
          ->check(CLI::Range(0.0, 1.0));
      return [args] { return run_evaluate(*args); };
    }};

}  // namespace
}  // namespace ellipsis::app

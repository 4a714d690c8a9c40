// The dataset evaluation's text outputs: evaluation.json, evaluation.csv and summary.md
// (dataset_evaluation.h), written atomically.
#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "ellipsis/core/error.h"
#include "ellipsis/io/atomic_file.h"
#include "ellipsis/recon/dataset_evaluation.h"

namespace ellipsis {

namespace {

// A JSON string literal (quotes, backslashes and control characters escaped).
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\')
      out += '\\', out += char(c);
    else if (c < 0x20)
      out += fmt::format("\\u{:04x}", int(c));
    else
      out += char(c);
  }
  return out + "\"";
}

// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string kinds_text(const ManifestScene& s, const char* sep) {
  std::string out;
  for (std::size_t i = 0; i < s.object_kinds.size(); ++i) out += (i ? sep : "") + s.object_kinds[i];
  return out;
}

std::string score_json(const MethodScore& s) {
  const EvaluationResult& r = s.result;
  return fmt::format(
      "{{\"object_pixels\": {}, \"recon_pixels\": {}, \"depth_median_m\": {:.9g}, "
      "\"depth_mean_m\": {:.9g}, \"depth_rmse_m\": {:.9g}, \"depth_bias_m\": {:.9g}, "
      "\"iou\": {:.9g}, \"voxel_z_m\": {:.9g}, \"window_cuts\": {}, \"seconds\": {:.4f}}}",
      r.object_pixels, r.recon_pixels, r.depth_median, r.depth_mean, r.depth_rmse, r.depth_bias,
      r.iou, r.voxel_z, s.window_cuts ? "true" : "false", s.seconds);
}

}  // namespace

std::string dataset_evaluation_json(const DatasetEvaluation& ev) {
  std::ostringstream o;
  o << "{\n  \"manifest\": " << quoted(ev.manifest.string()) << ",\n  \"methods\": [";
  for (std::size_t i = 0; i < ev.options.methods.size(); ++i)
    o << (i ? ", " : "") << quoted(method_name(ev.options.methods[i]));
  o << "],\n  \"sets\": [";
  for (std::size_t i = 0; i < ev.options.sets.size(); ++i)
    o << (i ? ", " : "") << quoted(ev.options.sets[i]);
  o << fmt::format("],\n  \"mip_threshold\": {:.9g},\n  \"scenes\": [\n",
                   ev.options.evaluation.mip_threshold);
  for (std::size_t i = 0; i < ev.scenes.size(); ++i) {
    const SceneEvaluation& s = ev.scenes[i];
    o << "    {\"scene_id\": " << quoted(s.scene.scene_id)
      << ", \"split\": " << quoted(s.scene.split) << ", \"object_kinds\": [";
    for (std::size_t k = 0; k < s.scene.object_kinds.size(); ++k)
      o << (k ? ", " : "") << quoted(s.scene.object_kinds[k]);
    o << "], \"groups\": [";
    const std::vector<std::string> groups = scene_groups(s.scene);
    for (std::size_t k = 0; k < groups.size(); ++k) o << (k ? ", " : "") << quoted(groups[k]);
    o << "],\n     \"results\": {";
    for (std::size_t m = 0; m < s.scores.size(); ++m)
      o << (m ? ",\n                 " : "") << quoted(method_name(s.scores[m].method)) << ": "
        << score_json(s.scores[m]);
    o << "}}" << (i + 1 < ev.scenes.size() ? "," : "") << "\n";
  }
  o << "  ],\n  \"groups\": [\n";
  for (std::size_t i = 0; i < ev.groups.size(); ++i) {
    const GroupRow& g = ev.groups[i];
    o << fmt::format(
        "    {{\"group\": {}, \"method\": {}, \"scenes\": {}, \"mean_depth_median_m\": {:.9g}, "
        "\"median_depth_median_m\": {:.9g}, \"mean_depth_rmse_m\": {:.9g}, "
        "\"mean_depth_bias_m\": {:.9g}, \"mean_iou\": {:.9g}}}{}\n",
        quoted(g.group), quoted(method_name(g.method)), g.scenes, g.mean_depth_median,
        g.median_depth_median, g.mean_depth_rmse, g.mean_depth_bias, g.mean_iou,
        i + 1 < ev.groups.size() ? "," : "");
  }
  o << "  ]\n}\n";
  return o.str();
}

std::string dataset_evaluation_csv(const DatasetEvaluation& ev) {
  std::ostringstream o;
  o << "scene_id,split,objects,object_kinds,method,object_pixels,recon_pixels,depth_median_m,"
       "depth_mean_m,depth_rmse_m,depth_bias_m,iou,voxel_z_m,window_cuts,seconds\n";
  for (const SceneEvaluation& s : ev.scenes)
    for (const MethodScore& m : s.scores) {
      const EvaluationResult& r = m.result;
      o << fmt::format("{},{},{},{},{},{},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{:.4f}\n",
                       csv_field(s.scene.scene_id), csv_field(s.scene.split),
                       s.scene.object_kinds.size(), csv_field(kinds_text(s.scene, "+")),
                       method_name(m.method), r.object_pixels, r.recon_pixels, r.depth_median,
                       r.depth_mean, r.depth_rmse, r.depth_bias, r.iou, r.voxel_z,
                       m.window_cuts ? 1 : 0, m.seconds);
    }
  return o.str();
}

std::string dataset_evaluation_markdown(const DatasetEvaluation& ev) {
  std::ostringstream o;
  o << "# Dataset evaluation\n\n"
    << fmt::format("Manifest `{}`: {} scenes, methods", ev.manifest.string(), ev.scenes.size());
  for (Method m : ev.options.methods) o << " " << method_name(m);
  o << " with default options for the capture format";
  for (const std::string& s : ev.options.sets) o << ", `--set " << s << "`";
  o << fmt::format(
      ". Depth error over the ground-truth object mask, IoU of the MIP mask (MIP >= {:.2f} of its "
      "maximum) with it. Groups: all scenes, by object count (`objects=N`), by object kind "
      "(`kind=K`; a scene counts under every kind it holds).\n\n",
      ev.options.evaluation.mip_threshold);
  o << "| group | method | scenes | median depth error, mean (cm) | median depth error, median "
       "(cm) | RMSE, mean (cm) | bias, mean (cm) | IoU, mean |\n"
    << "|---|---|---|---|---|---|---|---|\n";
  for (const GroupRow& g : ev.groups)
    o << fmt::format("| {} | {} | {} | {:.2f} | {:.2f} | {:.2f} | {:+.2f} | {:.3f} |\n", g.group,
                     method_name(g.method), g.scenes, 100 * g.mean_depth_median,
                     100 * g.median_depth_median, 100 * g.mean_depth_rmse, 100 * g.mean_depth_bias,
                     g.mean_iou);
  int cut = 0;
  for (const SceneEvaluation& s : ev.scenes)
    for (const MethodScore& m : s.scores) cut += m.window_cuts;
  if (cut > 0)
    o << fmt::format("\n{} reconstructions had their time window cut by the options.\n", cut);
  return o.str();
}

std::vector<std::filesystem::path> write_dataset_evaluation(const DatasetEvaluation& ev,
                                                            const std::filesystem::path& dir) {
  const std::vector<std::filesystem::path> paths{dir / "evaluation.json", dir / "evaluation.csv",
                                                 dir / "summary.md", dir / "evaluation.png"};
  write_text_atomically(paths[0], dataset_evaluation_json(ev));
  write_text_atomically(paths[1], dataset_evaluation_csv(ev));
  write_text_atomically(paths[2], dataset_evaluation_markdown(ev));
  write_dataset_evaluation_plot(ev, paths[3]);
  return paths;
}

}  // namespace ellipsis

// Typed reconstruction options: per-format defaults, then the `--set key=value` overrides read
// through the config layer (so that unknown keys and bad values are located ConfigErrors).
#include <string>
#include <vector>

#include "ellipsis/core/error.h"
#include "ellipsis/recon/reconstruct.h"

namespace ellipsis {

Method parse_method(const std::string& name) {
  if (name == "bp") return Method::Backprojection;
  if (name == "fbp") return Method::FilteredBackprojection;
  if (name == "lct") return Method::Lct;
  if (name == "fk") return Method::FK;
  if (name == "pf") return Method::Phasor;
  throw InputError("unknown reconstruction method '" + name + "' (valid: bp, fbp, lct, fk, pf)");
}

std::string method_name(Method method) {
  switch (method) {
    case Method::Backprojection:
      return "bp";
    case Method::FilteredBackprojection:
      return "fbp";
    case Method::Lct:
      return "lct";
    case Method::FK:
      return "fk";
    case Method::Phasor:
      return "pf";
  }
  return "?";
}

ReconstructionOptions default_reconstruction_options(Method method,
                                                     const std::string& source_format) {
  ReconstructionOptions opts;
  opts.method = method;
  opts.preprocess = default_preprocess_options(source_format);
  // The Stanford scenes are retroreflective: intensity falls as 1/r^2, not 1/r^4 (the LCT demo
  // weights by z^2 for them).
  opts.bp.falloff = source_format == "stanford" ? Falloff::R2 : Falloff::R4;
  // Their 16 ps bins resolve depth to 2.4 mm; at 64 depth voxels (19 mm) the filtered
  // backprojection of the LCT letters is striped and unreadable, at 256 (4.8 mm) it is clean.
  if (source_format == "stanford") opts.volume.resolution = {64, 64, 256};
  opts.lct = default_lct_options(source_format);
  opts.fk = default_fk_options(source_format);
  opts.pf = default_phasor_options(source_format);
  return opts;
}

void parse_reconstruction_options(const ConfigNode& root, ReconstructionOptions& opts) {
  // One section per option struct (method sections: bp, fbp, lct, fk, pf).
  parse_preprocess_options(root.child("preprocess"), opts.preprocess);
  parse_volume_grid_options(root.child("volume"), opts.volume);
  parse_backprojection_options(root.child("bp"), opts.bp);
  parse_laplacian_filter_options(root.child("fbp"), opts.fbp);
  parse_lct_options(root.child("lct"), opts.lct);
  parse_fk_options(root.child("fk"), opts.fk);
  parse_phasor_options(root.child("pf"), opts.pf);
  root.reject_unread_keys();
}

ReconstructionOptions reconstruction_options_from_sets(const std::vector<std::string>& sets,
                                                       Method method,
                                                       const std::string& source_format) {
  ReconstructionOptions opts = default_reconstruction_options(method, source_format);
  auto doc = ConfigDocument::load_string("", "--set");
  for (const std::string& s : sets) doc->apply_override(s);
  parse_reconstruction_options(ConfigNode::root(doc), opts);
  return opts;
}

}  // namespace ellipsis

#include "ellipsis/recon/reconstruct.h"

#include "ellipsis/core/error.h"

namespace ellipsis {

Volume reconstruct_preprocessed(const Capture& capture, const ReconstructionOptions& opts) {
  switch (opts.method) {
    case Method::Backprojection: {
      Volume v = make_volume_grid(capture, opts.volume);
      backproject(capture, opts.bp, v);
      return v;
    }
    case Method::FilteredBackprojection: {
      Volume v = make_volume_grid(capture, opts.volume);
      backproject(capture, opts.bp, v);
      laplacian_filter(v, opts.fbp);
      return v;
    }
    case Method::Lct:
      return lct_reconstruct(capture, opts.lct);
    case Method::FK:
      return fk_reconstruct(capture, opts.fk);
    case Method::Phasor:
      return phasor_reconstruct(capture, opts.pf);
  }
  throw InputError("reconstruction method '" + method_name(opts.method) +
                   "' is not available in this build");
}

Volume reconstruct(const Capture& capture, const ReconstructionOptions& opts) {
  return reconstruct_preprocessed(preprocess(capture, opts.preprocess), opts);
}

}  // namespace ellipsis

// Paths of order n > 3 for render.method: ellipsoidal (docs/path_orders.md "The ellipsoidal
// estimator and longer paths"): the prefix/suffix construction of Pediredla et al. 2019.
//
// Per sample of a pair (l, s): a prefix walk from the laser spot l and a suffix walk from the
// sensor spot s, each up to n_max - 2 vertices: the first drawn by area on the hidden scene (a
// per-spot triangle table, so no draw leaves the scene), the others by the cosine-weighted
// steps of render/path_walk.h (no roulette: every vertex has a known density). A path of order n, l = v0 -> v1 -> ... -> v_{n-2} -> v_{n-1} = s, is then built by
// n strategies:
//   - a connection at c (1 <= c <= n - 2): prefix v1..v_{c-1} (length t1), suffix
//     v_{c+1}..v_{n-2} (length t2), and v_c on the spheroid with foci v_{c-1}, v_{c+1} and
//     major axis tau = t - t1 - t2, drawn by render/ellipsoidal_connection.h in every bin of the
//     film the spheroid reaches (so every such sample lands in its bin);
//   - the two end splits: the whole prefix joined to s by one segment, or the whole suffix
//     joined to l (next-event estimation, as render.method: pathtrace does): they land in
//     whatever bin their length falls in.
// Every strategy draws one sample per pair sample (per bin for the connections), so the balance
// heuristic gives each sample the contribution f(path) / sum_s p_s(path), the sum over the
// strategies that CAN produce the path: a connection vertex on the relay wall (wall.interreflect)
// is never produced by a connection, and each p_s is evaluated exactly (walk step densities, the
// connection's own pdf with the same importances). The weights sum to one wherever f > 0, so
// the estimate is unbiased (the seed's code also counts strategies that cannot produce the path
// and comes out low). The end splits keep the variance finite where two hidden vertices come
// close (a corner's edge, where the segment factor cos cos / d^2 of the connection strategies
// is not in their density but is in the walk's).
#pragma once

#include <memory>

#include "ellipsis/render/ellipsoidal_connection.h"
#include "ellipsis/render/estimator.h"

namespace ellipsis {

class LongerPaths {
 public:
  virtual ~LongerPaths() = default;
  // Adds the sum over `samples` pair samples of the estimates of orders max(4, min_order) to
  // max_order to `row`, the pair's whole row (order n at (n - min_order) * bins), drawing from
  // the pair's extension streams only (so order 3 and every other order keep their numbers).
  virtual void render_pair(std::size_t pair, long long samples, const RandomStreams& streams,
                           double* row) const = 0;
};

// Null when no order above 3 is recorded or the scene cannot interreflect
// (render/interreflection.h): those orders stay exactly 0 and nothing is sampled.
std::unique_ptr<LongerPaths> make_ellipsoidal_paths(const EstimatorInputs& in,
                                                    const ConnectionMesh& mesh);

}  // namespace ellipsis

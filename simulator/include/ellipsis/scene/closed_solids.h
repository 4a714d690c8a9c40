// Which triangles bound a solid, and on which side: the fact behind the back-face rule of the
// ellipsoidal estimator (render/ellipsoidal.cpp, docs/rendering.md "Back faces of solids").
//
// A connected component of one object's triangles (vertices welded by position, components
// joined across shared edges) is closed when every edge is shared by exactly two of its
// triangles, which traverse it in opposite directions (a consistently oriented 2-manifold
// without boundary). Its orientation is the sign of its enclosed volume
//     V = 1/6 sum_faces p0 . (p1 x p2)
// (divergence theorem), positive when the normals (p1 - p0) x (p2 - p0) point out of it.
//
// Why it matters: for a closed component that does not cross itself, the winding number w of the
// oriented component (normals flipped where V < 0) is 1 inside and 0 outside, so the sum over
// all closed components is >= 0 everywhere, 0 outside every one, and it rises by exactly 1 from
// a face's outer side to its inner side. A point x on a face seen from a point l strictly on the
// face's inner side of its plane is therefore occluded whenever l lies outside every closed
// component (w(l) = 0, while w >= 1 just behind x along the segment, which must cross a surface
// to get back to 0). Every wall spot is such a point: the scene lies in z > 0
// (scene/scene.h), the wall is z = 0. Self-crossing components are not detected; the rule is
// one of render.visibility_shortcuts (off: no face is skipped).
#pragma once

#include <cstdint>
#include <vector>

#include "ellipsis/scene/scene.h"

namespace ellipsis {

// Per face of `scene`: +1 where it belongs to a closed component whose normals point out of the
// solid it bounds, -1 where they point in, 0 where its component is open (or encloses no
// volume).
std::vector<std::int8_t> closed_solid_sides(const Scene& scene);

}  // namespace ellipsis

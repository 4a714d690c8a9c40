// Loading OBJ and PLY meshes through assimp (Debian's libassimp), with our own validation:
// a missing file, a file with no faces, NaN/Inf vertices or out-of-range indices is an
// InputError naming the mesh file and the config entry that asked for it.
#pragma once

#include <filesystem>

#include "ellipsis/core/error.h"
#include "ellipsis/scene/triangle_mesh.h"

namespace ellipsis {

// `requested_by` is the config location of the object (for the error message).
TriangleMesh load_mesh(const std::filesystem::path& path, const SourceLocation& requested_by);

}  // namespace ellipsis

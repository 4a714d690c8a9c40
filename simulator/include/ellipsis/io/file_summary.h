// What `ellipsis info FILE` prints: a summary of any file ellipsis writes or reads, recognised
// from its content: a capture (tal layout, Zaragoza layout, Stanford .mat: capture_summary), a
// ground-truth sidecar (depth, normal, x, y) or a reconstruction file (volume, x, y, z, mip,
// depth; CONVENTIONS.md "Output: reconstruction file").
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace ellipsis {

// Throws InputError naming the file when it is missing, unreadable or of no known kind.
std::string file_summary(const std::filesystem::path& path);

// Names of the root group's members of an HDF5 file, in name order (InputError if not HDF5).
std::vector<std::string> hdf5_root_keys(const std::filesystem::path& path);

}  // namespace ellipsis

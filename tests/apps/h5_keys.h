// The names at the root of an HDF5 file, read with the HDF5 C API directly (independently of our
// readers): the CLI tests check a written capture's exact key set with it.
#pragma once

#include <hdf5.h>

#include <filesystem>
#include <set>
#include <string>

namespace ellipsis::test {

// Empty when the file cannot be opened.
inline std::set<std::string> root_keys(const std::filesystem::path& p) {
  std::set<std::string> keys;
  const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return keys;
  H5Literate(
      f, H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
        static_cast<std::set<std::string>*>(out)->insert(name);
        return 0;
      },
      &keys);
  H5Fclose(f);
  return keys;
}

}  // namespace ellipsis::test

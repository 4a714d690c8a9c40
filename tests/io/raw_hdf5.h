// Raw HDF5 C API helpers for the io tests: build files key by key (as other tools would write
// them) and inspect what our writers put on disk, independently of our reader.
#pragma once

#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace ellipsis::test {

class RawH5 {
 public:
  static RawH5 create(const std::filesystem::path& p) {
    return RawH5(H5Fcreate(p.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  }
  static RawH5 open(const std::filesystem::path& p) {
    return RawH5(H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  }
  RawH5(RawH5&& o) noexcept : m_file(o.m_file) { o.m_file = -1; }
  ~RawH5() {
    if (m_file >= 0) H5Fclose(m_file);
  }
  hid_t id() const { return m_file; }

  template <typename T>
  void write(const std::string& key, hid_t type, const std::vector<hsize_t>& dims,
             const std::vector<T>& data) {
    hid_t space = dims.empty() ? H5Screate(H5S_SCALAR)
                               : H5Screate_simple(int(dims.size()), dims.data(), nullptr);
    hid_t d = H5Dcreate2(m_file, key.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
    H5Dclose(d);
    H5Sclose(space);
  }
  void floats(const std::string& key, const std::vector<hsize_t>& dims,
              const std::vector<float>& v) {
    write(key, H5T_NATIVE_FLOAT, dims, v);
  }
  void doubles(const std::string& key, const std::vector<hsize_t>& dims,
               const std::vector<double>& v) {
    write(key, H5T_NATIVE_DOUBLE, dims, v);
  }
  void int64s(const std::string& key, const std::vector<hsize_t>& dims,
              const std::vector<std::int64_t>& v) {
    write(key, H5T_NATIVE_INT64, dims, v);
  }
  // h5py.Empty(float): a dataset with a null dataspace (what tal writes for None).
  void empty(const std::string& key) {
    hid_t space = H5Screate(H5S_NULL);
    hid_t d = H5Dcreate2(m_file, key.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT,
                         H5P_DEFAULT);
    H5Dclose(d);
    H5Sclose(space);
  }
  void enum_int(const std::string& key, const std::vector<std::pair<std::string, int>>& members,
                int value, const std::vector<hsize_t>& dims) {
    hid_t t = H5Tenum_create(H5T_NATIVE_INT);
    for (const auto& [n, v] : members) H5Tenum_insert(t, n.c_str(), &v);
    write(key, t, dims, std::vector<int>{value});
    H5Tclose(t);
  }
  void boolean(const std::string& key, bool value) {
    hid_t t = H5Tenum_create(H5T_NATIVE_INT8);
    const std::int8_t f = 0, tr = 1;
    H5Tenum_insert(t, "FALSE", &f);
    H5Tenum_insert(t, "TRUE", &tr);
    write(key, t, {}, std::vector<std::int8_t>{std::int8_t(value ? 1 : 0)});
    H5Tclose(t);
  }
  void vlen_string(const std::string& key, const std::string& value) {
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    write(key, t, {}, std::vector<const char*>{value.c_str()});
    H5Tclose(t);
  }

  // Inspection.
  bool has(const std::string& key) const { return H5Lexists(m_file, key.c_str(), H5P_DEFAULT) > 0; }
  std::vector<hsize_t> dims(const std::string& key) const {
    hid_t d = H5Dopen2(m_file, key.c_str(), H5P_DEFAULT);
    hid_t s = H5Dget_space(d);
    std::vector<hsize_t> out(std::size_t(std::max(0, H5Sget_simple_extent_ndims(s))));
    H5Sget_simple_extent_dims(s, out.data(), nullptr);
    H5Sclose(s);
    H5Dclose(d);
    return out;
  }
  H5S_class_t space_class(const std::string& key) const {
    hid_t d = H5Dopen2(m_file, key.c_str(), H5P_DEFAULT);
    hid_t s = H5Dget_space(d);
    const H5S_class_t c = H5Sget_simple_extent_type(s);
    H5Sclose(s);
    H5Dclose(d);
    return c;
  }
  // The file datatype of a dataset (caller closes it).
  hid_t type(const std::string& key) const {
    hid_t d = H5Dopen2(m_file, key.c_str(), H5P_DEFAULT);
    hid_t t = H5Dget_type(d);
    H5Dclose(d);
    return t;
  }
  std::vector<float> read_floats(const std::string& key) const {
    hid_t d = H5Dopen2(m_file, key.c_str(), H5P_DEFAULT);
    hid_t s = H5Dget_space(d);
    std::vector<float> out(std::size_t(H5Sget_simple_extent_npoints(s)));
    H5Dread(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
    H5Sclose(s);
    H5Dclose(d);
    return out;
  }

 private:
  explicit RawH5(hid_t f) : m_file(f) {}
  hid_t m_file;
};

}  // namespace ellipsis::test

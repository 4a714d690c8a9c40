#include "capture_builder.h"

#include <hdf5.h>
#include <matio.h>

#include <array>
#include <cstring>
#include <string>

namespace ellipsis::fuzz {

namespace {

// Every root name the tal, Zaragoza and Stanford readers look up, and one they do not.
const std::array<const char*, 37> kNames = {
    "H", "H_format", "sensor_xyz", "laser_xyz", "sensor_grid_xyz", "laser_grid_xyz",
    "sensor_grid_normals", "laser_grid_normals", "sensor_grid_format", "laser_grid_format",
    "volume_format", "delta_t", "t_start", "t_accounts_first_and_last_bounces", "scene_info",
    "data", "deltaT", "t0", "t", "isConfocal", "cameraPosition", "cameraGridPositions",
    "cameraGridNormals", "cameraGridPoints", "cameraGridSize", "laserPosition",
    "laserGridPositions", "laserGridNormals", "laserGridPoints", "laserGridSize",
    "hiddenVolumePosition", "hiddenVolumeRotation", "hiddenVolumeSize", "rect_data", "width",
    "bin_resolution", "unknown_key"};

enum Type : std::uint8_t { F32, F64, I32, I64, EnumInt, BoolInt8, VlenString, NullSpace, kTypes };

struct Cursor {
  const std::uint8_t* p;
  std::size_t n;
  bool empty() const { return n == 0; }
  std::uint8_t byte() {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
  void bytes(void* out, std::size_t count) {
    if (count == 0) return;  // `out` may be null then (an empty vector's data())
    const std::size_t k = std::min(count, n);
    if (k > 0) std::memcpy(out, p, k);  // memcpy's pointers must be valid even for 0 bytes
    std::memset(static_cast<char*>(out) + k, 0, count - k);
    p += k;
    n -= k;
  }
};

std::size_t type_size(Type t) {
  switch (t) {
    case F32: case I32: case EnumInt: case NullSpace: return 4;
    case F64: case I64: return 8;
    case BoolInt8: return 1;
    default: return 0;
  }
}

hid_t make_type(Type t) {
  switch (t) {
    case F32: case NullSpace: return H5Tcopy(H5T_IEEE_F32LE);
    case F64: return H5Tcopy(H5T_IEEE_F64LE);
    case I32: return H5Tcopy(H5T_STD_I32LE);
    case I64: return H5Tcopy(H5T_STD_I64LE);
    case EnumInt: {
      const hid_t e = H5Tenum_create(H5T_NATIVE_INT);
      const char* names[] = {"UNKNOWN", "A", "B", "C", "D"};
      for (int v = 0; v < 5; ++v) H5Tenum_insert(e, names[v], &v);
      return e;
    }
    case BoolInt8: {
      const hid_t e = H5Tenum_create(H5T_NATIVE_INT8);
      const std::int8_t f = 0, t1 = 1;
      H5Tenum_insert(e, "FALSE", &f);
      H5Tenum_insert(e, "TRUE", &t1);
      return e;
    }
    case VlenString: {
      const hid_t s = H5Tcopy(H5T_C_S1);
      H5Tset_size(s, H5T_VARIABLE);
      H5Tset_cset(s, H5T_CSET_UTF8);
      return s;
    }
    default: return -1;
  }
}

bool build_hdf5(Cursor c, const std::filesystem::path& path) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) return false;
  for (int record = 0; record < 40 && !c.empty(); ++record) {
    const char* name = kNames[c.byte() % kNames.size()];
    const Type type = Type(c.byte() % kTypes);
    const int rank = type == VlenString ? 0 : c.byte() % 6;
    std::vector<hsize_t> dims(rank);
    std::size_t count = 1;
    for (hsize_t& d : dims) {
      d = c.byte() % 65;
      count *= std::size_t(d);
    }
    if (H5Lexists(file, name, H5P_DEFAULT) > 0) continue;
    const hid_t space = type == NullSpace ? H5Screate(H5S_NULL)
                        : rank == 0       ? H5Screate(H5S_SCALAR)
                                          : H5Screate_simple(rank, dims.data(), nullptr);
    const hid_t dtype = make_type(type);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    const bool claim_only = count > kMaxElements;
    if (claim_only) {
      std::vector<hsize_t> chunk(rank, 1);
      H5Pset_chunk(dcpl, rank, chunk.data());
    }
    const hid_t dset = H5Dcreate2(file, name, dtype, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    if (dset >= 0 && !claim_only && type != NullSpace) {
      if (type == VlenString) {
        std::string text(c.byte(), '\0');
        c.bytes(text.data(), text.size());
        const char* ptr = text.c_str();
        H5Dwrite(dset, dtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, &ptr);
      } else {
        std::vector<unsigned char> values(count * type_size(type));
        c.bytes(values.data(), values.size());
        // Native little-endian memory types of the same layout.
        const hid_t mem = type == EnumInt || type == BoolInt8 ? H5Tcopy(dtype)
                          : type == F32                       ? H5Tcopy(H5T_NATIVE_FLOAT)
                          : type == F64                       ? H5Tcopy(H5T_NATIVE_DOUBLE)
                          : type == I32                       ? H5Tcopy(H5T_NATIVE_INT32)
                                                              : H5Tcopy(H5T_NATIVE_INT64);
        if (!values.empty()) H5Dwrite(dset, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
        H5Tclose(mem);
      }
    }
    if (dset >= 0) H5Dclose(dset);
    H5Pclose(dcpl);
    H5Tclose(dtype);
    H5Sclose(space);
  }
  return H5Fclose(file) >= 0;
}

const std::array<const char*, 4> kMatNames = {"rect_data", "width", "bin_resolution", "other"};

bool build_mat(Cursor c, const std::filesystem::path& path) {
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
  if (!mat) return false;
  for (int record = 0; record < 8 && !c.empty(); ++record) {
    const char* name = kMatNames[c.byte() % kMatNames.size()];
    const int cls = c.byte() % 4;
    const int rank = 2 + c.byte() % 3;
    std::vector<std::size_t> dims(rank);
    std::size_t count = 1;
    for (std::size_t& d : dims) {
      d = c.byte() % 33;
      count *= d;
    }
    if (count > kMaxElements) continue;
    const matio_classes classes[] = {MAT_C_DOUBLE, MAT_C_SINGLE, MAT_C_INT32, MAT_C_UINT8};
    const matio_types types[] = {MAT_T_DOUBLE, MAT_T_SINGLE, MAT_T_INT32, MAT_T_UINT8};
    const std::size_t sizes[] = {8, 4, 4, 1};
    std::vector<unsigned char> values(count * sizes[cls]);
    c.bytes(values.data(), values.size());
    matvar_t* v = Mat_VarCreate(name, classes[cls], types[cls], rank, dims.data(), values.data(),
                                MAT_F_DONT_COPY_DATA);
    if (v) {
      Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE);
      Mat_VarFree(v);
    }
  }
  return Mat_Close(mat) == 0;
}

}  // namespace

bool build_capture_file(const std::uint8_t* data, std::size_t size,
                        const std::filesystem::path& path) {
  if (size == 0) return false;
  const Cursor c{data + 1, size - 1};
  return data[0] % 2 == 0 ? build_hdf5(c, path) : build_mat(c, path);
}

std::vector<std::uint8_t> describe_hdf5_file(const std::filesystem::path& path) {
  std::vector<std::uint8_t> out = {0};
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) return out;
  for (std::size_t k = 0; k < kNames.size(); ++k) {
    if (H5Lexists(file, kNames[k], H5P_DEFAULT) <= 0) continue;
    const hid_t dset = H5Dopen2(file, kNames[k], H5P_DEFAULT);
    const hid_t dtype = H5Dget_type(dset), space = H5Dget_space(dset);
    const H5T_class_t cls = H5Tget_class(dtype);
    const std::size_t tsize = H5Tget_size(dtype);
    Type type = F32;
    if (H5Sget_simple_extent_type(space) == H5S_NULL) type = NullSpace;
    else if (cls == H5T_STRING) type = VlenString;
    else if (cls == H5T_ENUM) type = tsize == 1 ? BoolInt8 : EnumInt;
    else if (cls == H5T_FLOAT) type = tsize == 8 ? F64 : F32;
    else if (cls == H5T_INTEGER) type = tsize == 8 ? I64 : I32;
    const int rank = H5Sget_simple_extent_ndims(space);
    std::vector<hsize_t> dims(std::max(rank, 0));
    if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    out.push_back(std::uint8_t(k));
    out.push_back(type);
    if (type != VlenString) {
      out.push_back(std::uint8_t(std::max(rank, 0)));
      for (hsize_t d : dims) out.push_back(std::uint8_t(std::min<hsize_t>(d, 64)));
    }
    std::size_t count = 1;
    for (hsize_t d : dims) count *= std::size_t(std::min<hsize_t>(d, 64));
    if (type == VlenString) {
      const hid_t mem = make_type(VlenString);
      char* ptr = nullptr;
      H5Dread(dset, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, &ptr);
      const std::string text = ptr ? std::string(ptr).substr(0, 255) : std::string();
      out.push_back(std::uint8_t(text.size()));
      out.insert(out.end(), text.begin(), text.end());
      H5free_memory(ptr);
      H5Tclose(mem);
    } else if (type != NullSpace && count > 0 && dims.size() == std::size_t(std::max(rank, 0))) {
      bool clipped = false;
      for (hsize_t d : dims) clipped |= d > 64;
      std::vector<unsigned char> values(count * type_size(type), 0);
      if (!clipped) {
        const hid_t mem = H5Tget_native_type(dtype, H5T_DIR_ASCEND);
        H5Dread(dset, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
        H5Tclose(mem);
      }
      out.insert(out.end(), values.begin(), values.end());
    }
    H5Sclose(space);
    H5Tclose(dtype);
    H5Dclose(dset);
  }
  H5Fclose(file);
  return out;
}

std::vector<std::uint8_t> describe_stanford(int n, int bins, const std::vector<double>& rect,
                                            double width, double bin_resolution) {
  std::vector<std::uint8_t> out = {1};
  auto put_doubles = [&](std::uint8_t name, std::vector<std::uint8_t> dims, const double* v,
                         std::size_t count) {
    out.push_back(name);
    out.push_back(0);  // double
    out.push_back(std::uint8_t(dims.size() - 2));
    out.insert(out.end(), dims.begin(), dims.end());
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(v);
    out.insert(out.end(), bytes, bytes + count * sizeof(double));
  };
  put_doubles(0, {std::uint8_t(n), std::uint8_t(n), std::uint8_t(bins)}, rect.data(), rect.size());
  put_doubles(1, {1, 1}, &width, 1);
  put_doubles(2, {1, 1}, &bin_resolution, 1);
  return out;
}

}  // namespace ellipsis::fuzz

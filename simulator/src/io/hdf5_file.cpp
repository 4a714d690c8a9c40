#include "ellipsis/io/hdf5_file.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>

#include "ellipsis/core/error.h"
#include "ellipsis/io/finite_check.h"

namespace ellipsis::h5 {

Id& Id::operator=(Id&& o) noexcept {
  if (this != &o) {
    reset();
    m_id = std::exchange(o.m_id, -1);
    m_close = o.m_close;
  }
  return *this;
}

herr_t Id::reset() {
  herr_t status = 0;
  if (m_id >= 0 && m_close) status = m_close(m_id);
  m_id = -1;
  return status;
}

QuietErrors::QuietErrors() {
  H5Eget_auto2(H5E_DEFAULT, &m_func, &m_data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

QuietErrors::~QuietErrors() {
  H5Eset_auto2(H5E_DEFAULT, m_func, m_data);
}

bool has_hdf5_signature(const std::filesystem::path& path) {
  static constexpr std::array<unsigned char, 8> kSignature = {0x89, 'H',  'D',  'F',
                                                              '\r', '\n', 0x1a, '\n'};
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::array<char, 8> buf{};
  for (std::uint64_t offset = 0; offset < (std::uint64_t(1) << 30);
       offset = offset == 0 ? 512 : offset * 2) {
    in.seekg(std::streamoff(offset));
    if (!in.read(buf.data(), buf.size())) return false;
    if (std::memcmp(buf.data(), kSignature.data(), kSignature.size()) == 0) return true;
  }
  return false;
}

namespace {
herr_t innermost_walker(unsigned n, const H5E_error2_t* err, void* client) {
  if (n == 0 && err->desc) *static_cast<std::string*>(client) = err->desc;
  return 0;
}

std::size_t element_count(const std::vector<hsize_t>& dims) {
  std::size_t n = 1;
  for (hsize_t d : dims) n *= std::size_t(d);
  return n;
}
}  // namespace

std::string innermost_error() {
  std::string desc;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost_walker, &desc);
  return desc;
}

std::vector<hsize_t> chunk_dims(const std::vector<hsize_t>& dims, std::size_t element_bytes) {
  std::vector<hsize_t> chunk = dims;
  for (hsize_t& c : chunk) c = std::max<hsize_t>(c, 1);
  // Halve the leading axis that is still > 1 until the chunk fits (at most ~64 halvings per
  // axis); a chunk of one element per leading axis is always small for our arrays.
  for (std::size_t axis = 0; axis < chunk.size(); ++axis)
    while (chunk[axis] > 1 && element_count(chunk) * element_bytes > kChunkBytes)
      chunk[axis] = (chunk[axis] + 1) / 2;
  return chunk;
}

// ---------------------------------------------------------------------------------------------
// Writer

Writer::Writer(const AtomicFile& file) : Writer(file.temp_path()) {
  m_shown = file.target();
}

Writer::Writer(std::filesystem::path path) : m_path(std::move(path)), m_shown(m_path) {
  // Strong close degree: H5Fclose really closes (and flushes) the file, so the rename that
  // follows never publishes a half-written file.
  Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (!fapl.valid() || H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG) < 0)
    fail("cannot set up file access");
  // The 1.8 file format: version-2 superblock and object headers, each with a checksum (the
  // 1.6 format HDF5 writes by default has none). Readable by HDF5 1.8 and later (h5py, MATLAB).
  if (H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18) < 0)
    fail("cannot select the HDF5 1.8 file format");
  m_file = Id(H5Fcreate(m_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose);
  if (!m_file.valid()) fail("cannot create the file");
}

void Writer::fail(const std::string& what) const {
  const std::string cause = innermost_error();
  throw RuntimeError(fmt::format("cannot write HDF5 file '{}': {}{}", m_shown.string(), what,
                                 cause.empty() ? "" : " (HDF5: " + cause + ")"));
}

void Writer::dataset(const std::string& key, hid_t mem_type, hid_t file_type,
                     const std::vector<hsize_t>& dims, const void* data) {
  Id space(dims.empty() ? H5Screate(H5S_SCALAR)
                        : H5Screate_simple(int(dims.size()), dims.data(), nullptr),
           H5Sclose);
  if (!space.valid()) fail(fmt::format("cannot create the dataspace of '{}'", key));
  // Arrays: chunked with the Fletcher32 checksum filter. Scalars cannot be chunked: they are
  // stored compact, in the dataset's object header, which the 1.8 format checksums.
  Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!dcpl.valid()) fail(fmt::format("cannot create the properties of '{}'", key));
  if (dims.empty()) {
    if (H5Pset_layout(dcpl.get(), H5D_COMPACT) < 0)
      fail(fmt::format("cannot store '{}' compact", key));
  } else if (element_count(dims) > 0) {
    const std::vector<hsize_t> chunk = chunk_dims(dims, H5Tget_size(file_type));
    if (H5Pset_chunk(dcpl.get(), int(chunk.size()), chunk.data()) < 0 ||
        H5Pset_fletcher32(dcpl.get()) < 0)
      fail(fmt::format("cannot set up the checksummed chunks of '{}'", key));
  }
  Id dset(H5Dcreate2(m_file.get(), key.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl.get(),
                     H5P_DEFAULT),
          H5Dclose);
  if (!dset.valid()) fail(fmt::format("cannot create dataset '{}'", key));
  if (H5Dwrite(dset.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail(fmt::format("cannot write dataset '{}'", key));
  if (dset.reset() < 0) fail(fmt::format("cannot close dataset '{}'", key));
}

void Writer::floats(const std::string& key, const std::vector<hsize_t>& dims, const float* data) {
  require_finite(data, element_count(dims), {dims.begin(), dims.end()}, m_shown, key);
  dataset(key, H5T_NATIVE_FLOAT, H5T_IEEE_F32LE, dims, data);
}

void Writer::doubles(const std::string& key, const std::vector<hsize_t>& dims, const double* data) {
  require_finite(data, element_count(dims), {dims.begin(), dims.end()}, m_shown, key);
  dataset(key, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, dims, data);
}

void Writer::ints(const std::string& key, const std::vector<hsize_t>& dims,
                  const std::int32_t* data) {
  dataset(key, H5T_NATIVE_INT32, H5T_STD_I32LE, dims, data);
}

void Writer::enumeration(const std::string& key, const EnumMembers& members, int value,
                         const std::vector<hsize_t>& dims) {
  Id type(H5Tenum_create(H5T_NATIVE_INT), H5Tclose);
  if (!type.valid()) fail(fmt::format("cannot create the enum type of '{}'", key));
  for (const auto& [name, v] : members)
    if (H5Tenum_insert(type.get(), name.c_str(), &v) < 0)
      fail(fmt::format("cannot add member {} to the enum type of '{}'", name, key));
  std::size_t n = 1;
  for (hsize_t d : dims) n *= d;
  const std::vector<int> values(n, value);
  dataset(key, type.get(), type.get(), dims, values.data());
}

void Writer::boolean(const std::string& key, bool value) {
  Id type(H5Tenum_create(H5T_NATIVE_INT8), H5Tclose);
  if (!type.valid()) fail(fmt::format("cannot create the bool type of '{}'", key));
  const std::int8_t f = 0, t = 1;
  if (H5Tenum_insert(type.get(), "FALSE", &f) < 0 || H5Tenum_insert(type.get(), "TRUE", &t) < 0)
    fail(fmt::format("cannot create the bool type of '{}'", key));
  const std::int8_t v = value ? 1 : 0;
  dataset(key, type.get(), type.get(), {}, &v);
}

void Writer::string(const std::string& key, const std::string& value) {
  Id type(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!type.valid() || H5Tset_size(type.get(), H5T_VARIABLE) < 0 ||
      H5Tset_cset(type.get(), H5T_CSET_UTF8) < 0)
    fail(fmt::format("cannot create the string type of '{}'", key));
  const char* ptr = value.c_str();
  dataset(key, type.get(), type.get(), {}, &ptr);
}

void Writer::root_attribute(const std::string& name, const std::vector<double>& values) {
  const hsize_t n = values.size();
  Id space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  Id attr(
      H5Acreate2(m_file.get(), name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
      H5Aclose);
  require_finite(values.data(), values.size(), {values.size()}, m_shown, "@" + name);
  if (!space.valid() || !attr.valid() ||
      H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, values.data()) < 0 || attr.reset() < 0)
    fail(fmt::format("cannot write attribute '{}'", name));
}

void Writer::dataset_attribute(const std::string& key, const std::string& name,
                               const std::vector<double>& values) {
  Id dset(H5Dopen2(m_file.get(), key.c_str(), H5P_DEFAULT), H5Dclose);
  const hsize_t n = values.size();
  Id space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  if (!dset.valid() || !space.valid()) fail(fmt::format("cannot open dataset '{}'", key));
  Id attr(H5Acreate2(dset.get(), name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                     H5P_DEFAULT),
          H5Aclose);
  if (!attr.valid() || H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, values.data()) < 0 ||
      attr.reset() < 0)
    fail(fmt::format("cannot write attribute '{}' of '{}'", name, key));
}

Id Writer::create_floats(const std::string& key, const std::vector<hsize_t>& dims,
                         const std::vector<hsize_t>& chunk) {
  Id space(H5Screate_simple(int(dims.size()), dims.data(), nullptr), H5Sclose);
  if (!space.valid()) fail(fmt::format("cannot create the dataspace of '{}'", key));
  Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!dcpl.valid()) fail(fmt::format("cannot set up dataset '{}'", key));
  // Without a chunk shape of the caller's, the bounded chunks every other array gets.
  const std::vector<hsize_t> shape =
      chunk.empty() && element_count(dims) > 0 ? chunk_dims(dims, sizeof(float)) : chunk;
  if (!shape.empty()) {
    if (shape.size() != dims.size())
      fail(fmt::format("chunk rank of '{}' differs from its rank", key));
    // Chunks are allocated when first written, so a never-written chunk costs nothing and
    // reads as the (zero) fill value.
    // Checksummed like every other array we write (dataset() above).
    if (H5Pset_chunk(dcpl.get(), int(shape.size()), shape.data()) < 0 ||
        H5Pset_alloc_time(dcpl.get(), H5D_ALLOC_TIME_INCR) < 0 ||
        H5Pset_fletcher32(dcpl.get()) < 0)
      fail(fmt::format("cannot chunk dataset '{}'", key));
  }
  const float zero = 0.0f;
  if (H5Pset_fill_value(dcpl.get(), H5T_NATIVE_FLOAT, &zero) < 0)
    fail(fmt::format("cannot set the fill value of '{}'", key));
  Id dset(H5Dcreate2(m_file.get(), key.c_str(), H5T_IEEE_F32LE, space.get(), H5P_DEFAULT,
                     dcpl.get(), H5P_DEFAULT),
          H5Dclose);
  if (!dset.valid()) fail(fmt::format("cannot create dataset '{}'", key));
  return dset;
}

void Writer::write_hyperslab(const Id& dset, const std::string& key,
                             const std::vector<hsize_t>& start, const std::vector<hsize_t>& count,
                             const float* data) {
  std::size_t n = 1;
  for (hsize_t c : count) n *= std::size_t(c);
  require_finite(data, n, {count.begin(), count.end()}, m_shown, key);
  Id file_space(H5Dget_space(dset.get()), H5Sclose);
  Id mem_space(H5Screate_simple(int(count.size()), count.data(), nullptr), H5Sclose);
  if (!file_space.valid() || !mem_space.valid() ||
      H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                          nullptr) < 0 ||
      H5Dwrite(dset.get(), H5T_NATIVE_FLOAT, mem_space.get(), file_space.get(), H5P_DEFAULT, data) <
          0)
    fail(fmt::format("cannot write part of dataset '{}'", key));
}

void Writer::close() {
  if (!m_file.valid()) return;
  if (H5Fflush(m_file.get(), H5F_SCOPE_GLOBAL) < 0) fail("cannot flush the file");
  if (m_file.reset() < 0) fail("cannot close the file");
}

// ---------------------------------------------------------------------------------------------
// Reader

std::size_t Shape::count() const {
  if (null) return 0;
  std::size_t n = 1;
  for (hsize_t d : dims) n *= std::size_t(d);
  return n;
}

std::string Shape::str() const {
  if (null) return "empty";
  if (dims.empty()) return "scalar";
  std::string s = "(";
  for (std::size_t i = 0; i < dims.size(); ++i) s += (i ? ", " : "") + std::to_string(dims[i]);
  return s + ")";
}

Reader::Reader(std::filesystem::path path) : m_path(std::move(path)) {
  std::error_code ec;
  if (!std::filesystem::exists(m_path, ec))
    throw InputError(SourceLocation{m_path.string()}, "no such file");
  if (!std::filesystem::is_regular_file(m_path, ec))
    throw InputError(SourceLocation{m_path.string()}, "not a regular file");
  if (!has_hdf5_signature(m_path))
    throw InputError(SourceLocation{m_path.string()}, "not an HDF5 file (no HDF5 signature)");
  m_file = Id(H5Fopen(m_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!m_file.valid())
    throw InputError(SourceLocation{m_path.string()},
                     "cannot open as HDF5 (truncated or corrupt?)");
}

void Reader::read_failed(const std::string& key) const {
  const std::string cause = innermost_error();
  if (cause.find("checksum") != std::string::npos)
    fail(key,
         fmt::format("the stored data fail their checksum: the file is corrupt (HDF5: {})", cause));
  fail(key, cause.empty() ? "cannot read the values"
                          : fmt::format("cannot read the values (HDF5: {})", cause));
}

void Reader::fail(const std::string& key, const std::string& problem) const {
  throw InputError(SourceLocation{m_path.string()},
                   key.empty() ? problem : fmt::format("key '{}': {}", key, problem));
}

std::vector<std::string> Reader::keys() const {
  H5G_info_t info;
  if (H5Gget_info(m_file.get(), &info) < 0) fail("", "cannot list the root group");
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len = H5Lget_name_by_idx(m_file.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i,
                                           nullptr, 0, H5P_DEFAULT);
    if (len < 0) fail("", "cannot list the root group");
    std::string name(std::size_t(len) + 1, '\0');
    H5Lget_name_by_idx(m_file.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(),
                       H5P_DEFAULT);
    name.resize(std::size_t(len));
    names.push_back(std::move(name));
  }
  return names;
}

bool Reader::has(const std::string& key) const {
  return H5Lexists(m_file.get(), key.c_str(), H5P_DEFAULT) > 0;
}

Id Reader::open(const std::string& key) const {
  if (!has(key)) fail(key, "missing");
  H5O_info_t oinfo;
#if H5_VERSION_GE(1, 12, 0)
  const herr_t st =
      H5Oget_info_by_name3(m_file.get(), key.c_str(), &oinfo, H5O_INFO_BASIC, H5P_DEFAULT);
#else
  const herr_t st =
      H5Oget_info_by_name2(m_file.get(), key.c_str(), &oinfo, H5O_INFO_BASIC, H5P_DEFAULT);
#endif
  if (st < 0 || oinfo.type != H5O_TYPE_DATASET) fail(key, "not a dataset");
  Id dset(H5Dopen2(m_file.get(), key.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dset.valid()) fail(key, "cannot open the dataset");
  return dset;
}

namespace {
Shape shape_of(hid_t dset) {
  Id space(H5Dget_space(dset), H5Sclose);
  Shape s;
  const H5S_class_t cls = H5Sget_simple_extent_type(space.get());
  if (cls == H5S_NULL) {
    s.null = true;
    return s;
  }
  const int rank = H5Sget_simple_extent_ndims(space.get());
  s.dims.resize(std::size_t(rank > 0 ? rank : 0));
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), s.dims.data(), nullptr);
  return s;
}
}  // namespace

Shape Reader::shape(const std::string& key) const {
  return shape_of(open(key).get());
}

H5T_class_t Reader::type_class(const std::string& key) const {
  Id dset = open(key);
  Id type(H5Dget_type(dset.get()), H5Tclose);
  return H5Tget_class(type.get());
}

std::vector<double> Reader::doubles(const std::string& key, Shape* shape_out) const {
  Id dset = open(key);
  const Shape s = shape_of(dset.get());
  if (shape_out) *shape_out = s;
  std::vector<double> out(s.count());
  if (out.empty()) return out;
  Id type(H5Dget_type(dset.get()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls == H5T_INTEGER || cls == H5T_FLOAT) {
    if (H5Dread(dset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
      read_failed(key);
    return out;
  }
  if (cls == H5T_ENUM) {
    // HDF5 converts enums only to enums, so read the raw members in the native form of the
    // file's enum type and widen its integer base by hand.
    Id mem(H5Tget_native_type(type.get(), H5T_DIR_ASCEND), H5Tclose);
    Id base(H5Tget_super(mem.get()), H5Tclose);
    const std::size_t size = H5Tget_size(mem.get());
    const bool is_signed = H5Tget_sign(base.get()) == H5T_SGN_2;
    if (size != 1 && size != 2 && size != 4 && size != 8) fail(key, "unsupported enum base type");
    std::vector<unsigned char> raw(out.size() * size);
    if (H5Dread(dset.get(), mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()) < 0)
      read_failed(key);
    for (std::size_t i = 0; i < out.size(); ++i) {
      const unsigned char* p = raw.data() + i * size;
      switch (size) {
        case 1:
          out[i] = is_signed ? double(*reinterpret_cast<const std::int8_t*>(p)) : double(*p);
          break;
        case 2: {
          std::int16_t v;
          std::memcpy(&v, p, 2);
          out[i] = is_signed ? double(v) : double(std::uint16_t(v));
          break;
        }
        case 4: {
          std::int32_t v;
          std::memcpy(&v, p, 4);
          out[i] = is_signed ? double(v) : double(std::uint32_t(v));
          break;
        }
        default: {
          std::int64_t v;
          std::memcpy(&v, p, 8);
          out[i] = is_signed ? double(v) : double(std::uint64_t(v));
        }
      }
    }
    return out;
  }
  fail(key, "not numeric");
}

std::vector<float> Reader::floats(const std::string& key, Shape* shape_out) const {
  Id dset = open(key);
  const Shape s = shape_of(dset.get());
  if (shape_out) *shape_out = s;
  std::vector<float> out(s.count());
  if (out.empty()) return out;
  Id type(H5Dget_type(dset.get()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_INTEGER && cls != H5T_FLOAT) fail(key, "not a numeric array");
  if (H5Dread(dset.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    read_failed(key);
  return out;
}

std::vector<float> Reader::floats_slab(const std::string& key,
                                       const std::vector<hsize_t>& prefix) const {
  const Shape s = shape(key);
  if (s.null || prefix.size() > s.dims.size()) fail(key, "slab outside the dataset");
  std::vector<hsize_t> start(s.dims.size(), 0), count = s.dims;
  for (std::size_t i = 0; i < prefix.size(); ++i) {
    start[i] = prefix[i];
    count[i] = 1;
  }
  return floats_hyperslab(key, start, count);
}

std::vector<float> Reader::floats_hyperslab(const std::string& key,
                                            const std::vector<hsize_t>& start,
                                            const std::vector<hsize_t>& count) const {
  Id dset = open(key);
  const Shape s = shape_of(dset.get());
  if (s.null || start.size() != s.dims.size() || count.size() != s.dims.size())
    fail(key, "slab outside the dataset");
  std::size_t n = 1;
  for (std::size_t i = 0; i < s.dims.size(); ++i) {
    if (start[i] + count[i] > s.dims[i]) fail(key, "slab outside the dataset");
    n *= std::size_t(count[i]);
  }
  Id type(H5Dget_type(dset.get()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_INTEGER && cls != H5T_FLOAT) fail(key, "not a numeric array");
  std::vector<float> out(n);
  Id file_space(H5Dget_space(dset.get()), H5Sclose);
  Id mem_space(H5Screate_simple(int(count.size()), count.data(), nullptr), H5Sclose);
  if (H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                          nullptr) < 0 ||
      H5Dread(dset.get(), H5T_NATIVE_FLOAT, mem_space.get(), file_space.get(), H5P_DEFAULT,
              out.data()) < 0)
    read_failed(key);
  return out;
}

double Reader::scalar(const std::string& key) const {
  // The shape first: a file may declare a dataset of any size where one value belongs, and
  // reading it whole to find out allocated what it declared (fuzzing: 2 GB for a 99-byte input).
  const Shape s = shape(key);
  if (s.count() != 1) fail(key, fmt::format("expected a single value, found shape {}", s.str()));
  return doubles(key)[0];
}

std::string Reader::string(const std::string& key) const {
  Id dset = open(key);
  const Shape s = shape_of(dset.get());
  if (s.null) return {};
  if (s.count() != 1) fail(key, fmt::format("expected one string, found shape {}", s.str()));
  Id type(H5Dget_type(dset.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING) fail(key, "not a string");
  Id mem(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
  if (H5Tis_variable_str(type.get()) > 0) {
    H5Tset_size(mem.get(), H5T_VARIABLE);
    char* ptr = nullptr;
    if (H5Dread(dset.get(), mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &ptr) < 0) read_failed(key);
    std::string out = ptr ? std::string(ptr) : std::string();
    Id space(H5Dget_space(dset.get()), H5Sclose);
#if H5_VERSION_GE(1, 12, 0)
    H5Treclaim(mem.get(), space.get(), H5P_DEFAULT, &ptr);
#else
    H5Dvlen_reclaim(mem.get(), space.get(), H5P_DEFAULT, &ptr);
#endif
    return out;
  }
  const std::size_t size = H5Tget_size(type.get());
  H5Tset_size(mem.get(), size + 1);
  H5Tset_strpad(mem.get(), H5T_STR_NULLTERM);
  std::string out(size + 1, '\0');
  if (H5Dread(dset.get(), mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    read_failed(key);
  out.resize(std::strlen(out.c_str()));
  return out;
}

std::optional<std::vector<double>> Reader::root_attribute(const std::string& name) const {
  if (H5Aexists(m_file.get(), name.c_str()) <= 0) return std::nullopt;
  Id attr(H5Aopen(m_file.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
  Id space(H5Aget_space(attr.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (!attr.valid() || n < 0) fail("", fmt::format("cannot read attribute '{}'", name));
  std::vector<double> out(static_cast<std::size_t>(n));
  if (n > 0 && H5Aread(attr.get(), H5T_NATIVE_DOUBLE, out.data()) < 0)
    fail("", fmt::format("cannot read attribute '{}'", name));
  return out;
}

std::optional<std::vector<double>> Reader::dataset_attribute(const std::string& key,
                                                             const std::string& name) const {
  const Id dset = open(key);
  if (H5Aexists(dset.get(), name.c_str()) <= 0) return std::nullopt;
  Id attr(H5Aopen(dset.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
  Id space(H5Aget_space(attr.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (!attr.valid() || n < 0) fail(key, fmt::format("cannot read attribute '{}'", name));
  std::vector<double> out(static_cast<std::size_t>(n));
  if (n > 0 && H5Aread(attr.get(), H5T_NATIVE_DOUBLE, out.data()) < 0)
    fail(key, fmt::format("cannot read attribute '{}'", name));
  return out;
}

}  // namespace ellipsis::h5

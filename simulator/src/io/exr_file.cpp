// OpenEXR through its C++ API (Imf::OutputFile / Imf::InputFile with a FrameBuffer of float
// slices). Everything is written as float32 with ZIP compression, so a write -> read round trip
// is exact. Metadata we need to read a streak set back (time axis, extent, device positions,
// mode) are header attributes named ellipsis_*.
#include "ellipsis/io/exr_file.h"

#include <ImfChannelList.h>
#include <ImfDoubleAttribute.h>
#include <ImfFloatAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <exception>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>

#include "capture_formats.h"
#include "ellipsis/core/error.h"
#include "ellipsis/core/memory_budget.h"
#include "ellipsis/io/atomic_file.h"

namespace ellipsis {

const std::vector<float>* ExrImage::channel(const std::string& name) const {
  for (std::size_t c = 0; c < channels.size(); ++c)
    if (channels[c] == name) return &planes[c];
  return nullptr;
}

void write_exr(const ExrImage& image, const std::filesystem::path& path) {
  auto fail = [&](const std::string& what) {
    throw RuntimeError(fmt::format("cannot write EXR '{}': {}", path.string(), what));
  };
  if (image.width <= 0 || image.height <= 0)
    fail(fmt::format("empty image ({} x {})", image.width, image.height));
  if (image.channels.empty() || image.planes.size() != image.channels.size()) fail("no channels");
  const std::size_t pixels = std::size_t(image.width) * image.height;
  for (const std::vector<float>& plane : image.planes) {
    if (plane.size() != pixels) fail("a channel does not match the image size");
    for (float v : plane)
      if (!std::isfinite(v)) fail("non-finite pixel value");
  }
  AtomicFile file(path);
  try {
    Imf::Header header(image.width, image.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    for (const std::string& name : image.channels)
      header.channels().insert(name, Imf::Channel(Imf::FLOAT));
    for (const auto& [name, value] : image.numbers)
      header.insert(name, Imf::DoubleAttribute(value));
    for (const auto& [name, value] : image.texts) header.insert(name, Imf::StringAttribute(value));
    Imf::FrameBuffer frame;
    for (std::size_t c = 0; c < image.channels.size(); ++c)
      frame.insert(image.channels[c],
                   Imf::Slice(Imf::FLOAT, (char*)image.planes[c].data(), sizeof(float),
                              sizeof(float) * std::size_t(image.width)));
    Imf::OutputFile out(file.temp_path().c_str(), header);
    out.setFrameBuffer(frame);
    out.writePixels(image.height);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  file.commit();
}

namespace {

// The EXR file layout (openexr.com, "OpenEXR File Layout"): magic, version word, then header
// attributes (name\0 type\0 int32 size, value) up to an empty name; multi-part files hold several
// headers and an empty one. OpenEXR's C++ reader trusts the sizes a header claims (it allocates
// an attribute's claimed size, and one line-offset entry per chunk of the data window) before
// it looks at the rest of the file, so a few-byte file could make it allocate gigabytes. The
// first header is checked here, against the file size and the memory budget, before OpenEXR
// opens the file.
constexpr std::uint32_t kExrMagic = 20000630;
constexpr std::uint32_t kExrTiledFlag = 0x200, kExrMultipartFlag = 0x1000;
constexpr std::size_t kExrOffsetBytes = 8;  // one uint64 per chunk in the offset table
constexpr std::uint64_t kExrHeaderScanMax = 16u << 20;  // bytes of a file read for the check

// Sizes of OpenEXR's fixed-size attribute types: OpenEXR reads that many bytes whatever size the
// header claims, so a different claim desynchronises its parse of the rest of the header (into
// attributes of garbage size: found by fuzzing).
std::optional<std::size_t> exr_fixed_size(const std::string& type) {
  static const std::map<std::string, std::size_t> kSizes = {
      {"box2i", 16},       {"box2f", 16},     {"compression", 1}, {"double", 8},
      {"envmap", 1},       {"float", 4},      {"int", 4},         {"lineOrder", 1},
      {"m33f", 36},        {"m33d", 72},      {"m44f", 64},       {"m44d", 128},
      {"rational", 8},     {"tiledesc", 9},   {"timecode", 8},    {"v2i", 8},
      {"v2f", 8},          {"v2d", 16},       {"v3i", 12},        {"v3f", 12},
      {"v3d", 24},         {"keycode", 28},   {"chromaticities", 32},
      {"deepImageState", 1}};
  const auto it = kSizes.find(type);
  return it == kSizes.end() ? std::nullopt : std::optional<std::size_t>(it->second);
}

// Scan lines per chunk of a scan-line file by compression code (ImfCompression.h order).
int exr_lines_per_chunk(int compression) {
  constexpr int kLines[] = {1, 1, 1, 16, 32, 16, 32, 32, 32, 256};
  return compression >= 0 && compression < int(std::size(kLines)) ? kLines[compression] : 1;
}

struct ExrHeaderScan {
  std::string bytes;
  std::size_t pos = 0;
  bool read_string(std::string& out) {
    const std::size_t end = bytes.find('\0', pos);
    if (end == std::string::npos) return false;
    out = bytes.substr(pos, end - pos);
    pos = end + 1;
    return true;
  }
  template <class T>
  T value_at(std::size_t at) const {
    T v{};
    if (at + sizeof(T) <= bytes.size()) std::memcpy(&v, bytes.data() + at, sizeof(T));
    return v;
  }
};

// The channels of a chlist attribute (per channel: name\0 and 16 bytes; then \0), which must
// end exactly where its size says: OpenEXR reads it to its terminator, not to its size.
std::size_t exr_channel_count(const ExrHeaderScan& h, std::size_t claimed, const std::string& name,
                              const SourceLocation& where) {
  constexpr std::size_t kChannelFields = 16;  // pixel type, pLinear + reserved, x/y sampling
  const std::size_t end = h.pos + claimed;
  std::size_t at = h.pos, channels = 0;
  for (; at < end && at < h.bytes.size() && h.bytes[at] != '\0'; ++channels) {
    const std::size_t zero = h.bytes.find('\0', at);
    if (zero == std::string::npos || zero >= end) break;
    at = zero + 1 + kChannelFields;
  }
  if (at + 1 != end || at >= h.bytes.size() || h.bytes[at] != '\0')
    throw InputError(where, fmt::format("EXR channel list '{}' does not end where its size ({} "
                                        "bytes) says",
                                        name, claimed));
  return channels;
}

void check_exr_header(const std::filesystem::path& path) {
  const SourceLocation where{path.string()};
  const std::uint64_t size = std::filesystem::file_size(path);
  ExrHeaderScan h;
  h.bytes.resize(std::size_t(std::min<std::uint64_t>(size, kExrHeaderScanMax)));
  std::ifstream(path, std::ios::binary).read(h.bytes.data(), std::streamsize(h.bytes.size()));
  // A header longer than what was read: OpenEXR reads it (its sizes were real enough so far).
  const bool whole = h.bytes.size() == size;
  if (size < 8 || h.value_at<std::uint32_t>(0) != kExrMagic)
    throw InputError(where, "not a readable OpenEXR file: no EXR magic number");
  const std::uint32_t flags = h.value_at<std::uint32_t>(4) & ~0xffu;
  h.pos = 8;
  std::int32_t window[4] = {0, 0, -1, -1};
  std::uint32_t tile[2] = {0, 0};
  int compression = 0;
  std::size_t channels = 0;
  std::string name, type;
  while (true) {
    if (!h.read_string(name)) {
      if (!whole) return;
      throw InputError(where, "EXR header is truncated");
    }
    if (name.empty()) break;
    if (!h.read_string(type) || h.pos + 4 > h.bytes.size()) {
      if (!whole) return;
      throw InputError(where, fmt::format("EXR header attribute '{}' is truncated", name));
    }
    const std::int32_t claimed = h.value_at<std::int32_t>(h.pos);
    h.pos += 4;
    if (claimed < 0 || std::size_t(claimed) > size - h.pos)
      throw InputError(where, fmt::format("EXR header attribute '{}' claims {} bytes; the file "
                                          "has {} after it",
                                          name, claimed, size - h.pos));
    if (const auto fixed = exr_fixed_size(type); fixed && std::size_t(claimed) != *fixed)
      throw InputError(where, fmt::format("EXR header attribute '{}' of type {} claims {} bytes; "
                                          "that type has {}",
                                          name, type, claimed, *fixed));
    // A preview image: width and height (uint32 each), then 4 bytes per pixel, read as claimed.
    if (type == "preview" &&
        (claimed < 8 || std::uint64_t(h.value_at<std::uint32_t>(h.pos)) *
                                h.value_at<std::uint32_t>(h.pos + 4) * 4 !=
                            std::uint64_t(claimed) - 8))
      throw InputError(where, fmt::format("EXR preview attribute '{}' does not hold the {} bytes "
                                          "its size claims",
                                          name, claimed));
    if (name == "dataWindow" && type == "box2i")
      for (int k = 0; k < 4; ++k) window[k] = h.value_at<std::int32_t>(h.pos + 4 * k);
    else if (name == "compression")
      compression = h.value_at<std::uint8_t>(h.pos);
    else if (name == "tiles" && type == "tiledesc")
      tile[0] = h.value_at<std::uint32_t>(h.pos), tile[1] = h.value_at<std::uint32_t>(h.pos + 4);
    else if (type == "chlist")
      channels = exr_channel_count(h, claimed, name, where);
    h.pos += std::size_t(claimed);
  }
  const std::int64_t width = std::int64_t(window[2]) - window[0] + 1;
  const std::int64_t height = std::int64_t(window[3]) - window[1] + 1;
  if (width <= 0 || height <= 0 || (flags & kExrMultipartFlag)) return;  // OpenEXR's to refuse
  // Every chunk has an entry in the offset table after the header.
  const std::uint64_t chunks =
      (flags & kExrTiledFlag) && tile[0] > 0 && tile[1] > 0
          ? std::uint64_t((width + tile[0] - 1) / tile[0]) * ((height + tile[1] - 1) / tile[1])
          : std::uint64_t(height + exr_lines_per_chunk(compression) - 1) /
                exr_lines_per_chunk(compression);
  if (chunks > (size - h.pos) / kExrOffsetBytes)
    throw InputError(where, fmt::format("EXR data window {} x {} needs {} chunk offsets; the file "
                                        "has {} bytes after its header",
                                        width, height, chunks, size - h.pos));
  MemoryEstimate estimate;
  estimate.add(fmt::format("EXR image {} x {} x {} channels float32", width, height, channels),
               buffer_bytes({std::uint64_t(width), std::uint64_t(height), channels},
                            sizeof(float)));
  require_memory(estimate, "reading this EXR image",
                 "the file's header claims more than this machine can hold (set "
                 "ELLIPSIS_MEMORY_BUDGET to allow it)",
                 where);
}

}  // namespace

ExrImage read_exr(const std::filesystem::path& path) {
  const SourceLocation where{path.string()};
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(where, "no such file");
  check_exr_header(path);
  ExrImage image;
  try {
    Imf::InputFile in(path.c_str());
    const Imf::Header& header = in.header();
    const Imath::Box2i window = header.dataWindow();
    image.width = window.max.x - window.min.x + 1;
    image.height = window.max.y - window.min.y + 1;
    if (image.width <= 0 || image.height <= 0)
      throw InputError(where,
                       fmt::format("empty data window ({} x {})", image.width, image.height));
    const std::size_t pixels = std::size_t(image.width) * image.height;
    for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
      if (it.channel().xSampling != 1 || it.channel().ySampling != 1)
        throw InputError(where, fmt::format("channel '{}' is subsampled", it.name()));
      image.channels.emplace_back(it.name());
    }
    image.planes.assign(image.channels.size(), std::vector<float>(pixels, 0.0f));
    Imf::FrameBuffer frame;
    for (std::size_t c = 0; c < image.channels.size(); ++c)
      frame.insert(image.channels[c],
                   Imf::Slice::Make(Imf::FLOAT, image.planes[c].data(), window, sizeof(float),
                                    sizeof(float) * std::size_t(image.width)));
    in.setFrameBuffer(frame);
    in.readPixels(window.min.y, window.max.y);
    for (auto it = header.begin(); it != header.end(); ++it) {
      const Imf::Attribute& a = it.attribute();
      if (auto* d = dynamic_cast<const Imf::DoubleAttribute*>(&a))
        image.numbers[it.name()] = d->value();
      else if (auto* f = dynamic_cast<const Imf::FloatAttribute*>(&a))
        image.numbers[it.name()] = f->value();
      else if (auto* i = dynamic_cast<const Imf::IntAttribute*>(&a))
        image.numbers[it.name()] = i->value();
      else if (auto* s = dynamic_cast<const Imf::StringAttribute*>(&a))
        image.texts[it.name()] = s->value();
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(where, fmt::format("not a readable OpenEXR file: {}", e.what()));
  }
  return image;
}

void write_exr_gray(const GrayImage& image, const std::filesystem::path& path) {
  ExrImage exr;
  exr.width = image.width;
  exr.height = image.height;
  exr.channels = {"Y"};
  exr.planes = {image.data};
  write_exr(exr, path);
}

namespace {

void require_sensor_grid_histograms(const Capture& c, const std::filesystem::path& path) {
  detail::check_capture_for_writing(c, path);
  if (c.mode == CaptureMode::Exhaustive)
    throw RuntimeError(fmt::format("cannot write '{}': {}", path.string(),
                                   detail::mode_refusal(c,
                                                        "an image per sensor spot needs one "
                                                        "histogram per sensor spot")));
}

std::vector<double> steady_values(const Capture& c) {
  std::vector<double> sum(c.sensor_points(), 0.0);
  for (std::size_t p = 0; p < sum.size(); ++p)
    for (int k = 0; k < c.bins; ++k) sum[p] += c.pair_histogram(p)[k];
  return sum;
}

}  // namespace

void write_exr_steady(const Capture& c, const std::filesystem::path& path) {
  require_sensor_grid_histograms(c, path);
  write_exr_gray(wall_view_image(steady_values(c), c.nx, c.ny), path);
}

void write_exr_frames(const Capture& c, const std::filesystem::path& path) {
  require_sensor_grid_histograms(c, path);
  ExrImage exr;
  exr.width = c.nx;
  exr.height = c.ny;
  const int digits = int(std::to_string(std::max(0, c.bins - 1)).size());
  std::vector<float> bin(c.sensor_points());
  for (int k = 0; k < c.bins; ++k) {
    for (std::size_t p = 0; p < bin.size(); ++p) bin[p] = c.pair_histogram(p)[k];
    exr.channels.push_back(fmt::format("{:0{}d}.Y", k, digits));
    exr.planes.push_back(wall_view_image(bin, c.nx, c.ny).data);
  }
  exr.numbers = {{"ellipsis_delta_t", c.delta_t}, {"ellipsis_t_start", c.t_start}};
  write_exr(exr, path);
}

void write_exr_ground_truth(const GroundTruth& gt, const std::filesystem::path& depth_path,
                            const std::filesystem::path& normal_path) {
  const std::size_t points = std::size_t(gt.nx) * gt.ny;
  if (gt.depth.size() != points || gt.normal.size() != 3 * points)
    throw RuntimeError(fmt::format("cannot write '{}': ground truth maps do not match {} x {}",
                                   depth_path.string(), gt.nx, gt.ny));
  write_exr_gray(wall_view_image(gt.depth, gt.nx, gt.ny), depth_path);
  ExrImage normals;
  normals.width = gt.nx;
  normals.height = gt.ny;
  normals.channels = {"B", "G", "R"};  // ChannelList order (alphabetical); B = n_z
  for (int k : {2, 1, 0}) {
    std::vector<float> component(points);
    for (std::size_t p = 0; p < points; ++p) component[p] = gt.normal[p * 3 + k];
    normals.planes.push_back(wall_view_image(component, gt.nx, gt.ny).data);
  }
  write_exr(normals, normal_path);
}

}  // namespace ellipsis

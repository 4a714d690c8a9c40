#include "ellipsis/scene/mesh_loader.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

namespace ellipsis {

namespace {

[[noreturn]] void mesh_error(const std::filesystem::path& path, const SourceLocation& by,
                             const std::string& what) {
  throw InputError({path.string()},
                   fmt::format("{} (mesh requested at {})", what, by.str()));
}

// Assimp accepts some malformed OBJ face indices silently (clamping or dropping them), so the
// OBJ face records are checked against the vertex count first: an out-of-range index is an
// error, not a silently different mesh.
void check_obj_records(const std::filesystem::path& path, const SourceLocation& by) {
  std::ifstream in(path);
  std::string line;
  long long vertices = 0;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.size() > 1 && line[0] == 'v' && (line[1] == ' ' || line[1] == '\t')) {
      ++vertices;
      // strtod reads "nan" and "inf" (which assimp's own parser may turn into other numbers).
      const char* c = line.c_str() + 1;
      for (int k = 0; k < 3; ++k) {
        char* end = nullptr;
        const double value = std::strtod(c, &end);
        if (end == c)
          throw InputError({path.string(), line_no, 0},
                           fmt::format("vertex {} has fewer than 3 coordinates (mesh requested at {})",
                                       vertices, by.str()));
        if (!std::isfinite(value))
          throw InputError({path.string(), line_no, int(c - line.c_str()) + 1},
                           fmt::format("vertex {} is not finite (mesh requested at {})", vertices, by.str()));
        c = end;
      }
    } else if (line.size() > 1 && line[0] == 'f' && (line[1] == ' ' || line[1] == '\t')) {
      std::size_t pos = 1;
      while (pos < line.size()) {
        while (pos < line.size() && (line[pos] == ' ' || line[pos] == '\t' || line[pos] == '\r')) ++pos;
        if (pos >= line.size()) break;
        std::size_t end = line.find_first_of(" \t\r", pos);
        const std::string token = line.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
        pos = end == std::string::npos ? line.size() : end;
        const std::string first = token.substr(0, token.find('/'));
        long long idx = 0;
        try {
          std::size_t used = 0;
          idx = std::stoll(first, &used);
          if (used != first.size()) throw std::invalid_argument(first);
        } catch (const std::exception&) {
          throw InputError({path.string(), line_no, 0},
                           fmt::format("malformed face index '{}' (mesh requested at {})", token, by.str()));
        }
        const long long resolved = idx < 0 ? vertices + idx + 1 : idx;
        if (idx == 0 || resolved < 1 || resolved > vertices)
          throw InputError({path.string(), line_no, 0},
                           fmt::format("face index {} out of range (1..{} vertices defined so far) "
                                       "(mesh requested at {})", idx, vertices, by.str()));
      }
    }
  }
}

// PLY (paulbourke.net/dataformats/ply, the format Assimp reads): a text header "ply", a format
// line, element/property lines, "end_header", then the body. Assimp trusts the header's element
// counts (it sizes its arrays by them) and, without an end_header line, scans on through the
// body: a few-byte file could claim 10^9 vertices and take minutes and gigabytes. So the header
// is checked first: it must end, and the body must be large enough for what it claims (at least
// one byte per property of every record, binary or ASCII).
constexpr std::size_t kPlyHeaderMax = 64 * 1024;  // a header longer than this is not a mesh

// "property TYPE NAME" or "property list COUNT_TYPE ITEM_TYPE NAME", with PLY's scalar types
// (Assimp leaks its half-built mesh on a malformed list property: found by fuzzing).
bool valid_ply_property(std::istringstream& words) {
  static const std::set<std::string> kTypes = {
      "char",  "uchar", "short",  "ushort", "int",    "uint",   "float",   "double", "int8",
      "uint8", "int16", "uint16", "int32",  "uint32", "float32", "float64"};
  std::string type, name;
  if (!(words >> type)) return false;
  if (type == "list") {
    std::string count_type;
    if (!(words >> count_type >> type) || !kTypes.count(count_type)) return false;
  }
  return kTypes.count(type) && bool(words >> name);
}

void check_ply_header(const std::filesystem::path& path, const SourceLocation& by) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t header_bytes = 0;
  int line_no = 0;
  bool ended = false;
  struct Element {
    std::string name;
    unsigned long long count = 0;
    unsigned properties = 0;
  };
  std::vector<Element> elements;
  auto fail = [&](const std::string& what) {
    throw InputError({path.string(), line_no, 0},
                     fmt::format("cannot read mesh: {} (mesh requested at {})", what, by.str()));
  };
  while (!ended && std::getline(in, line)) {
    ++line_no;
    header_bytes += line.size() + 1;
    if (header_bytes > kPlyHeaderMax)
      fail(fmt::format("PLY header has no end_header line in its first {} bytes", kPlyHeaderMax));
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (line_no == 1) {
      if (word != "ply") fail("not a PLY file (first line is not 'ply')");
    } else if (word == "element") {
      Element e;
      if (!(words >> e.name >> e.count)) fail("malformed PLY element line '" + line + "'");
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) fail("PLY property before any element");
      if (!valid_ply_property(words)) fail("malformed PLY property line '" + line + "'");
      ++elements.back().properties;
    } else if (word == "end_header") {
      ended = true;
    } else if (word != "format" && word != "comment" && word != "obj_info" && !word.empty()) {
      // The header has these keywords only; Assimp skips others and then misreads the body.
      fail("unknown PLY header line '" + line + "'");
    }
  }
  if (!ended) fail("PLY header has no end_header line");
  const auto size = std::filesystem::file_size(path);
  const unsigned long long body = size > header_bytes ? size - header_bytes : 0;
  unsigned long long needed = 0;
  for (const Element& e : elements) {
    const unsigned long long per_record = std::max(1u, e.properties);
    if (e.count > body / per_record || needed > body - e.count * per_record)
      fail(fmt::format("PLY header claims {} {} records, more than the {} bytes after the header "
                       "can hold",
                       e.count, e.name, body));
    needed += e.count * per_record;
  }
}

// Every face has indices, each naming a vertex of its mesh.
void check_faces(const aiScene& scene, const std::filesystem::path& path, const SourceLocation& by) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh& am = *scene.mMeshes[m];
    for (unsigned f = 0; f < am.mNumFaces; ++f) {
      const aiFace& face = am.mFaces[f];
      if (face.mNumIndices == 0 || !face.mIndices)
        mesh_error(path, by, fmt::format("cannot read mesh: face {} has no vertex indices", f));
      for (unsigned k = 0; k < face.mNumIndices; ++k)
        if (face.mIndices[k] >= am.mNumVertices)
          mesh_error(path, by,
                     fmt::format("face {} has index {} out of range", f, face.mIndices[k]));
    }
  }
}

}  // namespace

TriangleMesh load_mesh(const std::filesystem::path& path, const SourceLocation& requested_by) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) mesh_error(path, requested_by, "mesh file not found");
  std::string ext = path.extension().string();
  for (char& ch : ext) ch = char(std::tolower((unsigned char)ch));
  if (ext != ".obj" && ext != ".ply")
    mesh_error(path, requested_by, "unsupported mesh format (use .obj or .ply)");
  if (ext == ".obj") check_obj_records(path, requested_by);
  if (ext == ".ply") check_ply_header(path, requested_by);

  Assimp::Importer importer;
  // Read without post-processing, check the faces, then triangulate polygons; vertices stay as
  // they are (no welding, no degenerate removal: we count and drop zero-area triangles
  // ourselves, with a warning). The check comes first because a body Assimp's parser misread
  // (a PLY face count of "-" gives a face with no indices) stops the program on an assertion
  // inside its triangulation.
  const aiScene* read = importer.ReadFile(path.string(), 0);
  if (!read || !read->mRootNode)
    mesh_error(path, requested_by, fmt::format("cannot read mesh: {}", importer.GetErrorString()));
  check_faces(*read, path, requested_by);
  const aiScene* scene = importer.ApplyPostProcessing(aiProcess_Triangulate);
  if (!scene || !scene->mRootNode)
    mesh_error(path, requested_by, fmt::format("cannot read mesh: {}", importer.GetErrorString()));

  TriangleMesh mesh;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    const auto base = std::uint32_t(mesh.vertices.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        mesh_error(path, requested_by, fmt::format("vertex {} is not finite ({}, {}, {})", v, p.x, p.y, p.z));
      mesh.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no area
      std::array<std::uint32_t, 3> tri{};
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= am->mNumVertices)
          mesh_error(path, requested_by, fmt::format("face {} has index {} out of range", f, face.mIndices[k]));
        tri[k] = base + face.mIndices[k];
      }
      mesh.faces.push_back(tri);
    }
  }
  if (mesh.faces.empty()) mesh_error(path, requested_by, "mesh has no triangle faces");
  return mesh;
}

}  // namespace ellipsis

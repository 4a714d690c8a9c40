// Regressions found by fuzz/fuzz_mesh (docs/reliability.md "Fuzzing"): PLY headers that made
// Assimp run for minutes and allocate gigabytes are refused up front by the loader's header check
// (simulator/src/scene/mesh_loader.cpp, check_ply_header), quickly and with the file named;
// so are malformed property lines, on which Assimp leaks.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "ellipsis/core/error.h"
#include "ellipsis/scene/mesh_loader.h"

namespace ellipsis {
namespace {

namespace fs = std::filesystem;

const fs::path kData = fs::path(ELLIPSIS_SOURCE_DIR) / "tests/data/fuzz";
// Assimp took over 10 s (under ASan) on the reproducer; the header check takes microseconds.
constexpr double kQuickSeconds = 1.0;

fs::path scratch(const std::string& name, const std::string& content) {
  const fs::path d = fs::temp_directory_path() / ("ellipsis_mesh_fuzz_" + std::to_string(getpid()));
  fs::create_directories(d);
  std::ofstream(d / name, std::ios::binary) << content;
  return d / name;
}

// Loads `path`, expects an InputError naming the file and containing `needle`, within a second.
void expect_quick_refusal(const fs::path& path, const std::string& needle) {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    (void)load_mesh(path, {"cfg.yaml", 2, 5});
    FAIL() << "expected an InputError for " << path;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("cfg.yaml:2:5"), std::string::npos) << msg;
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
  }
  const std::chrono::duration<double> took = std::chrono::steady_clock::now() - t0;
  EXPECT_LT(took.count(), kQuickSeconds);
}

const std::string kHeader =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nelement face 1\nproperty list uchar int vertex_indices\n";

TEST(MeshFuzzRegression, PlyWithoutEndHeaderIsRefused) {
  // The fuzzer's reproducer: "end_header" mistyped as "end_deader" (and a "property" line cut
  // to "proper"): its first line that is no header keyword is refused.
  expect_quick_refusal(kData / "mesh_no_end_header.ply", "unknown PLY header line 'proper'");
  // A header of valid lines that the file ends in.
  expect_quick_refusal(scratch("no_end.ply", kHeader), "no end_header line");
}

TEST(MeshFuzzRegression, PlyClaimingMoreRecordsThanTheFileHoldsIsRefused) {
  std::string claim = kHeader + "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  claim.replace(claim.find("vertex 3"), 8, "vertex 1000000000");
  expect_quick_refusal(scratch("claims.ply", claim), "claims 1000000000 vertex records");
  std::string faces = kHeader + "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  faces.replace(faces.find("face 1"), 6, "face 99");
  expect_quick_refusal(scratch("faces.ply", faces), "claims 99 face records");
}

TEST(MeshFuzzRegression, PlyWithMalformedPropertyIsRefused) {
  // The fuzzer's reproducer: "property list utex_indices" (no count and item types), on which
  // Assimp leaks its half-built mesh (LeakSanitizer).
  expect_quick_refusal(kData / "mesh_malformed_list_property.ply", "malformed PLY property line");
  std::string bad_type = kHeader + "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  bad_type.replace(bad_type.find("float y"), 7, "quux y");
  expect_quick_refusal(scratch("type.ply", bad_type), "malformed PLY property line");
}

TEST(MeshFuzzRegression, PlyWithUnknownHeaderLineOrFaceWithoutIndicesIsRefused) {
  // The fuzzer's reproducer: "property" mistyped as "proeprty" and a face count of "-"; Assimp
  // read the face with no indices and its triangulation aborted the program (exit 134).
  expect_quick_refusal(kData / "mesh_misspelt_property.ply", "unknown PLY header line 'proeprty");
  // The same body under a correct header: the face check refuses it before the triangulation.
  const std::string no_indices = kHeader + "end_header\n0 0 0\n1 0 0\n0 1 0\n- 0 1 2\n";
  expect_quick_refusal(scratch("no_indices.ply", no_indices), "face 0 has no vertex indices");
}

TEST(MeshFuzzRegression, WellFormedPlyStillLoads) {
  // ASCII without a final newline, and binary: the check counts at least a byte per property.
  const TriangleMesh ascii =
      load_mesh(scratch("ok.ply", kHeader + "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2"), {"t"});
  EXPECT_EQ(ascii.faces.size(), 1u);
  std::string binary =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  binary.append(reinterpret_cast<const char*>(v), sizeof v);
  const unsigned char n = 3;
  const int idx[3] = {0, 1, 2};
  binary.append(reinterpret_cast<const char*>(&n), 1);
  binary.append(reinterpret_cast<const char*>(idx), sizeof idx);
  const TriangleMesh bin = load_mesh(scratch("bin.ply", binary), {"t"});
  ASSERT_EQ(bin.faces.size(), 1u);
  EXPECT_EQ(bin.vertices.size(), 3u);
}

}  // namespace
}  // namespace ellipsis

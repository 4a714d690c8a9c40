// Writes the fuzz targets' seed corpora (small inputs taken from what the tests use) under
// DIR/config, DIR/mesh, DIR/capture and DIR/exr:  make_seeds DIR
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "capture_builder.h"
#include "ellipsis/io/capture_file.h"
#include "ellipsis/io/exr_file.h"
#include "ellipsis/io/ground_truth.h"

namespace fs = std::filesystem;
using namespace ellipsis;

namespace {

void put(const fs::path& p, const std::string& bytes) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << bytes;
}

void put(const fs::path& p, const std::vector<std::uint8_t>& bytes) {
  put(p, std::string(bytes.begin(), bytes.end()));
}

Capture small_capture() {
  Capture c;
  c.resize(4, 4, 8);
  set_planar_grid(c, 1.0, 1.0);
  c.delta_t = 0.01;
  for (std::size_t i = 0; i < c.H.size(); ++i) c.H[i] = float(i % 7) * 0.25f;
  c.scene_info = "generator: ellipsis\n";
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_seeds DIR\n";
    return 2;
  }
  const fs::path dir = argv[1];
  const fs::path src = ELLIPSIS_SOURCE_DIR;

  // Config: the shipped configs and bench scenes, and override lines.
  for (const fs::path& sub : {src / "configs", src / "bench", src / "datasets_gen"})
    for (const auto& e : fs::directory_iterator(sub))
      if (e.path().extension() == ".yaml" && fs::file_size(e.path()) < 8192) {
        std::ifstream in(e.path());
        put(dir / "config" / e.path().filename(),
            std::string(std::istreambuf_iterator<char>(in), {}));
      }
  put(dir / "config" / "sets.yaml",
      "--set capture.grid=[4,4]\n--set time.bins=16\n--set render.method=pathtrace\n"
      "scene:\n  objects:\n    - shape: quad\n      size: [0.3, 0.3]\n      position: [0, 0, 0.5]\n"
      "time: {bins: 64, bin_width: 0.05}\n");

  // Meshes: byte 0 selects the extension (0 .obj, 1 .ply).
  put(dir / "mesh" / "quad.obj", std::string("\0", 1) +
                                     "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1 2 3\n"
                                     "f 1 3 4\n");
  put(dir / "mesh" / "negative.obj", std::string("\0", 1) + "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n");
  put(dir / "mesh" / "ascii.ply", std::string("\1", 1) +
                                      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                      "property float y\nproperty float z\nelement face 1\n"
                                      "property list uchar int vertex_indices\nend_header\n"
                                      "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");

  // Captures: our own writers' files, described for the structure-aware target.
  const fs::path tmp = fs::temp_directory_path() / ("ellipsis_make_seeds_" + std::to_string(getpid()));
  fs::create_directories(tmp);
  const Capture c = small_capture();
  write_tal_capture(c, tmp / "tal.h5");
  put(dir / "capture" / "tal", fuzz::describe_hdf5_file(tmp / "tal.h5"));
  write_zaragoza_capture(c, tmp / "zaragoza.hdf5");
  put(dir / "capture" / "zaragoza", fuzz::describe_hdf5_file(tmp / "zaragoza.hdf5"));
  GroundTruth gt;
  gt.nx = gt.ny = 2;
  gt.extent_x = gt.extent_y = 1.0;
  gt.depth.assign(4, 0.5f);
  gt.normal.assign(12, 0.0f);
  write_ground_truth(gt, tmp / "gt.h5");
  put(dir / "capture" / "ground_truth", fuzz::describe_hdf5_file(tmp / "gt.h5"));
  std::vector<double> rect(4 * 4 * 8);
  for (std::size_t i = 0; i < rect.size(); ++i) rect[i] = double(i % 5);
  put(dir / "capture" / "stanford", fuzz::describe_stanford(4, 8, rect, 0.5, 16e-12));

  // EXR streak sets: our writer's frame_0.exr as raw bytes (byte 0 even), and descriptions for
  // the structure-aware mode (byte 0 odd; layout in fuzz/fuzz_exr.cpp): 2 rows of 4 x 8, channel
  // Y, then R/G/B; all number attributes; confocal, then single; options given (bit 1).
  write_exr_streaks(c, tmp / "streaks");
  {
    std::ifstream in(tmp / "streaks" / "frame_0.exr", std::ios::binary);
    put(dir / "exr" / "ours_frame0", std::string("\0", 1) +
                                         std::string(std::istreambuf_iterator<char>(in), {}));
  }
  put(dir / "exr" / "described_y", std::vector<std::uint8_t>{1, 1, 3, 7, 0x01, 0xff, 0, 0});
  put(dir / "exr" / "described_rgb", std::vector<std::uint8_t>{3, 1, 3, 7, 0x0e, 0x0f, 1, 0});
  fs::remove_all(tmp);
  return 0;
}

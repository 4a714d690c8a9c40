// The converged reference of a bench scene: rendered with one estimator at a high budget as two
// independent halves A and B (seeds kSeedA, kSeedB, which no ladder run uses), stored as their
// mean, with its own relative L2 error estimated as ||A - B|| / 2 / ||(A + B) / 2||
// (half_difference_error). That estimate covers the reference's variance, not a bias of its
// estimator; the bench's other estimator, converging to the same values, is the check of that.
//
// Cache: <cache_dir>/<key>.ref (binary: magic, identity text, metadata, float32 H) and
// <key>.yaml (the identity, for people). key = FNV-1a 64 of reference_identity() (the resolved
// scene, reference method and budget, mesh bytes, program version and kEstimatorRevision), and the
// identity is stored in the file and compared on load, so a hash collision cannot serve a wrong
// reference. Writes are atomic.
#include <fmt/format.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "ellipsis/core/error.h"
#include "ellipsis/core/version.h"
#include "ellipsis/io/atomic_file.h"
#include "ellipsis/render/estimator.h"
#include "ellipsis/render/renderer.h"
#include "ellipsis/bench/speed_bench.h"

namespace ellipsis {

namespace {

constexpr unsigned long long kSeedA = 0x5eed0000aULL, kSeedB = 0x5eed0000bULL;
// 02: the per-order transients follow H (a count, the first order, then error and data each).
// 03: the method is its render.method name (length, then bytes), not a code for one of two.
constexpr char kMagic[8] = {'E', 'L', 'L', 'R', 'E', 'F', '0', '3'};

// A cached method name longer than this is a corrupt file, not an estimator's name.
constexpr std::uint64_t kMaxMethodName = 256;

std::string file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return "<missing>";
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

template <typename T>
void put(std::ostream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <typename T>
bool get(std::istream& in, T& v) {
  return bool(in.read(reinterpret_cast<char*>(&v), sizeof(T)));
}

RenderConfig reference_config(const RenderConfig& render, const std::string& method, long long samples) {
  RenderConfig c = render;
  c.render.method = method;
  c.render.samples = samples;
  c.render.time_budget = 0;
  c.render.seed = 0;
  c.output.path = "";
  c.output.previews = false;
  c.ground_truth.enabled = false;
  c.ground_truth.resolution = {1, 1};
  c.ground_truth.extent = {1, 1};
  c.source = "";
  return c;
}

std::optional<BenchReference> load_cached(const std::filesystem::path& file,
                                          const std::string& identity) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  char magic[8];
  if (!in.read(magic, 8) || std::memcmp(magic, kMagic, 8) != 0) return std::nullopt;
  std::uint64_t len = 0;
  if (!get(in, len) || len > (1u << 26)) return std::nullopt;
  std::string id(len, '\0');
  if (!in.read(id.data(), std::streamsize(len)) || id != identity) return std::nullopt;
  BenchReference r;
  std::uint64_t name_len = 0;
  if (!get(in, name_len) || name_len > kMaxMethodName) return std::nullopt;
  r.method.assign(name_len, '\0');
  if (!in.read(r.method.data(), std::streamsize(name_len))) return std::nullopt;
  std::uint64_t n = 0;
  if (!get(in, r.samples) || !get(in, r.rel_l2_error) || !get(in, r.seconds) ||
      !get(in, n) || n > (1ULL << 34))
    return std::nullopt;
  r.H.resize(n);
  if (!in.read(reinterpret_cast<char*>(r.H.data()), std::streamsize(n * sizeof(float))))
    return std::nullopt;
  std::int32_t orders = 0, first = 0;
  if (!get(in, orders) || !get(in, first) || orders < 0 || orders > 16) return std::nullopt;
  r.first_order = first;
  for (std::int32_t i = 0; i < orders; ++i) {
    double e = 0;
    if (!get(in, e)) return std::nullopt;
    r.order_rel_l2_error.push_back(e);
    r.order_H.emplace_back(n);
    if (!in.read(reinterpret_cast<char*>(r.order_H.back().data()),
                 std::streamsize(n * sizeof(float))))
      return std::nullopt;
  }
  r.from_cache = true;
  r.file = file;
  return r;
}

void store(const BenchReference& r, const std::string& identity,
           const std::filesystem::path& file) {
  {
    AtomicFile af(file);
    std::ofstream out(af.temp_path(), std::ios::binary);
    out.write(kMagic, 8);
    put(out, std::uint64_t(identity.size()));
    out.write(identity.data(), std::streamsize(identity.size()));
    put(out, std::uint64_t(r.method.size()));
    out.write(r.method.data(), std::streamsize(r.method.size()));
    put(out, r.samples);
    put(out, r.rel_l2_error);
    put(out, r.seconds);
    put(out, std::uint64_t(r.H.size()));
    out.write(reinterpret_cast<const char*>(r.H.data()),
              std::streamsize(r.H.size() * sizeof(float)));
    put(out, std::int32_t(r.order_H.size()));
    put(out, std::int32_t(r.first_order));
    for (std::size_t i = 0; i < r.order_H.size(); ++i) {
      put(out, r.order_rel_l2_error[i]);
      out.write(reinterpret_cast<const char*>(r.order_H[i].data()),
                std::streamsize(r.order_H[i].size() * sizeof(float)));
    }
    out.close();
    if (!out) throw RuntimeError(fmt::format("cannot write reference cache '{}'", file.string()));
    af.commit();
  }
  std::filesystem::path side = file;
  side.replace_extension(".yaml");
  write_text_atomically(side, fmt::format("# ellipsis bench reference: {}, {} samples, estimated "
                                          "relative L2 error {:.3e}, rendered in {:.1f} s\n{}",
                                          r.method, r.samples, r.rel_l2_error,
                                          r.seconds, identity));
}

}  // namespace

std::string hash_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a 64 offset basis
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 1099511628211ULL;  // FNV prime
  }
  return fmt::format("{:016x}", h);
}

std::string reference_identity(const RenderConfig& render, const std::string& method, long long samples) {
  std::string id = fmt::format("# reference identity v2\nellipsis: {}\nestimator_revision: {}\n",
                               version_string(), kEstimatorRevision) +
                   to_yaml(reference_config(render, method, samples));
  id += "\nmesh_files:\n";
  for (const auto& o : render.objects)
    if (o.shape == ShapeKind::Mesh)
      id += fmt::format("  - {{path: '{}', fnv1a: {}}}\n", o.mesh.string(),
                        hash_hex(file_bytes(o.mesh)));
  return id;
}

std::filesystem::path default_reference_cache_dir() {
  if (const char* d = std::getenv("ELLIPSIS_BENCH_CACHE"); d && *d) return d;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x)
    return std::filesystem::path(x) / "ellipsis" / "bench_ref";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".cache" / "ellipsis" / "bench_ref";
  return std::filesystem::temp_directory_path() / "ellipsis_bench_ref";
}

BenchReference get_reference(const RenderConfig& render, const std::string& method, long long samples,
                             const std::filesystem::path& cache_dir, int threads,
                             const BenchLog& log) {
  if (samples < 2) throw InputError("bench: the reference needs at least 2 samples");
  const std::string identity = reference_identity(render, method, samples);
  const std::string key = hash_hex(identity);
  std::filesystem::path file;
  if (!cache_dir.empty()) {
    file = cache_dir / (key + ".ref");
    if (auto cached = load_cached(file, identity)) {
      cached->key = key;
      if (log)
        log(fmt::format("reference: cached {} ({} {} samples, error {:.2e})", file.string(),
                        method, cached->samples, cached->rel_l2_error));
      return *cached;
    }
  }
  if (log)
    log(fmt::format("reference: rendering {} with {} samples (two halves)", method,
                    samples));
  RenderConfig c = reference_config(render, method, samples / 2);
  RenderOptions opt;
  opt.threads = threads;
  c.render.seed = kSeedA;
  RenderResult a = ellipsis::render(c, opt);
  c.render.seed = kSeedB;
  const RenderResult b = ellipsis::render(c, opt);

  BenchReference r;
  r.method = method;
  r.samples = 2 * (samples / 2);
  r.rel_l2_error = half_difference_error(a.capture.H, b.capture.H);
  r.seconds = a.stats.seconds_render + b.stats.seconds_render;
  r.key = key;
  r.H = std::move(a.capture.H);
  for (std::size_t i = 0; i < r.H.size(); ++i)
    r.H[i] = float(0.5 * (double(r.H[i]) + b.capture.H[i]));
  r.first_order = a.first_order;
  for (std::size_t o = 0; o < a.order_H.size(); ++o) {
    r.order_rel_l2_error.push_back(half_difference_error(a.order_H[o], b.order_H[o]));
    std::vector<float> h = std::move(a.order_H[o]);
    for (std::size_t i = 0; i < h.size(); ++i) h[i] = float(0.5 * (double(h[i]) + b.order_H[o][i]));
    r.order_H.push_back(std::move(h));
  }
  if (!cache_dir.empty()) {
    store(r, identity, file);
    r.file = file;
    if (log)
      log(fmt::format("reference: stored {} (error {:.2e}, {:.1f} s)", file.string(),
                      r.rel_l2_error, r.seconds));
  }
  return r;
}

}  // namespace ellipsis

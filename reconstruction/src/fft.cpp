// FFTW plan cache and TBB threading for ellipsis/recon/fft.h.
#include "ellipsis/recon/fft.h"

#include <fftw3.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <sys/mman.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <mutex>
#include <new>
#include <string>
#include <tuple>

#include "ellipsis/core/error.h"

namespace ellipsis::fft {

// Large arrays (the padded volumes run to ~100 MB) are aligned to 2 MB and marked for
// transparent huge pages, and kept mapped after release for the next reconstruction of the same
// shape: first-touch page faults on fresh memory otherwise cost more than the FFTs themselves
// (~0.2 s for 67 MB on 4 KB pages). Small arrays get 64-byte (cache line, AVX-512) alignment.
namespace {

constexpr std::size_t kHuge = std::size_t(2) << 20;
constexpr std::size_t kKeepBytes = std::size_t(1) << 30;  // at most 1 GB kept for reuse

struct LargeBufferPool {
  std::mutex mutex;
  std::multimap<std::size_t, void*> free;  // rounded size -> block
  std::size_t kept = 0;
  ~LargeBufferPool() {
    for (auto& kv : free) std::free(kv.second);
  }
};

LargeBufferPool& pool() {
  static LargeBufferPool p;
  return p;
}

std::size_t rounded(std::size_t bytes) {
  const std::size_t align = bytes >= kHuge ? kHuge : 64;
  return (bytes + align - 1) / align * align;
}

}  // namespace

void* aligned_allocate(std::size_t bytes) {
  if (bytes == 0) return nullptr;
  const std::size_t size = rounded(bytes);
  if (size >= kHuge) {
    LargeBufferPool& p = pool();
    std::lock_guard<std::mutex> lock(p.mutex);
    auto it = p.free.find(size);
    if (it != p.free.end()) {
      void* block = it->second;
      p.free.erase(it);
      p.kept -= size;
      return block;
    }
  }
  void* block = std::aligned_alloc(size >= kHuge ? kHuge : 64, size);
  if (!block) throw std::bad_alloc();
  if (size >= kHuge) madvise(block, size, MADV_HUGEPAGE);  // advisory: failure is harmless
  return block;
}

void aligned_free(void* block, std::size_t bytes) {
  if (!block) return;
  const std::size_t size = rounded(bytes);
  if (size >= kHuge) {
    LargeBufferPool& p = pool();
    std::lock_guard<std::mutex> lock(p.mutex);
    if (p.kept + size <= kKeepBytes) {
      p.free.emplace(size, block);
      p.kept += size;
      return;
    }
  }
  std::free(block);
}

namespace {

enum class Kind { DftForward, DftBackward, R2C, C2R, Dct1 };

// Everything FFTW's new-array execute requires to be unchanged, plus the thread count.
using Key = std::tuple<int, std::vector<std::ptrdiff_t>, bool, int, int, int>;

// FFTW hands its parallel loops to this callback; running them with tbb::parallel_for keeps one
// thread pool for the whole library (and honours tbb::global_control).
void tbb_threads_callback(void* (*work)(char*), char* jobdata, std::size_t elsize, int njobs,
                          void* /*data*/) {
  tbb::parallel_for(0, njobs, [&](int i) { work(jobdata + elsize * std::size_t(i)); });
}

class PlanCache {
 public:
  static PlanCache& instance() {
    static PlanCache cache;
    return cache;
  }

  // The cached plan for this problem, created (FFTW_ESTIMATE: the arrays are not touched while
  // planning, and the heuristic plans are within ~15% of measured ones for these shapes) on
  // first use.
  fftwf_plan get(Kind kind, const std::vector<Dim>& dims, const std::vector<Dim>& loops, void* in,
                 void* out, int requested_threads) {
    // TBB's limit here: the arena's, capped by a tbb::global_control (--threads) if any.
    const int available =
        std::max<int>(1, std::min<int>(tbb::this_task_arena::max_concurrency(),
                                       int(tbb::global_control::active_value(
                                           tbb::global_control::max_allowed_parallelism))));
    const int threads = requested_threads > 0 ? requested_threads : available;
    std::vector<std::ptrdiff_t> shape;
    for (const auto* v : {&dims, &loops}) {
      shape.push_back(std::ptrdiff_t(v->size()));
      for (const Dim& d : *v) {
        shape.push_back(d.n);
        shape.push_back(d.in_stride);
        shape.push_back(d.out_stride);
      }
    }
    const Key key{int(kind),
                  shape,
                  in == out,
                  fftwf_alignment_of(static_cast<float*>(in)),
                  fftwf_alignment_of(static_cast<float*>(out)),
                  threads};
    std::lock_guard<std::mutex> lock(m_mutex);
    auto it = m_plans.find(key);
    if (it != m_plans.end()) return it->second;

    std::vector<fftwf_iodim64> d(dims.size()), l(loops.size());
    for (std::size_t i = 0; i < dims.size(); ++i)
      d[i] = {dims[i].n, dims[i].in_stride, dims[i].out_stride};
    for (std::size_t i = 0; i < loops.size(); ++i)
      l[i] = {loops[i].n, loops[i].in_stride, loops[i].out_stride};
    fftwf_plan_with_nthreads(threads);
    const unsigned flags = FFTW_ESTIMATE;
    const int rank = int(d.size()), loop_rank = int(l.size());
    fftwf_plan plan = nullptr;
    auto* cin = static_cast<fftwf_complex*>(in);
    auto* cout = static_cast<fftwf_complex*>(out);
    auto* rin = static_cast<float*>(in);
    auto* rout = static_cast<float*>(out);
    switch (kind) {
      case Kind::DftForward:
        plan = fftwf_plan_guru64_dft(rank, d.data(), loop_rank, l.data(), cin, cout, FFTW_FORWARD,
                                     flags);
        break;
      case Kind::DftBackward:
        plan = fftwf_plan_guru64_dft(rank, d.data(), loop_rank, l.data(), cin, cout, FFTW_BACKWARD,
                                     flags);
        break;
      case Kind::R2C:
        plan = fftwf_plan_guru64_dft_r2c(rank, d.data(), loop_rank, l.data(), rin, cout, flags);
        break;
      case Kind::C2R:
        plan = fftwf_plan_guru64_dft_c2r(rank, d.data(), loop_rank, l.data(), cin, rout, flags);
        break;
      case Kind::Dct1: {
        std::vector<fftwf_r2r_kind> kinds(d.size(), FFTW_REDFT00);
        plan = fftwf_plan_guru64_r2r(rank, d.data(), loop_rank, l.data(), rin, rout, kinds.data(),
                                     flags);
        break;
      }
    }
    if (!plan) throw RuntimeError("FFTW could not plan a transform of this shape");
    m_plans.emplace(key, plan);
    return plan;
  }

  std::size_t size() {
    std::lock_guard<std::mutex> lock(m_mutex);
    return m_plans.size();
  }

 private:
  PlanCache() {
    fftwf_init_threads();
    fftwf_threads_set_callback(&tbb_threads_callback, nullptr);
  }
  ~PlanCache() {
    for (auto& kv : m_plans) fftwf_destroy_plan(kv.second);
  }

  std::mutex m_mutex;
  std::map<Key, fftwf_plan> m_plans;
};

}  // namespace

void dft(const std::vector<Dim>& dims, const std::vector<Dim>& loops, Direction direction,
         cfloat* in, cfloat* out, int threads) {
  const Kind kind = direction == Direction::Forward ? Kind::DftForward : Kind::DftBackward;
  fftwf_plan p = PlanCache::instance().get(kind, dims, loops, in, out, threads);
  fftwf_execute_dft(p, reinterpret_cast<fftwf_complex*>(in), reinterpret_cast<fftwf_complex*>(out));
}

void r2c(const std::vector<Dim>& dims, const std::vector<Dim>& loops, float* in, cfloat* out,
         int threads) {
  fftwf_plan p = PlanCache::instance().get(Kind::R2C, dims, loops, in, out, threads);
  fftwf_execute_dft_r2c(p, in, reinterpret_cast<fftwf_complex*>(out));
}

void c2r(const std::vector<Dim>& dims, const std::vector<Dim>& loops, cfloat* in, float* out,
         int threads) {
  fftwf_plan p = PlanCache::instance().get(Kind::C2R, dims, loops, in, out, threads);
  fftwf_execute_dft_c2r(p, reinterpret_cast<fftwf_complex*>(in), out);
}

void dct1(const std::vector<Dim>& dims, const std::vector<Dim>& loops, float* in, float* out,
          int threads) {
  fftwf_plan p = PlanCache::instance().get(Kind::Dct1, dims, loops, in, out, threads);
  fftwf_execute_r2r(p, in, out);
}

std::size_t plans_created() {
  return PlanCache::instance().size();
}

int good_size(int n) {
  for (int m = std::max(n, 1);; ++m) {
    int r = m;
    for (int f : {2, 3, 5, 7})
      while (r % f == 0) r /= f;
    if (r == 1) return m;
  }
}

}  // namespace ellipsis::fft

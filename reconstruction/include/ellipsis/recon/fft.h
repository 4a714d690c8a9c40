// Single-precision FFTs through FFTW's guru interface, for the Fourier reconstructions (LCT, f-k,
// phasor fields). FFTW stays a private dependency of ellipsis_recon: this header names none of
// its types.
//
// Plans are created once per transform shape and cached for the life of the process (the planner
// is serialised by a mutex; execution is thread-safe), then executed on any arrays with the same
// SIMD alignment and in-place-ness (FFTW's new-array execute). FFTW's parallel loops run on TBB's
// thread pool (fftwf_threads_set_callback), so a tbb::global_control limits them like every other
// loop of the library; the thread count is part of the plan key.
#pragma once

#include <complex>
#include <cstddef>
#include <vector>

namespace ellipsis::fft {

using cfloat = std::complex<float>;  // layout-compatible with fftwf_complex

// One dimension of a guru transform or of its loop: length and strides, in elements of the input
// and output arrays' types (reals for the real side of r2c/c2r, complexes for the other).
struct Dim {
  int n = 0;
  std::ptrdiff_t in_stride = 1;
  std::ptrdiff_t out_stride = 1;
};

// SIMD-aligned allocation (at least 64 bytes; throws std::bad_alloc when out of memory). Blocks
// of 2 MB and more are kept mapped for reuse after release (up to 1 GB in all).
void* aligned_allocate(std::size_t bytes);
void aligned_free(void* p, std::size_t bytes);

// An array from aligned_allocate, uninitialised, movable, not copyable.
template <class T>
class Buffer {
 public:
  Buffer() = default;
  explicit Buffer(std::size_t n)
      : m_data(static_cast<T*>(aligned_allocate(n * sizeof(T)))), m_size(n) {}
  ~Buffer() { aligned_free(m_data, m_size * sizeof(T)); }
  Buffer(Buffer&& o) noexcept : m_data(o.m_data), m_size(o.m_size) {
    o.m_data = nullptr;
    o.m_size = 0;
  }
  Buffer& operator=(Buffer&& o) noexcept {
    if (this != &o) {
      aligned_free(m_data, m_size * sizeof(T));
      m_data = o.m_data;
      m_size = o.m_size;
      o.m_data = nullptr;
      o.m_size = 0;
    }
    return *this;
  }
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  T* data() { return m_data; }
  const T* data() const { return m_data; }
  std::size_t size() const { return m_size; }
  T& operator[](std::size_t i) { return m_data[i]; }
  const T& operator[](std::size_t i) const { return m_data[i]; }

 private:
  T* m_data = nullptr;
  std::size_t m_size = 0;
};

// Complex DFT, unnormalised: out[k] = sum_n in[n] exp(sign 2 pi i n k / N), sign = -1 (Forward)
// or +1 (Backward), over the `dims` (rank 1-3), repeated over the `loops`.
// `threads`: 0 = as many as TBB allows here; 1 for small transforms run inside a parallel loop.
enum class Direction { Forward = -1, Backward = 1 };
void dft(const std::vector<Dim>& dims, const std::vector<Dim>& loops, Direction direction,
         cfloat* in, cfloat* out, int threads = 0);

// Real to half-complex (the last dim's output holds n / 2 + 1 values) and back; c2r destroys its
// input. dims[i].n is the logical (real) length.
void r2c(const std::vector<Dim>& dims, const std::vector<Dim>& loops, float* in, cfloat* out,
         int threads = 0);
void c2r(const std::vector<Dim>& dims, const std::vector<Dim>& loops, cfloat* in, float* out,
         int threads = 0);

// DCT-I (FFTW REDFT00, unnormalised): Y_k = X_0 + (-1)^k X_{n-1} + 2 sum_{j=1}^{n-2} X_j
// cos(pi j k / (n - 1)); with n = N + 1 it is the DFT of length 2N of an even sequence.
void dct1(const std::vector<Dim>& dims, const std::vector<Dim>& loops, float* in, float* out,
          int threads = 0);

// The number of plans created so far (tests check that plans are reused).
std::size_t plans_created();

// The smallest n' >= n whose prime factors are all 2, 3, 5 or 7 (sizes FFTW transforms fastest).
int good_size(int n);

}  // namespace ellipsis::fft

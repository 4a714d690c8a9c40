#include "ellipsis/core/parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>

namespace ellipsis {

struct ThreadLimit::Impl {
  std::unique_ptr<tbb::global_control> control;
};

ThreadLimit::ThreadLimit(int threads) : m_impl(std::make_unique<Impl>()) {
  m_threads = threads > 0 ? threads : hardware_threads();
  m_impl->control = std::make_unique<tbb::global_control>(
      tbb::global_control::max_allowed_parallelism, std::size_t(m_threads));
}

ThreadLimit::~ThreadLimit() = default;

void parallel_for(std::size_t n, const std::function<void(std::size_t)>& body, std::size_t grain) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain ? grain : 1),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) body(i);
                    });
}

int hardware_threads() { return tbb::info::default_concurrency(); }

}  // namespace ellipsis

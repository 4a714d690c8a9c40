// Threading: one TBB arena sized by --threads, and a parallel loop over independent work items.
// Work items never share mutable state or random streams, so results do not depend on the thread
// count or on scheduling.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>

namespace ellipsis {

// Limits TBB to `threads` worker threads while alive (0 = all hardware threads).
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads);
  ~ThreadLimit();
  int threads() const { return m_threads; }

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
  int m_threads = 0;
};

// Calls body(i) for every i in [0, n), in parallel, each i exactly once (grain: items per task).
void parallel_for(std::size_t n, const std::function<void(std::size_t)>& body,
                  std::size_t grain = 1);

// Hardware threads available.
int hardware_threads();

}  // namespace ellipsis

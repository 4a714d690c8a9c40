// A progress bar on stderr: thread-safe `advance`, redrawn at most ~10 times a second, silent
// when disabled (--quiet, or stderr is not a terminal).
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace ellipsis {

class ProgressBar {
 public:
  ProgressBar(std::string label, std::size_t total, bool enabled);
  ~ProgressBar();  // finishes the line if anything was drawn
  void advance(std::size_t n = 1);
  void set_total(std::size_t total) { m_total = total; }
  void finish();

 private:
  void draw(std::size_t done);

  std::string m_label;
  std::atomic<std::size_t> m_total;
  std::atomic<std::size_t> m_done{0};
  bool m_enabled;
  bool m_drawn = false;
  std::mutex m_mutex;
  std::chrono::steady_clock::time_point m_start, m_last;
};

}  // namespace ellipsis

#include "ellipsis/core/progress.h"

#include <fmt/format.h>

#include <cstdio>

namespace ellipsis {

ProgressBar::ProgressBar(std::string label, std::size_t total, bool enabled)
    : m_label(std::move(label)), m_total(total), m_enabled(enabled) {
  m_start = m_last = std::chrono::steady_clock::now();
}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::advance(std::size_t n) {
  const std::size_t done = m_done.fetch_add(n) + n;
  if (!m_enabled) return;
  const auto now = std::chrono::steady_clock::now();
  std::unique_lock lock(m_mutex, std::try_to_lock);
  if (!lock.owns_lock()) return;
  if (now - m_last < std::chrono::milliseconds(100) && done < m_total) return;
  m_last = now;
  draw(done);
}

void ProgressBar::draw(std::size_t done) {
  const std::size_t total = m_total;
  const double frac = total ? std::min(1.0, double(done) / double(total)) : 1.0;
  const int width = 40;
  const int filled = int(frac * width);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
  fmt::print(stderr, "\r{} [{}{}] {:5.1f}% {:.1f}s", m_label, std::string(filled, '#'),
             std::string(width - filled, '.'), 100.0 * frac, secs);
  std::fflush(stderr);
  m_drawn = true;
}

void ProgressBar::finish() {
  if (!m_enabled) return;
  std::lock_guard lock(m_mutex);
  if (m_drawn) {
    draw(m_done.load());
    fmt::print(stderr, "\n");
    m_drawn = false;
  }
}

}  // namespace ellipsis

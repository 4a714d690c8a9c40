// AtomicFile: the temporary sits beside the target (same directory, hence same file system), so
// the final std::filesystem::rename is an atomic replace (POSIX rename(2)). Its name keeps the
// target's extension last (writers such as cv::imwrite choose the format from it) and holds the
// pid and a process-wide counter, so concurrent writers (threads or processes) never collide.
// A process killed before its commit (kill -9, power loss) leaves its temporary behind; the next
// AtomicFile for the same target removes the temporaries of writers that are no longer alive
// (the pid in the name has no process), so a rerun leaves no partial file (docs/reliability.md).
#include "ellipsis/io/atomic_file.h"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <csignal>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

#include "ellipsis/core/error.h"

namespace ellipsis {

namespace {
std::atomic<unsigned long> g_counter{0};

// Removes ".<name>.<pid>-<n>.tmp<ext>" beside `target` when process <pid> is gone. A pid reused
// by an unrelated live process keeps its file: harmless, it is removed by a later run.
void remove_stale_temporaries(const std::filesystem::path& target) {
  const std::filesystem::path parent = target.parent_path().empty() ? "." : target.parent_path();
  // Built with append: GCC 12 warns (-Wrestrict, a false positive) on "." + string + ".".
  std::string prefix(1, '.'), suffix(".tmp");
  prefix.append(target.filename().string()).push_back('.');
  suffix.append(target.extension().string());
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(parent, ec)) {
    const std::string name = entry.path().filename().string();
    const std::string_view view(name);
    if (view.size() <= prefix.size() + suffix.size() || !view.starts_with(prefix) ||
        !view.ends_with(suffix))
      continue;
    // "<pid>-<n>" between prefix and suffix.
    const std::string_view middle =
        view.substr(prefix.size(), view.size() - prefix.size() - suffix.size());
    long pid = 0;
    const auto [end, err] = std::from_chars(middle.data(), middle.data() + middle.size(), pid);
    if (err != std::errc() || end == middle.data() || *end != '-' || pid <= 0) continue;
    if (pid == long(getpid())) continue;
    if (kill(pid_t(pid), 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to judge)
    std::error_code rm;
    std::filesystem::remove(entry.path(), rm);
  }
}
}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target) : m_target(std::move(target)) {
  if (m_target.empty() || !m_target.has_filename())
    throw RuntimeError(fmt::format("cannot write '{}': not a file path", m_target.string()));
  const std::filesystem::path parent = m_target.parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
    if (ec || !std::filesystem::is_directory(parent))
      throw RuntimeError(fmt::format("cannot create directory '{}' for '{}': {}", parent.string(),
                                     m_target.string(),
                                     ec ? ec.message() : std::string("not a directory")));
  }
  const std::string name =
      fmt::format(".{}.{}-{}.tmp{}", m_target.filename().string(), static_cast<long>(getpid()),
                  g_counter.fetch_add(1), m_target.extension().string());
  m_temp = parent.empty() ? std::filesystem::path(name) : parent / name;
  remove_stale_temporaries(m_target);
}

AtomicFile::~AtomicFile() {
  if (m_committed) return;
  std::error_code ec;  // never throw from a destructor; a missing temporary is fine
  std::filesystem::remove(m_temp, ec);
}

void AtomicFile::commit() {
  if (m_committed) return;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(m_temp, ec))
    throw RuntimeError(fmt::format("cannot write '{}': the temporary file '{}' was not written",
                                   m_target.string(), m_temp.string()));
  std::filesystem::rename(m_temp, m_target, ec);
  if (ec)
    throw RuntimeError(fmt::format("cannot write '{}': rename from '{}' failed: {}",
                                   m_target.string(), m_temp.string(), ec.message()));
  m_committed = true;
}

void write_text_atomically(const std::filesystem::path& path, std::string_view text) {
  AtomicFile file(path);
  {
    std::ofstream out(file.temp_path(), std::ios::binary);
    out.write(text.data(), std::streamsize(text.size()));
    out.close();
    if (!out) throw RuntimeError(fmt::format("cannot write '{}'", path.string()));
  }
  file.commit();
}

namespace {

std::filesystem::path strip_trailing_slash(std::filesystem::path p) {
  std::string s = p.string();
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  return s;
}

}  // namespace

AtomicDirectory::AtomicDirectory(std::filesystem::path target)
    : m_target(strip_trailing_slash(std::move(target))) {
  if (m_target.empty() || !m_target.has_filename())
    throw RuntimeError(fmt::format("cannot write '{}': not a directory path", m_target.string()));
  const std::filesystem::path parent = m_target.parent_path();
  const std::string name = fmt::format(".{}.{}-{}.tmpdir", m_target.filename().string(),
                                       static_cast<long>(getpid()), g_counter.fetch_add(1));
  m_temp = parent.empty() ? std::filesystem::path(name) : parent / name;
  std::error_code ec;
  std::filesystem::create_directories(m_temp, ec);
  if (ec)
    throw RuntimeError(fmt::format("cannot create directory '{}' for '{}': {}", m_temp.string(),
                                   m_target.string(), ec.message()));
}

AtomicDirectory::~AtomicDirectory() {
  if (m_committed) return;
  std::error_code ec;
  std::filesystem::remove_all(m_temp, ec);
}

void AtomicDirectory::commit() {
  if (m_committed) return;
  std::error_code ec;
  std::filesystem::path aside;
  if (std::filesystem::exists(m_target, ec)) {
    if (!std::filesystem::is_directory(m_target, ec))
      throw RuntimeError(
          fmt::format("cannot write '{}': it exists and is not a directory", m_target.string()));
    aside = m_temp;
    aside += ".old";
    std::filesystem::rename(m_target, aside, ec);
    if (ec)
      throw RuntimeError(fmt::format("cannot replace '{}': {}", m_target.string(), ec.message()));
  }
  std::filesystem::rename(m_temp, m_target, ec);
  if (ec) {
    std::error_code restore;
    if (!aside.empty()) std::filesystem::rename(aside, m_target, restore);
    throw RuntimeError(fmt::format("cannot write '{}': rename from '{}' failed: {}",
                                   m_target.string(), m_temp.string(), ec.message()));
  }
  m_committed = true;
  if (!aside.empty()) std::filesystem::remove_all(aside, ec);
}

}  // namespace ellipsis

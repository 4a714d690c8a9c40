// Atomic output: write to a temporary file beside the target, then rename it over the target.
// A failed or interrupted run leaves the target untouched and no half-written file behind.
#pragma once

#include <filesystem>

namespace ellipsis {

class AtomicFile {
 public:
  // Creates the parent directory of `target` if needed. Picks a unique temporary path beside it.
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();  // removes the temporary file unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::filesystem::path& temp_path() const { return m_temp; }
  const std::filesystem::path& target() const { return m_target; }
  void commit();  // rename temp -> target; throws RuntimeError on failure

 private:
  std::filesystem::path m_target;
  std::filesystem::path m_temp;
  bool m_committed = false;
};

}  // namespace ellipsis

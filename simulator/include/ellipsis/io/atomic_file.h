// Atomic output: write to a temporary file beside the target, then rename it over the target.
// A failed or interrupted run leaves the target untouched and no half-written file behind.
#pragma once

#include <filesystem>
#include <string_view>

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

// Writes `text` to `path` atomically (an AtomicFile); RuntimeError "cannot write 'PATH'" when
// the write fails. Reports, configs and JSON files of every room go through it.
void write_text_atomically(const std::filesystem::path& path, std::string_view text);

// The same for a directory of files (an x-t streak set): fill temp_path(), then commit() moves it
// to the target. An existing target is first renamed aside and removed only after the new
// directory is in place, so a failure at any point leaves either the old or the new set whole.
class AtomicDirectory {
 public:
  explicit AtomicDirectory(std::filesystem::path target);  // creates the temporary directory
  ~AtomicDirectory();  // removes the temporary directory unless commit() succeeded
  AtomicDirectory(const AtomicDirectory&) = delete;
  AtomicDirectory& operator=(const AtomicDirectory&) = delete;

  const std::filesystem::path& temp_path() const { return m_temp; }
  void commit();

 private:
  std::filesystem::path m_target;
  std::filesystem::path m_temp;
  bool m_committed = false;
};

}  // namespace ellipsis

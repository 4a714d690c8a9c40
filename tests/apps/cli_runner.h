// Runs the built `ellipsis` program in a shell and captures its exit status and output.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace ellipsis::test {

struct CliResult {
  int status = -1;
  std::string out, err;
};

// An empty directory `<temp>/<stem><pid>` (removed first if a previous run left it).
inline std::filesystem::path fresh_temp_dir(const std::string& stem) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / (stem + std::to_string(getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// `args` is appended to the program path as shell words (quote them as needed).
inline CliResult run_ellipsis(const std::string& args, const std::filesystem::path& cwd = {}) {
  static int counter = 0;
  const auto dir = std::filesystem::temp_directory_path() / "ellipsis_cli_runs";
  std::filesystem::create_directories(dir);
  const auto base = dir / ("run" + std::to_string(getpid()) + "_" + std::to_string(counter++));
  const std::string cd = cwd.empty() ? "" : "cd '" + cwd.string() + "' && ";
  const std::string cmd = cd + "'" + std::string(ELLIPSIS_EXE) + "' " + args + " > '" +
                          base.string() + ".out' 2> '" + base.string() + ".err' < /dev/null";
  const int raw = std::system(cmd.c_str());
  CliResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(base.string() + ".out");
  r.err = slurp(base.string() + ".err");
  std::filesystem::remove(base.string() + ".out");
  std::filesystem::remove(base.string() + ".err");
  return r;
}

}  // namespace ellipsis::test

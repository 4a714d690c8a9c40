// Typed errors of the ellipsis libraries. Only `main` catches them: it maps InputError (and its
// subclasses) to exit status 2 and every other failure to 1. A location names the file and,
// where there is one, the 1-based line:column of the offending text.
#pragma once

#include <stdexcept>
#include <string>

namespace ellipsis {

struct SourceLocation {
  std::string file;  // file path, or a pseudo-source such as "--set render.samples=abc"
  int line = 0;      // 1-based; 0 = unknown
  int column = 0;    // 1-based; 0 = unknown

  std::string str() const;  // "file:line:column", "file:line" or "file"
};

// Bad user input: malformed or invalid config, missing or broken mesh or capture file,
// impossible parameters. Exit status 2.
class InputError : public std::runtime_error {
 public:
  InputError(SourceLocation where, const std::string& what);
  explicit InputError(const std::string& what);

  const SourceLocation& where() const { return m_where; }
  const std::string& message() const { return m_message; }

 private:
  SourceLocation m_where;
  std::string m_message;
};

// A config key problem: unknown key, wrong type, out-of-range value.
class ConfigError : public InputError {
 public:
  using InputError::InputError;
};

// Failure that is not the user's input: I/O errors while writing, library failures. Exit 1.
class RuntimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ellipsis

#include "ellipsis/core/error.h"

#include <fmt/format.h>

namespace ellipsis {

std::string SourceLocation::str() const {
  if (line > 0 && column > 0) return fmt::format("{}:{}:{}", file, line, column);
  if (line > 0) return fmt::format("{}:{}", file, line);
  return file;
}

namespace {
std::string compose(const SourceLocation& where, const std::string& what) {
  const std::string loc = where.str();
  return loc.empty() ? what : loc + ": " + what;
}
}  // namespace

InputError::InputError(SourceLocation where, const std::string& what)
    : std::runtime_error(compose(where, what)), m_where(std::move(where)), m_message(what) {}

InputError::InputError(const std::string& what)
    : std::runtime_error(what), m_message(what) {}

}  // namespace ellipsis

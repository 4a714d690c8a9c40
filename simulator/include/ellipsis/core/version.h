#pragma once

#include <string_view>

namespace ellipsis {
// The project version, recorded in every capture's scene_info.
constexpr std::string_view version_string() { return "0.1.0"; }
}  // namespace ellipsis

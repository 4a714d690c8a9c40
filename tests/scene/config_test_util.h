// Shared by the tests that parse render configs from text (tests/scene, tests/render): the
// parse with `--set` overrides, and the message of the ConfigError a text must raise.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "ellipsis/scene/render_config.h"

namespace ellipsis::test {

// `text` parsed as the config file `name`, after `overrides` (key.path=value).
inline RenderConfig parse_config(const std::string& text,
                                 const std::vector<std::string>& overrides = {},
                                 const std::string& name = "test.yaml") {
  auto doc = ConfigDocument::load_string(text, name);
  for (const auto& o : overrides) doc->apply_override(o);
  return parse_render_config(ConfigNode::root(doc));
}

// The message of the ConfigError that parsing `text` raises; a test failure if it raises none.
inline std::string config_error_of(const std::string& text, const std::string& name = "test.yaml") {
  try {
    parse_config(text, {}, name);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return {};
}

}  // namespace ellipsis::test

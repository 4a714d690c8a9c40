// Regressions found by fuzz/fuzz_config (docs/reliability.md "Fuzzing"): a YAML key that is a map
// or a sequence ("? {albedo: 1.0}") escaped yaml-cpp's conversion as YAML::TypedBadConversion
// (std::terminate in the fuzzer, exit 1 in the program); it is a located ConfigError (exit 2).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "ellipsis/core/config_node.h"
#include "ellipsis/core/error.h"
#include "ellipsis/scene/render_config.h"

namespace ellipsis {
namespace {

const std::filesystem::path kData = std::filesystem::path(ELLIPSIS_SOURCE_DIR) / "tests/data/fuzz";

// Parses `text` as a render config; expects a ConfigError at `line` containing `needle`.
void expect_config_error(const std::string& text, int line, const std::string& needle) {
  try {
    (void)parse_render_config(ConfigNode::root(ConfigDocument::load_string(text, "fuzz.yaml")));
    FAIL() << "expected a ConfigError for:\n" << text;
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("fuzz.yaml:" + std::to_string(line) + ":"), std::string::npos) << msg;
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
  }
}

TEST(ConfigFuzzRegression, MapAsKeyInTheFuzzersInputIsALocatedError) {
  // The fuzzer's reproducer: configs/default.yaml mangled, line 15 is "?  albedo: 1.0".
  std::ifstream in(kData / "config_map_as_key.yaml", std::ios::binary);
  const std::string text(std::istreambuf_iterator<char>(in), {});
  expect_config_error(text, 15, "must be a name, not a YAML map");
}

TEST(ConfigFuzzRegression, MapOrSequenceKeysAreLocatedErrorsAtAnyDepth) {
  expect_config_error("? [a, b]\n: 1\n", 1, "at the top level must be a name, not a YAML sequence");
  expect_config_error("time: {bins: 8}\nwall:\n  ? {size: 1}\n  : 2\n", 3,
                      "in 'wall' must be a name, not a YAML map");
}

}  // namespace
}  // namespace ellipsis

// scene_info must stay readable by tal: tal.io.read_capture yaml-loads it and, whenever it has a
// `config` key, reads scene_info['config']['mitsuba_variant'] (its own render config).
#include <gtest/gtest.h>

#include "ellipsis/io/scene_info.h"

namespace ellipsis {
namespace {

TEST(SceneInfo, OurConfigKeyIsAcceptedByTal) {
  const std::string info = "generator: ellipsis\nellipsis_config:\n  time: {bins: 8}\n";
  EXPECT_EQ(tal_scene_info_problem(info), "");
  const auto config = stored_render_config(info);
  ASSERT_TRUE(config.has_value());
  EXPECT_NE(config->find("bins: 8"), std::string::npos) << *config;
}

TEST(SceneInfo, ConfigWithoutMitsubaVariantBreaksTal) {
  // The layout ellipsis wrote before: tal raised KeyError: 'mitsuba_variant' on it.
  const std::string old = "generator: ellipsis\nconfig:\n  time: {bins: 8}\n";
  EXPECT_NE(tal_scene_info_problem(old), "");
  // ... and we still read our config back from such files.
  const auto config = stored_render_config(old);
  ASSERT_TRUE(config.has_value());
  EXPECT_NE(config->find("bins: 8"), std::string::npos);
}

TEST(SceneInfo, TalsOwnConfigIsNotMistakenForOurs) {
  const std::string tal = "config:\n  mitsuba_variant: llvm_mono\n  scan_type: confocal\n";
  EXPECT_EQ(tal_scene_info_problem(tal), "");
  EXPECT_FALSE(stored_render_config(tal).has_value());
}

TEST(SceneInfo, NonMappingsAndBrokenYaml) {
  EXPECT_EQ(tal_scene_info_problem(""), "");
  EXPECT_NE(tal_scene_info_problem("- a\n- b\n"), "");
  EXPECT_NE(tal_scene_info_problem("key: [unclosed\n"), "");
  EXPECT_NE(tal_scene_info_problem("config: 3\n"), "");
  EXPECT_FALSE(stored_render_config("").has_value());
  EXPECT_FALSE(stored_render_config("just text").has_value());
}

TEST(SceneInfo, KeysThatAreNotNamesAreWrappedNotThrown) {
  // Found by fuzzing (docs/reliability.md): a map as a key made yaml-cpp's conversion throw out
  // of the tal writer. Python's yaml.safe_load refuses such a key (unhashable), so it is a tal
  // problem, and the text is kept whole under original_scene_info.
  const std::string info = "config: {time: 1}\n? [a, b]\n: 1\n";
  EXPECT_NE(tal_scene_info_problem(info).find("not a name"), std::string::npos);
  const std::string fixed = tal_readable_scene_info(info);
  EXPECT_EQ(tal_scene_info_problem(fixed), "") << fixed;
  EXPECT_NE(fixed.find("original_scene_info"), std::string::npos) << fixed;
}

}  // namespace
}  // namespace ellipsis

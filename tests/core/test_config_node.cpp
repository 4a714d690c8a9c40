// The config layer's valid keys are the keys a parser asked for (core/config_node.h): a key read
// by get_*, child or has is valid, any other is refused at its line:column with the asked keys
// listed in the order asked; and the one YAML writer (core/yaml_writer.h) writes what reads back.
#include <gtest/gtest.h>

#include <string>

#include "ellipsis/core/config_node.h"
#include "ellipsis/core/yaml_writer.h"

namespace ellipsis {
namespace {

std::string error_of(const ConfigNode& n) {
  try {
    n.reject_unread_keys();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigNode, ValidKeysAreTheKeysAsked) {
  const auto doc = ConfigDocument::load_string("a: {x: 1, y: 2, z: 3}\n", "t.yaml");
  const ConfigNode root = ConfigNode::root(doc);
  const ConfigNode a = root.child("a");
  EXPECT_EQ(a.get_int("x", 0, 0, 9), 1);
  EXPECT_TRUE(a.has("y"));  // asking whether it is there makes it valid too
  (void)a.get_double("w", 0.0);  // asked, absent: valid, listed
  const std::string msg = error_of(a);
  // At the unread key, with the asked keys in the order asked.
  EXPECT_NE(msg.find("t.yaml:1:17: unknown key 'z' in 'a'; valid keys: x, y, w"), std::string::npos)
      << msg;
  // A key asked of a fresh view of the same section counts (the record is per path).
  (void)root.child("a").get_int("z", 0, 0, 9);
  EXPECT_EQ(error_of(a), "");
  // The root asked only for `a`; a key asked in `a` is not valid at the top level.
  EXPECT_EQ(error_of(root), "");
  const auto doc2 = ConfigDocument::load_string("x: 1\n", "t.yaml");
  const ConfigNode root2 = ConfigNode::root(doc2);
  (void)root2.child("a").get_int("x", 0, 0, 9);
  EXPECT_NE(error_of(root2).find("unknown key 'x' at the top level; valid keys: a"),
            std::string::npos)
      << error_of(root2);
}

TEST(ConfigNode, ASectionThatIsNotAMapListsTheAskedKeys) {
  const auto doc = ConfigDocument::load_string("a: 5\n", "t.yaml");
  const ConfigNode a = ConfigNode::root(doc).child("a");
  (void)a.get_bool("on", false);
  (void)a.get_string("name", "");
  EXPECT_NE(error_of(a).find("expected a map with keys on, name"), std::string::npos) << error_of(a);
}

TEST(YamlWriter, WritesWhatReadsBack) {
  YamlWriter w;
  w.begin_map();
  w.key("d").value(0.1);
  w.key("i").value(-3);
  w.key("u").value(7ull);
  w.key("b").value(true);
  w.key("s").value("two words");
  w.key("v").flow(std::array<double, 2>{1.5, 1e-300});
  w.key(3).value(2.5);  // an integer key
  w.end_map();
  const auto doc = ConfigDocument::load_string(w.str(), "w.yaml");
  const ConfigNode r = ConfigNode::root(doc);
  EXPECT_EQ(r.get_double("d", 0.0), 0.1);  // 17 digits: the same double
  EXPECT_EQ(r.get_int("i", 0, -9, 9), -3);
  EXPECT_EQ(r.get_int("u", 0, 0, 9), 7);
  EXPECT_TRUE(r.get_bool("b", false));
  EXPECT_EQ(r.get_string("s", ""), "two words");
  const auto v = r.get_doubles<2>("v", {0.0, 0.0});
  EXPECT_EQ(v[0], 1.5);
  EXPECT_EQ(v[1], 1e-300);
  EXPECT_EQ(r.get_double("3", 0.0), 2.5);
  EXPECT_NE(w.str().find("v: [1.5, 1e-300]"), std::string::npos) << w.str();
}

}  // namespace
}  // namespace ellipsis

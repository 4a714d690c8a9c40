// The one place YAML is read. A ConfigNode wraps a yaml-cpp node with where it came from (the
// config file, or a `--set key=value` override), and turns it into typed values with located
// errors: unknown keys (listing the valid ones), wrong types and out-of-range values all throw
// ConfigError naming file:line:column. Typed config structs are built from ConfigNodes in their
// parse functions (render_config.cpp, the reconstruction options); nothing else sees YAML.
//
// Valid keys are the keys a parser asks for: every child()/has()/get_* of a map is noted in the
// document, and a parser ends each section with reject_unread_keys(), which refuses any key of
// that map no parser asked for and lists the asked ones. So no list of keys is kept by hand.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ellipsis/core/error.h"

namespace ellipsis {

// A YAML document plus the overrides applied to it. Shared by every ConfigNode of the document.
class ConfigDocument {
 public:
  // Parses `path`; InputError if missing, ConfigError (with line:column) if malformed.
  static std::shared_ptr<ConfigDocument> load_file(const std::filesystem::path& path);
  // The same, then apply_override for each of `overrides` in order (the `--set` of every command).
  static std::shared_ptr<ConfigDocument> load_file(const std::filesystem::path& path,
                                                   const std::vector<std::string>& overrides);
  // Parses text; `name` is what error messages call it.
  static std::shared_ptr<ConfigDocument> load_string(const std::string& text,
                                                     const std::string& name);

  // Applies `key.path=value` (value in YAML syntax; sequence elements by index, e.g.
  // scene.objects.0.albedo=0.5). Creates missing map keys; ConfigError if the path runs through
  // a scalar or an index is out of range, or the value is malformed.
  void apply_override(const std::string& assignment);

  const YAML::Node& root() const { return m_root; }
  const std::string& name() const { return m_name; }
  // Directory relative paths in this document are resolved against.
  const std::filesystem::path& base_dir() const { return m_base_dir; }
  void set_base_dir(std::filesystem::path dir) { m_base_dir = std::move(dir); }

  // Where a node came from: an override's description, or the file with its line:column.
  SourceLocation locate(const YAML::Node& node) const;

  // Notes that a parser asked for `key` of the map at dotted path `path` (ConfigNode::child).
  void note_asked(const std::string& path, std::string_view key) const;
  // The keys asked for at `path`, in the order first asked.
  std::vector<std::string> asked(const std::string& path) const;

 private:
  YAML::Node m_root;
  std::string m_name;
  std::filesystem::path m_base_dir;
  std::vector<std::pair<YAML::Node, std::string>> m_overrides;  // value node, "--set ..." text
  // Per map path, the keys asked for. Parsing a document is single-threaded; the record is not
  // part of the document's value, hence mutable.
  mutable std::map<std::string, std::vector<std::string>, std::less<>> m_asked;
};

class ConfigNode {
 public:
  ConfigNode(std::shared_ptr<const ConfigDocument> doc, YAML::Node node, std::string path,
             SourceLocation fallback_location);

  // The root of a document.
  static ConfigNode root(const std::shared_ptr<const ConfigDocument>& doc);

  const std::string& path() const { return m_path; }  // dotted key path, e.g. "capture.grid"
  bool defined() const { return m_node.IsDefined() && !m_node.IsNull(); }
  bool is_map() const { return m_node.IsMap(); }
  bool is_sequence() const { return m_node.IsSequence(); }
  bool is_scalar() const { return m_node.IsScalar(); }
  std::size_t size() const { return m_node.size(); }
  SourceLocation location() const;
  const ConfigDocument& document() const { return *m_doc; }

  // Call after a section is parsed: requires a map (or an absent node) whose keys were all asked
  // for (child, has, get_*); otherwise ConfigError at the first key no parser read, listing
  // the valid keys, i.e. those asked for.
  void reject_unread_keys() const;
  // has, child and every get_* note `key` as asked for (a valid key of this map).
  bool has(std::string_view key) const;
  ConfigNode child(std::string_view key) const;  // undefined node if absent
  ConfigNode element(std::size_t i) const;       // sequence element

  // Typed scalar reads. The key-less forms read this node itself.
  double as_double() const;
  long long as_int() const;
  bool as_bool() const;
  std::string as_string() const;
  std::vector<double> as_doubles() const;  // a sequence of numbers (a scalar reads as one)
  std::vector<long long> as_ints() const;

  // Reads key `key` or returns `fallback` when absent. Range checks throw with the location.
  double get_double(std::string_view key, double fallback) const;
  double get_double(std::string_view key, double fallback, double lo, double hi) const;
  long long get_int(std::string_view key, long long fallback, long long lo, long long hi) const;
  bool get_bool(std::string_view key, bool fallback) const;
  std::string get_string(std::string_view key, const std::string& fallback) const;
  // One of `choices`; ConfigError listing them otherwise.
  std::string get_choice(std::string_view key, const std::string& fallback,
                         std::initializer_list<std::string_view> choices) const;
  std::string get_choice(std::string_view key, const std::string& fallback,
                         std::span<const std::string_view> choices) const;
  template <std::size_t N>
  std::array<double, N> get_doubles(std::string_view key, std::array<double, N> fallback) const;
  template <std::size_t N>
  std::array<long long, N> get_ints(std::string_view key, std::array<long long, N> fallback,
                                    long long lo, long long hi) const;
  // A path relative to the document's base directory (absolute paths kept).
  std::filesystem::path get_path(std::string_view key, const std::filesystem::path& fallback) const;

  [[noreturn]] void fail(const std::string& message) const;

 private:
  std::shared_ptr<const ConfigDocument> m_doc;
  YAML::Node m_node;
  std::string m_path;
  SourceLocation m_location;  // of the node, or of its parent when it is absent
};

template <std::size_t N>
std::array<double, N> ConfigNode::get_doubles(std::string_view key,
                                              std::array<double, N> fallback) const {
  const ConfigNode c = child(key);
  if (!c.defined()) return fallback;
  const std::vector<double> v = c.as_doubles();
  if (v.size() != N) c.fail("expected a list of " + std::to_string(N) + " numbers");
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = v[i];
  return out;
}

template <std::size_t N>
std::array<long long, N> ConfigNode::get_ints(std::string_view key,
                                              std::array<long long, N> fallback, long long lo,
                                              long long hi) const {
  const ConfigNode c = child(key);
  if (!c.defined()) return fallback;
  const std::vector<long long> v = c.as_ints();
  if (v.size() != N) c.fail("expected a list of " + std::to_string(N) + " integers");
  std::array<long long, N> out{};
  for (std::size_t i = 0; i < N; ++i) {
    if (v[i] < lo || v[i] > hi)
      c.fail("element " + std::to_string(i) + " = " + std::to_string(v[i]) +
             " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    out[i] = v[i];
  }
  return out;
}

}  // namespace ellipsis

#include "ellipsis/core/config_node.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace ellipsis {

namespace {

SourceLocation mark_location(const std::string& name, const YAML::Mark& mark) {
  if (mark.is_null()) return {name, 0, 0};
  return {name, mark.line + 1, mark.column + 1};
}

std::string join_keys(std::span<const std::string_view> keys) {
  std::string out;
  for (std::string_view k : keys) {
    if (!out.empty()) out += ", ";
    out += k;
  }
  return out;
}

bool parse_index(const std::string& s, std::size_t& out) {
  if (s.empty()) return false;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && p == s.data() + s.size();
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// ConfigDocument

std::shared_ptr<ConfigDocument> ConfigDocument::load_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path.string()}, "cannot open config file");
  std::stringstream ss;
  ss << in.rdbuf();
  auto doc = load_string(ss.str(), path.string());
  doc->m_base_dir = std::filesystem::absolute(path).parent_path();
  return doc;
}

std::shared_ptr<ConfigDocument> ConfigDocument::load_file(const std::filesystem::path& path,
                                                          const std::vector<std::string>& overrides) {
  auto doc = load_file(path);
  for (const auto& o : overrides) doc->apply_override(o);
  return doc;
}

namespace {

// Keys are names. YAML allows any node as a key ("? [a, b]: 1"); such a key can never be valid,
// so the whole document is checked when it loads: the error comes first, whichever section
// holds it and whenever that section's parser runs.
void reject_non_name_keys(const YAML::Node& node, const std::string& path, const std::string& file) {
  if (node.IsSequence()) {
    for (const auto& item : node) reject_non_name_keys(item, path, file);
    return;
  }
  if (!node.IsMap()) return;
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!it->first.IsScalar())
      throw ConfigError(
          mark_location(file, it->first.Mark()),
          fmt::format("a key {} must be a name, not a YAML {}",
                      path.empty() ? "at the top level" : "in '" + path + "'",
                      it->first.IsMap() ? "map" : it->first.IsSequence() ? "sequence" : "null"));
    const std::string key = it->first.Scalar();
    reject_non_name_keys(it->second, path.empty() ? key : path + "." + key, file);
  }
}

}  // namespace

std::shared_ptr<ConfigDocument> ConfigDocument::load_string(const std::string& text,
                                                            const std::string& name) {
  auto doc = std::make_shared<ConfigDocument>();
  doc->m_name = name;
  doc->m_base_dir = std::filesystem::current_path();
  try {
    doc->m_root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(mark_location(name, e.mark), "malformed YAML: " + e.msg);
  }
  if (!doc->m_root.IsDefined() || doc->m_root.IsNull()) doc->m_root = YAML::Node(YAML::NodeType::Map);
  if (!doc->m_root.IsMap())
    throw ConfigError(mark_location(name, doc->m_root.Mark()),
                      "the top level of a config must be a map of keys");
  reject_non_name_keys(doc->m_root, "", name);
  return doc;
}

void ConfigDocument::apply_override(const std::string& assignment) {
  const std::string what = "--set " + assignment;
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError({what}, "expected key.path=value");
  const std::string key_path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError({what}, "malformed YAML value: " + e.msg);
  }
  if (!value.IsDefined()) value = YAML::Node(YAML::NodeType::Null);

  std::vector<std::string> keys;
  std::size_t start = 0;
  while (true) {
    const auto dot = key_path.find('.', start);
    keys.push_back(key_path.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (const auto& k : keys)
    if (k.empty()) throw ConfigError({what}, "empty component in key path '" + key_path + "'");

  // Walk down, creating maps where keys are missing. yaml-cpp's Node has reference semantics,
  // so `cur` is rebound with reset() rather than assigned.
  YAML::Node cur;
  cur.reset(m_root);
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    YAML::Node next;
    std::size_t index = 0;
    if (cur.IsSequence()) {
      if (!parse_index(keys[i], index) || index >= cur.size())
        throw ConfigError({what}, fmt::format("'{}' is a list of {} elements: '{}' is not an index",
                                              keys[i > 0 ? i - 1 : 0], cur.size(), keys[i]));
      next.reset(cur[index]);
    } else if (cur.IsMap() || cur.IsNull() || !cur.IsDefined()) {
      if (!cur[keys[i]].IsDefined() || cur[keys[i]].IsNull()) cur[keys[i]] = YAML::Node(YAML::NodeType::Map);
      next.reset(cur[keys[i]]);
    } else {
      throw ConfigError({what}, fmt::format("'{}' is a scalar and has no key '{}'", keys[i], keys[i + 1]));
    }
    cur.reset(next);
  }
  const std::string& last = keys.back();
  std::size_t index = 0;
  if (cur.IsSequence()) {
    if (!parse_index(last, index) || index >= cur.size())
      throw ConfigError({what}, fmt::format("'{}' is not an index of a list of {} elements", last, cur.size()));
    cur[index] = value;
  } else if (cur.IsMap() || cur.IsNull()) {
    cur[last] = value;
  } else {
    throw ConfigError({what}, fmt::format("cannot set '{}' inside a scalar", last));
  }
  m_overrides.emplace_back(value, what);
}

void ConfigDocument::note_asked(const std::string& path, std::string_view key) const {
  std::vector<std::string>& keys = m_asked[path];
  if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.emplace_back(key);
}

std::vector<std::string> ConfigDocument::asked(const std::string& path) const {
  const auto it = m_asked.find(path);
  return it == m_asked.end() ? std::vector<std::string>{} : it->second;
}

SourceLocation ConfigDocument::locate(const YAML::Node& node) const {
  for (const auto& [n, text] : m_overrides)
    if (n.is(node)) return {text};
  return mark_location(m_name, node.Mark());
}

// ---------------------------------------------------------------------------------------------
// ConfigNode

ConfigNode::ConfigNode(std::shared_ptr<const ConfigDocument> doc, YAML::Node node,
                       std::string path, SourceLocation fallback_location)
    // An absent key gives yaml-cpp an "invalid" node on which most calls throw: replace it by a
    // null node, which reads as "not defined".
    : m_doc(std::move(doc)), m_node(node.IsDefined() ? node : YAML::Node()), m_path(std::move(path)) {
  // Inside an override's value, marks refer to the value text, not the file: keep the
  // override's description for every descendant.
  const bool parent_is_override = fallback_location.file != m_doc->name();
  m_location = std::move(fallback_location);
  if (defined() && !parent_is_override) {
    SourceLocation here = m_doc->locate(m_node);
    if (here.line > 0 || here.file != m_doc->name()) m_location = here;
  }
}

ConfigNode ConfigNode::root(const std::shared_ptr<const ConfigDocument>& doc) {
  return ConfigNode(doc, doc->root(), "", {doc->name()});
}

SourceLocation ConfigNode::location() const { return m_location; }

void ConfigNode::fail(const std::string& message) const {
  const std::string key = m_path.empty() ? "" : "'" + m_path + "': ";
  throw ConfigError(m_location, key + message);
}

void ConfigNode::reject_unread_keys() const {
  if (!defined()) return;
  const std::vector<std::string> valid = m_doc->asked(m_path);
  const std::string listed = fmt::format("{}", fmt::join(valid, ", "));
  if (!m_node.IsMap()) fail("expected a map with keys " + listed);
  for (auto it = m_node.begin(); it != m_node.end(); ++it) {
    const std::string where = m_path.empty() ? "at the top level" : "in '" + m_path + "'";
    const SourceLocation at = m_doc->locate(it->first);
    // YAML allows any node as a key ("? [a, b]: 1"); ours are names.
    if (!it->first.IsScalar())
      throw ConfigError(at.line > 0 ? at : m_location,
                        fmt::format("a key {} must be a name, not a YAML {}", where,
                                    it->first.IsMap()        ? "map"
                                    : it->first.IsSequence() ? "sequence"
                                                             : "null"));
    const std::string key = it->first.Scalar();
    if (std::find(valid.begin(), valid.end(), key) != valid.end()) continue;
    throw ConfigError(at.line > 0 ? at : m_location,
                      fmt::format("unknown key '{}' {}; valid keys: {}", key, where, listed));
  }
}

bool ConfigNode::has(std::string_view key) const {
  m_doc->note_asked(m_path, key);
  return m_node.IsMap() && m_node[std::string(key)].IsDefined() &&
         !m_node[std::string(key)].IsNull();
}

ConfigNode ConfigNode::child(std::string_view key) const {
  const std::string k(key);
  const std::string p = m_path.empty() ? k : m_path + "." + k;
  m_doc->note_asked(m_path, key);
  if (!m_node.IsMap()) return ConfigNode(m_doc, YAML::Node(), p, m_location);
  // const access: does not insert the key.
  const YAML::Node& cn = m_node;
  return ConfigNode(m_doc, cn[k], p, m_location);
}

ConfigNode ConfigNode::element(std::size_t i) const {
  const std::string p = m_path + "." + std::to_string(i);
  if (!m_node.IsSequence() || i >= m_node.size()) return ConfigNode(m_doc, YAML::Node(), p, m_location);
  const YAML::Node& cn = m_node;
  return ConfigNode(m_doc, cn[i], p, m_location);
}

double ConfigNode::as_double() const {
  if (!m_node.IsScalar()) fail("expected a number");
  const std::string s = m_node.Scalar();
  double v = 0;
  try {
    std::size_t used = 0;
    v = std::stod(s, &used);
    if (used != s.size()) throw std::invalid_argument(s);
  } catch (const std::exception&) {
    fail("expected a number, got '" + s + "'");
  }
  if (!std::isfinite(v)) fail("expected a finite number, got '" + s + "'");
  return v;
}

long long ConfigNode::as_int() const {
  if (!m_node.IsScalar()) fail("expected an integer");
  const std::string s = m_node.Scalar();
  long long v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) fail("expected an integer, got '" + s + "'");
  return v;
}

bool ConfigNode::as_bool() const {
  if (!m_node.IsScalar()) fail("expected true or false");
  const std::string s = m_node.Scalar();
  if (s == "true" || s == "True" || s == "TRUE" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "False" || s == "FALSE" || s == "no" || s == "off") return false;
  fail("expected true or false, got '" + s + "'");
}

std::string ConfigNode::as_string() const {
  if (!m_node.IsScalar()) fail("expected a string");
  return m_node.Scalar();
}

std::vector<double> ConfigNode::as_doubles() const {
  if (m_node.IsScalar()) return {as_double()};
  if (!m_node.IsSequence()) fail("expected a list of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < m_node.size(); ++i) out.push_back(element(i).as_double());
  return out;
}

std::vector<long long> ConfigNode::as_ints() const {
  if (m_node.IsScalar()) return {as_int()};
  if (!m_node.IsSequence()) fail("expected a list of integers");
  std::vector<long long> out;
  for (std::size_t i = 0; i < m_node.size(); ++i) out.push_back(element(i).as_int());
  return out;
}

double ConfigNode::get_double(std::string_view key, double fallback) const {
  const ConfigNode c = child(key);
  return c.defined() ? c.as_double() : fallback;
}

double ConfigNode::get_double(std::string_view key, double fallback, double lo, double hi) const {
  const ConfigNode c = child(key);
  if (!c.defined()) return fallback;
  const double v = c.as_double();
  if (v < lo || v > hi) c.fail(fmt::format("{} is out of range [{}, {}]", v, lo, hi));
  return v;
}

long long ConfigNode::get_int(std::string_view key, long long fallback, long long lo,
                              long long hi) const {
  const ConfigNode c = child(key);
  if (!c.defined()) return fallback;
  const long long v = c.as_int();
  if (v < lo || v > hi) c.fail(fmt::format("{} is out of range [{}, {}]", v, lo, hi));
  return v;
}

bool ConfigNode::get_bool(std::string_view key, bool fallback) const {
  const ConfigNode c = child(key);
  return c.defined() ? c.as_bool() : fallback;
}

std::string ConfigNode::get_string(std::string_view key, const std::string& fallback) const {
  const ConfigNode c = child(key);
  return c.defined() ? c.as_string() : fallback;
}

std::string ConfigNode::get_choice(std::string_view key, const std::string& fallback,
                                   std::initializer_list<std::string_view> choices) const {
  return get_choice(key, fallback, std::span<const std::string_view>(choices.begin(), choices.size()));
}

std::string ConfigNode::get_choice(std::string_view key, const std::string& fallback,
                                   std::span<const std::string_view> choices) const {
  const ConfigNode c = child(key);
  if (!c.defined()) return fallback;
  const std::string v = c.as_string();
  for (std::string_view ch : choices)
    if (v == ch) return v;
  c.fail(fmt::format("'{}' is not one of: {}", v, join_keys(choices)));
}

std::filesystem::path ConfigNode::get_path(std::string_view key,
                                           const std::filesystem::path& fallback) const {
  const ConfigNode c = child(key);
  std::filesystem::path p = c.defined() ? std::filesystem::path(c.as_string()) : fallback;
  if (p.empty()) return p;
  return p.is_absolute() ? p : (m_doc->base_dir() / p).lexically_normal();
}

}  // namespace ellipsis

#include "ellipsis/core/yaml_writer.h"

#include <yaml-cpp/yaml.h>

namespace ellipsis {

struct YamlWriter::Impl {
  YAML::Emitter e;
};

YamlWriter::YamlWriter(int precision) : m_impl(std::make_unique<Impl>()), m_digits(precision) {
  m_impl->e.SetDoublePrecision(precision);
}

YamlWriter::~YamlWriter() = default;

YamlWriter& YamlWriter::precision(int digits) {
  m_impl->e.SetDoublePrecision(digits);
  m_digits = digits;
  return *this;
}

YamlWriter& YamlWriter::key(std::string_view k) {
  m_impl->e << YAML::Key << std::string(k) << YAML::Value;
  return *this;
}

YamlWriter& YamlWriter::key(long long k) {
  m_impl->e << YAML::Key << k << YAML::Value;
  return *this;
}

YamlWriter& YamlWriter::value(std::string_view v) {
  m_impl->e << std::string(v);
  return *this;
}

YamlWriter& YamlWriter::write_bool(bool v) {
  m_impl->e << v;
  return *this;
}

YamlWriter& YamlWriter::write_double(double v) {
  m_impl->e << v;
  return *this;
}

YamlWriter& YamlWriter::write_int(long long v) {
  m_impl->e << v;
  return *this;
}

YamlWriter& YamlWriter::write_uint(unsigned long long v) {
  m_impl->e << v;
  return *this;
}

YamlWriter& YamlWriter::begin_map() {
  m_impl->e << YAML::BeginMap;
  return *this;
}

YamlWriter& YamlWriter::end_map() {
  m_impl->e << YAML::EndMap;
  return *this;
}

YamlWriter& YamlWriter::begin_seq() {
  m_impl->e << YAML::BeginSeq;
  return *this;
}

YamlWriter& YamlWriter::begin_flow_seq() {
  m_impl->e << YAML::Flow << YAML::BeginSeq;
  return *this;
}

YamlWriter& YamlWriter::end_seq() {
  m_impl->e << YAML::EndSeq;
  return *this;
}

std::string YamlWriter::str() const { return m_impl->e.c_str(); }

}  // namespace ellipsis

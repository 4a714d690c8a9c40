// The one YAML writer: typed structs become YAML text here and nowhere else (the resolved
// render config in a capture's scene_info, the sensor section, `ellipsis sensor fit` files).
// Writers call key()/value() and begin_map()/end_map() in document order; yaml-cpp stays
// behind this class, as it stays behind config_node.h on the reading side.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace ellipsis {

// Significant digits that write every double so that it reads back bit for bit.
inline constexpr int kExactDigits = 17;

class YamlWriter {
 public:
  // `precision`: significant digits of every double.
  explicit YamlWriter(int precision = kExactDigits);
  ~YamlWriter();
  YamlWriter(const YamlWriter&) = delete;
  YamlWriter& operator=(const YamlWriter&) = delete;

  // Digits of the doubles written from here on; digits() is the current setting.
  YamlWriter& precision(int digits);
  int digits() const { return m_digits; }

  YamlWriter& key(std::string_view k);
  YamlWriter& key(long long k);  // an integer key (e.g. a path order)
  YamlWriter& value(std::string_view v);
  YamlWriter& value(const char* v) { return value(std::string_view(v)); }
  YamlWriter& value(const std::string& v) { return value(std::string_view(v)); }
  template <class T>
    requires std::is_arithmetic_v<T>
  YamlWriter& value(T v) {
    if constexpr (std::is_same_v<T, bool>) return write_bool(v);
    else if constexpr (std::is_floating_point_v<T>) return write_double(double(v));
    else if constexpr (std::is_signed_v<T>) return write_int((long long)v);
    else return write_uint((unsigned long long)v);
  }

  // A sequence on one line: [a, b, c].
  template <class T, std::size_t N>
  YamlWriter& flow(const std::array<T, N>& values) {
    return flow(std::span<const T>(values.data(), N));
  }
  template <class T>
  YamlWriter& flow(const std::vector<T>& values) {
    return flow(std::span<const T>(values));
  }
  template <class T>
  YamlWriter& flow(std::span<const T> values) {
    begin_flow_seq();
    for (const T& v : values) value(v);
    return end_seq();
  }

  YamlWriter& begin_map();
  YamlWriter& end_map();
  YamlWriter& begin_seq();
  YamlWriter& begin_flow_seq();
  YamlWriter& end_seq();

  // The text written so far.
  std::string str() const;

 private:
  YamlWriter& write_bool(bool v);
  YamlWriter& write_double(double v);
  YamlWriter& write_int(long long v);
  YamlWriter& write_uint(unsigned long long v);

  struct Impl;
  std::unique_ptr<Impl> m_impl;
  int m_digits;
};

}  // namespace ellipsis

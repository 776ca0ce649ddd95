// Reading result and digest JSON with errors that name the JSON path of the offending field, so a
// malformed file says "snapshots[3].stress.xy: missing" rather than a bare nlohmann type_error.
#pragma once

#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "wetgran/run/run_spec.h"

namespace wetgran::analysis::json_read {

inline std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

inline const nlohmann::json& member(const nlohmann::json& parent, const std::string& key, const std::string& path) {
  const std::string where = join(path, key);
  if (!parent.is_object()) throw ValidationError(path.empty() ? "(document)" : path, "must be an object", "");
  const auto it = parent.find(key);
  if (it == parent.end()) throw ValidationError(where, "is missing", "");
  return *it;
}

inline const nlohmann::json& object(const nlohmann::json& parent, const std::string& key, const std::string& path) {
  const auto& v = member(parent, key, path);
  if (!v.is_object())
    throw ValidationError(join(path, key), "must be an object, got " + std::string(v.type_name()), "");
  return v;
}

inline const nlohmann::json& array(const nlohmann::json& parent, const std::string& key, const std::string& path) {
  const auto& v = member(parent, key, path);
  if (!v.is_array()) throw ValidationError(join(path, key), "must be an array, got " + std::string(v.type_name()), "");
  return v;
}

inline double number(const nlohmann::json& parent, const std::string& key, const std::string& path) {
  const auto& v = member(parent, key, path);
  if (!v.is_number()) throw ValidationError(join(path, key), "must be a number, got " + std::string(v.type_name()), "");
  return v.get<double>();
}

inline std::string string(const nlohmann::json& parent, const std::string& key, const std::string& path) {
  const auto& v = member(parent, key, path);
  if (!v.is_string()) throw ValidationError(join(path, key), "must be a string, got " + std::string(v.type_name()), "");
  return v.get<std::string>();
}

template <class Int>
Int integer(const nlohmann::json& parent, const std::string& key, const std::string& path) {
  const auto& v = member(parent, key, path);
  if (!v.is_number_integer())
    throw ValidationError(join(path, key), "must be an integer, got " + std::string(v.type_name()), "");
  return v.get<Int>();
}

// A number written through json_out::num: null reads as NaN.
inline double number_or_null(const nlohmann::json& parent, const std::string& key, const std::string& path) {
  const auto& v = member(parent, key, path);
  if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!v.is_number())
    throw ValidationError(join(path, key), "must be a number or null, got " + std::string(v.type_name()), "");
  return v.get<double>();
}

inline bool boolean(const nlohmann::json& parent, const std::string& key, const std::string& path) {
  const auto& v = member(parent, key, path);
  if (!v.is_boolean()) throw ValidationError(join(path, key), "must be true or false, got " + std::string(v.type_name()), "");
  return v.get<bool>();
}

// A string member that may be absent.
inline std::optional<std::string> optional_string(const nlohmann::json& parent, const std::string& key,
                                                  const std::string& path) {
  if (!parent.is_object() || !parent.contains(key)) return std::nullopt;
  return string(parent, key, path);
}

inline std::vector<std::string> strings(const nlohmann::json& parent, const std::string& key, const std::string& path) {
  const auto& a = array(parent, key, path);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_string())
      throw ValidationError(join(path, key) + "[" + std::to_string(i) + "]",
                            "must be a string, got " + std::string(a[i].type_name()), "");
    out.push_back(a[i].get<std::string>());
  }
  return out;
}

// "points[3]": the path of an array element.
inline std::string at(const std::string& path, const std::string& key, std::size_t i) {
  return join(path, key) + "[" + std::to_string(i) + "]";
}

// Throws unless parent[key] is the integer `expected` (a schema version).
inline void expect_integer(const nlohmann::json& parent, const std::string& key, const std::string& path, int expected) {
  const auto& v = member(parent, key, path);
  if (!v.is_number_integer() || v.get<long long>() != expected)
    throw ValidationError(join(path, key), "must be " + std::to_string(expected) + ", got " + v.dump(),
                          std::to_string(expected));
}

inline void expect_string(const nlohmann::json& parent, const std::string& key, const std::string& path,
                          const std::string& expected) {
  if (string(parent, key, path) != expected)
    throw ValidationError(join(path, key), "must be \"" + expected + "\", got " + member(parent, key, path).dump(),
                          "\"" + expected + "\"");
}

}  // namespace wetgran::analysis::json_read

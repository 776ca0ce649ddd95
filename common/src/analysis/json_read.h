// Reading result and digest JSON with errors that name the JSON path of the offending field, so a
// malformed file says "snapshots[3].stress.xy: missing" rather than a bare nlohmann type_error.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "wetgran/run_spec.h"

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

}  // namespace wetgran::analysis::json_read

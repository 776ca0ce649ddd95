#include "studies/study_fields.h"

#include <algorithm>

#include "http/problem.h"

namespace wetgran::server {

const nlohmann::json& study_object_member(const nlohmann::json& body, const char* key, bool required) {
  static const nlohmann::json kEmpty = nlohmann::json::object();
  auto it = body.find(key);
  if (it == body.end()) {
    if (required) throw unprocessable(std::string("a study needs '") + key + "' (an object)", key, "an object");
    return kEmpty;
  }
  if (!it->is_object()) throw unprocessable(std::string("'") + key + "' must be an object", key, "an object");
  return *it;
}

void refuse_unknown_members(const nlohmann::json& object, const std::string& prefix,
                            std::initializer_list<const char*> known) {
  for (const auto& item : object.items()) {
    const std::string& key = item.key();
    if (std::none_of(known.begin(), known.end(), [&](const char* k) { return key == k; })) {
      std::string names;
      for (const char* k : known) names += (names.empty() ? "" : ", ") + std::string(k);
      throw unprocessable(prefix + key + " is not a field of " + (prefix.empty() ? "a study" : prefix.substr(0, prefix.size() - 1)),
                          prefix + key, names);
    }
  }
}

double study_number_in(const nlohmann::json& v, const std::string& field, const FieldRange& range) {
  if (!v.is_number() || !range.contains(v.get<double>()))
    throw unprocessable(field + " = " + v.dump() + " is out of range", field, range.text());
  return v.get<double>();
}

std::uint64_t study_unsigned_in(const nlohmann::json& v, const std::string& field, std::uint64_t max) {
  const std::string allowed = "integer [0, " + format_number(double(max)) + "]";
  const bool in_range = v.is_number_unsigned() ? v.get<std::uint64_t>() <= max
                                               : v.is_number_integer() && v.get<long long>() >= 0 &&
                                                     std::uint64_t(v.get<long long>()) <= max;
  if (!in_range) throw unprocessable(field + " = " + v.dump() + " is out of range", field, allowed);
  return v.is_number_unsigned() ? v.get<std::uint64_t>() : std::uint64_t(v.get<long long>());
}

double study_budget(const nlohmann::json& body, const FieldRange& range) {
  const nlohmann::json& budget = study_object_member(body, "budget", true);
  refuse_unknown_members(budget, "budget.", {"cpu_seconds"});
  if (!budget.contains("cpu_seconds"))
    throw unprocessable("budget needs cpu_seconds", "budget.cpu_seconds", range.text());
  return study_number_in(budget["cpu_seconds"], "budget.cpu_seconds", range);
}

int study_int_in(const nlohmann::json& v, const std::string& field, int lo, int hi) {
  const std::string allowed = "integer [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!v.is_number_integer() || v.get<long long>() < lo || v.get<long long>() > hi)
    throw unprocessable(field + " = " + v.dump() + " is out of range", field, allowed);
  return v.get<int>();
}

}  // namespace wetgran::server

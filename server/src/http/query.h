// Typed, validated access to query parameters. Unknown or repeated parameters are rejected (400) so
// that typos never silently change a result; out-of-range values get 422 naming the allowed range. The
// router builds one Query per request from the parameters its route declares (router.h), so no endpoint
// can forget the check.
#pragma once

#include <initializer_list>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "wetgran/parameters/parameter.h"

namespace wetgran::server {

class Query {
 public:
  // Throws ApiError(400) for a parameter not in `known`, or given twice.
  Query(const std::vector<std::pair<std::string, std::string>>& params, const std::vector<std::string>& known);

  std::optional<std::string> text(const char* name) const;
  // A finite number in [lo, hi]; `allowed` describes the range for the problem document. Malformed: 400;
  // well-formed but outside [lo, hi] or beyond the range of its type (1e999, 99999999999999999999): 422.
  std::optional<double> number(const char* name, double lo, double hi, const char* allowed) const;
  std::optional<long long> integer(const char* name, long long lo, long long hi, const char* allowed) const;
  std::optional<bool> boolean(const char* name) const;  // true/false/1/0
  // A value from a fixed set.
  std::optional<std::string> choice(const char* name, std::initializer_list<const char*> allowed) const;
  double required_number(const char* name, double lo, double hi, const char* allowed) const;
  // A parameter of a table (parameters/parameter.h), read as its type and range say: not of the type, 400;
  // outside the range, 422; absent and required (with `required`), 400.
  std::optional<nlohmann::json> parameter(const Parameter& p) const;
  nlohmann::json required_parameter(const Parameter& p) const;

 private:
  const std::string* find(const char* name) const;
  std::vector<std::pair<std::string, std::string>> params_;
};

}  // namespace wetgran::server

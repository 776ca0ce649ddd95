#include "http/query.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <set>

#include "http/problem.h"

namespace wetgran::server {

Query::Query(const std::vector<std::pair<std::string, std::string>>& params, const std::vector<std::string>& known)
    : params_(params) {
  std::set<std::string> seen;
  std::string names;
  for (const auto& k : known) names += (names.empty() ? "" : ", ") + k;
  for (const auto& [k, v] : params_) {
    bool ok = false;
    for (const auto& n : known) ok = ok || k == n;
    if (!ok) throw bad_request("unknown query parameter '" + k + "'", k, names.empty() ? "no parameters" : names);
    if (!seen.insert(k).second) throw bad_request("query parameter '" + k + "' given more than once", k, "once");
  }
}

const std::string* Query::find(const char* name) const {
  for (const auto& [k, v] : params_)
    if (k == name) return &v;
  return nullptr;
}

std::optional<std::string> Query::text(const char* name) const {
  if (const auto* v = find(name)) return *v;
  return std::nullopt;
}

std::optional<double> Query::number(const char* name, double lo, double hi, const char* allowed) const {
  const auto* v = find(name);
  if (!v) return std::nullopt;
  double x = 0;
  const char* b = v->data();
  const char* e = b + v->size();
  if (b != e && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, e, x);
  const bool overflow = ec == std::errc::result_out_of_range && p == e;
  if (!overflow && (v->empty() || ec != std::errc() || p != e || !std::isfinite(x)))
    throw bad_request("query parameter '" + std::string(name) + "' must be a number, got '" + *v + "'", name, allowed);
  if (overflow || x < lo || x > hi)
    throw unprocessable("query parameter '" + std::string(name) + "' = " + *v + " is out of range", name, allowed);
  return x;
}

std::optional<long long> Query::integer(const char* name, long long lo, long long hi, const char* allowed) const {
  const auto* v = find(name);
  if (!v) return std::nullopt;
  long long x = 0;
  const char* e = v->data() + v->size();
  auto [p, ec] = std::from_chars(v->data(), e, x);
  const bool overflow = ec == std::errc::result_out_of_range && p == e;
  if (!overflow && (v->empty() || ec != std::errc() || p != e))
    throw bad_request("query parameter '" + std::string(name) + "' must be an integer, got '" + *v + "'", name, allowed);
  if (overflow || x < lo || x > hi)
    throw unprocessable("query parameter '" + std::string(name) + "' = " + *v + " is out of range", name, allowed);
  return x;
}

std::optional<bool> Query::boolean(const char* name) const {
  const auto* v = find(name);
  if (!v) return std::nullopt;
  if (*v == "true" || *v == "1") return true;
  if (*v == "false" || *v == "0") return false;
  throw bad_request("query parameter '" + std::string(name) + "' must be true or false, got '" + *v + "'", name,
                    "true, false");
}

std::optional<std::string> Query::choice(const char* name, std::initializer_list<const char*> allowed) const {
  const auto* v = find(name);
  if (!v) return std::nullopt;
  std::string names;
  for (const char* a : allowed) {
    if (*v == a) return *v;
    names += (names.empty() ? "" : ", ") + std::string(a);
  }
  throw unprocessable("query parameter '" + std::string(name) + "' = '" + *v + "' is not one of " + names, name, names);
}

std::optional<nlohmann::json> Query::parameter(const Parameter& p) const {
  const auto* v = find(p.name.c_str());
  if (!v) return std::nullopt;
  nlohmann::json value;
  try {
    value = p.lex(*v);
  } catch (const ValidationError& e) {
    throw bad_request("query parameter '" + p.name + "': " + e.detail(), p.name, p.allowed());
  }
  try {
    return p.read(value);
  } catch (const ValidationError& e) {
    throw unprocessable("query parameter '" + p.name + "' = " + *v + " is out of range", p.name, p.allowed());
  }
}

nlohmann::json Query::required_parameter(const Parameter& p) const {
  auto v = parameter(p);
  if (!v) throw bad_request("query parameter '" + p.name + "' is required", p.name, p.allowed());
  return *v;
}

double Query::required_number(const char* name, double lo, double hi, const char* allowed) const {
  auto v = number(name, lo, hi, allowed);
  if (!v) throw bad_request("query parameter '" + std::string(name) + "' is required", name, allowed);
  return *v;
}

}  // namespace wetgran::server

#include "api/run_filter_query.h"

#include <algorithm>
#include <cstdio>

#include "http/problem.h"
#include "wetgran/parameters/run_filters.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/support/number_text.h"

namespace wetgran::server {

std::vector<std::string> run_selection_names() { return wetgran::run_selection_names(); }

std::vector<std::string> run_filter_names() {
  std::vector<std::string> names = {"state", "protocol", "phi", "eps", "L", "shear_rate"};
  for (auto& name : run_selection_names()) names.push_back(std::move(name));
  return names;
}

RunFilter run_filter_from_query(const Query& q) {
  RunFilter f;
  if (auto s = q.text("state")) {
    f.state = kRunStateNames.find(*s);
    if (!f.state) throw unprocessable("unknown state '" + *s + "'", "state", kRunStateNames.allowed());
  }
  const auto number = [&](const char* name) -> std::optional<double> {
    if (auto v = q.parameter(run_parameter(name))) return v->get<double>();
    return std::nullopt;
  };
  f.phi = number("phi");
  f.eps = number("eps");
  f.L = number("L");
  f.shear_rate = number("shear_rate");
  if (auto p = q.parameter(run_parameter("protocol"))) f.protocol = protocol_from_string(p->get<std::string>());
  f.sweep = q.text("sweep");
  f.study = q.text("study");
  for (const auto& name : run_selection_names())
    if (name != "sweep" && name != "study")
      if (auto v = q.parameter(run_parameter(name))) f.params.emplace_back(name, *v);
  return f;
}

std::string run_filter_key(const RunFilter& f) {
  const auto num = [](const std::optional<double>& v) { return v ? support::exact_number(*v) : std::string("*"); };
  std::string key = std::string(f.state ? to_string(*f.state) : "*") + "|" +
                    (f.protocol ? std::string(to_string(*f.protocol)) : "*") + "|" + num(f.phi) + "|" + num(f.eps) +
                    "|" + num(f.L) + "|" + num(f.shear_rate) + "|" + (f.sweep ? "s:" + *f.sweep : "*") + "|" +
                    (f.study ? "t:" + *f.study : "*");
  for (const auto& [name, value] : f.params) key += "|" + name + "=" + value.dump();
  return key;
}

}  // namespace wetgran::server

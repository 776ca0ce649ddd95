#include "api/filter_query.h"

#include "wetgran/analysis/analysis_request.h"
#include "wetgran/parameters/analysis_options.h"

namespace wetgran::server {

analysis::FitOptions analysis_options_from_query(const Query& q, const std::vector<std::string>& names) {
  nlohmann::json values = nlohmann::json::object();
  for (const auto& name : names)
    if (auto v = q.parameter(analysis_option(name))) values[name] = *v;
  return analysis::fit_options_from(values);
}

analysis::FilterOptions filter_from_query(const Query& q) {
  return analysis_options_from_query(q, filter_option_names()).filter;
}

}  // namespace wetgran::server

#include "wetgran/parameters/run_filters.h"

#include <algorithm>

#include "wetgran/parameters/analysis_options.h"
#include "wetgran/parameters/run_parameters.h"

namespace wetgran {

std::vector<std::string> run_selection_names() {
  const std::vector<std::string> analysis = analysis_option_names();
  std::vector<std::string> names = {"sweep", "study"};
  for (const auto& p : run_parameters())
    if (is_protocol_option(p) && std::find(analysis.begin(), analysis.end(), p.name) == analysis.end())
      names.push_back(p.name);
  return names;
}

}  // namespace wetgran

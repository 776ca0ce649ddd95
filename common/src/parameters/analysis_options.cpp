#include "wetgran/parameters/analysis_options.h"

#include <stdexcept>

// The tables name only the fields a row sets (designated initializers); the others keep their defaults.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace wetgran {

const std::vector<Parameter>& analysis_options() {
  using T = ParameterType;
  static const std::vector<Parameter> table = {
      {.name = "filter", .type = T::Choice, .default_value = "amplitude", .words = {"local", "amplitude"},
       .meaning = "uniform-shear filter: amplitude (|u_k - w_k| <= threshold shear_rate L/2) or local "
                  "(<= threshold |w_k|, the paper's literal reading); docs/analysis.md"},
      {.name = "threshold", .default_value = 0.3, .range = {0.0, 1000.0, true},
       .meaning = "relative stripe-velocity deviation a snapshot may have and count as uniform shear"},
      {.name = "window", .type = T::Boolean, .default_value = false,
       .meaning = "filter and average the window-averaged stresses and profiles instead of the instantaneous ones"},
      {.name = "bootstrap", .type = T::Integer, .default_value = 200, .range = {0, 10000},
       .meaning = "bootstrap replicas over runs for the confidence interval of sigma_a (0: none)"},
      {.name = "skip_sparse", .type = T::Boolean, .default_value = false,
       .meaning = "leave out of the fit shear rates with too few usable runs for a standard error, instead of failing"},
      {.name = "mix_options", .type = T::Boolean, .default_value = false,
       .meaning = "pool the runs of every set of protocol options at a point (strain, C, integrator, ...) instead of "
                  "only the set with the most runs; docs/analysis.md"},
  };
  return table;
}

std::vector<std::string> analysis_option_names() {
  std::vector<std::string> names;
  for (const auto& p : analysis_options()) names.push_back(p.name);
  return names;
}

std::vector<std::string> filter_option_names() {
  auto names = analysis_option_names();
  std::erase_if(names,
                [](const std::string& n) { return n == "bootstrap" || n == "skip_sparse" || n == "mix_options"; });
  return names;
}

std::vector<std::string> band_option_names() {
  auto names = filter_option_names();
  names.push_back("mix_options");
  return names;
}

const Parameter& analysis_option(const std::string& name) {
  if (const Parameter* p = find_parameter(analysis_options(), name)) return *p;
  throw std::logic_error("no analysis option '" + name + "'");
}

}  // namespace wetgran

#include "point_options.h"

#include "wetgran/parameters/run_parameters.h"

namespace wgclient {

CLI::Option* add_point_option(CLI::App& cmd, const char* name, std::optional<double>& value, bool required) {
  const auto& p = wetgran::run_parameter(name);
  CLI::Option* o =
      cmd.add_option(p.cli_flag(), value, p.meaning + " (allowed " + p.allowed() + ")")->check(CLI::Range(p.range.lo, p.range.hi));
  if (required) o->required();
  return o;
}

}  // namespace wgclient

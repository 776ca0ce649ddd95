// The analysis options: the one table of how results are analysed (the uniform-shear filter, the window
// profiles, the bootstrap, sparse shear rates, pooling of protocol options), with default, range and meaning.
// `wgsim fit`, `wgclient fit|bands`, the daemon's /v1/fits and /v1/shear-bands queries, GET /v1/defaults (which
// the results page reads) and the analysis library's own defaults (analysis::FilterOptions,
// analysis::FitOptions) read it.
#pragma once

#include <string>
#include <vector>

#include "wetgran/parameters/parameter.h"

namespace wetgran {

const std::vector<Parameter>& analysis_options();
// The option `name`; throws std::logic_error when there is none (a programming error).
const Parameter& analysis_option(const std::string& name);
// The names of every option (what a fit takes), of the uniform-shear filter's alone (filter, threshold,
// window: what judging one run takes) and of a shear-band query's (the filter's and mix_options).
std::vector<std::string> analysis_option_names();
std::vector<std::string> filter_option_names();
std::vector<std::string> band_option_names();
// Its default, typed: analysis_default<double>("threshold").
template <class T>
T analysis_default(const std::string& name) {
  return analysis_option(name).default_value.get<T>();
}

}  // namespace wetgran

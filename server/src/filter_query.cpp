#include "filter_query.h"

#include "store.h"

namespace wetgran::server {

analysis::FilterOptions filter_from_query(const Query& q) {
  analysis::FilterOptions f;
  if (auto m = q.choice("filter", {"local", "amplitude"})) f.mode = analysis::filter_mode_from_string(*m);
  f.threshold = q.number("threshold", 1e-9, 1e3, "(0, 1000]").value_or(kStoredDigestThreshold);
  f.use_window = q.boolean("window").value_or(false);
  return f;
}

nlohmann::json filter_echo(const analysis::FilterOptions& f) {
  return {{"mode", analysis::to_string(f.mode)}, {"threshold", f.threshold}, {"window", f.use_window}};
}

}  // namespace wetgran::server

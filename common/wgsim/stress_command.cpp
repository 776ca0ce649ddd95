#include "stress_command.h"

#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "result_file.h"
#include "wetgran/analysis.h"
#include "wetgran/exit_codes.h"

namespace wa = wetgran::analysis;
using nlohmann::json;

int wgsim_fit_stress(const std::vector<std::string>& files, const wa::FitOptions& opt, bool table) {
  std::vector<wa::StressDigest> stress;
  std::vector<wa::RunDigest> shear;
  try {
    for (const auto& path : files) {
      const json result = read_result_file(path);
      try {
        if (wa::is_stress_result(result))
          stress.push_back(wa::stress_digest_from_result(result, path));
        else if (!wa::is_cosine_result(result))
          shear.push_back(wa::digest_run(result, opt.filter, path));
      } catch (const wetgran::ValidationError& e) {
        throw std::runtime_error(path + ": not a wgsim result: " + e.what());
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "wgsim fit: " << e.what() << "\n";
    return wetgran::kExitFailed;
  }
  if (stress.empty()) {
    std::cerr << "wgsim fit: none of the files is a stress run (params.protocol \"stress\"); --stress analyses "
                 "stress runs, plain wgsim fit fits shear runs\n";
    return wetgran::kExitFailed;
  }
  const auto shear_groups = wa::group_by_point(shear);
  json points = json::array();
  for (const auto& group : wa::group_by_point(stress)) {
    wa::StressFlowCurve c = wa::stress_flow_curve(group.key, group.runs);
    for (const auto& g : shear_groups)
      if (group.key.matches(g.key.phi, g.key.eps, g.key.L)) wa::add_shear_fit(c, g.runs, opt);
    points.push_back(to_json(c));
    if (table) std::cerr << wa::stress_table(c);
  }
  std::cout << json{{"points", std::move(points)}}.dump(2) << "\n";
  return wetgran::kExitOk;
}

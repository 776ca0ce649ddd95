#include "critical_command.h"

#include <cmath>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "result_file.h"
#include "wetgran/analysis.h"
#include "wetgran/analysis/model_options.h"
#include "wetgran/exit_codes.h"

namespace {

namespace wa = wetgran::analysis;
using nlohmann::json;

struct Digests {
  std::vector<wa::CosineDigest> cosine;
  std::vector<wa::RunDigest> shear;
  std::map<std::string, std::string> model_of;  // cosine file -> its model options (canonical JSON)
};

// Reads every file and digests it by its protocol; throws std::runtime_error naming the file.
Digests digest_files(const std::vector<std::string>& files, const wa::FilterOptions& filter) {
  Digests out;
  for (const auto& path : files) {
    const json result = read_result_file(path);
    try {
      if (wa::is_cosine_result(result)) {
        out.cosine.push_back(wa::cosine_digest_from_result(result, path));
        out.model_of[path] = wa::model_options(result["params"]).dump();
      } else
        out.shear.push_back(wa::digest_run(result, filter, path));
    } catch (const wetgran::ValidationError& e) {
      throw std::runtime_error(path + ": not a wgsim result: " + e.what());
    }
  }
  return out;
}

std::string describe(const wa::PointKey& k) {
  std::ostringstream s;
  s << "phi = " << k.phi << ", eps = " << k.eps << ", L = " << k.L;
  return s.str();
}

// The shear fit's nu_measured at the point from the shear runs of the cosine runs' model, or a warning saying
// why there is none.
std::optional<wa::ShearNu> shear_nu_at(const wa::PointKey& key, const nlohmann::json& model,
                                       const std::vector<wa::PointGroup>& shear, const wa::FitOptions& opt,
                                       std::vector<std::string>& warnings) {
  for (const auto& g : shear)
    if (key.matches(g.key.phi, g.key.eps, g.key.L)) {
      std::vector<wa::RunDigest> runs;
      for (const auto& d : g.runs)
        if (wa::same_model(d, model)) runs.push_back(d);
      if (runs.empty()) return std::nullopt;
      return wa::shear_nu_of_runs(runs, opt, warnings);
    }
  return std::nullopt;
}

}  // namespace

int wgsim_fit_cosine(const std::vector<std::string>& files, const wa::FitOptions& opt, CosineOutput output) {
  Digests digests;
  try {
    digests = digest_files(files, opt.filter);
  } catch (const std::exception& e) {
    std::cerr << "wgsim fit: " << e.what() << "\n";
    return wetgran::kExitFailed;
  }
  if (digests.cosine.empty()) {
    std::cerr << "wgsim fit: none of the files is a cosine run (params.protocol \"cosine\"); "
              << (output == CosineOutput::Universality ? "--universality" : "--critical")
              << " analyses cosine runs, plain wgsim fit fits shear runs\n";
    return wetgran::kExitFailed;
  }

  const auto shear_groups = wa::group_by_point(digests.shear);
  std::vector<wa::CriticalForce> points;
  int rc = wetgran::kExitOk;
  for (const auto& group : wa::group_by_point(digests.cosine)) {
    const wa::ModelChoice m = wa::choose_model(group.runs, [&](const wa::CosineDigest& d) {
      const auto it = digests.model_of.find(d.id);
      return it == digests.model_of.end() ? std::string() : it->second;
    }, group.key.eps);
    std::vector<std::string> shear_warnings;
    const auto nu = shear_nu_at(group.key, m.model, shear_groups, opt, shear_warnings);
    wa::CriticalForce c = wa::critical_force(m.runs, nu);
    c.warnings.insert(c.warnings.end(), m.warnings.begin(), m.warnings.end());
    c.warnings.insert(c.warnings.end(), shear_warnings.begin(), shear_warnings.end());
    if (!c.has_F_c() && output == CosineOutput::CriticalForces) {
      std::cerr << "wgsim fit: " << describe(group.key) << ": " << *wa::missing_F_c_reason(c) << "\n";
      rc = wetgran::kExitFailed;
    }
    points.push_back(std::move(c));
  }

  if (output == CosineOutput::CriticalForces) {
    json docs = json::array();
    for (const auto& c : points) docs.push_back(to_json(c));
    std::cout << json{{"points", std::move(docs)}}.dump(2) << "\n";
    return rc;
  }
  const wa::Universality u = wa::universality(points);
  std::cout << to_json(u).dump(2) << "\n";
  if (!std::isfinite(u.B)) {
    std::cerr << "wgsim fit: " << u.warnings.back() << "\n";
    return wetgran::kExitFailed;
  }
  return wetgran::kExitOk;
}

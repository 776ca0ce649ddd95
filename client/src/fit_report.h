// The arrest-stress fit (GET /v1/fits, SPEC §5 "Fit") for a terminal and for a spreadsheet.
#pragma once

#include <ostream>

#include <nlohmann/json.hpp>

namespace wgclient {

// One point's fit: the components a + b gd^2 with uncertainties (next to the paper's where it has
// them), sigma_a, Herschel-Bulkley, theory and ratios, the points, the shear-band probability, the
// error-vs-CPU-time projection, warnings. A document with "error" prints the reason and what is missing.
void print_fit_table(std::ostream& out, const nlohmann::json& fit);
// Several points ({"fits": [...]}, no --phi): one line per phi.
void print_fit_summary(std::ostream& out, const nlohmann::json& fits);

// CSV, one row per (phi, component, shear rate) point with the component's fit on every row:
// phi,eps,L,component,shear_rate,mean,stderr,runs,accepted,rejected,a,a_err,b,b_err,chi2_dof,sigma_a,sigma_a_err
void write_fit_csv(std::ostream& out, const nlohmann::json& fit_or_fits);

}  // namespace wgclient

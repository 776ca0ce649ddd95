// The arrest-stress fit (GET /v1/fits) for a spreadsheet; the table is the project's fit report
// (wetgran/report/fit_report.h).
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>

namespace wgclient {

// CSV, one row per (phi, component, shear rate) point with the component's fit on every row:
// phi,eps,L,component,shear_rate,mean,stderr,runs,accepted,rejected,a,a_err,b,b_err,chi2_dof,sigma_a,sigma_a_err
void write_fit_csv(std::ostream& out, const nlohmann::json& fit_or_fits);

}  // namespace wgclient

// The arrest-stress fit (GET /v1/fits) for a spreadsheet; the table is the project's fit report
// (wetgran/report/fit_report.h).
#pragma once

#include <ostream>
#include <vector>

#include "wetgran/analysis/answers.h"

namespace wgclient {

// CSV, one row per (phi, component, shear rate) point with the component's fit on every row:
// phi,eps,L,component,shear_rate,mean,stderr,runs,accepted,rejected,a,a_err,b,b_err,chi2_dof,sigma_a,sigma_a_err
// Points without a fit have no rows.
void write_fit_csv(std::ostream& out, const std::vector<wetgran::analysis::FitAnswer>& fits);

}  // namespace wgclient

// A run's result (GET /v1/runs/{id}/result, docs/result-format.md) as CSV: one row per snapshot with strain, time,
// the stress components (total, kinetic, contact), bridges, ruptures, the energy ledger, the stripe
// v_y profile, and the window averages (stress, v_y) when the run kept them. Columns:
//   strain,time[,accepted],stress_xx,stress_xy,stress_yx,stress_yy,kinetic_xx..yy,contact_xx..yy,
//   bridges,ruptures,energy_kinetic,energy_elastic,energy_capillary,energy_total,energy_work_shear,
//   energy_dissipated,energy_residual,v_y_0..v_y_9[,window_xx..window_yy,window_v_y_0..9,window_steps]
// Numbers are written so that they read back as the same doubles; a missing value is an empty cell.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace wgclient {

std::vector<std::string> result_csv_header(const nlohmann::json& result);
// Writes the header and one row per snapshot; returns the number of snapshot rows.
std::size_t write_result_csv(std::ostream& out, const nlohmann::json& result);

}  // namespace wgclient

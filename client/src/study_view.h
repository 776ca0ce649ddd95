// How wgclient prints a study (docs/client.md, Studies): its one-line progress, by kind, and for a
// critical-force study the compact survival table of its held forces.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace wgclient {

// sigma_a: "st1 running  sigma_a 0.1023 +- 0.0031 (target 0.0020)  cpu 41.2 of 600 s  (to target ~310 s)  12 runs"
// critical_force: "st2 met  F_c 0.1037 +- 0.0476  bracket [0.06912, 0.1382] width 0.6667 (target 1)  hold 80 tau
//                  cpu 1.2 of 1000 s  8 runs"
std::string study_progress_line(const nlohmann::json& study);

// One row per held force: "  F 0.06912  2 runs  flowing 1 @0  0.5 @12.3  0 @31 (observed to 80 tau)".
std::string survival_table(const nlohmann::json& study);

}  // namespace wgclient

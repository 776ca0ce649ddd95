// RunResult: what one run produces. Field meanings, units and signs: docs/result-format.md, units.h.
// Stress components are reported as sigma (xx, xy, yx, yy) per units.h.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "wetgran/run_spec.h"
#include "wetgran/units.h"

namespace wetgran {

struct Stress {  // sigma_ab in F_c/D, sign convention of units.h
  double xx = 0, xy = 0, yx = 0, yy = 0;
};

using StripeArray = std::array<double, units::kStripes>;

struct Snapshot {
  double strain = 0;  // shear_rate * t (time in tau when shear_rate = 0)
  double time = 0;
  Stress stress, kinetic, contact;  // total = kinetic + contact
  bool has_profiles = false;
  StripeArray v_y{}, density{}, density_small{}, density_large{}, temperature{};
  std::int64_t bridges = 0;   // bridges present
  std::int64_t ruptures = 0;  // cumulative since t = 0
  struct Energy {             // F_c D
    double kinetic = 0;       // peculiar, relative to the ideal profile
    double elastic = 0;       // sum C_ij delta^(alpha+1)/(alpha+1)
    double capillary = 0;     // sum over bridges F_c (r_ij - R_i - R_j)
    double total = 0;
    double work_shear = 0;    // cumulative work done by the shear since t = 0
    double dissipated = 0;    // eps * ruptures
    double residual = 0;      // total - total(0) + dissipated - work_shear
  } energy;
  bool has_window = false;
  Stress window_stress;
  StripeArray window_v_y{};
  std::int64_t window_steps = 0;
};

// The final configuration, for drawing (the web page's snapshot view).
struct Frame {
  double L = 0, offset = 0;               // box side, Lees-Edwards offset Delta at the end
  std::vector<double> x, y, r;            // positions and radii
  std::vector<std::array<int, 2>> bridges;
  struct Contact { int i, j; double f; };  // f: force of i on j along e_ij (+ repulsive, - attractive)
  std::vector<Contact> forces;
};

// How a run ended; written "ok", "failed", "cancelled" in the result JSON.
enum class RunStatus { Ok, Failed, Cancelled };
const char* to_string(RunStatus s);
// The status a result JSON names, or none for another text.
std::optional<RunStatus> run_status_from_string(std::string_view s);

struct RunResult {
  RunStatus status = RunStatus::Ok;
  std::string error;          // reason, when not ok
  RunSpec params;
  int N = 0, N_small = 0, N_large = 0;
  double phi_actual = 0, n_a = 0;
  double dt = 0;
  std::int64_t steps = 0;
  std::int64_t neighbor_rebuilds = 0;
  double cpu_seconds = 0, wall_seconds = 0;
  std::vector<Snapshot> snapshots;
  struct Summary {
    Stress stress_mean;           // mean over all snapshots (unfiltered)
    Stress window_stress_mean;    // mean of window stresses over the measured interval
    double nu_measured = 0;       // ruptures per disk per unit strain in [strain_skip, strain]
    std::int64_t ruptures = 0;    // ruptures in [strain_skip, strain]
    double bridges_mean = 0;      // mean bridges per disk over snapshots
    std::optional<double> energy_balance_residual;  // (W - eps R - dE)/W over the measured window; none if W=0
    double energy_error_max = 0;  // max |ledger residual| / energy scale seen (see engine.h)
  } summary;
  std::optional<Frame> frame;
};

nlohmann::json to_json(const RunResult& r);
nlohmann::json to_json(const Frame& f);

}  // namespace wetgran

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

#include "wetgran/run/run_spec.h"
#include "wetgran/units.h"

namespace wetgran {

struct Stress {  // sigma_ab in F_c/D, sign convention of units.h
  double xx = 0, xy = 0, yx = 0, yy = 0;
};

using StripeArray = std::array<double, units::kStripes>;

struct Snapshot {
  double strain = 0;  // shear_rate * t (time in tau when shear_rate = 0; stress protocol: the accumulated strain)
  double time = 0;
  double force = 0;   // cosine protocol: F(t), F_c per disk (cosine_force.h)
  double V = 0;       // cosine protocol: flow amplitude (2/N) sum_i v_y,i cos(2 pi x_i / L), D/tau
  double shear_rate = 0;     // stress protocol: the box's shear rate of the step ending here, 1/tau
  double stress_target = 0;  // stress protocol: the imposed stress sigma_target(t), F_c/D (stress_target.h)
  Stress stress, kinetic, contact;  // total = kinetic + contact
  Stress capillary;  // the bridges' part of contact (zero in dry runs); contact - capillary is the repulsive part
  bool has_profiles = false;
  StripeArray v_y{}, density{}, density_small{}, density_large{}, temperature{};
  // fine_stripes > 0: centre-of-mass v_y (lab frame, D/tau) in fine_stripes stripes of width L/fine_stripes
  // along x at this instant; NaN (JSON null) for a stripe without a disk. Empty otherwise.
  std::vector<double> fine_v_y;
  std::int64_t bridges = 0;   // bridges present
  std::int64_t ruptures = 0;  // cumulative since t = 0
  struct Energy {             // F_c D
    double kinetic = 0;       // peculiar, relative to the ideal profile (cosine: the full lab-frame one)
    double elastic = 0;       // sum C_ij delta^(alpha+1)/(alpha+1)
    double capillary = 0;     // sum over bridges F_c (r_ij - R_i - R_j)
    double total = 0;
    double work = 0;          // cumulative work of the drive since t = 0: the shear's, or the cosine field's
    double dissipated = 0;    // eps * ruptures
    double residual = 0;      // total - total(0) + dissipated - work
  } energy;
  bool has_window = false;
  Stress window_stress;
  StripeArray window_v_y{};
  double window_V = 0;  // cosine protocol: V averaged over the window's steps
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
  double cpu_seconds = 0, wall_seconds = 0;  // summed over the parts of a resumed run
  // The steps after which the run was continued from a checkpoint (RunControl::resume_from), in order;
  // empty for a run that went through in one piece. Written to JSON only when not empty.
  std::vector<std::int64_t> resumed_at_steps;
  // The spec_hash (run id) of the run whose final state this run continued (RunControl::continue_from; also
  // when it was resumed since), empty for a run computed from step 0. Not in to_json: wgsim writes it into
  // the result's provenance.
  std::string continued_from;
  // The force sweep's kernel ("scalar", "avx2", "avx512"; docs/engine.md, Speed): bit-identical results
  // whichever ran, so a fact of the machine, not of the run. Not in to_json: wgsim writes it into provenance.
  std::string pair_kernel;
  std::vector<Snapshot> snapshots;
  struct Summary {
    Stress stress_mean;           // mean over all snapshots (unfiltered)
    Stress window_stress_mean;    // mean of window stresses over the measured interval
    double nu_measured = 0;       // shear: ruptures per disk per unit strain in [strain_skip, strain]
    std::int64_t ruptures = 0;    // ruptures in [strain_skip, strain] (cosine: [time_skip, time])
    double bridges_mean = 0;      // mean bridges per disk over snapshots
    std::optional<double> energy_balance_residual;  // (W - eps R - dE)/W over the measured window; none if W=0
    double energy_error_max = 0;  // max |ledger residual| / energy scale seen (see engine.h)
    // Cosine protocol (docs/engine.md, Protocols): ruptures per tau in [time_skip, time]; the time mean of V
    // over every step of [time_skip, time] (D/tau); nu_flow = rupture_rate / (N 4 |V_mean| / L), none when
    // V_mean = 0; the arrest of the flow.
    double rupture_rate = 0;
    double V_mean = 0;
    std::optional<double> nu_flow;
    struct Arrest {
      bool arrested = false;
      std::optional<double> time, force;  // t_a (tau) and F(t_a) (F_c) when arrested
    } arrest;
    // Cosine protocol with fine_stripes > 0: the shape of the flow (engine/flow_shape.h).
    struct FlowShape {
      int stripes = 0;
      int snapshots = 0;                 // snapshots averaged (those with a disk in every fine stripe)
      std::vector<double> profile;       // their mean fine v_y profile (D/tau)
      std::optional<double> first_mode_fraction;  // share of the profile's variance in the cos/sin(2 pi x/L) mode
      std::optional<double> mean_abs_gradient;    // <|dv_y/dx|> of the mean profile (1/tau)
      std::optional<double> mean_abs_gradient_cosine;  // 4 |V_mean| / L: the same for a cosine flow (1/tau)
      std::optional<double> nu_flow_gradient;     // rupture_rate / (N mean_abs_gradient)
    };
    std::optional<FlowShape> flow_shape;
    // Stress protocol (docs/engine.md, Protocols): the mean shear rate over every step of [time_skip, time]
    // (1/tau), the accumulated strain at the end, and the two events of the boundary's flow: its arrest
    // (the cosine protocol's rule, arrest.time, with the imposed stress then) and its start-up (the first
    // time the flow was sustained), each with its time (tau) and sigma_target then (F_c/D).
    double shear_rate_mean = 0;
    double strain = 0;
    struct StressEvent {
      bool happened = false;
      std::optional<double> time, stress;
    } stress_arrest, startup;
  } summary;
  std::optional<Frame> frame;
};

nlohmann::json to_json(const RunResult& r);
nlohmann::json to_json(const Frame& f);

}  // namespace wetgran

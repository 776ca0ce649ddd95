#include "wetgran/run/run_cost.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "engine/packing.h"
#include "engine/run_length.h"
#include "engine/huge_page_allocator.h"
#include "engine/time_step.h"

namespace wetgran {
namespace {

// Fits to wgsim on the reference machine (2 shared cores), docs/engine.md (Cost model) has the data.
// Peak resident memory: the process and libraries, the engine's per-disk state (particles, Gear5's four
// extra derivatives per axis, the neighbour list with its pairs, reference positions and cells), the
// final frame in the result and its JSON, and each snapshot in the result and its JSON.
constexpr double kBaseBytes = 5.5e6;
constexpr double kBytesPerDiskVerlet = 140, kBytesPerDiskGear5 = 210;
// Per-disk arrays of at least 1 MiB sit on whole 2 MiB pages (engine/huge_page_allocator.h), which the kernel's
// transparent huge pages make resident whole: each array's rounding is added, the per-disk bytes counted as
// arrays of N doubles.
double huge_page_rounding_bytes(double disks, double bytes_per_disk) {
  const double array = 8.0 * disks;
  if (array < static_cast<double>(engine::kHugePageMinBytes)) return 0;
  const double page = static_cast<double>(engine::kHugePage);
  return bytes_per_disk / 8.0 * (std::ceil(array / page) * page - array);
}
constexpr double kFrameBytesPerDisk = 160;
constexpr double kSnapshotBytes = 4.7e3, kProfileBytes = 3.7e3;  // per snapshot; profiles add the stripes
// Each thread beyond the first: its two force buffers of N doubles (docs/engine.md, Threads), and its stack's
// resident pages and per-thread sums.
constexpr double kBytesPerDiskPerExtraThread = 16, kBytesPerExtraThread = 0.2e6;

// CPU: the step at the upper end of the bench figures (30-45 ns per particle-step, bench/bench_engine.cpp;
// the same CPU in all on more threads, docs/engine.md, Threads), and the FIRE packing per disk, which
// depends steeply on phi near jamming (phi_J ~ 0.84).
constexpr double kSecondsPerParticleStep = 45e-9;
constexpr std::array<std::pair<double, double>, 13> kPackingSecondsPerDisk = {{
    {0.05, 3e-6}, {0.30, 8e-6}, {0.60, 17e-6}, {0.78, 50e-6}, {0.80, 60e-6}, {0.82, 70e-6}, {0.83, 100e-6},
    {0.84, 1.7e-3}, {0.85, 550e-6}, {0.86, 600e-6}, {0.88, 420e-6}, {0.90, 280e-6}, {1.00, 280e-6}}};

// The result's JSON text: a fixed part (params, summary), each snapshot (its stresses and energies; the 10
// stripes' five profiles; the window averages), and the frame's per-disk arrays (x, y, r, bridges) and
// contact forces. Fits to result.json of wgsim runs at L = 8 with 100 and 2,000 snapshots (the snapshot
// parts add up to within 0.1 %; shear: 765 + 717 + 345 B, cosine: 753 + 692 + 364 B) and to frames at
// L = 8 to 64 (97-100 B per disk at phi = 0.6-0.8, 149 at phi = 0.9: more contacts); the larger of the two
// protocols' figures where they differ by little.
constexpr double kResultBaseBytes = 1.2e3;
constexpr double kSnapshotTextShear = 765, kSnapshotTextCosine = 755;
constexpr double kProfileTextBytes = 720, kWindowTextBytes = 365;  // per snapshot
constexpr double kFrameTextBytesPerDisk = 150;

double packing_seconds_per_disk(double phi) {
  const auto& t = kPackingSecondsPerDisk;
  if (phi <= t.front().first) return t.front().second;
  for (std::size_t k = 1; k < t.size(); ++k) {
    if (phi <= t[k].first) {
      const double w = (phi - t[k - 1].first) / (t[k].first - t[k - 1].first);
      return t[k - 1].second + w * (t[k].second - t[k - 1].second);
    }
  }
  return t.back().second;
}

}  // namespace

double resolved_time_step(const RunSpec& s) {
  return engine::time_step_used(s.dt, s.dt_factor, s.C, s.alpha, s.shear_rate);
}

RunCost estimate_cost(const RunSpec& s) {
  RunCost c;
  c.disks = engine::disk_count(s.phi, s.L);
  c.steps = engine::step_count(s.strain, s.shear_rate, resolved_time_step(s));
  const double per_disk = s.integrator == Integrator::Gear5 ? kBytesPerDiskGear5 : kBytesPerDiskVerlet;
  c.memory_bytes = kBaseBytes + c.disks * (per_disk + (s.frame ? kFrameBytesPerDisk : 0.0)) +
                   huge_page_rounding_bytes(c.disks, per_disk) +
                   s.snapshots * (kSnapshotBytes + (s.profiles ? kProfileBytes : 0.0)) +
                   (s.threads - 1) * (kBytesPerExtraThread + c.disks * kBytesPerDiskPerExtraThread);
  c.cpu_seconds = kSecondsPerParticleStep * c.disks * c.steps + packing_seconds_per_disk(s.phi) * c.disks;
  const double snapshot_text = (s.protocol == Protocol::Cosine ? kSnapshotTextCosine : kSnapshotTextShear) +
                               (s.profiles ? kProfileTextBytes : 0.0) + (s.window ? kWindowTextBytes : 0.0);
  c.frame_bytes = s.frame ? kFrameTextBytesPerDisk * c.disks : 0.0;
  c.result_bytes = kResultBaseBytes + s.snapshots * snapshot_text + c.frame_bytes;
  return c;
}

}  // namespace wetgran

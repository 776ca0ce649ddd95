// Engine speed: ns per particle-step of the real protocol step (forces, bridges, Gear5 or Verlet,
// neighbour list, window averages and ledger) at L = 20 (N = 396) and L = 200 (N = 39,600), phi = 0.8,
// eps = 0.05; counters ns_per_particle_step (CPU of all the run's threads) and wall_ns_per_particle_step, and
// the workload of the last step (pairs_per_disk listed, interacting_per_disk with a force, bridges_per_disk):
// - ProtocolStep: shear at rate 0.02 (Lees-Edwards boundaries), also at L = 400 (N = 158,400), on each pair
//   kernel (argument kernel: 0 scalar, 1 AVX2, 2 AVX-512, -1 the default, the best this CPU runs;
//   engine/pair_kernel.h; a kernel the CPU lacks is skipped), and on the run's threads (argument threads: 1,
//   and 1 and 2 with the default kernel: the speed-up shows in the wall time);
// - SharedCore: the wet shear step on two threads confined to one core (an oversubscribed machine);
// - DryStep: the same shear step dry (eps 0, repulsion only), best kernel, one thread: the LAMMPS
//   baseline's workload (bench/vs_lammps.py);
// - CosineStep: the cosine protocol at force amplitude 2/L (about twice the arrest force 8 eps nu / L
//   predicted there), the same disks: what the field costs against the boundaries.
// - Checkpoint: one checkpoint of the same sheared run (Gear5) at L = 20 and L = 80 (N = 6,336): its bytes,
//   and the CPU time of making it (the state, sealed with the CRC-32), alone (file:0) and written to a file
//   atomically as wgsim --checkpoint does (file:1; the file goes to $TMPDIR, the page cache, no fsync).
// - CheckpointDue: what asking "is a CPU-time checkpoint due?" costs each step (checkpoint_schedule.h).
// Run: build/bench/bench_engine (add --benchmark_repetitions=9 for median and minimum;
// --benchmark_filter=L:20 for one size; --benchmark_filter='ProtocolStep/L:200/verlet:0/kernel:-1/threads:2'
// for one thread case).
#include <benchmark/benchmark.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <vector>

#include "engine/checkpoint_schedule.h"
#include "engine/pair_kernel.h"
#include "engine/simulation.h"
#include "engine/summation_order.h"
#include "wetgran/support/atomic_file.h"

namespace {

double thread_cpu() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

wetgran::RunSpec bench_spec(const benchmark::State& state) {
  wetgran::RunSpec spec;
  spec.phi = 0.8;
  spec.eps = 0.05;
  spec.L = static_cast<double>(state.range(0));
  spec.integrator = state.range(1) ? wetgran::Integrator::Verlet : wetgran::Integrator::Gear5;
  spec.strain = 1000;  // never reached: the benchmark only steps
  spec.strain_skip = 999;
  spec.snapshots = 1;
  return spec;
}

// Warms the run up (a fixed number of particle-steps), then times chunks of steps.
void time_steps(benchmark::State& state, const wetgran::RunSpec& spec) {
  wetgran::engine::Simulation sim(spec, {});
  wetgran::RunResult res;
  sim.setup(res);
  const int n = sim.particle_count();
  const std::int64_t warm = std::max<std::int64_t>(2000, 8'000'000 / n);
  std::int64_t step = 0;
  try {
    while (step < warm) sim.step(++step);
  } catch (const wetgran::engine::Failure& f) {
    state.SkipWithError(("warm-up failed: " + f.reason).c_str());
    return;
  }
  const std::int64_t chunk = std::max<std::int64_t>(10, 400'000 / n);
  double cpu = 0, wall = 0;
  std::int64_t steps = 0;
  const std::int64_t builds0 = sim.neighbor_builds();
  for (auto _ : state) {
    const double c0 = sim.cpu_seconds();
    const auto w0 = std::chrono::steady_clock::now();
    try {
      for (std::int64_t k = 1; k <= chunk; ++k) sim.step(step + k);
    } catch (const wetgran::engine::Failure& f) {
      state.SkipWithError(("step failed: " + f.reason).c_str());
      break;
    }
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    cpu += sim.cpu_seconds() - c0;
    step += chunk;
    steps += chunk;
  }
  const double particle_steps = static_cast<double>(steps) * n;
  state.counters["N"] = n;
  state.counters["threads"] = spec.threads;
  state.counters["dt"] = res.dt;
  state.counters["steps_per_rebuild"] = static_cast<double>(steps) / std::max<std::int64_t>(1, sim.neighbor_builds() - builds0);
  // The workload of the last step: listed pairs, pairs with a force (contact or bridge), bridges, per disk.
  const wetgran::engine::NeighborList& nl = sim.neighbor_list();
  std::int64_t interacting = 0;
  for (std::size_t k = 0; k < nl.partner.size(); ++k)
    {
    const double* f = nl.pair_force.data() + wetgran::engine::kPairForceStride * k;
    interacting += f[0] != 0.0 || f[1] != 0.0;
  }
  state.counters["pairs_per_disk"] = static_cast<double>(nl.partner.size()) / n;
  state.counters["interacting_per_disk"] = static_cast<double>(interacting) / n;
  state.counters["bridges_per_disk"] = static_cast<double>(nl.bridge_count()) / n;
  state.counters["ns_per_particle_step"] = 1e9 * cpu / particle_steps;
  state.counters["wall_ns_per_particle_step"] = 1e9 * wall / particle_steps;
}

void BM_ProtocolStep(benchmark::State& state) {
  const auto k = state.range(2);
  const auto kernel = k < 0 ? wetgran::engine::best_pair_kernel() : wetgran::engine::kPairKernels[k];
  if (!wetgran::engine::pair_kernel_supported(kernel)) {
    state.SkipWithError("this CPU cannot run the kernel");
    return;
  }
  wetgran::engine::set_default_pair_kernel(kernel);  // the kernel of the simulation's PairForces
  wetgran::RunSpec spec = bench_spec(state);
  spec.shear_rate = 0.02;  // warmed up into sheared flow with bridges formed
  spec.threads = static_cast<int>(state.range(3));
  time_steps(state, spec);
}

// Two threads on one core (the calling thread's affinity narrowed to the CPU it runs on before the run's team
// is made, so the workers inherit it, and restored after the timing): a machine with more runnable threads
// than cores. The team's waiting threads must give the core to the ones they wait for (team_barrier.h): a
// step then costs a few one-thread steps (docs/engine.md, Threads), not a hundred.
void BM_SharedCore(benchmark::State& state) {
  wetgran::engine::set_default_pair_kernel(wetgran::engine::best_pair_kernel());
  cpu_set_t all, one;
  CPU_ZERO(&one);
  CPU_SET(sched_getcpu(), &one);
  if (sched_getaffinity(0, sizeof all, &all) != 0 || sched_setaffinity(0, sizeof one, &one) != 0) {
    state.SkipWithError("cannot confine the run to one core");
    return;
  }
  wetgran::RunSpec spec = bench_spec(state);
  spec.shear_rate = 0.02;
  spec.threads = 2;
  time_steps(state, spec);
  sched_setaffinity(0, sizeof all, &all);
}

// The dry shear step (eps 0: repulsion only, no bridges), on the best kernel and one thread: the workload
// of the LAMMPS baseline (bench/vs_lammps.py). Nothing dissipates in a dry box (the engine has no damping),
// so the shear heats it until, near strain 4.6 at L = 20, an overlap exceeds the guard: the timing is
// kept shorter than that.
void BM_DryStep(benchmark::State& state) {
  wetgran::engine::set_default_pair_kernel(wetgran::engine::best_pair_kernel());
  wetgran::RunSpec spec = bench_spec(state);
  spec.eps = 0;
  spec.shear_rate = 0.02;
  time_steps(state, spec);
}

void BM_CosineStep(benchmark::State& state) {
  wetgran::RunSpec spec = bench_spec(state);
  spec.protocol = wetgran::Protocol::Cosine;
  spec.shear_rate = 0;
  spec.force_amplitude = 2.0 / spec.L;
  spec.force_start = -1;
  spec.ramp_time = 0;
  time_steps(state, spec);
}

void BM_Checkpoint(benchmark::State& state) {
  wetgran::RunSpec spec = bench_spec(state);
  spec.integrator = wetgran::Integrator::Gear5;
  spec.shear_rate = 0.02;
  wetgran::engine::Simulation sim(spec, {});
  wetgran::RunResult res;
  sim.setup(res);
  const int n = sim.particle_count();
  // Warmed up into sheared flow with bridges formed, as the step benchmark.
  const std::int64_t warm = std::max<std::int64_t>(2000, 8'000'000 / n);
  for (std::int64_t step = 1; step <= warm; ++step) sim.step(step);
  const bool to_file = state.range(1) != 0;
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "bench_engine.ckpt";
  double cpu = 0, bytes = 0;
  std::int64_t count = 0;
  for (auto _ : state) {
    const double c0 = thread_cpu();
    const std::string ckpt = sim.checkpoint({});
    if (to_file) wetgran::support::write_atomically(file, ckpt);
    cpu += thread_cpu() - c0;
    bytes = static_cast<double>(ckpt.size());
    ++count;
  }
  if (to_file) std::filesystem::remove(file);
  const double seconds = cpu / static_cast<double>(count);
  state.counters["N"] = n;
  state.counters["bytes"] = bytes;
  state.counters["bytes_per_disk"] = bytes / n;
  state.counters["ms_per_checkpoint"] = 1e3 * seconds;
  state.counters["overhead_at_60s"] = seconds / 60.0;  // fraction of the run's CPU time at a 60 s interval
}

void BM_CheckpointDue(benchmark::State& state) {
  wetgran::engine::CheckpointSchedule schedule(60.0, 0);
  std::int64_t n = 0;
  for (auto _ : state) benchmark::DoNotOptimize(schedule.due(++n));
}

// On a shared VM single runs spread by a third: with --benchmark_repetitions, the minimum (the least
// disturbed run) is reported beside mean and median.
double minimum(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

}  // namespace

BENCHMARK(BM_ProtocolStep)->ArgNames({"L", "verlet", "kernel", "threads"})
    ->ArgsProduct({{20, 200, 400}, {0}, {0, 1, 2}, {1}})->ArgsProduct({{20, 200, 400}, {0}, {-1}, {1, 2}})
    ->Args({20, 1, -1, 1})->Args({200, 1, -1, 1})
    ->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime()->ComputeStatistics("min", minimum);
BENCHMARK(BM_SharedCore)->ArgNames({"L", "verlet"})->Args({20, 0})->Args({200, 0})
    ->Unit(benchmark::kMillisecond)->MinTime(1.0)->UseRealTime()->ComputeStatistics("min", minimum);
BENCHMARK(BM_DryStep)->ArgNames({"L", "verlet"})->Args({20, 0})->Args({200, 0})
    ->Unit(benchmark::kMillisecond)->MinTime(0.5)->ComputeStatistics("min", minimum);
BENCHMARK(BM_CosineStep)->ArgNames({"L", "verlet"})->Args({20, 0})->Args({200, 0})->Args({20, 1})->Args({200, 1})
    ->Unit(benchmark::kMillisecond)->MinTime(2.0)->ComputeStatistics("min", minimum);

BENCHMARK(BM_Checkpoint)->ArgNames({"L", "file"})->Args({20, 0})->Args({80, 0})->Args({20, 1})->Args({80, 1})
    ->Unit(benchmark::kMillisecond)->MinTime(1.0)->ComputeStatistics("min", minimum);

BENCHMARK(BM_CheckpointDue)->Unit(benchmark::kNanosecond);

BENCHMARK_MAIN();

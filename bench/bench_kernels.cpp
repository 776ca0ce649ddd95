// The step's kernels one by one, per disk, against system size: the pair loop (PairForces::block_forces
// over all disks, or over 3,072 disks in the middle, which then stay in cache), the Gear5 corrector and
// predictor, the stripe sums (StripeProfile::accumulate), the neighbour-list build. phi = 0.8, eps = 0.05, a
// fresh packing or one sheared for 2,000 steps (gamma-dot 0.02). It shows where the cost per particle-step
// grows with N (docs/engine.md, Speed). The pair loop runs on each kernel of pair_kernel.h (argument kernel:
// 0 scalar, 1 AVX2, 2 AVX-512; skipped where the CPU lacks it), from the particle arrays or from the disks'
// records (argument packed).
// Run: build/bench/bench_kernels --benchmark_repetitions=7 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <memory>
#include <vector>

#include "engine/dynamics.h"
#include "engine/integrator.h"
#include "engine/neighbor_list.h"
#include "engine/packed_disks.h"
#include "engine/packing.h"
#include "engine/pair_forces.h"
#include "engine/random.h"
#include "engine/stripe_profile.h"
#include "engine/time_step.h"
#include "wetgran/units.h"

namespace {

using namespace wetgran;
using namespace wetgran::engine;

struct System {
  Particles p;
  LeesEdwardsBox box;
  NeighborList nl{0.05, 0.3, units::kRadiusLarge};
  PairForces forces{HertzRepulsion(1e4, 1.5, units::kRadiusSmall, units::kRadiusLarge), CapillaryBridge{1.0, 0.05},
                    true};
  std::unique_ptr<engine::Integrator> gear = make_integrator("gear5");
  // sheared: 2,000 steps of shear from the ideal profile first, so that bridges have formed and broken
  // and the list order has aged as in a run (the pair loop's speed depends on the state: docs/engine.md).
  System(double L, bool sheared) : box(L, 0.02) {
    Random rng(7);
    pack_disks(p, L, 0.8, rng);
    if (!sheared) {
      nl.build(p, box, 0.0, true);
      forces.compute(p, box, nl, false);
      gear->init(p, 1e-3);
      return;
    }
    for (int i = 0; i < p.size(); ++i) p.vy[i] = box.ideal_vy(p.x[i]);
    Dynamics dyn(box, nl, forces, make_integrator("gear5"), auto_time_step(1e4, 1.5, 0.02));
    dyn.start(p);
    for (int n = 1; n <= 2000; ++n) dyn.step(p, n);
  }
};

// Built once per (L, sheared) and kept: setting up L = 200 takes ~20 s, and repetitions re-enter.
System& system(int L, bool sheared) {
  static std::map<std::pair<int, bool>, std::unique_ptr<System>> made;
  auto& s = made[{L, sheared}];
  if (!s) s = std::make_unique<System>(L, sheared);
  return *s;
}

// Argument 0: L; argument 1: 1 = all disks, 0 = 3,072 disks in the middle; argument 2: 1 = sheared state;
// argument 3: the kernel (an index into kPairKernels); argument 4: 1 = the vector kernels read the disks'
// records (packed_disks.h, as a step does), 0 = the particle arrays.
void BM_PairLoop(benchmark::State& state) {
  const PairKernel kernel = kPairKernels[state.range(3)];
  if (!pair_kernel_supported(kernel)) {
    state.SkipWithError("this CPU cannot run the kernel");
    return;
  }
  System& s = system(static_cast<int>(state.range(0)), state.range(2) != 0);
  s.forces.set_kernel(kernel);
  // The pair loop runs over whole list blocks: 12 blocks (3,072 disks) in the middle, or all.
  const int n = s.p.size(), blocks = 3072 / NeighborList::kBlock;
  const int b = state.range(1) ? 0 : std::max(0, (n / NeighborList::kBlock - blocks) / 2) * NeighborList::kBlock;
  const int m = state.range(1) ? n : std::min(n - b, blocks * NeighborList::kBlock);
  PackedDisks packed;
  if (state.range(4)) {
    packed.resize(n);
    packed.pack(s.p, 0, n);
  }
  for (auto _ : state) {
    PairSums sums;
    s.forces.block_forces(s.p, s.box, s.nl, b, b + m, sums, state.range(4) ? &packed : nullptr);
    benchmark::DoNotOptimize(sums);
  }
  state.counters["N"] = n;
  state.counters["pairs_per_disk"] = static_cast<double>(s.nl.partner.size()) / n;
  state.counters["ns_per_disk"] = benchmark::Counter(static_cast<double>(m) * state.iterations() * 1e-9,
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_Gear5(benchmark::State& state) {
  System& s = system(static_cast<int>(state.range(0)), false);
  const int n = s.p.size();
  for (auto _ : state) {
    s.gear->correct(s.p, 1e-9);  // dt tiny: the numbers stay put, the work is the same
    s.gear->predict(s.p, 1e-9);
  }
  state.counters["N"] = n;
  state.counters["ns_per_disk"] = benchmark::Counter(static_cast<double>(n) * state.iterations() * 1e-9,
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_Stripes(benchmark::State& state) {
  System& s = system(static_cast<int>(state.range(0)), false);
  StripeProfile profile;
  for (auto _ : state) {
    profile.accumulate(s.p, s.box);
    benchmark::DoNotOptimize(profile);
  }
  state.counters["N"] = s.p.size();
  state.counters["ns_per_disk"] = benchmark::Counter(static_cast<double>(s.p.size()) * state.iterations() * 1e-9,
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// One neighbour-list build of the sheared state (NeighborList::build: the position check, the cells, the
// re-sort when argument 1 is 1, the carried bridges, the pair search and the term index), repeated on the
// same disks: after the first, the re-sort is the identity permutation, which costs as much as any.
void BM_ListBuild(benchmark::State& state) {
  System& s = system(static_cast<int>(state.range(0)), true);
  const bool resort = state.range(1) != 0;
  for (auto _ : state) {
    if (!s.nl.build(s.p, s.box, 0.0, resort)) {
      state.SkipWithError("a disk outside the box");
      return;
    }
    benchmark::DoNotOptimize(s.nl.partner.data());
  }
  state.counters["N"] = s.p.size();
  state.counters["ns_per_disk"] = benchmark::Counter(static_cast<double>(s.p.size()) * state.iterations() * 1e-9,
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// Single runs on a shared VM spread widely: with --benchmark_repetitions the minimum is reported too.
double minimum(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }
BENCHMARK(BM_PairLoop)
    ->ArgNames({"L", "all", "sheared", "kernel", "packed"})
    ->ArgsProduct({{20, 60, 120, 200}, {0, 1}, {0, 1}, {0, 1, 2}, {0, 1}})
    ->ComputeStatistics("min", minimum);
BENCHMARK(BM_ListBuild)
    ->ArgNames({"L", "resort"})
    ->ArgsProduct({{20, 200}, {0, 1}})
    ->ComputeStatistics("min", minimum);
BENCHMARK(BM_Gear5)->ArgNames({"L"})->Arg(20)->Arg(60)->Arg(120)->Arg(200)->ComputeStatistics("min", minimum);
BENCHMARK(BM_Stripes)->ArgNames({"L"})->Arg(20)->Arg(200)->ComputeStatistics("min", minimum);

}  // namespace

BENCHMARK_MAIN();

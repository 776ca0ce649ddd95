// The pair loop's kernels (engine/pair_kernel.h): every kernel this CPU runs gives the scalar loop's bits --
// forces, sums, bridge flags -- on hand-made and packed configurations, and whole runs give the scalar
// kernel's result. The environment variable WETGRAN_PAIR_KERNEL (scalar, avx2, avx512) sets the kernel of
// every PairForces this binary makes, so the other engine tests can be run on each kernel (CMakeLists.txt).
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/neighbor_list.h"
#include "engine/packed_disks.h"
#include "engine/pair_forces.h"
#include "engine/pair_kernel.h"
#include "engine/random.h"
#include "hand_made.h"
#include "result_physics.h"
#include "wetgran/engine.h"

using namespace wetgran;

namespace {

// WETGRAN_PAIR_KERNEL for the whole binary; a kernel this CPU cannot run skips every test.
class KernelFromEnvironment : public ::testing::Environment {
 public:
  void SetUp() override {
    const char* name = std::getenv("WETGRAN_PAIR_KERNEL");
    if (!name) return;
    const engine::PairKernel k = engine::pair_kernel_from_name(name);
    if (!engine::pair_kernel_supported(k)) GTEST_SKIP() << "this CPU cannot run the " << name << " kernel";
    engine::set_default_pair_kernel(k);
  }
};
const auto* const kEnvironment = ::testing::AddGlobalTestEnvironment(new KernelFromEnvironment);

std::vector<engine::PairKernel> vector_kernels() {
  std::vector<engine::PairKernel> ks;
  for (engine::PairKernel k : engine::kPairKernels)
    if (k != engine::PairKernel::Scalar && engine::pair_kernel_supported(k)) ks.push_back(k);
  return ks;
}

bool same_bits(const engine::DiskArray& a, const engine::DiskArray& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// One force sweep on a copy of (p, nl) with kernel k, in list blocks of `blocks` at a time; with `records`,
// the kernel reads the disks' records (packed_disks.h) instead of the particle arrays.
struct Sweep {
  engine::Particles p;
  engine::NeighborList nl;
  engine::PairSums sums;
};
Sweep sweep(const engine::PairForces& laws, engine::PairKernel k, const engine::Particles& p,
            const engine::LeesEdwardsBox& box, const engine::NeighborList& nl, int blocks, bool records = false) {
  Sweep s{p, nl, {}};
  engine::PairForces forces(laws.repulsion(), laws.bridge(), laws.wet(), k);
  engine::PackedDisks packed;
  packed.resize(p.size());
  packed.pack(p, 0, p.size());
  std::fill(s.p.fx.begin(), s.p.fx.end(), 0.5);  // block_forces sets every force: nothing of this remains
  std::fill(s.p.fy.begin(), s.p.fy.end(), -0.25);
  const int step = blocks * engine::NeighborList::kBlock;
  for (int b = 0; b < p.size(); b += step)
    forces.block_forces(s.p, box, s.nl, b, std::min(p.size(), b + step), s.sums, records ? &packed : nullptr);
  return s;
}

// Every vector kernel, reading the particle arrays and reading the records, against the scalar loop on (p, nl):
// forces, sums and flags bit for bit.
void expect_kernels_match(const engine::PairForces& laws, const engine::Particles& p,
                          const engine::LeesEdwardsBox& box, const engine::NeighborList& nl, const std::string& what) {
  for (int blocks : {1, 1000}) {
    const Sweep ref = sweep(laws, engine::PairKernel::Scalar, p, box, nl, blocks);
    for (engine::PairKernel k : vector_kernels())
      for (bool records : {false, true}) {
        const Sweep got = sweep(laws, k, p, box, nl, blocks, records);
        const std::string where = what + ", kernel " + std::string(engine::pair_kernel_name(k)) + ", " +
                                  std::to_string(blocks) + " block(s) per call" + (records ? ", from records" : "");
        EXPECT_TRUE(same_bits(got.p.fx, ref.p.fx)) << where;
        EXPECT_TRUE(same_bits(got.p.fy, ref.p.fy)) << where;
        EXPECT_EQ(got.nl.bridged, ref.nl.bridged) << where;
        EXPECT_TRUE(same_bits(got.sums.wxx, ref.sums.wxx)) << where;
        EXPECT_TRUE(same_bits(got.sums.wxy, ref.sums.wxy)) << where;
        EXPECT_TRUE(same_bits(got.sums.wyy, ref.sums.wyy)) << where;
        EXPECT_TRUE(same_bits(got.sums.max_overlap, ref.sums.max_overlap)) << where;
        EXPECT_EQ(got.sums.formations, ref.sums.formations) << where;
        EXPECT_EQ(got.sums.ruptures, ref.sums.ruptures) << where;
      }
  }
}

engine::PairForces laws(double alpha, bool wet) {
  return engine::PairForces(engine::HertzRepulsion(1e4, alpha, units::kRadiusSmall, units::kRadiusLarge),
                            engine::CapillaryBridge{1.0, 0.05}, wet, engine::PairKernel::Scalar);
}

RunSpec short_run(double eps, double alpha, double L) {
  RunSpec s;
  s.phi = 0.8;
  s.eps = eps;
  s.alpha = alpha;
  s.shear_rate = 0.1;
  s.L = L;
  s.strain = 0.6;
  s.strain_skip = 0.2;
  s.snapshots = 4;
  return s;
}

}  // namespace

TEST(PairKernels, NamesRoundTripAndAnUnknownNameListsTheKernels) {
  for (engine::PairKernel k : engine::kPairKernels)
    EXPECT_EQ(engine::pair_kernel_from_name(engine::pair_kernel_name(k)), k);
  try {
    engine::pair_kernel_from_name("sse9");
    FAIL() << "an unknown kernel name was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'sse9': not one of scalar, avx2, avx512"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(engine::pair_kernel_supported(engine::PairKernel::Scalar));
  EXPECT_TRUE(engine::pair_kernel_supported(engine::best_pair_kernel()));
}

TEST(PairKernels, OnlyHertzAndLinearHaveVectorKernels) {
  for (engine::PairKernel k : vector_kernels()) {
    for (double alpha : {1.5, 1.0, 2.5}) {
      engine::PairForces f = laws(alpha, true);
      f.set_kernel(k);
      EXPECT_EQ(f.kernel(), alpha == 2.5 ? engine::PairKernel::Scalar : k) << "alpha " << alpha;
    }
  }
}

// A row of disks with chosen gaps, each disk touching only its neighbours: 1 to 19 pairs, so every length
// of a vector's last partial step, and pairs exactly at contact (delta = 0), overlapping, inside s_c, beyond.
TEST(PairKernels, RowsOfEveryLengthGiveTheScalarBits) {
  const double L = 40.0, r = units::kRadiusSmall;
  const double gaps[] = {0.0, -0.01, 0.03, 0.07, -0.002, 0.049, 0.051, 0.0, 0.2, -0.03};
  for (int n = 2; n <= 20; ++n) {
    std::vector<wetgran::testing::Disk> disks;
    double x = 0.3;
    for (int i = 0; i < n; ++i) {
      disks.push_back({x, 20.0 + 0.01 * (i % 3), 0, 0, false});
      x += 2 * r + gaps[i % 10];
    }
    engine::Particles p = wetgran::testing::make_disks(disks);
    const engine::LeesEdwardsBox box(L, 0.0);
    for (bool wet : {false, true}) {
      engine::NeighborList nl(wet ? 0.05 : 0.0, 0.3, units::kRadiusLarge);
      nl.build(p, box, 0.0, false);
      for (std::size_t k = 0; k < nl.bridged.size(); ++k) nl.bridged[k] = wet && k % 3 != 1;
      for (double alpha : {1.5, 1.0})
        expect_kernels_match(laws(alpha, wet), p, box, nl,
                             std::to_string(n) + " disks, wet " + std::to_string(wet) + ", alpha " + std::to_string(alpha));
    }
  }
}

// Packings with pairs across the Lees-Edwards boundary at several offsets, disks moved since the list build
// (so that listed pairs are beyond reach, bridges rupture and form), random bridge flags, both species.
TEST(PairKernels, ShearedPackingsGiveTheScalarBits) {
  const double L = 20.0;
  for (double offset : {0.0, 0.37, 9.9, 10.0, 17.3}) {
    engine::Particles p = wetgran::testing::sheared_packing(L, 0.82, 0.1, 11);
    engine::LeesEdwardsBox box(L, 0.1);
    box.set_time(offset / (0.1 * L));
    engine::NeighborList nl(0.05, 0.3, units::kRadiusLarge);
    ASSERT_TRUE(nl.build(p, box, 0.0, true));
    engine::Random rng(5);
    for (auto& b : nl.bridged) b = rng.uniform() < 0.6;
    for (int i = 0; i < p.size(); ++i) {
      p.x[i] += 0.1 * (rng.uniform() - 0.5);
      p.y[i] += 0.1 * (rng.uniform() - 0.5);
      box.wrap(p.x[i], p.y[i], p.vy[i]);
    }
    for (bool wet : {false, true})
      for (double alpha : {1.5, 1.0})
        expect_kernels_match(laws(alpha, wet), p, box, nl,
                             "offset " + std::to_string(offset) + ", wet " + std::to_string(wet) + ", alpha " +
                                 std::to_string(alpha));
  }
}

// Whole sheared runs (wet Hertz, wet linear, dry Hertz) on each kernel: the scalar kernel's result.
TEST(PairKernels, ShearedRunsGiveTheScalarResult) {
  const engine::PairKernel before = engine::default_pair_kernel();
  for (const RunSpec& spec : {short_run(0.05, 1.5, 12.0), short_run(0.05, 1.0, 12.0), short_run(0.0, 1.5, 12.0)}) {
    engine::set_default_pair_kernel(engine::PairKernel::Scalar);
    const RunResult ref = run_simulation(spec);
    ASSERT_EQ(ref.status, RunStatus::Ok) << ref.error;
    ASSERT_GT(ref.summary.ruptures + (spec.eps == 0.0 ? 1 : 0), 0) << "bridges broke during the run";
    for (engine::PairKernel k : vector_kernels()) {
      engine::set_default_pair_kernel(k);
      EXPECT_EQ(test::physics(run_simulation(spec)), test::physics(ref))
          << "kernel " << engine::pair_kernel_name(k) << ", eps " << spec.eps << ", alpha " << spec.alpha;
    }
  }
  engine::set_default_pair_kernel(before);
}

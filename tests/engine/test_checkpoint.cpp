// Checkpoints (docs/engine.md, Checkpoints): a run interrupted at a checkpoint and resumed gives the
// uninterrupted run's result bit for bit (timings and resumed_at_steps aside), and its later checkpoints carry
// the same state; checkpointing does not change a run; a checkpoint that is empty, truncated, corrupt, of
// another format or engine version or of another run is refused with CheckpointError and nothing of it used.
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/checkpoint.h"
#include "engine/run_length.h"
#include "wetgran/engine.h"
#include "result_physics.h"

using namespace wetgran;

namespace {

// Tiny runs of each protocol and integrator. The shear runs at L = 20 have two list blocks and cross the
// Lees-Edwards boundary; the cosine runs ramp the force down to zero, and the flow arrests at t ~ 10; the
// stress runs ramp the imposed stress down.
struct Case {
  std::string name;
  RunSpec spec;
};

RunSpec shear_spec(const char* integrator) {
  return run_spec_from_json({{"phi", 0.78},       {"eps", 0.05},     {"shear_rate", 0.1}, {"L", 20.0},
                             {"seed", 5},         {"strain", 0.6},   {"strain_skip", 0.3}, {"snapshots", 4},
                             {"integrator", integrator}, {"frame", true}});
}

RunSpec cosine_spec(const char* integrator) {
  return run_spec_from_json({{"protocol", "cosine"}, {"phi", 0.7},          {"eps", 0.1},      {"L", 10.0},
                             {"seed", 2},            {"force_start", 0.2},  {"force_amplitude", 0.0},
                             {"ramp_time", 5.0},     {"time", 20.0},        {"time_skip", 4.0}, {"arrest_window", 2.0},
                             {"snapshots", 5},       {"integrator", integrator}, {"frame", true}});
}

// A stress run whose imposed stress ramps down from a flowing start: the feedback law's rate, the kicks and the
// driven box's offset are part of the state.
RunSpec stress_spec(const char* integrator) {
  return run_spec_from_json({{"protocol", "stress"}, {"phi", 0.78},        {"eps", 0.05},     {"L", 12.0},
                             {"seed", 3},            {"stress_start", 0.3}, {"stress", 0.0},
                             {"ramp_time", 6.0},     {"time", 10.0},        {"time_skip", 2.0}, {"arrest_window", 2.0},
                             {"snapshots", 5},       {"integrator", integrator}, {"frame", true}});
}

std::vector<Case> cases() {
  return {{"shear gear5", shear_spec("gear5")},   {"shear verlet", shear_spec("verlet")},
          {"cosine gear5", cosine_spec("gear5")}, {"cosine verlet", cosine_spec("verlet")},
          {"stress gear5", stress_spec("gear5")}, {"stress verlet", stress_spec("verlet")}};
}

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

using wetgran::test::physics;

// A run that hands out a checkpoint at every multiple of `every` steps (after every step by default) and
// keeps those of `keep`.
struct Recorded {
  RunResult result;
  std::map<std::int64_t, std::string> checkpoints;
};
Recorded record(const RunSpec& spec, const std::set<std::int64_t>& keep, const std::string* resume_from = nullptr,
                std::int64_t every = 1) {
  Recorded rec;
  RunControl c;
  c.checkpoint_every_steps = every;
  c.resume_from = resume_from;
  c.on_checkpoint = [&](std::int64_t step, std::string_view bytes) {
    if (keep.count(step)) rec.checkpoints[step] = std::string(bytes);
  };
  rec.result = run_simulation(spec, c);
  return rec;
}

RunResult resume(const RunSpec& spec, const std::string& bytes) {
  RunControl c;
  c.resume_from = &bytes;
  return run_simulation(spec, c);
}

std::string state_of(const RunSpec& spec, const std::string& bytes) {
  return std::string(engine::open_checkpoint(spec, bytes).state);
}

// The interruption points of a run: early, during the skip interval, at the skip step, right after each
// snapshot and the step after it, at an energy-ledger check, mid-run, the last step before the end.
std::set<std::int64_t> interruption_points(const RunSpec& spec, const RunResult& r) {
  const std::int64_t total = r.steps;
  const double per_strain = engine::time_per_strain(spec.shear_rate);
  const auto skip = static_cast<std::int64_t>(std::llround(spec.strain_skip * per_strain / r.dt));
  std::set<std::int64_t> points{1, 2, skip / 2, skip - 1, skip, skip + 1, total / 2, total - 1};
  for (const auto& s : r.snapshots) {
    const auto at = static_cast<std::int64_t>(std::llround(s.time / r.dt));
    points.insert(at);
    points.insert(at + 1);
  }
  if (total > 2000) points.insert(2000);
  std::erase_if(points, [&](std::int64_t n) { return n < 1 || n >= total; });
  return points;
}

// The same checkpoint with a field rewritten and the CRC-32 made right again: a well-formed checkpoint
// from another writer.
std::string resealed(std::string bytes, std::size_t at, const std::string& with) {
  bytes.replace(at, with.size(), with);
  const auto body = bytes.size() - 4;
  const auto crc = static_cast<std::uint32_t>(crc32_z(0, reinterpret_cast<const Bytef*>(bytes.data()), body));
  std::memcpy(bytes.data() + body, &crc, 4);
  return bytes;
}

// Expects run_simulation to refuse the bytes with a message containing `what`.
void expect_refused(const RunSpec& spec, const std::string& bytes, const std::string& what, const std::string& label) {
  try {
    const RunResult r = resume(spec, bytes);
    ADD_FAILURE() << label << ": accepted, status " << to_string(r.status);
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << label << ": " << e.what();
  }
}

}  // namespace

class CheckpointResume : public ::testing::TestWithParam<Case> {};

TEST_P(CheckpointResume, ResumedRunsEqualTheUninterruptedOne) {
  const RunSpec& spec = GetParam().spec;
  const RunResult plain = run_simulation(spec);
  ASSERT_EQ(plain.status, RunStatus::Ok) << plain.error;
  ASSERT_GT(plain.neighbor_rebuilds, 3) << "the list is rebuilt during the run";
  if (spec.protocol == Protocol::Cosine) {
    ASSERT_TRUE(plain.summary.arrest.arrested) << "the arrest is resumed too";
  }
  if (spec.protocol == Protocol::Stress) {
    ASSERT_TRUE(plain.summary.startup.happened) << "the start-up is resumed too";
    ASSERT_GT(plain.summary.strain, 0.1) << "the driven box moved";
  }
  const std::set<std::int64_t> points = interruption_points(spec, plain);
  ASSERT_GE(points.size(), 10u);
  // Later steps at which a resumed run's checkpoint is compared with the uninterrupted run's.
  std::set<std::int64_t> keep = points;
  for (std::int64_t p : points) keep.insert((p + plain.steps) / 2);
  const Recorded full = record(spec, keep);
  EXPECT_EQ(physics(full.result), physics(plain)) << "checkpointing after every step changes nothing";
  EXPECT_TRUE(full.result.resumed_at_steps.empty());
  ASSERT_EQ(full.checkpoints.size(), keep.size());

  for (std::int64_t p : points) {
    SCOPED_TRACE("resumed after step " + std::to_string(p));
    const std::int64_t later = (p + plain.steps) / 2;
    // later >= steps / 2: its multiples come after the end, it is the one checkpoint of this run.
    const Recorded resumed = record(spec, {later}, &full.checkpoints.at(p), later);
    ASSERT_EQ(resumed.result.status, RunStatus::Ok) << resumed.result.error;
    EXPECT_EQ(physics(resumed.result), physics(plain));
    EXPECT_EQ(resumed.result.resumed_at_steps, std::vector<std::int64_t>{p});
    EXPECT_EQ(to_json(resumed.result)["resumed_at_steps"], nlohmann::json::array({p}));
    if (later > p) {
      ASSERT_EQ(resumed.checkpoints.count(later), 1u);
      EXPECT_TRUE(state_of(spec, resumed.checkpoints.at(later)) == state_of(spec, full.checkpoints.at(later)))
          << "the state at step " << later << " after the resume";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, CheckpointResume, ::testing::ValuesIn(cases()), [](const auto& info) {
  std::string name = info.param.name;
  std::replace(name.begin(), name.end(), ' ', '_');
  return name;
});

TEST(Checkpoint, RunResumedTwiceRecordsBothResumesAndTheirTimings) {
  const RunSpec spec = shear_spec("gear5");
  const RunResult plain = run_simulation(spec);
  ASSERT_EQ(plain.status, RunStatus::Ok) << plain.error;
  const std::int64_t first = plain.steps / 4, second = plain.steps / 2;
  const Recorded a = record(spec, {first}, nullptr, first);
  const Recorded b = record(spec, {second}, &a.checkpoints.at(first), second);
  const Recorded c = record(spec, {}, &b.checkpoints.at(second), 0);
  EXPECT_EQ(physics(c.result), physics(plain));
  EXPECT_EQ(c.result.resumed_at_steps, (std::vector<std::int64_t>{first, second}));
  const auto history = engine::open_checkpoint(spec, b.checkpoints.at(second)).history;
  EXPECT_EQ(history.resumed_at_steps, std::vector<std::int64_t>{first});
  EXPECT_GT(history.cpu_seconds, 0.0);
  EXPECT_GE(c.result.cpu_seconds, history.cpu_seconds) << "the CPU time of the parts adds up";
  EXPECT_GE(c.result.wall_seconds, history.wall_seconds);
}

TEST(Checkpoint, CheckpointBytesAreTheSameInEveryRun) {
  // Nothing in the state depends on when or where it was taken: two runs give the same bytes (the history's
  // timings differ, so the state is compared).
  const RunSpec spec = cosine_spec("gear5");
  const Recorded a = record(spec, {100, 1000}, nullptr, 100);
  const Recorded b = record(spec, {100, 1000}, nullptr, 100);
  ASSERT_EQ(a.checkpoints.size(), 2u);
  for (std::int64_t n : {100, 1000})
    EXPECT_TRUE(state_of(spec, a.checkpoints.at(n)) == state_of(spec, b.checkpoints.at(n))) << "step " << n;
  EXPECT_FALSE(state_of(spec, a.checkpoints.at(100)) == state_of(spec, a.checkpoints.at(1000)));
}

TEST(Checkpoint, CpuTimeTriggerHandsOutCheckpointsWithoutChangingTheRun) {
  const RunSpec spec = shear_spec("verlet");
  const RunResult plain = run_simulation(spec);
  RunControl c;
  c.checkpoint_every_cpu_seconds = 1e-9;  // due at every step boundary
  std::int64_t count = 0, last = 0;
  std::string kept;
  c.on_checkpoint = [&](std::int64_t step, std::string_view bytes) {
    EXPECT_GT(step, last) << "in step order";
    last = step;
    if (++count == 50) kept = bytes;
  };
  const RunResult r = run_simulation(spec, c);
  EXPECT_EQ(physics(r), physics(plain));
  EXPECT_GT(count, plain.steps / 2);
  EXPECT_LT(last, plain.steps) << "none after the last step";
  ASSERT_FALSE(kept.empty());
  EXPECT_EQ(physics(resume(spec, kept)), physics(plain));
}

TEST(Checkpoint, StopHandsOutACheckpointThatContinuesTheRun) {
  const RunSpec spec = cosine_spec("verlet");
  const RunResult plain = run_simulation(spec);
  std::atomic<bool> stop{false};
  RunControl c;
  c.stop = &stop;
  c.on_progress = [&](const Progress& p) {
    if (p.fraction > 0.3) stop = true;
  };
  std::int64_t at = -1;
  std::string bytes;
  c.on_checkpoint = [&](std::int64_t step, std::string_view b) {
    at = step;
    bytes = b;
  };
  const RunResult cancelled = run_simulation(spec, c);
  ASSERT_EQ(cancelled.status, RunStatus::Cancelled);
  EXPECT_EQ(at, cancelled.steps);
  const RunResult resumed = resume(spec, bytes);
  EXPECT_EQ(physics(resumed), physics(plain));
  EXPECT_EQ(resumed.resumed_at_steps, std::vector<std::int64_t>{at});
}

TEST(Checkpoint, DamagedCheckpointsAreRefused) {
  const RunSpec spec = cosine_spec("gear5");
  const Recorded rec = record(spec, {500}, nullptr, 500);
  const std::string& good = rec.checkpoints.at(500);
  ASSERT_NO_THROW(resume(spec, good));

  expect_refused(spec, "", "empty", "empty");
  // Every single flipped bit pattern of every byte position, and every truncation.
  for (std::size_t i = 0; i < good.size(); ++i) {
    std::string bad = good;
    bad[i] = static_cast<char>(bad[i] ^ 0x5a);
    expect_refused(spec, bad, "refused", "byte " + std::to_string(i) + " changed");
    if (::testing::Test::HasFailure()) return;
  }
  for (std::size_t n = 1; n < good.size(); ++n) {
    expect_refused(spec, good.substr(0, n), "refused", "truncated to " + std::to_string(n) + " bytes");
    if (::testing::Test::HasFailure()) return;
  }
  expect_refused(spec, good.substr(0, 5), "truncated", "shorter than the header");
  expect_refused(spec, good.substr(0, good.size() - 1), "checksum", "one byte short");
  expect_refused(spec, good + "x", "checksum", "one byte more");
  expect_refused(spec, "{\"status\": \"ok\"}", "not a wetgran checkpoint", "a result file");
}

TEST(Checkpoint, CheckpointsOfAnotherFormatEngineOrRunAreRefused) {
  const RunSpec spec = shear_spec("gear5");
  const Recorded rec = record(spec, {300}, nullptr, 300);
  const std::string& good = rec.checkpoints.at(300);
  // Layout (checkpoint.h): magic (8), format u32, engine version (u64 length + text), ...
  std::uint32_t next_format = engine::kCheckpointFormat + 1;
  expect_refused(spec, resealed(good, 8, std::string(reinterpret_cast<const char*>(&next_format), 4)),
                 "checkpoint format " + std::to_string(next_format), "next format");
  const std::string version = kEngineVersion;
  ASSERT_EQ(good.substr(20, version.size()), version);
  const std::string other_version(version.size(), '9');
  expect_refused(spec, resealed(good, 20, other_version), "written by engine " + other_version, "other engine");

  RunSpec other = spec;
  other.seed += 1;
  expect_refused(other, good, "another run", "other seed");
  other = spec;
  other.integrator = Integrator::Verlet;
  expect_refused(other, good, "another run", "other integrator");
  other = spec;
  other.strain = 0.7;
  expect_refused(other, good, "another run", "longer run");

  // A well-formed envelope around a state that does not fit (a writer with a bug): refused too.
  const engine::OpenedCheckpoint opened = engine::open_checkpoint(spec, good);
  const std::string_view state = opened.state;
  expect_refused(spec, engine::seal_checkpoint(spec, {}, state.substr(0, state.size() - 8)), "inconsistent",
                 "state cut short");
  expect_refused(spec, engine::seal_checkpoint(spec, {}, std::string(state) + "12345678"), "inconsistent",
                 "state too long");

  // A state of another disk count than the run's box and packing fraction give is refused by that count, before
  // any array is allocated for it. The state begins with the step (i64), the snapshots taken (u64) and N (i32).
  std::string other_count(state);
  std::int32_t disks = 0;
  std::memcpy(&disks, other_count.data() + 16, sizeof disks);
  ASSERT_EQ(disks, resume(spec, good).N);
  disks += 1000000;
  std::memcpy(other_count.data() + 16, &disks, sizeof disks);
  expect_refused(spec, engine::seal_checkpoint(spec, {}, other_count), "disks, not the run's", "another disk count");
}

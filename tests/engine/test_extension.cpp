// Extending a run (docs/engine.md, Extending a run): a run continued from the final checkpoint of the run it
// extends gives the result of the same run computed from step 0, bit for bit (timings, resumed_at_steps and
// continued_from aside), for both integrators and both protocols, also extended twice; a continuation that
// would not give those bits is refused with CheckpointError; extended_run keeps the snapshot spacing when the
// length asked is on the parent's grid, respaces the snapshots when it is not, and names the field when the
// length is not longer or beyond the ranges.
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "wetgran/engine.h"
#include "wetgran/run/run_extension.h"
#include "result_physics.h"

using namespace wetgran;

namespace {

RunSpec extension_shear_spec(const char* integrator) {
  return run_spec_from_json({{"phi", 0.78},       {"eps", 0.05},     {"shear_rate", 0.1}, {"L", 20.0},
                             {"seed", 5},         {"strain", 0.6},   {"strain_skip", 0.3}, {"snapshots", 4},
                             {"integrator", integrator}, {"frame", true}});
}

// The force ramps down to zero and the flow arrests at t ~ 10, within the parent: the child's arrest time is
// the parent's, found again from the samples the parent took.
RunSpec extension_cosine_spec() {
  return run_spec_from_json({{"protocol", "cosine"}, {"phi", 0.7},          {"eps", 0.1},      {"L", 10.0},
                             {"seed", 2},            {"force_start", 0.2},  {"force_amplitude", 0.0},
                             {"ramp_time", 5.0},     {"time", 16.0},        {"time_skip", 4.0}, {"arrest_window", 2.0},
                             {"snapshots", 4}});
}

using wetgran::test::physics;

struct Finished {
  RunResult result;
  std::string final_checkpoint;
};
Finished run_keeping_final(const RunSpec& spec, const Continuation* from = nullptr) {
  Finished f;
  RunControl c;
  c.continue_from = from;
  c.on_final_checkpoint = [&](std::string_view bytes) { f.final_checkpoint = std::string(bytes); };
  f.result = run_simulation(spec, c);
  return f;
}

void expect_refused(const RunSpec& child, const Continuation& from, const std::string& what) {
  RunControl c;
  c.continue_from = &from;
  try {
    const RunResult r = run_simulation(child, c);
    ADD_FAILURE() << "continued, status " << to_string(r.status);
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

struct ExtensionCase {
  std::string name;
  RunSpec parent;
  double strain;
};
void PrintTo(const ExtensionCase& c, std::ostream* os) { *os << c.name; }

}  // namespace

class Extension : public ::testing::TestWithParam<ExtensionCase> {};

TEST_P(Extension, ContinuedChildEqualsTheChildFromStepZero) {
  const RunSpec& parent = GetParam().parent;
  const Finished p = run_keeping_final(parent);
  ASSERT_EQ(p.result.status, RunStatus::Ok) << p.result.error;
  ASSERT_FALSE(p.final_checkpoint.empty()) << "a run that reaches its end hands out its final state";
  const RunSpec child = extended_run(parent, GetParam().strain);
  EXPECT_EQ(child.snapshots, parent.snapshots + 3);
  const RunResult fresh = run_simulation(child);
  ASSERT_EQ(fresh.status, RunStatus::Ok) << fresh.error;
  ASSERT_GT(fresh.steps, p.result.steps);

  const Continuation from{parent, p.final_checkpoint};
  const Finished c = run_keeping_final(child, &from);
  ASSERT_EQ(c.result.status, RunStatus::Ok) << c.result.error;
  EXPECT_EQ(physics(c.result), physics(fresh)) << "snapshots, summary, frame, ledger: every bit";
  EXPECT_EQ(c.result.continued_from, spec_hash(parent));
  EXPECT_EQ(c.result.resumed_at_steps, std::vector<std::int64_t>{p.result.steps});
  EXPECT_GE(c.result.cpu_seconds, p.result.cpu_seconds) << "the timings add the parent's";
  EXPECT_TRUE(fresh.continued_from.empty());
  if (parent.protocol == Protocol::Cosine) {
    EXPECT_TRUE(fresh.summary.arrest.arrested);
  }

  // And once more, from the child's own final state.
  const double spacing = (child.strain - child.strain_skip) / (child.snapshots - 1);
  const RunSpec grandchild = extended_run(child, child.strain + 2 * spacing);
  const Continuation from_child{child, c.final_checkpoint};
  const Finished g = run_keeping_final(grandchild, &from_child);
  ASSERT_EQ(g.result.status, RunStatus::Ok) << g.result.error;
  EXPECT_EQ(physics(g.result), physics(run_simulation(grandchild)));
  EXPECT_EQ(g.result.continued_from, spec_hash(child));
  EXPECT_EQ(g.result.resumed_at_steps, (std::vector<std::int64_t>{p.result.steps, fresh.steps}));
}

INSTANTIATE_TEST_SUITE_P(Cases, Extension,
                         ::testing::Values(ExtensionCase{"shear_gear5", extension_shear_spec("gear5"), 0.9},
                                           ExtensionCase{"shear_verlet", extension_shear_spec("verlet"), 0.9},
                                           ExtensionCase{"cosine_gear5", extension_cosine_spec(), 28.0}),
                         [](const auto& info) { return info.param.name; });

TEST(Extension, ContinuationThatWouldNotGiveTheChildsBitsIsRefused) {
  const RunSpec parent = extension_shear_spec("gear5");
  const Finished p = run_keeping_final(parent);
  ASSERT_EQ(p.result.status, RunStatus::Ok) << p.result.error;
  const Continuation from{parent, p.final_checkpoint};
  RunSpec other = extended_run(parent, 0.9);
  other.eps = 0.06;
  expect_refused(other, from, "another parameter than its length and snapshot count");
  RunSpec respaced = extended_run(parent, 0.9);
  respaced.snapshots += 1;
  expect_refused(respaced, from, "snapshot spacings");
  expect_refused(parent, from, "not longer");

  // A checkpoint of the parent before its end is not its final state.
  std::string mid;
  RunControl c;
  c.checkpoint_every_steps = p.result.steps - 1;
  c.on_checkpoint = [&](std::int64_t, std::string_view bytes) { mid = std::string(bytes); };
  ASSERT_EQ(run_simulation(parent, c).status, RunStatus::Ok);
  ASSERT_FALSE(mid.empty());
  expect_refused(extended_run(parent, 0.9), Continuation{parent, mid}, "not of the parent's last step");
  // The final checkpoint of another run is not the parent's.
  RunSpec cousin = parent;
  cousin.seed = 6;
  expect_refused(extended_run(cousin, 0.9), Continuation{cousin, p.final_checkpoint}, "another run");
}

TEST(Extension, CosineParentThatSampledTheArrestDifferentlyIsRefused) {
  // An arrest_window longer than the parent is clamped to the parent's length: the child samples the flow at
  // another interval, so the parent's samples cannot be continued (the child runs from step 0 instead).
  RunSpec parent = extension_cosine_spec();
  parent.arrest_window = 100;
  const Finished p = run_keeping_final(parent);
  ASSERT_EQ(p.result.status, RunStatus::Ok) << p.result.error;
  expect_refused(extended_run(parent, 400.0), Continuation{parent, p.final_checkpoint}, "arrest");
}

TEST(Extension, ExtendedRunKeepsTheSpacingOrRespacesToTheLengthAsked) {
  const RunSpec parent = extension_shear_spec("gear5");  // spacing (0.6 - 0.3) / 3 = 0.1
  const RunSpec child = extended_run(parent, 1.0);
  EXPECT_EQ(child.strain, 1.0);
  EXPECT_EQ(child.snapshots, 8);
  EXPECT_EQ(extension_mismatch(parent, child), "");
  EXPECT_EQ(extension_note(parent, child), "");
  // Off the grid: the length asked, the nearest whole number of spacings (at least one) more snapshots.
  for (const auto& [strain, snapshots] : {std::pair{0.85, 7}, std::pair{0.65, 5}, std::pair{0.61, 5}}) {
    const RunSpec respaced = extended_run(parent, strain);
    EXPECT_EQ(respaced.strain, strain);
    EXPECT_EQ(respaced.snapshots, snapshots) << strain;
    EXPECT_NE(extension_mismatch(parent, respaced), "") << strain;
    const std::string note = extension_note(parent, respaced);
    EXPECT_NE(note.find("spacing 0.1:"), std::string::npos) << note;
    EXPECT_NE(note.find(std::to_string(snapshots) + " snapshots"), std::string::npos) << note;
  }
  // The case of docs/client.md: 150 snapshots over strain 1.5 from 0, extended to 2.5.
  RunSpec typed = parent;
  typed.strain = 1.5;
  typed.strain_skip = 0;
  typed.snapshots = 150;
  const RunSpec to_25 = extended_run(typed, 2.5);
  EXPECT_EQ(to_25.strain, 2.5);
  EXPECT_EQ(to_25.snapshots, 249);  // 150 + round(1 / (1.5 / 149)) = 150 + 99
  for (double bad : {0.6, 0.5, -1.0}) {
    try {
      extended_run(parent, bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const ValidationError& e) {
      EXPECT_EQ(e.field(), "strain");
      EXPECT_NE(std::string(e.what()).find("not longer"), std::string::npos) << bad << ": " << e.what();
    }
  }
  const RunSpec cosine = extended_run(extension_cosine_spec(), 17.0);  // spacing 4: respaced
  EXPECT_EQ(cosine.strain, 17.0);
  EXPECT_NE(extension_note(extension_cosine_spec(), cosine).find("time 17"), std::string::npos);
  RunSpec single = parent;
  single.snapshots = 1;
  try {
    extended_run(single, 1.0);
    ADD_FAILURE() << "one snapshot: no spacing";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "snapshots");
  }
  try {
    extended_run(parent, 0.6 + 200000 * 0.1);  // more snapshots than a run may take
    ADD_FAILURE() << "too many snapshots";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "snapshots");
  }
  // A length too large for the number of spacings to be finite, and one beyond the length's range (1e6) with the
  // snapshot count left room: the allowed values run from one spacing more to the longest extension.
  RunSpec sparse = parent;  // spacing 1e3
  sparse.strain = 3000;
  sparse.strain_skip = 0;
  const std::pair<RunSpec, std::string> cases[] = {{parent, "snapshots"}, {sparse, "strain"}};
  for (const auto& [from, field] : cases)
    for (double huge : {1.7e308, 2e6}) {
      try {
        extended_run(from, huge);
        ADD_FAILURE() << huge << " accepted";
      } catch (const ValidationError& e) {
        EXPECT_EQ(e.field(), field) << huge << ": " << e.what();
        EXPECT_EQ(e.allowed().find("inf"), std::string::npos) << e.allowed();
        EXPECT_EQ(e.allowed().rfind(from.strain == 3000 ? "4000 to 1000000 in steps of 1000" : "0.7 to ", 0), 0u)
            << e.allowed();
      }
    }
}

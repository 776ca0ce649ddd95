// RunSpec: defaults, validation naming the field and range, canonical JSON and identity hash.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "wetgran/run/run_spec.h"

using namespace wetgran;

namespace {
// j with the required state point filled in where it does not give it.
nlohmann::json at_point(nlohmann::json j) {
  if (j.is_null()) j = nlohmann::json::object();
  if (!j.is_object()) return j;
  const nlohmann::json point = {{"phi", 0.78}, {"eps", 0.05}, {"shear_rate", 0.02}};
  for (const auto& [k, v] : point.items())
    if (!j.contains(k)) j[k] = v;
  return j;
}

ValidationError spec_error_of(const nlohmann::json& j) {
  try {
    run_spec_from_json(at_point(j));
  } catch (const ValidationError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << j.dump();
  return ValidationError("", "", "");
}
}  // namespace

// The default run length is the preset strain-10, the cheaper reading of the paper's protocol
// (docs/result-format.md, Presets).
TEST(RunSpec, DefaultsAreTheStrain10Reading) {
  const RunSpec s = run_spec_from_json(at_point({}));
  EXPECT_EQ(s.strain, 10.0);
  EXPECT_EQ(s.strain_skip, 4.0);
  EXPECT_EQ(s.snapshots, 150);
  EXPECT_EQ(s.C, 1e4);
  EXPECT_EQ(s.alpha, 1.5);
  EXPECT_EQ(s.integrator, Integrator::Gear5);
  EXPECT_EQ(to_json(s)["dt"], "auto");
}

TEST(RunSpec, TheStatePointIsRequired) {
  for (const char* field : {"phi", "eps", "shear_rate"}) {
    nlohmann::json j = at_point({});
    j.erase(field);
    try {
      run_spec_from_json(j);
      ADD_FAILURE() << "accepted without " << field;
    } catch (const ValidationError& e) {
      EXPECT_EQ(e.field(), field);
      EXPECT_NE(e.detail().find("required"), std::string::npos) << e.what();
    }
  }
  // A spec built in code holds the headline point, so that C++ callers and the docs' examples agree.
  EXPECT_EQ(RunSpec{}.phi, 0.78);
  EXPECT_EQ(RunSpec{}.shear_rate, 0.02);
}

TEST(RunSpec, OutOfRangeNamesFieldAndRange) {
  auto e = spec_error_of({{"phi", 0.95}});
  EXPECT_EQ(e.field(), "phi");
  EXPECT_EQ(e.allowed(), "[0.05, 0.9]");
  e = spec_error_of({{"shear_rate", -1}});
  EXPECT_EQ(e.field(), "shear_rate");
  e = spec_error_of({{"strain", 5}, {"strain_skip", 6}});
  EXPECT_EQ(e.field(), "strain_skip");
  e = spec_error_of({{"L", "big"}});
  EXPECT_EQ(e.field(), "L");
  EXPECT_NE(std::string(e.what()).find("must be a number"), std::string::npos);
  e = spec_error_of({{"integrator", "rk4"}});
  EXPECT_EQ(e.field(), "integrator");
  EXPECT_NE(e.allowed().find("gear5"), std::string::npos);
  e = spec_error_of({{"seed", -3}});
  EXPECT_EQ(e.field(), "seed");
  e = spec_error_of({{"snapshots", 1.5}});
  EXPECT_EQ(e.field(), "snapshots");
  e = spec_error_of({{"dt", 0}});
  EXPECT_EQ(e.field(), "dt");
  e = spec_error_of({{"phii", 0.7}});
  EXPECT_EQ(e.field(), "phii");
  e = spec_error_of(nlohmann::json::array());
  EXPECT_EQ(e.field(), "(body)");
}

TEST(RunSpec, JsonRoundTripAndHashIdentity) {
  const RunSpec a = run_spec_from_json(at_point({{"phi", 0.7}, {"eps", 0.02}, {"seed", 5}, {"dt", 0.001}}));
  const RunSpec b = run_spec_from_json(to_json(a));
  EXPECT_EQ(canonical_string(a), canonical_string(b));
  EXPECT_EQ(spec_hash(a), spec_hash(b));
  EXPECT_EQ(spec_hash(a).size(), 16u);
  RunSpec c = a;
  c.seed = 6;
  EXPECT_NE(spec_hash(a), spec_hash(c));
  // Key order and spelling of defaults do not matter.
  const RunSpec d =
      run_spec_from_json({{"dt", 0.001}, {"shear_rate", 0.02}, {"seed", 5}, {"eps", 0.02}, {"phi", 0.7}, {"C", 1e4}});
  EXPECT_EQ(spec_hash(a), spec_hash(d));
}

// The thread count is part of a run's identity (it changes the last bits), but a one-thread run's
// canonical text has none: its id is the same with threads 1 given or not, and stays the sequential id.
TEST(RunSpec, ThreadsEnterTheIdentityOnlyWhenNotOne) {
  const RunSpec a = run_spec_from_json(at_point({{"L", 60}}));
  const RunSpec one = run_spec_from_json(at_point({{"L", 60}, {"threads", 1}}));
  const RunSpec two = run_spec_from_json(at_point({{"L", 60}, {"threads", 2}}));
  EXPECT_EQ(a.threads, 1);
  EXPECT_EQ(two.threads, 2);
  EXPECT_EQ(spec_hash(a), spec_hash(one));
  EXPECT_EQ(canonical_string(a).find("threads"), std::string::npos) << canonical_string(a);
  EXPECT_NE(spec_hash(a), spec_hash(two));
  EXPECT_EQ(to_json(a)["threads"], 1);  // the params echo always holds it
  EXPECT_EQ(run_spec_from_json(to_json(two)).threads, 2);
}

TEST(RunSpec, NegativeZeroIsZero) {
  // -0 and 0 are the same physics: the same canonical text, run id and echo.
  const nlohmann::json zeros = at_point({{"eps", 0.0}, {"shear_rate", 0.0}, {"strain_skip", 0.0}, {"velocity_noise", 0.0}});
  const nlohmann::json negative =
      at_point({{"eps", -0.0}, {"shear_rate", -0.0}, {"strain_skip", -0.0}, {"velocity_noise", -0.0}});
  const RunSpec a = run_spec_from_json(zeros), b = run_spec_from_json(negative);
  EXPECT_EQ(canonical_string(a), canonical_string(b));
  EXPECT_EQ(spec_hash(a), spec_hash(b));
  EXPECT_FALSE(std::signbit(b.eps));
  EXPECT_EQ(to_json(b).dump().find("-0"), std::string::npos) << to_json(b).dump();
  // Also for a spec built in code.
  RunSpec c = a;
  c.eps = -0.0;
  c.strain_skip = -0.0;
  EXPECT_EQ(spec_hash(a), spec_hash(c));
}

namespace {
// The field a spec is refused for (empty when accepted).
std::string refused_field(const nlohmann::json& j) {
  try {
    run_spec_from_json(at_point(j));
  } catch (const ValidationError& e) {
    return e.field();
  }
  return "";
}
}  // namespace

TEST(RunSpec, WhatTheEngineCannotComputeIsRefusedNamingTheField) {
  const nlohmann::json tiny = {{"phi", 0.7}, {"eps", 0.05}, {"shear_rate", 0.1}, {"L", 8}, {"strain", 1},
                               {"strain_skip", 0.5}, {"snapshots", 3}};
  auto with = [&](const nlohmann::json& extra) {
    nlohmann::json j = tiny;
    j.update(extra);
    return j;
  };
  // A time step beyond two collision times, with either integrator, wet or dry.
  EXPECT_EQ(refused_field(with({{"dt", 0.9}})), "dt");
  EXPECT_EQ(refused_field(with({{"dt", 1}})), "dt");
  EXPECT_EQ(refused_field(with({{"dt", 0.9}, {"integrator", "verlet"}})), "dt");
  EXPECT_EQ(refused_field(with({{"dt", 0.9}, {"eps", 0}})), "dt");
  // Disks so soft that the bridge alone overloads them; dry, that the automatic dt exceeds 1 tau.
  EXPECT_EQ(refused_field(with({{"C", 1e-223}})), "C");
  EXPECT_EQ(refused_field(with({{"C", 1e-223}, {"eps", 0}})), "C");
  EXPECT_EQ(refused_field(with({{"alpha", 4}})), "C");
  // More steps than the engine's limit: the field furthest from typical.
  EXPECT_EQ(refused_field(with({{"shear_rate", 1e-300}})), "shear_rate");
  EXPECT_EQ(refused_field(with({{"dt", 1e-300}})), "dt");
  EXPECT_EQ(refused_field(with({{"dt_factor", 1e-300}})), "dt_factor");
  EXPECT_EQ(refused_field(with({{"strain", 1e6}, {"shear_rate", 0}, {"C", 1e12}})), "strain");
  EXPECT_EQ(refused_field(with({{"alpha", 0.25}, {"C", 1e12}})), "C");
  // The bound in the message is itself accepted.
  const ValidationError e = spec_error_of(with({{"dt", 0.9}}));
  const std::string allowed = e.allowed();
  const double top = std::stod(allowed.substr(allowed.find(',') + 1));
  EXPECT_GT(top, 0.01) << allowed;
  EXPECT_EQ(refused_field(with({{"dt", top}})), "") << allowed;
  EXPECT_EQ(refused_field(with({{"dt", top * 1.02}})), "dt") << allowed;
  const ValidationError g = spec_error_of(with({{"shear_rate", 1e-300}}));
  const double lowest = std::stod(g.allowed().substr(1));
  EXPECT_EQ(refused_field(with({{"shear_rate", lowest}})), "") << g.allowed();
}

// A thread works on whole blocks of 256 disks: a box with fewer blocks than threads is refused naming
// threads and the count this box allows.
TEST(RunSpec, MoreThreadsThanBlocksAreRefusedNamingTheirRange) {
  EXPECT_EQ(refused_field({{"L", 10}, {"threads", 1}}), "");
  const ValidationError e = spec_error_of({{"L", 10}, {"threads", 2}});  // ~100 disks: one block
  EXPECT_EQ(e.field(), "threads");
  EXPECT_EQ(e.allowed(), "[1, 1] at this phi and L (or a larger L)") << e.what();
  // L 60 at phi 0.78: about 3,500 disks, 14 blocks; the allowed range is exact.
  const ValidationError f = spec_error_of({{"L", 60}, {"threads", 64}});
  EXPECT_EQ(f.field(), "threads");
  const int blocks = std::stoi(f.allowed().substr(4));
  EXPECT_GE(blocks, 2);
  EXPECT_EQ(refused_field({{"L", 60}, {"threads", blocks}}), "");
  EXPECT_EQ(refused_field({{"L", 60}, {"threads", blocks + 1}}), "threads");
  EXPECT_EQ(spec_error_of({{"threads", 0}}).field(), "threads");
  EXPECT_EQ(spec_error_of({{"threads", 65}}).field(), "threads");
}

TEST(RunSpec, TypicalAndStudySpecsStayAccepted) {
  EXPECT_EQ(refused_field(nlohmann::json::object()), "");
  for (const char* integrator : {"gear5", "verlet"})
    for (double f : {0.25, 0.5, 1.0, 2.0, 4.0, 100.0})  // the work-precision study's factors, and the top
      EXPECT_EQ(refused_field({{"integrator", integrator}, {"dt_factor", f}, {"shear_rate", 0.05}}), "") << f;
  EXPECT_EQ(refused_field({{"dt", 0.08}, {"shear_rate", 0.1}}), "");  // fails at run time, as before
  EXPECT_EQ(refused_field({{"shear_rate", 0}, {"strain", 100}, {"strain_skip", 10}}), "");
  EXPECT_EQ(refused_field({{"C", 1e6}, {"alpha", 2.5}}), "");
  EXPECT_EQ(refused_field({{"phi", 0.86}, {"eps", 0.2}, {"shear_rate", 1}}), "");
}

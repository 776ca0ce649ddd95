// RunSpec: defaults, validation naming the field and range, canonical JSON and identity hash.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "wetgran/run_spec.h"

using namespace wetgran;

namespace {
ValidationError error_of(const nlohmann::json& j) {
  try {
    run_spec_from_json(j);
  } catch (const ValidationError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << j.dump();
  return ValidationError("", "", "");
}
}  // namespace

TEST(RunSpec, DefaultsAreThePapersProtocol) {
  const RunSpec s = run_spec_from_json(nlohmann::json::object());
  EXPECT_EQ(s.strain, 10.0);
  EXPECT_EQ(s.strain_skip, 4.0);
  EXPECT_EQ(s.snapshots, 150);
  EXPECT_EQ(s.C, 1e4);
  EXPECT_EQ(s.alpha, 1.5);
  EXPECT_EQ(s.integrator, Integrator::Gear5);
  EXPECT_EQ(to_json(s)["dt"], "auto");
}

TEST(RunSpec, OutOfRangeNamesFieldAndRange) {
  auto e = error_of({{"phi", 0.95}});
  EXPECT_EQ(e.field(), "phi");
  EXPECT_EQ(e.allowed(), "[0.05, 0.9]");
  e = error_of({{"shear_rate", -1}});
  EXPECT_EQ(e.field(), "shear_rate");
  e = error_of({{"strain", 5}, {"strain_skip", 6}});
  EXPECT_EQ(e.field(), "strain_skip");
  e = error_of({{"L", "big"}});
  EXPECT_EQ(e.field(), "L");
  EXPECT_NE(std::string(e.what()).find("must be a number"), std::string::npos);
  e = error_of({{"integrator", "rk4"}});
  EXPECT_EQ(e.field(), "integrator");
  EXPECT_NE(e.allowed().find("gear5"), std::string::npos);
  e = error_of({{"seed", -3}});
  EXPECT_EQ(e.field(), "seed");
  e = error_of({{"snapshots", 1.5}});
  EXPECT_EQ(e.field(), "snapshots");
  e = error_of({{"dt", 0}});
  EXPECT_EQ(e.field(), "dt");
  e = error_of({{"phii", 0.7}});
  EXPECT_EQ(e.field(), "phii");
  e = error_of(nlohmann::json::array());
  EXPECT_EQ(e.field(), "(body)");
}

TEST(RunSpec, JsonRoundTripAndHashIdentity) {
  const RunSpec a = run_spec_from_json({{"phi", 0.7}, {"eps", 0.02}, {"seed", 5}, {"dt", 0.001}});
  const RunSpec b = run_spec_from_json(to_json(a));
  EXPECT_EQ(canonical_string(a), canonical_string(b));
  EXPECT_EQ(spec_hash(a), spec_hash(b));
  EXPECT_EQ(spec_hash(a).size(), 16u);
  RunSpec c = a;
  c.seed = 6;
  EXPECT_NE(spec_hash(a), spec_hash(c));
  // Key order and spelling of defaults do not matter.
  const RunSpec d = run_spec_from_json({{"dt", 0.001}, {"seed", 5}, {"eps", 0.02}, {"phi", 0.7}, {"C", 1e4}});
  EXPECT_EQ(spec_hash(a), spec_hash(d));
}

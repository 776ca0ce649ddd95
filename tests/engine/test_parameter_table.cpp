// The parameter tables: every default and example is itself allowed, names and options are unique, and a
// default-constructed RunSpec holds the table's values; the generic reader refuses what each type forbids.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "wetgran/parameters/analysis_options.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/run/run_spec.h"

using namespace wetgran;

TEST(ParameterTable, DefaultsAndExamplesAreAllowedAndNamesUnique) {
  for (const auto* table : {&run_parameters(), &analysis_options()}) {
    std::set<std::string> names, flags;
    for (const Parameter& p : *table) {
      EXPECT_TRUE(names.insert(p.name).second) << p.name;
      EXPECT_TRUE(flags.insert(p.cli_flag()).second) << p.cli_flag();
      EXPECT_FALSE(p.meaning.empty()) << p.name;
      const nlohmann::json& v = p.required() ? p.example : p.default_value;
      ASSERT_FALSE(v.is_null()) << p.name << ": a required parameter needs an example";
      EXPECT_NO_THROW(p.read(v)) << p.name << " = " << v.dump();
    }
  }
}

TEST(ParameterTable, DefaultRunSpecHoldsTheTablesValues) {
  const nlohmann::json echo = to_json(RunSpec{});
  std::size_t shear_rows = 0;
  for (const Parameter& p : run_parameters()) {
    if (!belongs_to(p, Protocol::Shear)) {
      EXPECT_FALSE(echo.contains(p.name)) << p.name << " is not a parameter of a shear run";
      continue;
    }
    if (p.omit_at_default) {  // echoed only when set to something else (FlowShape tests show that)
      EXPECT_FALSE(echo.contains(p.name)) << p.name << " is at its default and is not echoed";
      continue;
    }
    ++shear_rows;
    EXPECT_EQ(echo.at(p.name), p.required() ? p.example : p.default_value) << p.name;
  }
  EXPECT_EQ(echo.size(), shear_rows);
  EXPECT_EQ(echo.at("protocol"), "shear");
}

TEST(ParameterTable, CosineRunSpecHoldsItsProtocolsDefaults) {
  const RunSpec s = run_spec_from_json({{"protocol", "cosine"}, {"phi", 0.7}, {"eps", 0.01}, {"force_amplitude", 0.02}});
  EXPECT_EQ(s.shear_rate, 0.0);
  const nlohmann::json echo = to_json(s);
  for (const Parameter& p : run_parameters()) {
    EXPECT_EQ(echo.contains(p.name), belongs_to(p, Protocol::Cosine) && !p.omit_at_default) << p.name;
    if (belongs_to(p, Protocol::Cosine) && !p.required() && !p.omit_at_default && p.name != "protocol") {
      EXPECT_EQ(echo.at(p.name), p.default_value) << p.name;
    }
  }
  // time and time_skip are the run length of a cosine run, not strain's defaults.
  EXPECT_EQ(s.strain, run_parameter("time").default_value.get<double>());
  EXPECT_EQ(s.strain_skip, run_parameter("time_skip").default_value.get<double>());
  EXPECT_EQ(run_spec_from_json(echo).protocol, Protocol::Cosine);
  EXPECT_EQ(canonical_string(run_spec_from_json(echo)), canonical_string(s));
}

TEST(ParameterTable, CosineRulesNameTheField) {
  const nlohmann::json base = {{"protocol", "cosine"}, {"phi", 0.7}, {"eps", 0.01}, {"force_amplitude", 0.02}};
  const auto field_of = [](nlohmann::json j) -> std::string {
    try {
      run_spec_from_json(j);
    } catch (const ValidationError& e) {
      return e.field();
    }
    return "(accepted)";
  };
  auto with = [&](const char* k, nlohmann::json v) {
    nlohmann::json j = base;
    j[k] = v;
    return j;
  };
  EXPECT_EQ(field_of(base), "(accepted)");
  EXPECT_EQ(field_of(with("shear_rate", 0)), "(accepted)");
  EXPECT_EQ(field_of(with("shear_rate", 0.01)), "shear_rate");
  EXPECT_EQ(field_of(with("strain", 10)), "strain");
  EXPECT_EQ(field_of(with("eps", 0)), "eps");
  EXPECT_EQ(field_of(with("ramp_time", 100)), "force_start");  // a ramp needs its start
  EXPECT_EQ(field_of(with("force_start", 0.05)), "force_start");  // a start needs a ramp
  nlohmann::json ramp = with("ramp_time", 100);
  ramp["force_start"] = 0.05;
  EXPECT_EQ(field_of(ramp), "(accepted)");
  nlohmann::json skip = with("time", 10);
  skip["time_skip"] = 10;
  EXPECT_EQ(field_of(skip), "time_skip");
  nlohmann::json no_force = base;
  no_force.erase("force_amplitude");
  EXPECT_EQ(field_of(no_force), "force_amplitude");
  EXPECT_EQ(field_of({{"phi", 0.7}, {"eps", 0.01}, {"shear_rate", 0.01}, {"time", 10}}), "time");
}

TEST(ParameterTable, StressRulesNameTheFieldAndTheRange) {
  const nlohmann::json base = {{"protocol", "stress"}, {"phi", 0.78}, {"eps", 0.05}, {"stress", 0.1}};
  const auto refusal = [](nlohmann::json j) -> std::pair<std::string, std::string> {
    try {
      run_spec_from_json(j);
    } catch (const ValidationError& e) {
      return {e.field(), e.what()};
    }
    return {"(accepted)", ""};
  };
  auto with = [&](const char* k, nlohmann::json v) {
    nlohmann::json j = base;
    j[k] = v;
    return j;
  };
  EXPECT_EQ(refusal(base).first, "(accepted)");
  const RunSpec s = run_spec_from_json(base);
  EXPECT_EQ(s.protocol, Protocol::Stress);
  EXPECT_EQ(s.shear_rate, 0.0);
  EXPECT_EQ(s.strain, run_parameter("time").default_value.get<double>()) << "a stress run's length is a time";
  EXPECT_EQ(canonical_string(run_spec_from_json(to_json(s))), canonical_string(s));
  EXPECT_EQ(refusal(with("shear_rate", 0)).first, "(accepted)");
  const auto rate = refusal(with("shear_rate", 0.01));
  EXPECT_EQ(rate.first, "shear_rate");
  EXPECT_NE(rate.second.find("follows the stress"), std::string::npos) << rate.second;
  const auto negative = refusal(with("stress", -0.1));
  EXPECT_EQ(negative.first, "stress");
  EXPECT_NE(negative.second.find(run_parameter("stress").allowed()), std::string::npos) << negative.second;
  const auto inertia = refusal(with("stress_inertia", 0));
  EXPECT_EQ(inertia.first, "stress_inertia");
  EXPECT_NE(inertia.second.find(run_parameter("stress_inertia").allowed()), std::string::npos) << inertia.second;
  EXPECT_EQ(refusal(with("stress_damping", -1)).first, "stress_damping");
  EXPECT_EQ(refusal(with("stress_inertia", nullptr)).first, "stress_inertia");
  EXPECT_EQ(refusal(with("force_amplitude", 0.01)).first, "force_amplitude") << "a cosine parameter";
  EXPECT_EQ(refusal(with("strain", 10)).first, "strain") << "a shear parameter";
  EXPECT_EQ(refusal(with("ramp_time", 100)).first, "stress_start") << "a ramp needs its start";
  EXPECT_EQ(refusal(with("stress_start", 0.05)).first, "stress_start") << "a start needs a ramp";
  nlohmann::json ramp = with("ramp_time", 100);
  ramp["stress_start"] = 0.2;
  EXPECT_EQ(refusal(ramp).first, "(accepted)");
  nlohmann::json no_stress = base;
  no_stress.erase("stress");
  EXPECT_EQ(refusal(no_stress).first, "stress");
  // Parameters of the stress protocol are not those of cosine runs (and the reverse).
  EXPECT_EQ(refusal({{"protocol", "cosine"}, {"phi", 0.7}, {"eps", 0.01}, {"force_amplitude", 0.02}, {"stress", 0.1}})
                .first,
            "stress");
}

TEST(ParameterTable, UnknownProtocolIsRefusedWithTheAllowedNames) {
  for (const char* name : {"stres", "Shear", ""}) {
    try {
      run_spec_from_json({{"protocol", name}, {"phi", 0.78}, {"eps", 0.05}, {"shear_rate", 0.02}});
      ADD_FAILURE() << name << " accepted";
    } catch (const ValidationError& e) {
      EXPECT_EQ(e.field(), "protocol");
      const std::string what = e.what();
      for (const char* allowed : {"shear", "cosine", "stress"}) EXPECT_NE(what.find(allowed), std::string::npos) << what;
    }
    EXPECT_THROW(protocol_from_string(name), UnknownName) << "never a silent default";
  }
  for (Protocol p : {Protocol::Shear, Protocol::Cosine, Protocol::Stress}) EXPECT_EQ(protocol_from_string(to_string(p)), p);
}

TEST(ParameterTable, ReaderRefusesWhatTheTypeForbids) {
  const Parameter& snapshots = run_parameter("snapshots");
  EXPECT_THROW(snapshots.read(1.5), ValidationError);
  EXPECT_THROW(snapshots.read("3"), ValidationError);
  EXPECT_THROW(snapshots.read(0), ValidationError);
  EXPECT_EQ(snapshots.read(3), 3);
  EXPECT_THROW(snapshots.parse_text("3.0"), ValidationError);
  const Parameter& dt = run_parameter("dt");
  EXPECT_EQ(dt.parse_text("auto"), "auto");
  EXPECT_EQ(dt.parse_text("0.001"), 0.001);
  EXPECT_THROW(dt.parse_text("fast"), ValidationError);
  EXPECT_THROW(dt.read(0.0), ValidationError);
  EXPECT_THROW(dt.parse_text("1e999"), ValidationError);  // lexed as infinity, then out of range
  const Parameter& window = analysis_option("window");
  EXPECT_EQ(window.parse_text("1"), true);
  EXPECT_THROW(window.parse_text("yes"), ValidationError);
  EXPECT_THROW(analysis_option("filter").read("median"), ValidationError);
  // Bytes that are not UTF-8 (a hostile query) are a refused value, not an error of the message itself.
  EXPECT_THROW(analysis_option("filter").parse_text("\x8c" "ocal"), ValidationError);
  const Parameter& seed = run_parameter("seed");
  EXPECT_THROW(seed.parse_text("-1"), ValidationError);
  EXPECT_THROW(seed.parse_text("18446744073709551616"), ValidationError);
  EXPECT_EQ(seed.parse_text("9007199254740992"), 9007199254740992ULL);
  // Compared as integers, not as doubles (2^53 + 1 rounds to 2^53).
  EXPECT_THROW(seed.parse_text("9007199254740993"), ValidationError);
  EXPECT_THROW(seed.read(nlohmann::json(9007199254740993ULL)), ValidationError);
  EXPECT_THROW(seed.read(nlohmann::json(std::int64_t{-1})), ValidationError);
  EXPECT_EQ(seed.read(nlohmann::json(std::int64_t{9007199254740992})), 9007199254740992LL);
  EXPECT_EQ(seed.read(nlohmann::json(0)), 0);
  try {
    run_parameter("phi").read(0.95);
    ADD_FAILURE();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "phi");
    EXPECT_EQ(e.allowed(), "[0.05, 0.9]");
  }
}

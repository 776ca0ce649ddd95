// Protocol presets (parameters/protocol_presets.h): expansion at the run's L, the alias, identity equal to the
// same values given by hand, the refusals, and the table's values inside the run parameters' ranges.
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "wetgran/parameters/defaults_document.h"
#include "wetgran/parameters/protocol_presets.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/run/run_spec.h"

using namespace wetgran;

namespace {

const nlohmann::json kPoint = {{"phi", 0.78}, {"eps", 0.05}, {"shear_rate", 0.02}};

nlohmann::json with(nlohmann::json j, const nlohmann::json& more) {
  j.update(more);
  return j;
}

ValidationError error_of(const nlohmann::json& j) {
  try {
    run_spec_from_json(j);
  } catch (const ValidationError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << j.dump();
  return ValidationError("", "", "");
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(Presets, StrainPerBoxSideScalesWithL) {
  for (const double L : {20.0, 10.0}) {
    const RunSpec s = run_spec_from_json(with(kPoint, {{"preset", "strain-10L"}, {"L", L}}));
    EXPECT_EQ(s.L, L);
    EXPECT_EQ(s.strain, 10 * L) << "L = " << L;
    EXPECT_EQ(s.strain_skip, 4 * L) << "L = " << L;
    EXPECT_EQ(s.snapshots, 150);
  }
  // Without L the preset is taken at the default L.
  const double L = run_parameter("L").default_value.get<double>();
  const RunSpec s = run_spec_from_json(with(kPoint, {{"preset", "strain-10L"}}));
  EXPECT_EQ(s.strain, 10 * L);
}

TEST(Presets, FixedStrainIsTheSameAtEveryL) {
  for (const double L : {20.0, 10.0}) {
    const RunSpec s = run_spec_from_json(with(kPoint, {{"preset", "strain-10"}, {"L", L}}));
    EXPECT_EQ(s.strain, 10.0) << "L = " << L;
    EXPECT_EQ(s.strain_skip, 4.0) << "L = " << L;
    EXPECT_EQ(s.snapshots, 150);
  }
}

TEST(Presets, PaperIsAnAliasOfOnePreset) {
  const ProtocolPreset* row = nullptr;
  for (const auto& p : protocol_presets())
    if (p.name == "paper") row = &p;
  ASSERT_NE(row, nullptr);
  ASSERT_FALSE(row->alias_of.empty());
  EXPECT_TRUE(row->values.empty()) << "an alias has no values of its own";
  ASSERT_NE(find_preset("paper"), nullptr);
  EXPECT_EQ(find_preset("paper"), find_preset(row->alias_of));
  EXPECT_EQ(find_preset("paper")->name, row->alias_of);
  const RunSpec by_alias = run_spec_from_json(with(kPoint, {{"preset", "paper"}, {"L", 10}}));
  const RunSpec by_target = run_spec_from_json(with(kPoint, {{"preset", row->alias_of}, {"L", 10}}));
  EXPECT_EQ(spec_hash(by_alias), spec_hash(by_target));
  EXPECT_EQ(by_alias.strain, preset_values(*find_preset(row->alias_of), 10)["strain"].get<double>());
}

TEST(Presets, IdentityIsTheExpandedValues) {
  const RunSpec by_preset = run_spec_from_json(with(kPoint, {{"preset", "strain-10L"}, {"L", 20}}));
  const RunSpec by_hand =
      run_spec_from_json(with(kPoint, {{"L", 20}, {"strain", 200}, {"strain_skip", 80}, {"snapshots", 150}}));
  EXPECT_EQ(canonical_string(by_preset), canonical_string(by_hand));
  EXPECT_EQ(spec_hash(by_preset), spec_hash(by_hand));
  EXPECT_FALSE(to_json(by_preset).contains("preset")) << "the name is not part of the run's identity";
  // A request without a preset is read as before.
  EXPECT_EQ(expand_preset(kPoint), kPoint);
}

TEST(Presets, UnknownNameListsTheNames) {
  const ValidationError e = error_of(with(kPoint, {{"preset", "strain-1O"}}));
  EXPECT_EQ(e.field(), "preset");
  for (const auto& p : protocol_presets()) EXPECT_TRUE(has(e.allowed(), "\"" + p.name + "\"")) << e.what();
  EXPECT_TRUE(has(e.detail(), "unknown preset \"strain-1O\"")) << e.what();
  const ValidationError n = error_of(with(kPoint, {{"preset", 10}}));
  EXPECT_EQ(n.field(), "preset");
  EXPECT_TRUE(has(n.detail(), "got number")) << n.what();
}

TEST(Presets, AParameterThePresetSetsIsRefusedNamingIt) {
  for (const char* field : {"strain", "strain_skip", "snapshots"}) {
    nlohmann::json j = with(kPoint, {{"preset", "paper"}});
    j[field] = run_parameter(field).default_value;
    const ValidationError e = error_of(j);
    EXPECT_EQ(e.field(), field);
    EXPECT_TRUE(has(e.detail(), std::string("preset 'paper' sets ") + field)) << e.what();
    EXPECT_TRUE(has(e.detail(), std::string("leave ") + field + " out or drop the preset")) << e.what();
  }
}

TEST(Presets, ACosineRunTakesNoPreset) {
  const ValidationError e = error_of(
      {{"protocol", "cosine"}, {"phi", 0.78}, {"eps", 0.05}, {"force_amplitude", 0.01}, {"preset", "strain-10"}});
  EXPECT_EQ(e.field(), "preset");
  EXPECT_TRUE(has(e.detail(), "presets are for protocol shear")) << e.what();
  EXPECT_TRUE(has(e.allowed(), "absent for protocol cosine")) << e.what();
}

// Every preset's values at both ends of L's range are values a run accepts (the reader's checks, including
// strain_skip < strain), and every alias names a preset with values.
TEST(Presets, TheTableIsValidAtEveryL) {
  const FieldRange& L = run_parameter("L").range;
  for (const auto& p : protocol_presets()) {
    const ProtocolPreset* target = find_preset(p.name);
    ASSERT_NE(target, nullptr) << p.name;
    EXPECT_FALSE(target->values.empty()) << p.name;
    EXPECT_EQ(preset_protocol(*target), "shear") << p.name;
    EXPECT_FALSE(p.meaning.empty()) << p.name;
    for (const double at : {L.lo, L.hi}) {
      const nlohmann::json values = preset_values(*target, at);
      for (const auto& [field, value] : values.items()) EXPECT_NO_THROW(run_parameter(field).read(value)) << p.name;
      EXPECT_LT(values["strain_skip"].get<double>(), values["strain"].get<double>()) << p.name << " at L = " << at;
    }
  }
}

TEST(Presets, TheDefaultsDocumentListsThem) {
  const nlohmann::json d = defaults_document();
  ASSERT_TRUE(d.contains("presets"));
  ASSERT_EQ(d["presets"].size(), protocol_presets().size());
  for (const auto& p : d["presets"]) {
    if (p["name"] == "strain-10L") {
      EXPECT_EQ(p["sets"]["strain"]["formula"], "10 L");
      EXPECT_EQ(p["sets"]["strain_skip"]["formula"], "4 L");
      EXPECT_EQ(p["sets"]["snapshots"]["formula"], "150");
      EXPECT_TRUE(p["alias_of"].is_null());
    }
    if (p["name"] == "paper") {
      EXPECT_TRUE(p["alias_of"].is_string());
      EXPECT_FALSE(p["sets"].empty()) << "an alias lists its target's values";
    }
  }
}

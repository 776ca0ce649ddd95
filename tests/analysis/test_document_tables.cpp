// The documents described by field tables (wetgran/support/document.h). documents/ holds, per kind, the
// inputs of a few cases and the documents the analysis wrote for them before the tables existed (by code
// that built the JSON field by field): computing them again gives exactly those bytes; every stored document
// reads back through its table to the same JSON; a malformed document's error names its JSON path; the
// generic reader and writer keep the forms of the field kinds (null as NaN, omitted optionals, constants).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "wetgran/analysis.h"
#include "wetgran/analysis/answers.h"
#include "wetgran/analysis/critical_survival.h"
#include "wetgran/analysis/option_sets.h"
#include "wetgran/support/document.h"
#include "wetgran/validation_error.h"

namespace wa = wetgran::analysis;
namespace doc = wetgran::document;
using nlohmann::json;

namespace {

json stored_example(const std::string& name) {
  std::ifstream in(std::string(WETGRAN_ANALYSIS_DOCUMENTS) + "/" + name);
  if (!in) throw std::runtime_error("cannot open stored documents " + name);
  return json::parse(in);
}

// The daemon's answers stored beside the documents (data/reports.json: GET /v1/fits and /v1/shear-bands).
json stored_reports() {
  std::ifstream in(std::string(WETGRAN_ANALYSIS_DATA) + "/reports.json");
  if (!in) throw std::runtime_error("cannot open data/reports.json");
  return json::parse(in);
}

std::vector<wa::CosineDigest> cosine_digests(const json& list) {
  std::vector<wa::CosineDigest> out;
  for (const auto& d : list) out.push_back(wa::cosine_digest_from_json(d));
  return out;
}

std::optional<wa::ShearNu> shear_of(const json& j) {
  if (j.is_null()) return std::nullopt;
  return wa::ShearNu{j["value"], j["err"]};
}

// "field: detail" of the ValidationError `read` throws on `d`, or "(accepted)".
template <class Read>
std::string refusal(const json& d, Read read) {
  try {
    read(d);
  } catch (const wetgran::ValidationError& e) {
    return e.field() + ": " + e.detail();
  }
  return "(accepted)";
}

json with(json d, const json::json_pointer& at, const json& v) {
  d[at] = v;
  return d;
}

json without(json d, const json::json_pointer& parent, const std::string& key) {
  d[parent].erase(key);
  return d;
}

}  // namespace

TEST(DocumentTables, CriticalForcesOfTheStoredInputsAreTheStoredDocuments) {
  const json s = stored_example("critical_force.json");
  ASSERT_EQ(s["cases"].size(), 5u);
  for (const auto& c : s["cases"]) {
    const json d = wa::to_json(wa::critical_force(cosine_digests(c["digests"]), shear_of(c["shear_nu"])));
    EXPECT_EQ(d.dump(), c["critical_force"].dump()) << c["name"];
  }
}

TEST(DocumentTables, UniversalityOfTheStoredPointsIsTheStoredDocument) {
  const json s = stored_example("universality.json");
  std::vector<wa::CriticalForce> points;
  for (const auto& p : s["points"]) points.push_back(wa::critical_force_from_json(p));
  ASSERT_EQ(s["cases"].size(), 4u);
  for (const auto& c : s["cases"]) {
    std::optional<double> L;
    if (!c["L"].is_null()) L = c["L"].get<double>();
    std::vector<wa::CriticalForce> given = points;
    if (c.contains("only_point")) given = {points.at(c["only_point"].get<std::size_t>())};
    EXPECT_EQ(wa::to_json(wa::universality(given, L)).dump(), c["universality"].dump()) << c["name"];
  }
}

TEST(DocumentTables, StoredDocumentsRoundTripThroughTheirTables) {
  const json cf = stored_example("critical_force.json");
  for (const auto& c : cf["cases"])
    EXPECT_EQ(wa::to_json(wa::critical_force_from_json(c["critical_force"])).dump(), c["critical_force"].dump())
        << c["name"];
  const json u = stored_example("universality.json");
  for (const auto& p : u["points"]) EXPECT_EQ(wa::to_json(wa::critical_force_from_json(p)).dump(), p.dump());
  for (const auto& c : u["cases"])
    EXPECT_EQ(wa::to_json(wa::universality_from_json(c["universality"])).dump(), c["universality"].dump())
        << c["name"];
}

namespace {

// A stored case's result: the regression reference it names, with the case's edits.
json case_result(const json& c) {
  std::ifstream in(std::string(WETGRAN_RESULTS_DIR) + "/" + c["result"].get<std::string>());
  if (!in) throw std::runtime_error("cannot open result " + c["result"].get<std::string>());
  json r = json::parse(in);
  if (c.contains("edit"))
    for (const auto& [k, v] : c["edit"].items()) r[k] = v;
  return r;
}

wa::FilterOptions case_filter(const json& f) {
  wa::FilterOptions opt;
  if (f.contains("mode")) opt.mode = wa::filter_mode_from_string(f["mode"]);
  if (f.contains("threshold")) opt.threshold = f["threshold"];
  return opt;
}

}  // namespace

TEST(DocumentTables, DigestsOfTheStoredResultsAreTheStoredDocuments) {
  const json s = stored_example("digests.json");
  ASSERT_EQ(s["shear"].size(), 10u);
  for (const auto& c : s["shear"]) {
    const wa::RunDigest d = wa::digest_run(case_result(c), case_filter(c["filter"]), c["id"]);
    EXPECT_EQ(wa::to_json(d).dump(), c["digest"].dump()) << c["name"];
  }
  ASSERT_EQ(s["cosine"].size(), 2u);
  for (const auto& c : s["cosine"])
    EXPECT_EQ(wa::to_json(wa::cosine_digest_from_result(case_result(c), c["id"])).dump(), c["digest"].dump())
        << c["name"];
}

TEST(DocumentTables, OptionChoicesOfTheStoredProtocolsAreTheStoredDocuments) {
  const json s = stored_example("answers.json");
  ASSERT_EQ(s["option_choices"].size(), 5u);
  for (const auto& c : s["option_choices"]) {
    std::vector<wa::RunDigest> runs;
    for (const auto& p : c["protocols"]) runs.emplace_back().protocol = p.get<std::string>();
    wa::OptionChoice choice;
    wa::choose_option_set(runs, c["mix"].get<bool>(), choice);
    EXPECT_EQ(wa::to_json(choice).dump(), c["options"].dump()) << c["name"];
  }
}

TEST(DocumentTables, StoredDigestsAndAnswerPartsRoundTripThroughTheirTables) {
  const json d = stored_example("digests.json");
  for (const auto& c : d["shear"])
    EXPECT_EQ(wa::to_json(wa::digest_from_json(c["digest"])).dump(), c["digest"].dump()) << c["name"];
  for (const auto& c : d["cosine"])
    EXPECT_EQ(wa::to_json(wa::cosine_digest_from_json(c["digest"])).dump(), c["digest"].dump()) << c["name"];
  const json a = stored_example("answers.json");
  for (const auto& c : a["option_choices"])
    EXPECT_EQ(wa::to_json(wa::option_choice_from_json(c["options"], "")).dump(), c["options"].dump()) << c["name"];
  for (const auto& c : a["pending_runs"])
    EXPECT_EQ(wa::to_json(wa::pending_runs_from_json(c["pending"], "missing")).dump(), c["pending"].dump())
        << c["name"];
  // A digest without accepted snapshots has null means and reads back as one.
  const json none = d["shear"][1]["digest"];
  ASSERT_EQ(none["accepted"], 0);
  EXPECT_TRUE(none["mean"]["xy"].is_null());
}

TEST(DocumentTables, MalformedDigestsAndAnswerPartsNameTheJsonPath) {
  const json shear = stored_example("digests.json")["shear"][0]["digest"];
  ASSERT_GT(shear["accepted"].get<int>(), 0);
  const auto read_d = [](const json& j) { wa::digest_from_json(j); };
  EXPECT_EQ(refusal(with(shear, "/mean/xy"_json_pointer, nullptr), read_d), "mean.xy: must be a number, got null");
  EXPECT_EQ(refusal(with(shear, "/seed"_json_pointer, -1), read_d), "seed: must be a non-negative integer, got -1");
  EXPECT_EQ(refusal(with(shear, "/protocol"_json_pointer, "strain 10"), read_d),
            "protocol: must be an object, got string");
  EXPECT_EQ(refusal(without(shear, ""_json_pointer, "filter"), read_d), "filter: is missing");
  const json cosine = stored_example("digests.json")["cosine"][0]["digest"];
  const auto read_c = [](const json& j) { wa::cosine_digest_from_json(j); };
  EXPECT_EQ(refusal(with(cosine, "/kind"_json_pointer, "digest"), read_c),
            "kind: must be \"cosine_digest\", got \"digest\"");
  EXPECT_EQ(refusal(with(cosine, "/arrested"_json_pointer, 1), read_c), "arrested: must be true or false, got number");
  const json options = stored_example("answers.json")["option_choices"][1]["options"];
  const auto read_o = [](const json& j) { wa::option_choice_from_json(j, "runs.options"); };
  EXPECT_EQ(refusal(with(options, "/other_sets/0/runs"_json_pointer, "1"), read_o),
            "runs.options.other_sets[0].runs: must be an integer, got string");
  EXPECT_EQ(refusal(with(options, "/taken"_json_pointer, 3), read_o), "runs.options.taken: must be an object, got number");
  const json pending = stored_example("answers.json")["pending_runs"][1]["pending"];
  const auto read_p = [](const json& j) { wa::pending_runs_from_json(j, "missing"); };
  EXPECT_EQ(refusal(with(pending, "/per_shear_rate/1/queued"_json_pointer, 0.5), read_p),
            "missing.per_shear_rate[1].queued: must be an integer, got number");
}

TEST(DocumentTables, MalformedDocumentsNameTheJsonPath) {
  const json cf = stored_example("critical_force.json")["cases"][1]["critical_force"];  // two ramp rates
  const auto read_cf = [](const json& d) { wa::critical_force_from_json(d); };
  EXPECT_EQ(refusal(with(cf, "/ramps/1/F_c_err"_json_pointer, "small"), read_cf),
            "ramps[1].F_c_err: must be a number or null, got string");
  EXPECT_EQ(refusal(with(cf, "/ramps/0/rate"_json_pointer, nullptr), read_cf), "ramps[0].rate: must be a number, got null");
  EXPECT_EQ(refusal(with(cf, "/ramps/1"_json_pointer, 3), read_cf), "ramps[1]: must be an object, got number");
  EXPECT_EQ(refusal(with(cf, "/sustained/seeds"_json_pointer, 1.5), read_cf),
            "sustained.seeds: must be an integer, got number");
  EXPECT_EQ(refusal(with(cf, "/runs/ok"_json_pointer, "7"), read_cf), "runs.ok: must be an integer, got string");
  EXPECT_EQ(refusal(with(cf, "/sustained/run_ids/0"_json_pointer, 1), read_cf),
            "sustained.run_ids[0]: must be a string, got number");
  EXPECT_EQ(refusal(with(cf, "/units/force"_json_pointer, 1), read_cf), "units.force: must be a string, got number");
  EXPECT_EQ(refusal(with(cf, "/reading"_json_pointer, "guess"), read_cf),
            "reading: must be \"sustained\", \"ramp\" or \"none\", got \"guess\"");
  EXPECT_EQ(refusal(with(cf, "/schema_version"_json_pointer, 2), read_cf), "schema_version: must be 4, got 2");
  EXPECT_EQ(refusal(with(cf, "/kind"_json_pointer, "fit"), read_cf),
            "kind: must be \"critical_force\", got \"fit\"");
  EXPECT_EQ(refusal(without(cf, ""_json_pointer, "nu_cosine"), read_cf), "nu_cosine: is missing");
  EXPECT_EQ(refusal(with(cf, "/phi"_json_pointer, nullptr), read_cf), "phi: must be a number, got null");
  EXPECT_EQ(refusal(json::array(), read_cf), "(document): must be an object");
  const json fixed = stored_example("critical_force.json")["cases"][0]["critical_force"];
  ASSERT_FALSE(fixed["fixed_force"].empty());
  EXPECT_EQ(refusal(with(fixed, "/fixed_force/0/start"_json_pointer, "hold"), read_cf),
            "fixed_force[0].start: must be \"rest\" or \"ramp\", got \"hold\"");

  const json u = stored_example("universality.json")["cases"][0]["universality"];
  const auto read_u = [](const json& d) { wa::universality_from_json(d); };
  EXPECT_EQ(refusal(without(u, "/points/3"_json_pointer, "F_c"), read_u), "points[3].F_c: is missing");
  EXPECT_EQ(refusal(with(u, "/points/2/sustained/F_c"_json_pointer, true), read_u),
            "points[2].sustained.F_c: must be a number or null, got boolean");
  EXPECT_EQ(refusal(with(u, "/points/0/kind"_json_pointer, "universality"), read_u),
            "points[0].kind: must be \"critical_force\", got \"universality\"");
  EXPECT_EQ(refusal(with(u, "/L"_json_pointer, "all"), read_u), "L: must be a number, got string");
  EXPECT_EQ(refusal(with(u, "/B_err_shown"_json_pointer, "scaled"), read_u),
            "B_err_shown: must be \"statistical\" or \"scaled by sqrt(chi2_dof)\", got \"scaled\"");
}

TEST(DocumentTables, NullReadsBackAsNaNAndAnEmptyLAsNoBoxSize) {
  const json none = stored_example("critical_force.json")["cases"][3]["critical_force"];  // no F_c
  ASSERT_TRUE(none["F_c"].is_null());
  const wa::CriticalForce c = wa::critical_force_from_json(none);
  EXPECT_TRUE(std::isnan(c.F_c));
  EXPECT_TRUE(std::isnan(c.sustained.F_low));
  EXPECT_EQ(c.reading, wa::Reading::None);
  const json every_L = stored_example("universality.json")["cases"][0]["universality"];
  ASSERT_TRUE(every_L["L"].is_null());
  EXPECT_FALSE(wa::universality_from_json(every_L).L.has_value());
  EXPECT_EQ(*wa::universality_from_json(stored_example("universality.json")["cases"][1]["universality"]).L, 18.0);
}

// The field kinds no stored document reaches: an optional left out when absent, unsigned integers, booleans.
namespace {
struct Probe {
  std::optional<double> note_value;
  std::optional<std::string> note;
  std::uint64_t seed = 0;
  bool flag = false;
  double x = 0;
};
const doc::Table<Probe>& document_table(doc::Tag<Probe>) {
  static const doc::Table<Probe> t{"",
                                   "",
                                   {doc::field("note_value", &Probe::note_value, "", "", doc::Null::Omit),
                                    doc::field("note", &Probe::note, "", ""), doc::field("seed", &Probe::seed, "", ""),
                                    doc::field("flag", &Probe::flag, "", ""),
                                    doc::field("x", &Probe::x, "D", "a length", doc::Null::Allowed)}};
  return t;
}
}  // namespace

TEST(DocumentTables, OptionalsAreLeftOutWhenAbsentAndConstantsAreChecked) {
  Probe p;
  p.seed = 18446744073709551615ull;
  p.x = std::nan("");
  const json j = doc::write(p);
  EXPECT_EQ(j.dump(), R"({"flag":false,"seed":18446744073709551615,"x":null})");
  const Probe back = doc::read<Probe>(j);
  EXPECT_EQ(back.seed, p.seed);
  EXPECT_FALSE(back.note);
  EXPECT_FALSE(back.note_value);
  EXPECT_TRUE(std::isnan(back.x));
  p.note = "two seeds";
  p.note_value = 0.5;
  EXPECT_EQ(doc::write(doc::read<Probe>(doc::write(p))).dump(), doc::write(p).dump());
  EXPECT_EQ(refusal(with(j, "/seed"_json_pointer, -1), [](const json& d) { doc::read<Probe>(d); }),
            "seed: must be a non-negative integer, got -1");
  const json schema = doc::json_schema<Probe>();
  EXPECT_EQ(schema["required"], json({"seed", "flag", "x"}));
  EXPECT_EQ(schema["properties"]["x"], json({{"type", {"number", "null"}}, {"description", "a length (D)"}}));
}

TEST(DocumentTables, SchemasNameEveryFieldAndReferToNestedComponents) {
  const json cf = doc::json_schema<wa::CriticalForce>();
  const json one = stored_example("critical_force.json")["cases"][0]["critical_force"];
  for (const auto& [k, v] : one.items()) EXPECT_TRUE(cf["properties"].contains(k)) << k;
  EXPECT_EQ(cf["required"].size(), one.size());
  EXPECT_EQ(cf["properties"]["kind"]["const"], "critical_force");
  EXPECT_EQ(cf["properties"]["ramps"]["items"]["required"].size(), one["ramps"][0].size());
  const json u = doc::json_schema<wa::Universality>();
  EXPECT_EQ(u["properties"]["points"]["items"], json({{"$ref", "#/components/schemas/CriticalForce"}}));
}

namespace {

// The text of docs/analysis.md from the heading that starts with `heading` to the next heading of its level
// or above (its subsections included).
std::string docs_section(const std::string& heading) {
  std::ifstream in(std::string(WETGRAN_DOCS_DIR) + "/analysis.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  const auto start = s.find("\n" + heading);
  if (start == std::string::npos) return "";
  const std::size_t level = heading.find(' ');
  std::size_t end = start + 1;
  while ((end = s.find("\n#", end + 1)) != std::string::npos)
    if (s.find(' ', end + 1) - (end + 1) <= level) break;
  return s.substr(start, end == std::string::npos ? std::string::npos : end - start);
}

// Whether `name` is written in a code span of `section`: as a word of the span (`F_c`, `ramps[]`, each name
// of `{total, ok, failed}`), with a suffix in parentheses (`nu_measured(_err)`), as a suffix span after the
// name (`shear_band_probability`, `_err`), or matched by a span with wildcards (`ratio_*_err`).
bool named_in(const std::string& name, const std::string& section) {
  static const std::regex span("`([^`]*)`"), word("[A-Za-z_][A-Za-z0-9_]*"), suffixed("([A-Za-z0-9_]+)\\((_[A-Za-z0-9_]+)\\)"),
      wildcard("[A-Za-z0-9_*]*\\*[A-Za-z0-9_*]*");
  std::string previous;
  for (auto s = std::sregex_iterator(section.begin(), section.end(), span); s != std::sregex_iterator(); ++s) {
    const std::string inside = (*s)[1];
    for (auto w = std::sregex_iterator(inside.begin(), inside.end(), word); w != std::sregex_iterator(); ++w)
      if (w->str() == name) return true;
    for (auto m = std::sregex_iterator(inside.begin(), inside.end(), suffixed); m != std::sregex_iterator(); ++m)
      if ((*m)[1].str() + (*m)[2].str() == name) return true;
    if (!inside.empty() && inside[0] == '_' && previous + inside == name) return true;
    if (std::regex_match(inside, wildcard) &&
        std::regex_match(name, std::regex(std::regex_replace(inside, std::regex("\\*"), "[A-Za-z0-9]+"))))
      return true;
    std::smatch first;
    if (std::regex_search(inside, first, word)) previous = first.str();
  }
  return false;
}

// The fields of `fields` whose name (the last part of the path) no code span of `section` names.
std::vector<std::string> undocumented(const std::vector<doc::FieldInfo>& fields, const std::string& section) {
  std::vector<std::string> out;
  for (const auto& f : fields)
    if (!named_in(f.path.substr(f.path.find_last_of('.') + 1), section)) out.push_back(f.path);
  return out;
}

}  // namespace

TEST(DocumentTables, EveryFieldOfATableIsNamedInTheDocsOfItsDocument) {
  const std::string cf = docs_section("### The critical-force document");
  ASSERT_FALSE(cf.empty());
  const auto cf_fields = doc::field_list<wa::CriticalForce>();
  EXPECT_GT(cf_fields.size(), 50u);  // the nested ramps[], fixed_force[], sustained and runs fields included
  EXPECT_EQ(undocumented(cf_fields, cf), std::vector<std::string>{});
  const std::string u = docs_section("### The fit of B");
  ASSERT_FALSE(u.empty());
  EXPECT_EQ(undocumented(doc::field_list<wa::Universality>(), u), std::vector<std::string>{});
  EXPECT_EQ(undocumented(doc::field_list<wa::Fit>(), docs_section("## The Fit document")), std::vector<std::string>{});
  EXPECT_EQ(undocumented(doc::field_list<wa::ShearBands>(), docs_section("## The shear-band document")),
            std::vector<std::string>{});
  EXPECT_EQ(undocumented(doc::field_list<wa::StressFlowCurve>(), docs_section("## Stress runs")),
            std::vector<std::string>{});
  EXPECT_EQ(undocumented(doc::field_list<wa::RunDigest>(), docs_section("## The digest")), std::vector<std::string>{});
  EXPECT_EQ(undocumented(doc::field_list<wa::CosineDigest>(), docs_section("### The cosine digest")),
            std::vector<std::string>{});
  // A field missing from the docs is found.
  EXPECT_EQ(undocumented({{"ramps[].not_a_field", "", ""}}, cf), std::vector<std::string>{"ramps[].not_a_field"});
}

namespace {

std::vector<wa::CriticalHeldRun> held_runs(const json& list) {
  std::vector<wa::CriticalHeldRun> out;
  for (const auto& h : list) {
    wa::CriticalHeldRun& r = out.emplace_back();
    r.id = h["id"];
    r.force = h["force"];
    r.seed = h["seed"];
    r.hold = h["hold"];
    r.finished = h["finished"];
    r.ok = h["ok"];
    r.arrested = h["arrested"];
    if (!h["arrest_time"].is_null()) r.arrest_time = h["arrest_time"];
  }
  return out;
}

// The keys of `d` that `schema` (a component, with the branch of its oneOf that `d` takes) does not declare.
std::vector<std::string> undeclared(const json& d, const json& schema) {
  json properties = schema["properties"];
  if (schema.contains("oneOf")) {
    const json& with = schema["oneOf"][0];  // the form with the nested document: it has the branch's key
    const json& branch = with["required"].size() > 0 && d.contains(with["required"][0].get<std::string>())
                             ? with
                             : schema["oneOf"][1];
    properties.update(branch["properties"]);
  }
  std::vector<std::string> out;
  for (const auto& [k, v] : d.items())
    if (!properties.contains(k)) out.push_back(k);
  return out;
}

}  // namespace

TEST(DocumentTables, SurvivalCurvesOfTheStoredHeldRunsAreTheStoredDocuments) {
  const json s = stored_example("answers.json")["force_survival"];
  const auto curves = wa::survival_curves(held_runs(s["held"]));
  ASSERT_EQ(curves.size(), s["survival"].size());
  ASSERT_EQ(curves.size(), 2u);
  for (std::size_t i = 0; i < curves.size(); ++i) {
    EXPECT_EQ(wa::to_json(curves[i]).dump(), s["survival"][i].dump()) << i;
    EXPECT_EQ(wa::to_json(wa::force_survival_from_json(s["survival"][i])).dump(), s["survival"][i].dump()) << i;
  }
  const wa::ForceSurvival back = wa::force_survival_from_json(s["survival"][0]);
  ASSERT_EQ(back.arrest_times.size(), 4u);
  EXPECT_FALSE(back.arrest_times[2].has_value());  // null: flowing at its end
  EXPECT_EQ(*back.arrest_times[1], 20.0);
  const auto read_s = [](const json& d) { wa::force_survival_from_json(d, "forces[0]"); };
  EXPECT_EQ(refusal(with(s["survival"][0], "/arrest_times/1"_json_pointer, "late"), read_s),
            "forces[0].arrest_times[1]: must be a number or null, got string");
  EXPECT_EQ(refusal(with(s["survival"][0], "/survival/2/flowing"_json_pointer, nullptr), read_s),
            "forces[0].survival[2].flowing: must be a number, got null");
  EXPECT_EQ(doc::json_schema<wa::ForceSurvival>()["properties"]["survival"]["items"]["required"],
            json({"time", "flowing"}));
}

TEST(DocumentTables, StoredDaemonAnswersRoundTripAndTheirSchemasDeclareEveryField) {
  const json reports = stored_reports();
  const json fit = doc::json_schema<wa::FitAnswer>();
  ASSERT_EQ(reports["fit_tables"].size(), 5u);
  for (const auto& t : reports["fit_tables"]) {
    EXPECT_EQ(undeclared(t["answer"], fit), std::vector<std::string>{}) << t["name"];
    EXPECT_EQ(wa::fit_answer_from_json(t["answer"]).fit.has_value(), !t["answer"].contains("error")) << t["name"];
  }
  const json bands = doc::json_schema<wa::ShearBandsAnswer>();
  for (const auto& b : reports["bands"]) EXPECT_EQ(undeclared(b["answer"], bands), std::vector<std::string>{});
  // A list of points reads back (its points were stored before runs.options existed, which a fit now always
  // writes, so the list is compared on its own fields and written again unchanged); each point keeps the fit
  // and the point the query asked for.
  const json& list = reports["fit_summary"]["answers"];
  const wa::FitAnswers all = wa::fit_answers_from_json(list);
  const json written = doc::write(all);
  for (const char* k : {"eps", "L", "filter"}) EXPECT_EQ(written[k], list[k]) << k;
  ASSERT_EQ(written["fits"].size(), list["fits"].size());
  EXPECT_EQ(written["fits"][3].dump(), list["fits"][3].dump());  // the point without a fit
  EXPECT_EQ(doc::write(wa::fit_answers_from_json(written)).dump(), written.dump());
  ASSERT_FALSE(all.fits.empty());
  ASSERT_TRUE(all.fits[0].fit.has_value());
  EXPECT_EQ(all.fits[0].fit->phi, all.fits[0].phi);
  EXPECT_EQ(all.fits[0].fit->filter, all.fits[0].filter);
  // The daemon's provenance of a cached answer reads back too.
  json with_provenance = reports["fit_tables"][0]["answer"];
  with_provenance["provenance"] = {{"engine_version", "1"}, {"computed_at", "2026-01-01T00:00:00Z"}};
  EXPECT_EQ(wa::to_json(wa::fit_answer_from_json(with_provenance)).dump(), with_provenance.dump());
  // The filter is the query's form in the answer, the document's form in the Fit inside it.
  EXPECT_EQ(fit["properties"]["filter"], json({{"$ref", "#/components/schemas/Filter"},
                                               {"description", "the uniform-shear filter as the query gave it"}}));
  EXPECT_EQ(doc::json_schema<wa::FilterEcho>()["required"], json({"mode", "threshold", "window"}));
  EXPECT_FALSE(fit["oneOf"][0]["properties"].contains("filter"));
  EXPECT_EQ(fit["oneOf"][1]["required"], json({"error", "sigma_a", "sigma_a_err", "components"}));
}

TEST(DocumentTables, MalformedDaemonAnswersNameTheJsonPath) {
  const json reports = stored_reports();
  const json list = reports["fit_summary"]["answers"];
  ASSERT_GE(list["fits"].size(), 2u);
  const auto read_list = [](const json& d) { wa::fit_answers_from_json(d); };
  EXPECT_EQ(refusal(with(list, "/fits/1/filter/window"_json_pointer, 1), read_list),
            "fits[1].filter.window: must be true or false, got number");
  EXPECT_EQ(refusal(with(list, "/fits/0/runs/used"_json_pointer, "all"), read_list),
            "fits[0].runs.used: must be an integer, got string");
  EXPECT_EQ(refusal(with(list, "/fits/0/missing/total"_json_pointer, nullptr), read_list),
            "fits[0].missing.total: must be an integer, got null");
  const std::string threshold = refusal(with(list, "/filter/threshold"_json_pointer, 0), read_list);
  EXPECT_EQ(threshold.substr(0, threshold.find(':')), "filter.threshold") << threshold;
  const json no_fit = reports["fit_tables"][4]["answer"];
  ASSERT_TRUE(no_fit.contains("error"));
  const auto read_fit = [](const json& d) { wa::fit_answer_from_json(d); };
  EXPECT_EQ(refusal(with(no_fit, "/sigma_a"_json_pointer, 1.5), read_fit), "sigma_a: must be null, got 1.5");
  EXPECT_EQ(refusal(without(no_fit, ""_json_pointer, "error"), read_fit), "error: is missing");
  EXPECT_EQ(refusal(with(no_fit, "/filter/mode"_json_pointer, "strict"), read_fit),
            "filter.mode: must be \"local\" or \"amplitude\", got \"strict\"");

  const json bands = reports["bands"][0]["answer"];
  ASSERT_FALSE(bands["missing"].empty());
  const auto read_b = [](const json& d) { wa::shear_bands_answer_from_json(d); };
  EXPECT_EQ(refusal(without(bands, "/missing/0"_json_pointer, "phi"), read_b), "missing[0].phi: is missing");
  EXPECT_EQ(refusal(with(bands, "/points/0/by_shear_rate/0/runs"_json_pointer, -0.5), read_b),
            "points[0].by_shear_rate[0].runs: must be an integer, got number");
  json points_only = without(bands, ""_json_pointer, "schema_version");
  EXPECT_EQ(refusal(points_only, read_b), "schema_version: is missing");
}

TEST(DocumentTables, FilterFormsReadBackAndNameTheirField) {
  const wa::FilterOptions window{wa::FilterMode::Local, 0.25, true};
  EXPECT_EQ(wa::to_json(window).dump(), R"({"mode":"local","profiles":"window","threshold":0.25})");
  EXPECT_EQ(wa::filter_echo_json(window).dump(), R"({"mode":"local","threshold":0.25,"window":true})");
  EXPECT_EQ(doc::read<wa::FilterEcho>(wa::filter_echo_json(window)), window);
  // Documents written without a field keep its default.
  EXPECT_EQ(wa::filter_options_from_json(json{{"mode", "local"}}), (wa::FilterOptions{wa::FilterMode::Local}));
  const auto read_f = [](const json& d) { wa::filter_options_from_json(d); };
  EXPECT_EQ(refusal(json{{"profiles", "both"}}, read_f),
            "filter.profiles: must be \"instantaneous\" or \"window\", got \"both\"");
  EXPECT_EQ(refusal(json{{"threshold", "0.3"}}, read_f), "filter.threshold: must be a number, got string");
  EXPECT_EQ(refusal(json::array(), read_f), "filter: must be an object");
}

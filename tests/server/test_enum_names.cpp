// The names tables of the enums (wetgran/support/enum_names.h): every value round-trips through its name, the
// names are distinct, and an unknown name is refused with the name and the allowed ones in the error.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "store/run_record.h"
#include "exec/slurm_executor.h"
#include "studies/study_state.h"
#include "wetgran/analysis/critical_force.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/run/run_spec.h"

namespace {

using wetgran::UnknownName;

template <class Names>
void expect_round_trip(const Names& names, std::size_t values) {
  SCOPED_TRACE(std::string(names.kind()));
  ASSERT_EQ(names.entries().size(), values) << "one row per value of the enum";
  std::set<std::string> seen_names;
  std::set<int> seen_values;
  for (const auto& e : names.entries()) {
    EXPECT_EQ(names.parse(e.name), e.value) << e.name;
    EXPECT_EQ(std::string(names.to_string(e.value)), e.name);
    EXPECT_TRUE(seen_names.insert(e.name).second) << "name twice: " << e.name;
    EXPECT_TRUE(seen_values.insert(static_cast<int>(e.value)).second) << "value twice: " << e.name;
  }
  // The enum's values are 0 .. values - 1: each has its row.
  EXPECT_EQ(*seen_values.begin(), 0);
  EXPECT_EQ(*seen_values.rbegin(), static_cast<int>(values) - 1);
}

template <class Names>
void expect_refused(const Names& names, const std::string& word) {
  try {
    names.parse(word);
    ADD_FAILURE() << names.kind() << " parsed '" << word << "'";
  } catch (const UnknownName& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.value(), word);
    EXPECT_EQ(e.allowed(), names.allowed());
    EXPECT_NE(what.find(std::string(names.kind())), std::string::npos) << what;
    EXPECT_NE(what.find("'" + word + "'"), std::string::npos) << what;
    for (const auto& e2 : names.entries()) EXPECT_NE(what.find(e2.name), std::string::npos) << what;
  }
  EXPECT_FALSE(names.find(word));
}

}  // namespace

TEST(EnumNames, RunStateRoundTripsAndRefusesOtherNames) {
  using wetgran::RunState;
  expect_round_trip(wetgran::kRunStateNames, 5);
  EXPECT_EQ(wetgran::kRunStateNames.allowed(), "queued, running, done, failed, cancelled");
  expect_refused(wetgran::kRunStateNames, "paused");
  expect_refused(wetgran::kRunStateNames, "Done");  // names are case-sensitive
  expect_refused(wetgran::kRunStateNames, "");
  EXPECT_FALSE(wetgran::has_ended(RunState::Queued));
  EXPECT_FALSE(wetgran::has_ended(RunState::Running));
  EXPECT_TRUE(wetgran::has_ended(RunState::Done) && wetgran::has_ended(RunState::Failed) &&
              wetgran::has_ended(RunState::Cancelled));
}

TEST(EnumNames, StudyStateRoundTripsAndEveryVerdictHasOne) {
  using wetgran::StudyState;
  namespace wa = wetgran::analysis;
  expect_round_trip(wetgran::kStudyStateNames, 6);
  expect_refused(wetgran::kStudyStateNames, "sleeping");
  EXPECT_EQ(wetgran::server::study_state(wa::StudyVerdict::Running), StudyState::Running);
  EXPECT_EQ(wetgran::server::study_state(wa::StudyVerdict::Met), StudyState::Met);
  EXPECT_EQ(wetgran::server::study_state(wa::StudyVerdict::BudgetSpent), StudyState::BudgetSpent);
  EXPECT_EQ(wetgran::server::study_state(wa::StudyVerdict::OutOfReach), StudyState::OutOfReach);
  EXPECT_EQ(wetgran::server::study_state(wa::StudyVerdict::ModelRejected), StudyState::ModelRejected);
  EXPECT_EQ(wetgran::server::study_state(wa::CriticalVerdict::Running), StudyState::Running);
  EXPECT_EQ(wetgran::server::study_state(wa::CriticalVerdict::Met), StudyState::Met);
  EXPECT_EQ(wetgran::server::study_state(wa::CriticalVerdict::BudgetSpent), StudyState::BudgetSpent);
  EXPECT_EQ(wetgran::server::study_state(wa::CriticalVerdict::OutOfReach), StudyState::OutOfReach);
}

TEST(EnumNames, ProtocolRoundTripsAndAnUnknownOneIsAnErrorNotShear) {
  expect_round_trip(wetgran::kProtocolNames, 3);
  expect_refused(wetgran::kProtocolNames, "vortex");
  EXPECT_THROW(wetgran::protocol_from_string("Cosine"), UnknownName);
  // The run-parameter table offers exactly the table's names.
  EXPECT_EQ(wetgran::run_parameter("protocol").words, wetgran::kProtocolNames.names());
}

TEST(EnumNames, SlurmJobStatesRoundTrip) {
  namespace slurm = wetgran::server::slurm;
  expect_round_trip(slurm::kJobStateNames, 24);
  expect_refused(slurm::kJobStateNames, "WEIRD");
}

TEST(EnumNames, ReadingRoundTripsAndTheCriticalForceDocumentWritesItsName) {
  namespace wa = wetgran::analysis;
  expect_round_trip(wa::kReadingNames, 3);
  EXPECT_EQ(wa::kReadingNames.allowed(), "sustained, ramp, none");
  expect_refused(wa::kReadingNames, "held");
  wa::CriticalForce c;
  c.reading = wa::Reading::Ramp;
  const auto j = wa::to_json(c);
  EXPECT_EQ(j.at("reading"), "ramp");
  EXPECT_EQ(wa::critical_force_from_json(j).reading, wa::Reading::Ramp);
  // The schema offers the table's names.
  const auto schema = wetgran::document::json_schema<wa::CriticalForce>();
  EXPECT_EQ(schema.at("properties").at("reading").at("enum"), nlohmann::json(wa::kReadingNames.names()));
}

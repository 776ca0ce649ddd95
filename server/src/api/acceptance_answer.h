// The answer of GET /v1/runs/{id}/acceptance (docs/api.md): the uniform-shear filter's verdict on every
// snapshot of one shear run, described by its field table (wetgran/support/document.h), from which its reader
// and its OpenAPI component (Acceptance) come. The daemon writes it as text with the verdicts written one at a
// time (acceptance_text): a DOM of every verdict would be several times the text.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "wetgran/analysis/filter.h"
#include "wetgran/support/document.h"

namespace wetgran::server {

// The verdict on one snapshot (analysis::SnapshotVerdict); the profile and its deviations only when judged.
struct AcceptanceVerdict {
  std::size_t index = 0;  // position in the result's snapshots
  double strain = 0;
  bool judged = false;
  bool accepted = false;
  double max_deviation = 0;
  std::vector<std::optional<double>> v_y, deviation;  // per stripe
};

// The stripes of the run under the filter mode (analysis/filter.h): centres, ideal profile, deviation scales.
struct AcceptanceStripes {
  std::vector<std::optional<double>> x, ideal_v_y, scale;
};

struct AcceptanceAnswer {
  std::string id;
  document::Json params = document::Json::object();  // the run's parameters as its result holds them
  int N = 0;                                         // disks
  analysis::FilterEcho filter;
  AcceptanceStripes stripes;
  std::vector<AcceptanceVerdict> snapshots;
  int accepted = 0, rejected = 0, skipped = 0, total = 0;  // total: accepted + rejected
};

const document::Table<AcceptanceVerdict>& document_table(document::Tag<AcceptanceVerdict>);
const document::Table<AcceptanceStripes>& document_table(document::Tag<AcceptanceStripes>);
const document::Table<AcceptanceAnswer>& document_table(document::Tag<AcceptanceAnswer>);

// The answer's document as text, the same bytes as document::write of `answer` with the verdicts
// verdict(0), ..., verdict(count - 1) in its snapshots (those of `answer` are not written): each verdict is
// made and written in its turn.
std::string acceptance_text(const AcceptanceAnswer& answer, std::size_t count,
                            const std::function<AcceptanceVerdict(std::size_t)>& verdict);

}  // namespace wetgran::server

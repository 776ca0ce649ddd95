// Admission control of studies (docs/server.md, Admission control): a study is admitted as a sweep of all
// its runs. When it is posted, its budget is capped by the sweep limit (--max-sweep-cpu), its starting design
// is admitted as a sweep and priced against the budget; each batch the daemon plans later is admitted with
// the study's runs so far as one sweep (admission.h), so a study never computes more than a sweep may.
#pragma once

#include <string>
#include <vector>

#include "exec/admission.h"
#include "studies/study_request.h"

namespace wetgran::server {

// Throws ApiError 422 naming budget.cpu_seconds when the budget exceeds --max-sweep-cpu or when the starting
// design's estimated CPU time exceeds the budget, and the refusal of admit_sweep with its field named as the
// study's (design.seeds_per_rate, point.strain, ...) when the starting design is refused as a sweep.
void admit_study(const StudyRequest& study, const std::vector<RunSpec>& starting, const AdmissionLimits& limits);
// The same for any kind of study: its budget, its starting runs, how the errors describe the starting design
// ("3 shear rates x 3 seeds") and how to make it smaller.
void admit_study_start(double budget_cpu_seconds, const std::vector<RunSpec>& starting, const std::string& design_text,
                       const std::string& smaller, const AdmissionLimits& limits);

// Throws ApiError 422 (admit_sweep's) when the study's runs so far (not cancelled) with the batch `added` are
// refused as one sweep.
void admit_study_batch(const std::vector<RunSpec>& runs_so_far, const std::vector<RunSpec>& added,
                       const AdmissionLimits& limits);

}  // namespace wetgran::server

// The documents of the critical-force bracket and study plan described by field tables
// (wetgran/support/document.h): CriticalEstimate (held_bracket.h), the bracket of F_c at a hold, and
// CriticalAction (critical_study_planner.h), a run the planner asks for. From the tables come to_json, the
// readers (document::read) and the OpenAPI components CriticalEstimate and CriticalAction.
#pragma once

#include "wetgran/analysis/critical_study_planner.h"
#include "wetgran/analysis/held_bracket.h"
#include "wetgran/support/document.h"
#include "wetgran/support/enum_names.h"

namespace wetgran::analysis {

inline constexpr auto kCriticalActionKindNames = enum_names<CriticalActionKind>(
    "critical action", {{CriticalActionKind::Ramp, "ramp"},
                        {CriticalActionKind::Hold, "hold"},
                        {CriticalActionKind::Extend, "extend"}});

// {defined, note, hold} without a bracket; {defined, lo, hi, rel_width, F_c, F_c_err, half_width, seed_scatter,
// seeds_used, hold} with one (seed_err is not written: F_c_err holds it). Numbers that are not finite are null.
const document::Table<CriticalEstimate>& document_table(document::Tag<CriticalEstimate>);

// {action, seed, expected_cpu, reason}, with force and hold but for the ramp, and parent for an extension.
const document::Table<CriticalAction>& document_table(document::Tag<CriticalAction>);

}  // namespace wetgran::analysis

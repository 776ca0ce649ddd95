#include "wetgran/analysis/critical_documents.h"

#include <nlohmann/json.hpp>

#include "wetgran/units.h"

namespace wetgran::analysis {

const char* to_string(CriticalActionKind k) { return kCriticalActionKindNames.to_string(k); }

const document::Table<CriticalEstimate>& document_table(document::Tag<CriticalEstimate>) {
  using E = CriticalEstimate;
  using document::field;
  using document::Null;
  using document::only_if;
  const auto with_bracket = [](const E& e) { return e.defined; };
  const auto bracketed = [&](document::Field<E> f) { return only_if(std::move(f), with_bracket); };
  static const document::Table<E> t{
      "CriticalEstimate",
      "the bracket of F_c from held runs at one hold (held_bracket.h), or why there is none yet",
      {field("defined", &E::defined, "", "a bracket exists at the hold"),
       only_if(field("note", &E::note, "", "why there is no bracket (without one)"),
               [](const E& e) { return !e.defined; }),
       bracketed(field("lo", &E::lo, units::kForceUnit, "the highest known arrested force below hi", Null::Allowed)),
       bracketed(field("hi", &E::hi, units::kForceUnit, "the lowest known flowing force", Null::Allowed)),
       bracketed(field("rel_width", &E::rel_width, "", "(hi - lo) / ((hi + lo) / 2)", Null::Allowed)),
       bracketed(field("F_c", &E::F_c, units::kForceUnit, "(lo + hi) / 2", Null::Allowed)),
       bracketed(field("F_c_err", &E::F_c_err, units::kForceUnit,
                       "sqrt(half_width^2 + seed_err^2), the seeds' scatter with the Student-t factor", Null::Allowed)),
       bracketed(field("half_width", &E::half_width, units::kForceUnit, "(hi - lo) / 2", Null::Allowed)),
       bracketed(field("seed_scatter", &E::seed_scatter, units::kForceUnit,
                       "sample standard deviation of the seeds' own values (0 with fewer than 2)", Null::Allowed)),
       bracketed(field("seeds_used", &E::seeds_used, "", "seeds with a value of their own")),
       field("hold", &E::hold, units::kTimeUnit, "the hold the bracket is read at", Null::Allowed)}};
  return t;
}

const document::Table<CriticalAction>& document_table(document::Tag<CriticalAction>) {
  using A = CriticalAction;
  using document::field;
  using document::Null;
  using document::only_if;
  const auto held = [](const A& a) { return a.kind != CriticalActionKind::Ramp; };
  static const document::Table<A> t{
      "CriticalAction",
      "a run a critical-force study asks for: the range ramp, a held run, or an extension of one",
      {document::named("action", &A::kind, kCriticalActionKindNames,
                       "ramp: the range ramp; hold: a run that holds a force; extend: a held run continued to a "
                       "longer hold"),
       only_if(field("force", &A::force, units::kForceUnit, "the held force (not for the ramp)", Null::Allowed), held),
       field("seed", &A::seed, "", "the run's seed"),
       only_if(field("hold", &A::hold, units::kTimeUnit, "the run's hold (not for the ramp)", Null::Allowed), held),
       only_if(field("parent", &A::parent, "", "the run it continues (an extension)"),
               [](const A& a) { return a.kind == CriticalActionKind::Extend; }),
       field("expected_cpu", &A::expected_cpu, units::kCpuTimeUnit, "the run's expected CPU time", Null::Allowed),
       field("reason", &A::reason, "", "why the planner asks for it")}};
  return t;
}

nlohmann::json to_json(const CriticalEstimate& e) { return document::write(e); }

nlohmann::json to_json(const CriticalAction& a) { return document::write(a); }

}  // namespace wetgran::analysis

#include "api/acceptance_answer.h"

#include "api/json_valued_field.h"
#include "wetgran/units.h"

namespace wetgran::server {
namespace {

constexpr char kVelocityUnit[] = "D/tau";  // of the stripes' profiles, as the other documents write it

// A JSON value as the daemon sends it (invalid UTF-8 replaced, as json_response does).
std::string text_of(const document::Json& v) { return v.dump(-1, ' ', false, document::Json::error_handler_t::replace); }

}  // namespace

const document::Table<AcceptanceVerdict>& document_table(document::Tag<AcceptanceVerdict>) {
  using V = AcceptanceVerdict;
  using document::field;
  using document::Json;
  using document::Null;
  const auto judged = [](const V& v) { return v.judged; };
  auto accepted = document::custom<V>(
      "accepted", "max_deviation <= threshold; null when not judged",
      [] { return Json{{"type", Json::array({"boolean", "null"})}}; },
      [](const V& v) { return v.judged ? Json(v.accepted) : Json(nullptr); },
      [](V& v, const Json& j, const std::string& path) {
        v.accepted = v.judged && document::detail::boolean(j, "accepted", path);
      });
  static const document::Table<V> t{
      "",
      "the filter's verdict on one snapshot",
      {field("index", &V::index, "", "position in the result's snapshots"),
       field("strain", &V::strain, "", "the snapshot's strain"),
       field("judged", &V::judged, "",
             "false: window=true and the window holds no step; neither accepted nor rejected"),
       accepted,
       document::only_if(field("max_deviation", &V::max_deviation, "",
                               "largest |deviation|; null when infinite (a non-finite value, or motion without "
                               "shear): rejected",
                               Null::Allowed),
                         judged),
       document::only_if(field("v_y", &V::v_y, kVelocityUnit,
                               "the profile judged per stripe: instantaneous stripes or window average"),
                         judged),
       document::only_if(field("deviation", &V::deviation, "",
                               "signed (v_y - ideal_v_y) / scale per stripe; null where not finite"),
                         judged)}};
  return t;
}

const document::Table<AcceptanceStripes>& document_table(document::Tag<AcceptanceStripes>) {
  using S = AcceptanceStripes;
  using document::field;
  static const document::Table<S> t{
      "",
      "the stripes of the run under the filter mode",
      {field("x", &S::x, units::kLengthUnit, "stripe centres"),
       field("ideal_v_y", &S::ideal_v_y, kVelocityUnit, "ideal profile shear_rate (x - L/2) at the centres"),
       field("scale", &S::scale, kVelocityUnit,
             "what a stripe's deviation is divided by: local |ideal_v_y|, amplitude |shear_rate| L/2")}};
  return t;
}

const document::Table<AcceptanceAnswer>& document_table(document::Tag<AcceptanceAnswer>) {
  using A = AcceptanceAnswer;
  using document::field;
  static const document::Table<A> t{
      "Acceptance",
      "the uniform-shear filter's verdict on every snapshot of one shear run",
      {field("id", &A::id, "", "the run's id"),
       json_valued<A>("params", &A::params, {{"$ref", "#/components/schemas/RunParams"}}, "the run's parameters"),
       field("N", &A::N, "", "number of disks"),
       field("filter", &A::filter, "", "the uniform-shear filter as the query gave it"),
       field("stripes", &A::stripes, "", "the stripes of the run under the filter mode"),
       field("snapshots", &A::snapshots, "", "every snapshot of the result, in order"),
       field("accepted", &A::accepted, "", "snapshots accepted"),
       field("rejected", &A::rejected, "", "snapshots rejected"),
       field("skipped", &A::skipped, "", "snapshots not judged"),
       field("total", &A::total, "", "accepted + rejected")}};
  return t;
}

std::string acceptance_text(const AcceptanceAnswer& answer, std::size_t count,
                            const std::function<AcceptanceVerdict(std::size_t)>& verdict) {
  static const std::string kSnapshots = "snapshots";
  std::vector<std::string> others;
  for (const auto& f : document::table_of<AcceptanceAnswer>().fields)
    if (f.name != kSnapshots) others.push_back(f.name);
  document::Json fields = document::Json::object();
  document::write_fields(answer, others, fields);
  std::string body = "{";
  const auto key = [&body](const std::string& name) {
    if (body.size() > 1) body += ',';
    body += text_of(name) + ':';
  };
  bool written = false;
  const auto snapshots = [&] {
    key(kSnapshots);
    body += '[';
    for (std::size_t i = 0; i < count; ++i) {
      if (i) body += ',';
      body += text_of(document::write(verdict(i)));
    }
    body += ']';
    written = true;
  };
  for (const auto& [name, value] : fields.items()) {  // in the order document::write's object has them: sorted
    if (!written && kSnapshots < name) snapshots();
    key(name);
    body += text_of(value);
  }
  if (!written) snapshots();
  return body + '}';
}

}  // namespace wetgran::server

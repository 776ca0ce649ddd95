#include "api/export_documents.h"

namespace wetgran::server {

namespace {

using document::Field;
using document::Json;

// The layout's fields, the same in both documents.
template <class T>
std::vector<Field<T>> layout_fields() {
  return {document::named("protocol", &T::protocol, kProtocolNames, "the protocol of the exported runs"),
          document::named("per", &T::per, kExportPerNames, "a row per snapshot or per run"),
          document::field("stripe_profiles", &T::stripe_profiles, "",
                          "whether the stripe profiles v_y_0..v_y_9 and window_v_y_0..window_v_y_9 are columns")};
}

template <class T>
Field<T> columns_field() {
  return document::field("columns", &T::columns, "", "the columns in order");
}

}  // namespace

std::vector<ColumnEntry> column_entries(const std::vector<ExportColumn>& columns) {
  std::vector<ColumnEntry> out;
  for (const auto& c : columns) out.push_back({c.name, c.unit, c.description});
  return out;
}

const document::Table<ColumnEntry>& document_table(document::Tag<ColumnEntry>) {
  using C = ColumnEntry;
  static const document::Table<C> t{
      "",
      "one column of the export",
      {document::field("name", &C::name, "", "the column's header"),
       document::field("unit", &C::unit, "", "a unit of wetgran/units.h; empty for a dimensionless number, a name or a flag"),
       document::field("description", &C::description, "", "what the column holds")}};
  return t;
}

const document::Table<ExportColumnsAnswer>& document_table(document::Tag<ExportColumnsAnswer>) {
  using A = ExportColumnsAnswer;
  static const document::Table<A> t = [] {
    document::Table<A> out{"ExportColumns", "the data dictionary of an export's layout (docs/api.md, Export)",
                           layout_fields<A>()};
    out.fields.push_back(columns_field<A>());
    return out;
  }();
  return t;
}

const document::Table<ExportMetadata>& document_table(document::Tag<ExportMetadata>) {
  using M = ExportMetadata;
  static const document::Table<M> t = [] {
    document::Table<M> out{"ExportMetadata",
                           "what selected an export's rows and decided accepted, and its columns (docs/api.md, Export)",
                           {document::constant<M>("kind", "export_metadata", "the document's kind")}};
    for (auto& f : layout_fields<M>()) out.fields.push_back(std::move(f));
    out.fields.push_back(document::field("selection", &M::selection, "", "the selector and run filters as given"));
    out.fields.push_back(document::custom<M>(
        "acceptance", "the filter options that decided accepted; null for runs the filter does not judge",
        [] { return Json{{"oneOf", {document::schema_or_ref<analysis::FilterEcho>(), {{"type", "null"}}}}}; },
        [](const M& m) { return m.acceptance ? document::write(analysis::FilterEcho{*m.acceptance}) : Json(nullptr); },
        [](M& m, const Json& j, const std::string& path) {
          if (document::detail::member(j, "acceptance", path).is_null()) return;
          m.acceptance = document::read<analysis::FilterEcho>(document::detail::object(j, "acceptance", path),
                                                              document::detail::join(path, "acceptance"));
        }));
    out.fields.push_back(document::field("accepted_rule", &M::accepted_rule, "", "how accepted is decided"));
    out.fields.push_back(document::field("superseded_rule", &M::superseded_rule, "", "what superseded_by means"));
    out.fields.push_back(columns_field<M>());
    out.fields.push_back(document::custom<M>(
        "provenance", "the program that wrote the export and when (docs/result-format.md)",
        [] { return Json{{"type", "object"}}; }, [](const M& m) { return m.provenance; },
        [](M& m, const Json& j, const std::string& path) { m.provenance = document::detail::object(j, "provenance", path); }));
    return out;
  }();
  return t;
}

}  // namespace wetgran::server

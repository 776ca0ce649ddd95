#include "fit_csv.h"

#include "csv.h"
#include "format.h"
#include "wetgran/report/fit_report.h"

namespace wgclient {
namespace {

using json = nlohmann::json;

const json& get(const json& j, const char* key) { return wetgran::report::member(j, key); }

void fit_csv_rows(std::ostream& out, const json& fit) {
  for (const char* c : {"xx", "xy", "yx", "yy"}) {
    const json& comp = get(get(fit, "components"), c);
    for (const auto& p : get(comp, "points"))
      write_csv_row(out,
                    {cell(get(fit, "phi")), cell(get(fit, "eps")), cell(get(fit, "L")), c, cell(get(p, "shear_rate")),
                     cell(get(p, "mean")), cell(get(p, "stderr")), cell(get(p, "runs")), cell(get(p, "accepted")),
                     cell(get(p, "rejected")), cell(get(comp, "a")), cell(get(comp, "a_err")), cell(get(comp, "b")),
                     cell(get(comp, "b_err")), cell(get(comp, "chi2_dof")), cell(get(fit, "sigma_a")),
                     cell(get(fit, "sigma_a_err"))});
  }
}

}  // namespace

void write_fit_csv(std::ostream& out, const json& doc) {
  write_csv_row(out, {"phi", "eps", "L", "component", "shear_rate", "mean", "stderr", "runs", "accepted", "rejected",
                      "a", "a_err", "b", "b_err", "chi2_dof", "sigma_a", "sigma_a_err"});
  if (doc.contains("fits"))
    for (const auto& f : get(doc, "fits")) fit_csv_rows(out, f);
  else
    fit_csv_rows(out, doc);
}

}  // namespace wgclient

#include "fit_csv.h"

#include "csv.h"
#include "format.h"

namespace wgclient {

namespace wa = wetgran::analysis;

void write_fit_csv(std::ostream& out, const std::vector<wa::FitAnswer>& fits) {
  write_csv_row(out, {"phi", "eps", "L", "component", "shear_rate", "mean", "stderr", "runs", "accepted", "rejected",
                      "a", "a_err", "b", "b_err", "chi2_dof", "sigma_a", "sigma_a_err"});
  for (const wa::FitAnswer& a : fits) {
    if (!a.fit) continue;
    const wa::Fit& f = *a.fit;
    for (wa::Component c : wa::kComponents) {
      const wa::ComponentFit& comp = f.component(c);
      for (const auto& p : comp.points)
        write_csv_row(out, {cell(a.phi), cell(a.eps), cell(a.L), wa::to_string(c), cell(p.shear_rate), cell(p.mean),
                            cell(p.err), cell(p.runs), cell(p.accepted), cell(p.rejected), cell(comp.a),
                            cell(comp.a_err), cell(comp.b), cell(comp.b_err), cell(comp.chi2_dof), cell(f.sigma_a),
                            cell(f.sigma_a_err)});
    }
  }
}

}  // namespace wgclient

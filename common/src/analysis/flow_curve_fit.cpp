#include "wetgran/analysis/flow_curve_fit.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unsupported/Eigen/LevenbergMarquardt>

#include "analysis/text.h"

namespace wetgran::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double sqrt_or_nan(double v) { return v >= 0 && std::isfinite(v) ? std::sqrt(v) : kNaN; }

void check_curve(const FlowCurve& c, std::size_t min_points, const char* what) {
  if (c.value.size() != c.size() || c.err.size() != c.size())
    throw std::invalid_argument(std::string(what) + ": shear_rate, value and err differ in length");
  if (c.size() < min_points)
    throw std::invalid_argument(std::string(what) + ": needs at least " + std::to_string(min_points) + " points, got " +
                                std::to_string(c.size()));
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (!std::isfinite(c.shear_rate[i]) || !std::isfinite(c.value[i]))
      throw std::invalid_argument(std::string(what) + ": point " + std::to_string(i) + " is not finite");
    if (!(c.err[i] > 0) || !std::isfinite(c.err[i]))
      throw std::invalid_argument(std::string(what) + ": point at shear rate " + text::number(c.shear_rate[i]) +
                                  " has no positive standard error to weight it by");
  }
}

}  // namespace

double LinearFit::a_err() const { return sqrt_or_nan(var_a); }
double LinearFit::b_err() const { return sqrt_or_nan(var_b); }
double LinearFit::chi2_dof() const { return dof > 0 ? chi2 / dof : kNaN; }

LinearFit fit_offset_power(const FlowCurve& curve, double exponent) {
  check_curve(curve, 2, "weighted least squares");
  const auto n = static_cast<Eigen::Index>(curve.size());
  // Rows scaled by 1/err turn weighted least squares into ordinary least squares on (Xw, yw).
  Eigen::MatrixXd Xw(n, 2);
  Eigen::VectorXd yw(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double s = 1.0 / curve.err[k];
    Xw(i, 0) = s;
    Xw(i, 1) = s * std::pow(curve.shear_rate[k], exponent);
    yw(i) = s * curve.value[k];
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Xw);
  if (qr.rank() < 2)
    throw std::invalid_argument("weighted least squares: the shear rates do not determine a and b (all equal?)");
  const Eigen::Vector2d beta = qr.solve(yw);
  const Eigen::Matrix2d cov = (Xw.transpose() * Xw).inverse();

  LinearFit fit;
  fit.exponent = exponent;
  fit.a = beta(0);
  fit.b = beta(1);
  fit.var_a = cov(0, 0);
  fit.var_b = cov(1, 1);
  fit.cov_ab = cov(0, 1);
  const Eigen::VectorXd rw = yw - Xw * beta;
  fit.chi2 = rw.squaredNorm();
  fit.dof = static_cast<int>(n) - 2;
  fit.residuals.resize(curve.size());
  for (std::size_t i = 0; i < curve.size(); ++i) fit.residuals[i] = rw(static_cast<Eigen::Index>(i)) * curve.err[i];
  return fit;
}

namespace {

// Weighted residuals (a + K x^n - y) / err and their Jacobian, for Eigen::LevenbergMarquardt.
struct HerschelBulkleyResiduals : Eigen::DenseFunctor<double> {
  const FlowCurve& c;
  explicit HerschelBulkleyResiduals(const FlowCurve& curve)
      : DenseFunctor<double>(3, static_cast<int>(curve.size())), c(curve) {}

  int operator()(const InputType& p, ValueType& r) const {
    for (std::size_t i = 0; i < c.size(); ++i)
      r(static_cast<Eigen::Index>(i)) = (p(0) + p(1) * std::pow(c.shear_rate[i], p(2)) - c.value[i]) / c.err[i];
    return 0;
  }
  int df(const InputType& p, JacobianType& J) const {
    for (std::size_t i = 0; i < c.size(); ++i) {
      const auto row = static_cast<Eigen::Index>(i);
      const double xn = std::pow(c.shear_rate[i], p(2));
      J(row, 0) = 1.0 / c.err[i];
      J(row, 1) = xn / c.err[i];
      J(row, 2) = p(1) * xn * std::log(c.shear_rate[i]) / c.err[i];
    }
    return 0;
  }
};

const char* status_name(Eigen::LevenbergMarquardtSpace::Status s) {
  using namespace Eigen::LevenbergMarquardtSpace;
  switch (s) {
    case NotStarted:
      return "not started";
    case Running:
      return "running";
    case ImproperInputParameters:
      return "improper input parameters";
    case RelativeReductionTooSmall:
      return "relative reduction of chi2 below tolerance";
    case RelativeErrorTooSmall:
      return "relative change of the parameters below tolerance";
    case RelativeErrorAndReductionTooSmall:
      return "relative changes of chi2 and parameters below tolerance";
    case CosinusTooSmall:
      return "residuals orthogonal to the Jacobian";
    case TooManyFunctionEvaluation:
      return "too many function evaluations";
    case FtolTooSmall:
      return "chi2 at machine precision";
    case XtolTooSmall:
      return "parameters at machine precision";
    case GtolTooSmall:
      return "gradient at machine precision";
    case UserAsked:
      return "stopped by the residual function";
  }
  return "unknown";
}

// Success, or stopped because no further progress is possible at double precision (an exact fit).
bool converged(Eigen::LevenbergMarquardtSpace::Status s) {
  using namespace Eigen::LevenbergMarquardtSpace;
  return s == RelativeReductionTooSmall || s == RelativeErrorTooSmall || s == RelativeErrorAndReductionTooSmall ||
         s == CosinusTooSmall || s == FtolTooSmall || s == XtolTooSmall || s == GtolTooSmall;
}

HerschelBulkleyFit minimise_from(const FlowCurve& curve, double n0) {
  const LinearFit start = fit_offset_power(curve, n0);  // exact (a, K) at the starting exponent
  HerschelBulkleyResiduals f(curve);
  Eigen::LevenbergMarquardt<HerschelBulkleyResiduals> lm(f);
  lm.setMaxfev(2000);
  Eigen::VectorXd p(3);
  p << start.a, start.b, n0;
  const auto status = lm.minimize(p);

  HerschelBulkleyFit fit;
  fit.a = p(0);
  fit.K = p(1);
  fit.n = p(2);
  fit.status = status_name(status);
  fit.dof = static_cast<int>(curve.size()) - 3;
  Eigen::VectorXd r(curve.size());
  f(p, r);
  fit.chi2 = r.squaredNorm();
  fit.converged = converged(status) && p.allFinite() && std::isfinite(fit.chi2);
  fit.residuals.resize(curve.size());
  for (std::size_t i = 0; i < curve.size(); ++i) fit.residuals[i] = -r(static_cast<Eigen::Index>(i)) * curve.err[i];

  Eigen::MatrixXd J(curve.size(), 3);
  f.df(p, J);
  const Eigen::Matrix3d M = J.transpose() * J;
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(M);
  // K = 0 makes n unidentifiable; a near-singular normal matrix gives meaningless errors, so report none.
  const bool invertible = lu.isInvertible() && lu.rcond() > 1e-14;
  const Eigen::Matrix3d cov = invertible ? Eigen::Matrix3d(lu.inverse()) : Eigen::Matrix3d::Constant(kNaN);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) fit.cov[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = cov(i, j);
  return fit;
}

}  // namespace

double HerschelBulkleyFit::a_err() const { return sqrt_or_nan(cov[0][0]); }
double HerschelBulkleyFit::K_err() const { return sqrt_or_nan(cov[1][1]); }
double HerschelBulkleyFit::n_err() const { return sqrt_or_nan(cov[2][2]); }
double HerschelBulkleyFit::chi2_dof() const { return dof > 0 ? chi2 / dof : kNaN; }

HerschelBulkleyFit fit_herschel_bulkley(const FlowCurve& curve) {
  check_curve(curve, 3, "Herschel-Bulkley fit");
  for (double x : curve.shear_rate)
    if (!(x > 0)) throw std::invalid_argument("Herschel-Bulkley fit: shear rates must be positive");
  HerschelBulkleyFit best;
  bool have = false;
  for (double n0 : {0.25, 0.5, 1.0, 2.0, 3.0}) {
    HerschelBulkleyFit fit = minimise_from(curve, n0);
    // A converged fit beats any unconverged one; among equals the lower chi2 wins.
    const bool better =
        !have || (fit.converged && !best.converged) || (fit.converged == best.converged && fit.chi2 < best.chi2);
    if (better) best = std::move(fit);
    have = true;
  }
  return best;
}

}  // namespace wetgran::analysis

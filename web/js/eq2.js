// Eq. 2 of the paper as a curve: ν = B g(φ, ε), g = −√(φ/(φ_rcp − φ)) ln(4ε/3), the model the universality
// document names in `model`, with its B_paper and phi_rcp (docs/analysis.md, Critical force and universality).
// The daemon gives ν_theory at the points only; the page evaluates the same expression between them to draw
// the curve over the whole axis, and the page test checks it against every point's nu_theory.
// ν is defined for 0 < φ < φ_rcp and 0 < ε < 3/4 (null elsewhere).
export function eq2(phi, eps, B, phiRcp) {
  if (!(phi > 0 && phi < phiRcp && eps > 0 && eps < 0.75)) return null;
  return -B * Math.sqrt(phi / (phiRcp - phi)) * Math.log((4 * eps) / 3);
}

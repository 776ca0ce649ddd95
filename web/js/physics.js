// The few formulas the page needs on its own (mirroring common/src/analysis/filter.cpp and theory.cpp):
// the ideal stripe profile and the uniform-shear filter, to mark the snapshots of one run.

export const STRIPES = 10;

// Centre of stripe k of a box of side L.
export const stripeCentre = (k, L) => ((k + 0.5) * L) / STRIPES;
// Ideal flow v_y(x) = γ̇ (x − L/2).
export const ideal = (x, shearRate, L) => shearRate * (x - L / 2);

// Relative deviations of a 10-stripe profile from the ideal one, and the worst of them, as the
// analysis computes them: local: |u−w| / |w| per stripe; amplitude: |u−w| / (γ̇ L/2).
export function profileDeviation(vy, shearRate, L, mode = 'local') {
  const amplitude = Math.abs(shearRate) * L / 2;
  const rel = [];
  let worst = 0;
  for (let k = 0; k < STRIPES; k++) {
    const u = vy[k];
    const w = ideal(stripeCentre(k, L), shearRate, L);
    if (!Number.isFinite(u)) { rel.push(null); worst = Infinity; continue; }
    const scale = mode === 'local' ? Math.abs(w) : amplitude;
    const signed = scale > 0 ? (u - w) / scale : (u === w ? 0 : Infinity);
    rel.push(Number.isFinite(signed) ? signed : null);
    worst = Math.max(worst, Math.abs(signed));
  }
  return { rel, worst };
}

// nu(phi, eps) = −B sqrt(phi / (phi_rcp − phi)) ln(4 eps / 3), SPEC §3; null outside its domain.
export function nuTheory(phi, eps, B = 0.2, phiRcp = 0.84) {
  if (!(phi > 0 && phi < phiRcp && eps > 0 && eps < 0.75)) return null;
  return -B * Math.sqrt(phi / (phiRcp - phi)) * Math.log((4 * eps) / 3);
}

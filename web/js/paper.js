// The paper's own numbers that the page draws beside the daemon's: its fits σ = a + b γ̇² of the Fig. 4 flow
// curves, made at φ = 0.78, ε = 0.05, L = 20 only (docs/validation.md, 1.1 Flow curves; a in F_c/D, b in
// F_c τ²/D). The page draws them at that point and nowhere else, labelled as the paper's.
const PAPER_POINT = { phi: 0.78, eps: 0.05, L: 20 };
const PAPER_FLOW_FIT = { xx: { a: 0.095, b: 27 }, yy: { a: 0.097, b: 27 }, xy: { a: 0.09, b: 6 } };

const same = (a, b) => Math.abs(a - b) <= 1e-9 * Math.max(1, Math.abs(b));

// The paper's fits per component at the point of `s` ({phi, eps, L}), or null at any other point.
export function paperFlowFit(s) {
  const at = ['phi', 'eps', 'L'].every((k) => typeof s[k] === 'number' && same(s[k], PAPER_POINT[k]));
  return at ? PAPER_FLOW_FIT : null;
}

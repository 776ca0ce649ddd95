// The reason for a "—": where the daemon gives no value it gives a reason (a fit's `error`, the theory's
// `reason`, `nu_measured_note`, a point's warning); the page shows "—" with a numbered footnote marker and
// the reason as tooltip, and lists the reasons once under the table (one number per distinct reason).
import { esc } from './format.js';

export class Footnotes {
  constructor(id) {
    this.id = id;
    this.reasons = [];
  }

  // `text` as formatted; when it is "—" and a reason is known, the dash with its marker and tooltip.
  dash(text, reason) {
    if (text !== '—' || !reason) return text;
    let n = this.reasons.indexOf(reason) + 1;
    if (!n) n = this.reasons.push(reason);
    return `<span class="na" title="${esc(reason)}" data-reason="${esc(reason)}" data-note="${n}">—<sup>${n}</sup></span>`;
  }

  // The numbered list of the reasons, or '' when no "—" needed one.
  html() {
    if (!this.reasons.length) return '';
    return `<ol class="footnotes" id="${esc(this.id)}">${this.reasons.map((r, i) => `<li data-note="${i + 1}">${esc(r)}</li>`).join('')}</ol>`;
  }
}

// A "—" with its reason as tooltip only (for a reason that is plain from the row, such as "the run has ended").
export const naDash = (reason) => `<span class="na" title="${esc(reason)}">—</span>`;

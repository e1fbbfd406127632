// The chosen trajectory's cost, term by term: each weighted term w·C, its share of the total as
// a bar, and the total; the teaching view of which term decides the plan. Text via textContent.

import { TERMS, fmt } from './planner_controls.js';

/** Builds the panel in `box`; returns `update(info)` with `Sandbox.candidateInfo` of the chosen
 * candidate (empty: no plan, the panel hides). */
export function setupCostPanel(box) {
  const title = document.createElement('div');
  title.className = 'costs-title';
  const rows = TERMS.map(([key, name]) => {
    const row = document.createElement('div');
    row.className = 'cost-row';
    row.dataset.term = key;
    const label = document.createElement('span');
    label.textContent = name;
    const track = document.createElement('span');
    track.className = 'cost-bar';
    const fill = document.createElement('span');
    track.append(fill);
    const value = document.createElement('span');
    value.className = 'cost-value';
    row.append(label, track, value);
    box.append(row);
    return { fill, value };
  });
  const total = document.createElement('div');
  total.className = 'cost-total';
  box.prepend(title);
  box.append(total);
  return (info) => {
    box.hidden = info.length === 0;
    if (info.length === 0) return;
    title.textContent = info[6] === 1 ? 'Chosen trajectory: w·C' : 'Fallback (no feasible candidate): w·C';
    const sum = info.slice(0, 5).reduce((a, b) => a + b, 0);
    rows.forEach(({ fill, value }, i) => {
      const share = sum > 0 ? info[i] / sum : 0;
      fill.style.width = `${(100 * share).toFixed(1)}%`;
      value.textContent = fmt(info[i]);
    });
    total.textContent = `total ${fmt(info[6] === 1 ? info[5] : sum)}`;
  };
}

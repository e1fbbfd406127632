// The RL policy panel: the set the policy chose for the current step, a bar per set with its
// action probability, and a strip chart of the chosen set over the race (time on x, one row
// and colour per set). Also where a policy that could not be loaded says why. Text goes in
// through textContent only (set names come from the checkpoint file).

import { errorSlot } from './error_slot.js';
import { MIN_PLOT_SPAN_S, STEP_S } from './race_timing.js';

/** Row colours, in library order (NR blue, AG red, CD green, then more for larger libraries). */
export const SET_COLOURS = ['#2563eb', '#dc2626', '#16a34a', '#9333ea', '#d97706', '#0891b2'];
/** Left gutter for the row labels, CSS px. */
const GUTTER_CSS_PX = 26;
/** Plot margins (top, right, bottom), CSS px. */
const PAD_CSS_PX = 3;

const colour = (index) => SET_COLOURS[index % SET_COLOURS.length];
const percent = (p) => `${(100 * p).toFixed(1)} %`;

/**
 * Builds the panel in `box` (which holds `#policy-error`, `#policy-chosen`, `#policy-bars` and
 * the `#policy-plot` canvas). Returns `{ update(state, history), showError(message),
 * clearError(), plotArea() }`; `state` is `Sandbox.policyState()`, `history` its
 * `policyHistory()`.
 */
export function setupPolicyPanel(box) {
  const errorBox = box.querySelector('#policy-error');
  const body = box.querySelector('#policy-body');
  const chosenText = box.querySelector('#policy-chosen');
  const barsBox = box.querySelector('#policy-bars');
  const canvas = box.querySelector('#policy-plot');
  const ctx = canvas.getContext('2d');
  let bars = [];
  let libraryKey = '';

  /** One row per set: name, bar, percentage (rebuilt only when the library changes). */
  const buildBars = (library) => {
    barsBox.replaceChildren();
    bars = library.map((name, i) => {
      const row = document.createElement('div');
      row.className = 'policy-bar';
      const label = document.createElement('span');
      label.textContent = name;
      const track = document.createElement('span');
      track.className = 'policy-bar-track';
      const fill = document.createElement('span');
      fill.className = 'policy-bar-fill';
      fill.style.backgroundColor = colour(i);
      track.append(fill);
      const value = document.createElement('span');
      value.className = 'policy-bar-value';
      row.append(label, track, value);
      barsBox.append(row);
      return { row, fill, value };
    });
  };

  /** The plot area in device px: right of the labels, inside the margins. */
  const plotArea = () => {
    const dpr = canvas.width / Math.max(canvas.clientWidth, 1);
    const x = GUTTER_CSS_PX * dpr;
    const y = PAD_CSS_PX * dpr;
    return { x, y, width: canvas.width - x - PAD_CSS_PX * dpr, height: canvas.height - y - 2 * PAD_CSS_PX * dpr };
  };

  /** Redraws the strip chart: each run of steps with one chosen set is one block in its row. */
  const drawPlot = (library, history) => {
    const dpr = window.devicePixelRatio || 1;
    const width = Math.round(canvas.clientWidth * dpr);
    const height = Math.round(canvas.clientHeight * dpr);
    if (canvas.width !== width || canvas.height !== height) Object.assign(canvas, { width, height });
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    const rows = library.length;
    if (rows === 0) return;
    const area = plotArea();
    const rowHeight = area.height / rows;
    const span = Math.max(MIN_PLOT_SPAN_S, history.length * STEP_S);
    const xAt = (step) => area.x + (area.width * step * STEP_S) / span;
    ctx.font = `${10 * dpr}px system-ui, sans-serif`;
    ctx.textBaseline = 'middle';
    ctx.fillStyle = getComputedStyle(box).color;
    library.forEach((name, i) => ctx.fillText(name, 2 * dpr, area.y + (i + 0.5) * rowHeight, area.x - 4 * dpr));
    ctx.globalAlpha = 0.25;
    ctx.fillRect(area.x, area.y + area.height, area.width, dpr);
    ctx.globalAlpha = 1;
    for (let start = 0; start < history.length; ) {
      let end = start + 1;
      while (end < history.length && history[end] === history[start]) end += 1;
      const set = history[start];
      if (set >= 0 && set < rows) {
        ctx.fillStyle = colour(set);
        // At least a device pixel wide, so a single step shows once the race is long.
        const x0 = xAt(start);
        ctx.fillRect(x0, area.y + set * rowHeight + dpr, Math.max(xAt(end) - x0, dpr), rowHeight - 2 * dpr);
      }
      start = end;
    }
  };

  const update = (state, history) => {
    const library = state?.library ?? [];
    const key = library.join('\u0000');
    if (key !== libraryKey) {
      libraryKey = key;
      buildBars(library);
    }
    body.hidden = library.length === 0;
    const probabilities = state?.probabilities ?? [];
    const selection = state?.selection ?? null;
    // With the shield on, a choice the policy did not rank first is the shield's.
    const top = probabilities.reduce((best, p, i) => (p > probabilities[best] ? i : best), 0);
    const overruled = state?.shield_s != null && selection !== null && probabilities.length > 0 && selection !== top;
    chosenText.textContent = !state?.active
      ? 'off (mode is not RL)'
      : selection === null
        ? '—'
        : `${library[selection] ?? String(selection)}${overruled ? ' (shield: the policy ranked it lower)' : ''}`;
    bars.forEach(({ row, fill, value }, i) => {
      const p = probabilities[i];
      row.classList.toggle('chosen', i === selection);
      fill.style.width = p === undefined ? '0' : `${(100 * p).toFixed(1)}%`;
      value.textContent = p === undefined ? '—' : percent(p);
    });
    drawPlot(library, history ?? []);
  };

  const error = errorSlot(errorBox);
  return { update, showError: error.show, clearError: error.clear, plotArea };
}

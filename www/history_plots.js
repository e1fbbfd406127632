// The history plots: four small stacked plots of the recorded race against time (the ego's and
// the nearest opponent's lateral position n, the gap Δs = s_opp − s_ego, both speeds, and the
// weight set the ego planned with as a step plot), with a vertical cursor at the step on show.
// Clicking or dragging in the plots moves the cursor. Drawn at the device pixel ratio; colours
// follow the page's theme (read from CSS at each draw). Labels are drawn text, never HTML.

import { SET_COLOURS } from './policy_panel.js';
import { MIN_PLOT_SPAN_S, STEP_S } from './race_timing.js';

/** Values per step of `Sandbox.historySeries`: time, n_ego, n_opp, gap, v_ego, v_opp, set. */
export const STRIDE = 7;
/** Left gutter for the row labels, CSS px. */
const GUTTER_CSS_PX = 38;
/** Margins around the plots and between rows, CSS px. */
const PAD_CSS_PX = 3;
/** Line colours: the ego teal and the opponent orange (as their bodies), the gap violet. */
export const PLOT_COLOURS = { ego: '#0f766e', opponent: '#ea580c', gap: '#7c3aed', custom: '#6b7280' };
/** Step-plot colours by set code (NR blue, AG red, CD green as the policy panel; custom grey). */
export const SET_CODE_COLOURS = [SET_COLOURS[0], SET_COLOURS[1], SET_COLOURS[2], PLOT_COLOURS.custom];
const SET_NAMES = ['NR', 'AG', 'CD', 'cu'];

/** The rows: label, the series columns drawn (with colours), and how values are scaled. */
const ROWS = [
  { name: 'n m', lines: [[2, PLOT_COLOURS.opponent], [1, PLOT_COLOURS.ego]], minSpan: 2 },
  { name: 'Δs m', lines: [[3, PLOT_COLOURS.gap]], minSpan: 10 },
  { name: 'v km/h', lines: [[5, PLOT_COLOURS.opponent], [4, PLOT_COLOURS.ego]], scale: 3.6, minSpan: 10 },
  { name: 'set', set: true },
];

/**
 * Builds the plots on `canvas` (inside `box`). `onPick(step)` is called when the user clicks or
 * drags in the plots. Returns `{ draw(data, info), area() }`: `data` the flat series from the
 * oldest kept step, `info` is `Sandbox.historyInfo()`.
 */
export function setupHistoryPlots(box, canvas, onPick) {
  const ctx = canvas.getContext('2d');
  let last = { data: [], info: null };

  const dpr = () => window.devicePixelRatio || 1;

  /** The plots' geometry in device px: the whole plot area and one band per row. */
  const area = () => {
    const d = canvas.width / Math.max(canvas.clientWidth, 1);
    const x = GUTTER_CSS_PX * d;
    const y = PAD_CSS_PX * d;
    const width = canvas.width - x - PAD_CSS_PX * d;
    const height = canvas.height - 2 * y;
    const band = height / ROWS.length;
    const gap = PAD_CSS_PX * d;
    const rows = ROWS.map((row, i) => ({ name: row.name, y: y + i * band + gap / 2, height: band - gap }));
    return { x, y, width, height, rows };
  };

  /** Time span of the x axis, s: from the oldest kept step, at least MIN_PLOT_SPAN_S wide. */
  const span = (info) => {
    const t0 = info.first * STEP_S;
    return { t0, width: Math.max(MIN_PLOT_SPAN_S, (info.last - info.first) * STEP_S) };
  };

  const xOf = (a, s, t) => a.x + (a.width * (t - s.t0)) / s.width;
  /** Left column of the 2-device-px cursor at `info.cursor`, kept inside the plot area. */
  const cursorColumn = (a, info) => {
    const x = Math.round(xOf(a, span(info), info.cursor * STEP_S) - dpr());
    return Math.min(Math.max(x, Math.round(a.x)), Math.floor(a.x + a.width - 2 * dpr()));
  };

  /** Draws one row's lines, scaled to the row's data range (at least `minSpan` tall). */
  const drawLines = (a, band, row, data, count, s) => {
    const scale = row.scale ?? 1;
    let lo = Infinity;
    let hi = -Infinity;
    for (const [column] of row.lines) {
      for (let k = 0; k < count; k += 1) {
        const v = data[k * STRIDE + column] * scale;
        if (Number.isFinite(v)) {
          lo = Math.min(lo, v);
          hi = Math.max(hi, v);
        }
      }
    }
    if (!Number.isFinite(lo)) return;
    const middle = (lo + hi) / 2;
    const half = Math.max(hi - lo, row.minSpan) / 2;
    [lo, hi] = [middle - half, middle + half];
    const yOf = (v) => band.y + band.height * (1 - (v - lo) / (hi - lo));
    // The zero line, where it is in range: left of it / behind for n and Δs.
    if (lo < 0 && hi > 0) {
      ctx.globalAlpha = 0.3;
      ctx.fillStyle = getComputedStyle(box).color;
      ctx.fillRect(a.x, Math.round(yOf(0)), a.width, dpr());
      ctx.globalAlpha = 1;
    }
    ctx.lineWidth = 1.5 * dpr();
    for (const [column, colour] of row.lines) {
      ctx.strokeStyle = colour;
      ctx.beginPath();
      let pen = false;
      for (let k = 0; k < count; k += 1) {
        const v = data[k * STRIDE + column] * scale;
        if (!Number.isFinite(v)) {
          pen = false;
          continue;
        }
        const x = xOf(a, s, data[k * STRIDE]);
        if (pen) ctx.lineTo(x, yOf(v));
        else ctx.moveTo(x, yOf(v));
        pen = true;
      }
      ctx.stroke();
    }
  };

  /** The weight set as a step plot: one level per set, each run of steps in its set's colour. */
  const drawSets = (a, band, data, count, s) => {
    const level = band.height / SET_NAMES.length;
    for (let start = 0; start < count; ) {
      const set = data[start * STRIDE + 6];
      let end = start + 1;
      while (end < count && data[end * STRIDE + 6] === set) end += 1;
      const x0 = xOf(a, s, data[start * STRIDE]);
      // A run lasts until the next step begins (the last one step long), at least a pixel.
      const t1 = end < count ? data[end * STRIDE] : data[(end - 1) * STRIDE] + STEP_S;
      ctx.fillStyle = SET_CODE_COLOURS[set] ?? PLOT_COLOURS.custom;
      const y = band.y + set * level;
      ctx.fillRect(x0, y + level * 0.2, Math.max(xOf(a, s, t1) - x0, dpr()), level * 0.6);
      start = end;
    }
  };

  /** Redraws everything for `data` (flat series, oldest kept step first) and `info`. */
  const draw = (data, info) => {
    last = { data, info };
    const d = dpr();
    const width = Math.round(canvas.clientWidth * d);
    const height = Math.round(canvas.clientHeight * d);
    if (canvas.width !== width || canvas.height !== height) Object.assign(canvas, { width, height });
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    if (!info || data.length === 0) return;
    const a = area();
    const s = span(info);
    const count = Math.floor(data.length / STRIDE);
    const fg = getComputedStyle(box).color;
    ctx.font = `${9 * d}px system-ui, sans-serif`;
    ctx.textBaseline = 'middle';
    ROWS.forEach((row, i) => {
      const band = a.rows[i];
      ctx.fillStyle = fg;
      ctx.fillText(row.name, 2 * d, band.y + band.height / 2, a.x - 4 * d);
      ctx.globalAlpha = 0.12;
      ctx.fillRect(a.x, band.y, a.width, band.height);
      ctx.globalAlpha = 1;
      if (row.set) drawSets(a, band, data, count, s);
      else drawLines(a, band, row, data, count, s);
    });
    // The cursor over every row, in the text colour (so it reads in both themes).
    ctx.fillStyle = fg;
    ctx.fillRect(cursorColumn(a, info), a.y, 2 * d, a.height);
  };

  /** The step under device-px column `x`, clamped to the history. */
  const stepAt = (x) => {
    const { info } = last;
    if (!info) return null;
    const a = area();
    const s = span(info);
    const t = s.t0 + ((x - a.x) / a.width) * s.width;
    return Math.min(Math.max(Math.round(t / STEP_S), info.first), info.last);
  };

  const pick = (event) => {
    const rect = canvas.getBoundingClientRect();
    const step = stepAt((event.clientX - rect.left) * (canvas.width / Math.max(rect.width, 1)));
    if (step !== null) onPick(step);
  };
  canvas.addEventListener('pointerdown', (event) => {
    canvas.setPointerCapture(event.pointerId);
    pick(event);
  });
  canvas.addEventListener('pointermove', (event) => {
    if (canvas.hasPointerCapture(event.pointerId)) pick(event);
  });
  new ResizeObserver(() => draw(last.data, last.info)).observe(canvas);

  return {
    draw,
    redraw: () => draw(last.data, last.info),
    /** The plots in device px of their canvas: `{x, y, width, height, rows: [{name, y,
     * height}], cursorX}` (cursorX: the cursor's left column, null with nothing drawn). */
    area: () => {
      const a = area();
      const { info } = last;
      return { ...a, cursorX: info ? cursorColumn(a, info) : null };
    },
  };
}

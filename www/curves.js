// The training curves: mean recent return, success rate and collision rate per update, on a
// small HiDPI canvas. Rates use a fixed 0..1 scale; the return is scaled to the range it has
// covered so far (its axis labels say which). Colours read from CSS, so the plot follows the
// light and dark themes.

/** Series: log field, label, CSS custom property of its colour. */
export const SERIES = [
  { field: 'recent_return', label: 'return', colour: '--curve-return' },
  { field: 'success_rate', label: 'success', colour: '--curve-success' },
  { field: 'collision_rate', label: 'collision', colour: '--curve-collision' },
];
/** Plot margins, CSS px (left leaves room for the return labels). */
const PAD = { left: 30, right: 4, top: 4, bottom: 4 };

/** Draws `logs` (parsed UpdateLog objects) on `canvas`, sizing it to its CSS box first. */
export function drawCurves(canvas, logs) {
  const dpr = window.devicePixelRatio || 1;
  const width = Math.round(canvas.clientWidth * dpr);
  const height = Math.round(canvas.clientHeight * dpr);
  if (canvas.width !== width || canvas.height !== height) Object.assign(canvas, { width, height });
  const ctx = canvas.getContext('2d');
  ctx.clearRect(0, 0, width, height);
  const style = getComputedStyle(canvas);
  const area = {
    x: PAD.left * dpr, y: PAD.top * dpr,
    w: width - (PAD.left + PAD.right) * dpr, h: height - (PAD.top + PAD.bottom) * dpr,
  };
  ctx.strokeStyle = style.color;
  ctx.globalAlpha = 0.3;
  ctx.lineWidth = dpr;
  ctx.strokeRect(area.x, area.y, area.w, area.h);
  ctx.globalAlpha = 1;
  const returns = logs.map((l) => l.recent_return).filter((v) => v !== null && v !== undefined);
  let lo = Math.min(...returns);
  let hi = Math.max(...returns);
  if (!(hi - lo > 1e-6)) [lo, hi] = [lo - 1, hi + 1];
  ctx.fillStyle = style.color;
  ctx.font = `${9 * dpr}px system-ui, sans-serif`;
  ctx.textBaseline = 'top';
  if (returns.length) ctx.fillText(hi.toFixed(1), 2 * dpr, area.y, area.x - 4 * dpr);
  ctx.textBaseline = 'bottom';
  if (returns.length) ctx.fillText(lo.toFixed(1), 2 * dpr, area.y + area.h, area.x - 4 * dpr);
  if (logs.length === 0) return;
  const xAt = (i) => area.x + (logs.length === 1 ? area.w / 2 : (area.w * i) / (logs.length - 1));
  for (const series of SERIES) {
    const scale = series.field === 'recent_return' ? (v) => (v - lo) / (hi - lo) : (v) => v;
    const yAt = (v) => area.y + area.h * (1 - Math.min(Math.max(scale(v), 0), 1));
    ctx.strokeStyle = ctx.fillStyle = style.getPropertyValue(series.colour).trim() || style.color;
    ctx.lineWidth = 1.5 * dpr;
    ctx.beginPath();
    let drawing = false;
    logs.forEach((log, i) => {
      const v = log[series.field];
      // An update in which no episode ended has no statistics: a gap, not a zero.
      if (v === null || v === undefined) {
        drawing = false;
        return;
      }
      if (drawing) ctx.lineTo(xAt(i), yAt(v));
      else ctx.moveTo(xAt(i), yAt(v));
      drawing = true;
    });
    ctx.stroke();
    logs.forEach((log, i) => {
      const v = log[series.field];
      if (v === null || v === undefined) return;
      ctx.beginPath();
      ctx.arc(xAt(i), yAt(v), 2 * dpr, 0, 2 * Math.PI);
      ctx.fill();
    });
  }
}

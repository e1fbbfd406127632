// The metrics panel: the ego's race metrics as a definition list, rebuilt from the Sandbox's
// metrics object after every change. Values go in through textContent only.

const ROWS = [
  ['time', 'Time'],
  ['gap', 'Gap Δs'],
  ['overtakes', 'Overtakes'],
  ['collision', 'Collision'],
  ['fallback', 'Fallback steps'],
  ['offTrack', 'Off-track steps'],
  ['end', 'End'],
  ['digest', 'Digest'],
];

const seconds = (t) => `${t.toFixed(2)} s`;

/** What each row shows for `m` (the object of `Sandbox.raceMetrics()`). */
function rowTexts(m) {
  const times = m.overtake_times_s;
  return {
    time: `${seconds(m.time_s)} · step ${m.step}`,
    // s_opp − s_ego: positive while the nearest opponent is ahead.
    gap: m.gap_m === null ? '— (no opponent)' : `${m.gap_m >= 0 ? '+' : '−'}${Math.abs(m.gap_m).toFixed(1)} m`,
    overtakes: times.length === 0 ? '0' : `${times.length} (took ${times.map(seconds).join(', ')})`,
    collision: m.collision ? `yes, at ${seconds(m.collision_time_s)}` : 'no',
    fallback: String(m.fallback_steps),
    offTrack: String(m.off_track_steps),
    // World::digest: equal to `overtake run --link <this page's link> --json`'s digest.
    digest: m.digest,
    end:
      m.end === null
        ? 'running'
        : m.end === 'distance' && m.lap_time_s !== null
          ? `distance covered in ${seconds(m.lap_time_s)}`
          : m.end.replace('_', ' '),
  };
}

/** Builds the panel inside `box`; returns `update(metrics, ghost)` (null metrics: no race; a
 * `ghost`, the comparison ego's metrics with its `mode`, adds a column beside the race's). */
export function setupMetricsPanel(box) {
  const list = document.createElement('dl');
  const head = [document.createElement('dt'), document.createElement('dd'), document.createElement('dd')];
  head.forEach((cell) => cell.classList.add('metrics-head', 'ghost-only'));
  head[1].textContent = 'This race';
  list.append(...head);
  const cells = {};
  const ghostCells = {};
  for (const [key, label] of ROWS) {
    const dt = document.createElement('dt');
    dt.textContent = label;
    const dd = document.createElement('dd');
    dd.dataset.metric = key;
    const ghost = document.createElement('dd');
    ghost.dataset.ghostMetric = key;
    ghost.classList.add('ghost-only');
    cells[key] = dd;
    ghostCells[key] = ghost;
    list.append(dt, dd, ghost);
  }
  box.append(list);
  const fill = (target, metrics) => {
    const texts = rowTexts(metrics);
    for (const [key] of ROWS) {
      if (target[key].textContent !== texts[key]) target[key].textContent = texts[key];
    }
  };
  return (metrics, ghost = null) => {
    box.hidden = !metrics;
    if (!metrics) return;
    fill(cells, metrics);
    list.classList.toggle('comparing', Boolean(ghost));
    if (ghost) {
      head[2].textContent = `Ghost · ${ghost.mode.toUpperCase()}`;
      fill(ghostCells, ghost);
    }
  };
}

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

/** Builds the panel inside `box`; returns `update(metrics)` (null metrics: no race). */
export function setupMetricsPanel(box) {
  const list = document.createElement('dl');
  const cells = {};
  for (const [key, label] of ROWS) {
    const dt = document.createElement('dt');
    dt.textContent = label;
    const dd = document.createElement('dd');
    dd.dataset.metric = key;
    cells[key] = dd;
    list.append(dt, dd);
  }
  box.append(list);
  return (metrics) => {
    box.hidden = !metrics;
    if (!metrics) return;
    const texts = rowTexts(metrics);
    for (const [key] of ROWS) {
      if (cells[key].textContent !== texts[key]) cells[key].textContent = texts[key];
    }
  };
}

// The Evaluate panel: the paper's Table I campaign on the loaded shipped track in a module Web
// Worker (www/eval_worker.js), one scenario at a time so the progress shows "scenario i of N"
// and the race keeps animating; then the rows as a table (DOM methods, textContent only) and
// as CSV. The rows equal `overtake campaign --track <id> --opponent <kind> --modes <modes>
// --scenarios <N> --seed 1 --json`'s.
import { download } from './download.js';
import { errorSlot } from './error_slot.js';

/** The CLI's default campaign seed. */
const SEED = 1;
/** Table columns: header, row field, formatting. */
const COLUMNS = [
  ['Mode', 'mode', (v) => v],
  ['Collision [%]', 'collision_rate', (v) => v.toFixed(1)],
  // A handful of contacts in a few hundred scenarios is a wide range of true rates.
  ['95 % interval [%]', 'collision_ci95_pct', ([low, high]) => `${low.toFixed(1)}–${high.toFixed(1)}`],
  ['Time [s]', 'mean_overtake_time_s', (v) => (v === null ? '—' : v.toFixed(1))],
  ['Overtakes/lap', 'overtakes_per_lap', (v) => v.toFixed(2)],
  ['Fallback steps', 'fallback_steps', (v) => String(v)],
];
/** CSV columns: header and value, the `campaign --json` fields by name, the interval's two ends last. */
const CSV_COLUMNS = [
  ...['mode', 'scenarios', 'collision_rate', 'mean_overtake_time_s', 'overtakes_per_lap', 'fallback_steps']
    .map((field) => [field, (row) => row[field]]),
  ['collision_ci95_low_pct', (row) => row.collision_ci95_pct[0]],
  ['collision_ci95_high_pct', (row) => row.collision_ci95_pct[1]],
];

/** One CSV cell: quoted when it holds a separator, quote or line break. */
const csvCell = (v) => {
  const text = v === null || v === undefined ? '' : String(v);
  return /[",\n\r]/.test(text) ? `"${text.replaceAll('"', '""')}"` : text;
};

/**
 * Wires the panel. `trackId()` is the loaded shipped track's id (throws naming the track when
 * it is not a shipped one); `policy()` is `{bytes, name}` of the RL mode's policy or null;
 * `shield()` is the Shield box's horizon in s (0: off), which mode rl runs behind here as in
 * the race (`overtake campaign --shield S`).
 * Returns `{ evaluate({scenarios, opponent, modes}), state() }` for the test hooks.
 */
export function setupEvalPanel($, { trackId, policy, shield }) {
  const el = {
    toggle: $('eval-toggle'), panel: $('eval-panel'), scenarios: $('eval-scenarios'),
    opponent: $('eval-opponent'), modes: $('eval-modes'), run: $('eval-run'), stop: $('eval-stop'),
    csv: $('eval-csv'), progress: $('eval-progress'), status: $('eval-status'), error: $('eval-error'),
    table: $('eval-table'),
  };
  let worker = null;
  let current = null;
  let last = null;

  const { show: showError, clear: clearError } = errorSlot(el.error);

  const state = () => ({
    state: current?.state ?? 'idle',
    done: current?.done ?? 0,
    total: current?.total ?? 0,
    mean_scenario_ms: current?.ms.length ? current.ms.reduce((a, b) => a + b, 0) / current.ms.length : null,
    rows: last?.rows ?? null,
    selector: last?.selector ?? null,
    shield_s: last?.shieldS ?? null,
    error: current?.error ?? null,
  });

  const refresh = () => {
    const s = state();
    el.run.disabled = s.state === 'running';
    el.stop.disabled = s.state !== 'running';
    el.csv.disabled = !last;
    el.progress.max = Math.max(s.total, 1);
    el.progress.value = s.done;
    const parts = [s.state];
    if (s.total) parts.push(`scenario ${s.done} of ${s.total}`);
    if (s.mean_scenario_ms !== null) parts.push(`${(s.mean_scenario_ms / 1000).toFixed(2)} s/scenario`);
    el.status.textContent = parts.join(' · ');
  };

  const showTable = ({ rows, track, opponent, scenarios, selector }) => {
    el.table.replaceChildren();
    const caption = document.createElement('caption');
    const rl = selector ? `, rl: ${selector}` : '';
    caption.textContent = `${track}, opponent ${opponent}, ${scenarios} scenarios per mode, seed ${SEED}${rl}`;
    const head = document.createElement('tr');
    for (const [title] of COLUMNS) {
      const th = document.createElement('th');
      th.scope = 'col';
      th.textContent = title;
      head.append(th);
    }
    const thead = document.createElement('thead');
    thead.append(head);
    const tbody = document.createElement('tbody');
    for (const row of rows) {
      const tr = document.createElement('tr');
      for (const [, field, format] of COLUMNS) {
        const td = document.createElement('td');
        td.textContent = format(row[field]);
        tr.append(td);
      }
      tbody.append(tr);
    }
    el.table.append(caption, thead, tbody);
    el.table.hidden = false;
  };

  const end = (outcome, value) => {
    const settle = current?.settle;
    worker?.terminate();
    worker = null;
    if (!settle) return;
    current.settle = null;
    if (outcome === 'resolve') settle.resolve(value);
    else settle.reject(value);
  };

  /** Runs the campaign; resolves to `{rows}` (the CLI's `--json` rows), rejects naming the fault. */
  const evaluate = ({ scenarios, opponent, modes }) => {
    end('reject', new Error('evaluation was restarted'));
    clearError();
    let track;
    let message;
    const selected = policy();
    const withRl = modes.includes('rl');
    // Only mode rl is shielded; the CLI refuses --shield without it, and so does the worker.
    const horizon = withRl ? shield() : 0;
    const shieldS = horizon > 0 ? horizon : null;
    try {
      track = trackId();
      if (withRl && !selected) throw new Error('modes has rl but no policy is loaded');
      message = { type: 'run', track, scenarios, seed: SEED, opponent, modes,
        policy: withRl ? selected.bytes.slice() : null, policyName: selected?.name ?? '', shieldS };
    } catch (error) {
      showError(error.message);
      current = { state: 'error', done: 0, total: 0, ms: [], error: error.message };
      refresh();
      return Promise.reject(error);
    }
    const promise = new Promise((resolve, reject) => {
      current = { state: 'running', done: 0, total: 0, ms: [], error: null, settle: { resolve, reject } };
    });
    promise.catch(() => {});
    worker = new Worker(new URL('./eval_worker.js', import.meta.url), { type: 'module' });
    worker.onmessage = ({ data }) => {
      if (data.type === 'progress') {
        Object.assign(current, { done: data.done, total: data.total });
        if (data.done > 0) current.ms.push(data.ms);
      } else if (data.type === 'rows') {
        current.state = 'done';
        last = { rows: data.rows, track, opponent, scenarios, modes, selector: data.selector, shieldS };
        showTable(last);
        end('resolve', { rows: data.rows });
      } else if (data.type === 'error') {
        Object.assign(current, { state: 'error', error: data.message });
        showError(`Evaluation failed: ${data.message}`);
        end('reject', new Error(data.message));
      }
      refresh();
    };
    worker.onerror = (event) => worker.onmessage({ data: { type: 'error', message: event.message || 'worker error' } });
    worker.postMessage(message, message.policy ? [message.policy.buffer] : []);
    refresh();
    return promise;
  };

  el.toggle.addEventListener('click', () => {
    el.panel.hidden = !el.panel.hidden;
    el.toggle.setAttribute('aria-expanded', String(!el.panel.hidden));
  });
  el.run.addEventListener('click', () => {
    const modes = [...el.modes.querySelectorAll('input:checked')].map((input) => input.value);
    evaluate({ scenarios: Number(el.scenarios.value), opponent: el.opponent.value, modes });
  });
  el.stop.addEventListener('click', () => {
    if (current) current.state = 'stopped';
    end('reject', new Error('evaluation was stopped'));
    refresh();
  });
  el.csv.addEventListener('click', () => {
    if (!last) return;
    const lines = [CSV_COLUMNS.map(([header]) => header).join(','),
      ...last.rows.map((r) => CSV_COLUMNS.map(([, value]) => csvCell(value(r))).join(','))];
    // A shielded campaign's file says so in its name, as its caption does.
    const shielded = last.shieldS ? `-shield${last.shieldS}` : '';
    download(`${lines.join('\n')}\n`,
      `overtake-campaign-${last.track}-${last.opponent}-${last.scenarios}${shielded}.csv`, 'text/csv');
  });
  refresh();
  return { evaluate, state };
}

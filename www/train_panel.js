// The Train panel: PPO on the training tracks in a module Web Worker (www/train_worker.js), so
// the race keeps animating. Shows progress and live curves, pauses and resumes between
// updates, and hands the trained checkpoint to the RL mode, to a download or takes one from an
// uploaded file. Text goes in through textContent only.
import { drawCurves } from './curves.js';
import { download } from './download.js';
import { errorSlot } from './error_slot.js';

/** Seed of the page's training runs: the CLI's default, so `overtake train` can repeat one. */
const SEED = 1;

/**
 * Wires the panel. `loadPolicy(bytes, name)` is the page's policy loader (→ `{ok, error}`), which
 * reports a failure in the policy panel; `usePolicy(bytes, name)` is the same loader, silent on a
 * failure. Neither touches the current policy when the bytes are bad.
 * Returns `{ train({steps}), state() }` for the test hooks.
 */
export function setupTrainPanel($, { loadPolicy, usePolicy }) {
  const el = {
    toggle: $('train-toggle'), panel: $('train-panel'), steps: $('train-steps'), start: $('train-start'),
    pause: $('train-pause'), stop: $('train-stop'), progress: $('train-progress'), status: $('train-status'),
    curves: $('train-curves'), use: $('train-use'), download: $('train-download'), upload: $('train-upload'),
    error: $('train-error'), message: $('train-message'),
  };
  let worker = null;
  let run = null;
  let nextId = 0;
  const pending = new Map();

  const { show: showError, clear: clearError } = errorSlot(el.error);
  const say = (message) => {
    el.message.textContent = message;
  };

  const mean = (xs) => (xs.length ? xs.reduce((a, b) => a + b, 0) / xs.length : null);
  const state = () => ({
    state: run?.state ?? 'idle',
    updates: run?.logs.length ?? 0,
    env_steps: run?.envSteps ?? 0,
    total_steps: run?.totalSteps ?? 0,
    setup_ms: run?.setupMs ?? null,
    mean_update_ms: mean(run?.updateMs ?? []),
    error: run?.error ?? null,
  });

  const refresh = () => {
    const s = state();
    const active = s.state === 'running' || s.state === 'paused' || s.state === 'starting';
    el.start.disabled = s.state === 'starting';
    el.pause.disabled = !(s.state === 'running' || s.state === 'paused');
    el.pause.textContent = s.state === 'paused' ? 'Resume' : 'Pause';
    el.stop.disabled = !active;
    el.use.disabled = el.download.disabled = s.updates === 0;
    el.progress.max = Math.max(s.total_steps, 1);
    el.progress.value = Math.min(s.env_steps, s.total_steps);
    const last = run?.logs.at(-1);
    const pct = (x) => (x === null || x === undefined ? '—' : `${(100 * x).toFixed(0)} %`);
    const parts = [`${s.state}`, `${s.env_steps} / ${s.total_steps} steps`, `${s.updates} updates`];
    if (s.mean_update_ms !== null) parts.push(`${(s.mean_update_ms / 1000).toFixed(2)} s/update`);
    if (last) {
      const ret = last.recent_return === null ? '—' : last.recent_return.toFixed(2);
      parts.push(`return ${ret}`, `success ${pct(last.success_rate)}`, `collision ${pct(last.collision_rate)}`);
    }
    el.status.textContent = parts.join(' · ');
    drawCurves(el.curves, run?.logs ?? []);
  };

  const finish = (outcome, value) => {
    const settle = run?.settle;
    if (!settle) return;
    run.settle = null;
    if (outcome === 'resolve') settle.resolve(value);
    else settle.reject(value);
  };

  const onMessage = ({ data }) => {
    switch (data.type) {
      case 'ready':
        run.setupMs = data.ms;
        break;
      case 'log': {
        const log = JSON.parse(data.line);
        run.logs.push(log);
        run.envSteps = data.envSteps;
        run.totalSteps = data.totalSteps;
        run.updateMs.push(data.ms);
        break;
      }
      case 'state':
        run.state = data.state;
        if (data.state === 'done') {
          finish('resolve', { updates: run.logs.length, env_steps: run.envSteps, logs: run.logs });
        } else if (data.state === 'stopped') {
          finish('reject', new Error('training was stopped'));
        }
        break;
      case 'checkpoint':
        pending.get(data.id)?.resolve(data);
        pending.delete(data.id);
        break;
      case 'error':
        run.state = 'error';
        run.error = data.message;
        showError(`Training failed: ${data.message}`);
        for (const p of pending.values()) p.reject(new Error(data.message));
        pending.clear();
        finish('reject', new Error(data.message));
        break;
      default:
        break;
    }
    refresh();
  };

  /** Starts a run of `steps` env steps (ending any run before); resolves when it is done. */
  const train = ({ steps }) => {
    worker?.terminate();
    finish('reject', new Error('training was restarted'));
    clearError();
    say('');
    worker = new Worker(new URL('./train_worker.js', import.meta.url), { type: 'module' });
    worker.onmessage = onMessage;
    worker.onerror = (event) => onMessage({ data: { type: 'error', message: event.message || 'worker error' } });
    const promise = new Promise((resolve, reject) => {
      run = { state: 'starting', logs: [], envSteps: 0, totalSteps: steps, updateMs: [], setupMs: null,
        error: null, settle: { resolve, reject } };
    });
    // A caller that only watches the panel need not handle a stop.
    promise.catch(() => {});
    worker.postMessage({ type: 'start', steps, seed: SEED });
    refresh();
    return promise;
  };

  /** The worker's current policy as checkpoint bytes. */
  const checkpoint = () =>
    new Promise((resolve, reject) => {
      if (!worker) return reject(new Error('no training run'));
      const id = (nextId += 1);
      pending.set(id, { resolve, reject });
      worker.postMessage({ type: 'checkpoint', id });
    });

  el.toggle.addEventListener('click', () => {
    el.panel.hidden = !el.panel.hidden;
    el.toggle.setAttribute('aria-expanded', String(!el.panel.hidden));
    if (!el.panel.hidden) refresh();
  });
  el.start.addEventListener('click', () => train({ steps: Number(el.steps.value) }));
  el.pause.addEventListener('click', () => {
    if (!worker || !run) return;
    const resume = run.state === 'paused';
    worker.postMessage({ type: resume ? 'resume' : 'pause' });
  });
  el.stop.addEventListener('click', () => worker?.postMessage({ type: 'stop' }));
  el.use.addEventListener('click', async () => {
    try {
      const { bytes, envSteps } = await checkpoint();
      const name = `trained-${envSteps}-steps.safetensors`;
      const result = loadPolicy(bytes, name);
      if (result.ok) {
        clearError();
        say(`RL mode now uses ${name}`);
      } else showError(result.error);
    } catch (error) {
      showError(error.message ?? String(error));
    }
  });
  el.download.addEventListener('click', async () => {
    try {
      const { bytes, envSteps } = await checkpoint();
      download(bytes, `overtake-trained-${envSteps}-steps.safetensors`, 'application/octet-stream');
    } catch (error) {
      showError(error.message ?? String(error));
    }
  });
  el.upload.addEventListener('change', async (event) => {
    const [file] = event.target.files;
    event.target.value = '';
    if (!file) return;
    const bytes = new Uint8Array(await file.arrayBuffer());
    // A bad upload is reported here, in the panel it came from.
    const result = usePolicy(bytes, file.name);
    if (result.ok) {
      clearError();
      say(`RL mode now uses ${file.name}`);
    } else showError(`Upload rejected, the current policy stays: ${result.error}`);
  });
  new ResizeObserver(() => drawCurves(el.curves, run?.logs ?? [])).observe(el.curves);
  window.matchMedia('(prefers-color-scheme: dark)').addEventListener('change', refresh);
  refresh();
  return { train, state };
}

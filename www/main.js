// Page shell: loads the wasm module, wires the controls to the Sandbox and exposes test hooks.
// All text from files or errors goes through textContent, never innerHTML.
import init, { Sandbox } from './pkg/overtake.js';
import { setupCameraControls } from './camera_controls.js';
import { setupCostPanel } from './cost_panel.js';
import { download } from './download.js';
import { setupEvalPanel } from './eval_panel.js';
import { setupHelp } from './help.js';
import { setupMetricsPanel } from './metrics_panel.js';
import { setupPlannerControls } from './planner_controls.js';
import { SET_COLOURS, setupPolicyPanel } from './policy_panel.js';
import { setupRaceControls } from './race_controls.js';
import { setupShare } from './share.js';
import { setupTimeline } from './timeline.js';
import { setupTrainPanel } from './train_panel.js';

const $ = (id) => document.getElementById(id);
const errorBox = $('error');
const trackSelect = $('track-select');
/** The policies the page ships, by the id a link records (`&policy=careful`): E, the
 * default of mode RL, and run 8's careful fine-tune (README, RL evaluation). */
const SHIPPED_POLICIES = {
  shipped: 'www/policies/overtake-rl.safetensors',
  careful: 'www/policies/overtake-rl-careful.safetensors',
};
/** The shipped policy of mode RL (the page's default mode). */
const POLICY_PATH = SHIPPED_POLICIES.shipped;
/** The lookahead of the Shield box, s (the CLI's `--shield 4`, the horizon the README measured). */
const SHIELD_S = 4;
/** The id of the policy loaded as `name`: a shipped one's, else `local` (trained or uploaded). */
const policyIdOf = (name) => Object.keys(SHIPPED_POLICIES).find((id) => SHIPPED_POLICIES[id] === name) ?? 'local';

function showError(message) {
  errorBox.textContent = message;
  errorBox.hidden = false;
}

function clearError() {
  errorBox.textContent = '';
  errorBox.hidden = true;
}

// The banner lies over the top of the stage, the Train…/Evaluate… buttons included: a click
// dismisses it, so an error never locks the tools away.
errorBox.title = 'Click to dismiss';
errorBox.addEventListener('click', clearError);

async function fetchText(path) {
  const response = await fetch(path);
  if (!response.ok) throw new Error(`${path}: could not be loaded (HTTP ${response.status})`);
  return response.text();
}

async function fetchBytes(path) {
  const response = await fetch(path);
  if (!response.ok) throw new Error(`${path}: could not be loaded (HTTP ${response.status})`);
  return new Uint8Array(await response.arrayBuffer());
}

async function start() {
  await init();
  const sandbox = new Sandbox($('view'));
  let currentFile = null;
  // What the last successful load was labelled (`tracks/<file>` for a shipped track).
  let loadedLabel = null;
  // The RL mode's policy as loaded, for the evaluation worker's rl mode: {bytes, name}.
  let policySource = null;
  // Set once the race controls exist (the first track loads after them).
  let race = null;
  // Set once the track index is read (sharing keeps the address in step with the race).
  let share = null;

  let fraction = 0;
  const render = (f = fraction) => {
    fraction = f;
    sandbox.render(f);
  };
  const updateInfo = () => {
    const lap = sandbox.racelineLapTime();
    const problem = sandbox.racelineProblem();
    const parts = [sandbox.trackName(), `${(sandbox.trackLength() / 1000).toFixed(3)} km`];
    parts.push(problem ? `no raceline: ${problem}` : `raceline lap ${lap.toFixed(2)} s`);
    $('track-info').textContent = parts.join(' · ');
  };

  // Loads track text; on failure shows the error and keeps the track that was drawn.
  const loadTrackText = (label, text) => {
    try {
      sandbox.loadTrack(label, text);
    } catch (error) {
      showError(error.message ?? String(error));
      return false;
    }
    loadedLabel = label;
    clearError();
    updateInfo();
    race?.trackLoaded();
    render(0);
    return true;
  };

  const selectTrack = async (file) => {
    let ok = false;
    try {
      ok = loadTrackText(`tracks/${file}`, await fetchText(`tracks/${file}`));
    } catch (error) {
      showError(error.message);
    }
    if (ok) currentFile = file;
    trackSelect.value = currentFile ?? '';
    return ok;
  };

  const loadFile = async (file) => loadTrackText(file.name, await file.text());

  const dark = window.matchMedia('(prefers-color-scheme: dark)');
  sandbox.setDarkTheme(dark.matches);
  // The history plots read their colours from CSS, so they redraw too (once they exist).
  let redrawPlots = () => {};
  dark.addEventListener('change', (event) => {
    sandbox.setDarkTheme(event.matches);
    render();
    redrawPlots();
  });

  const stage = $('stage');
  const resize = () => {
    sandbox.resize(stage.clientWidth, stage.clientHeight, window.devicePixelRatio || 1);
    render();
  };
  new ResizeObserver(resize).observe(stage);
  resize();

  const showRaceline = $('show-raceline');
  const setShowRaceline = (show) => {
    showRaceline.checked = show;
    sandbox.setShowRaceline(show);
    render();
  };
  showRaceline.addEventListener('change', () => setShowRaceline(showRaceline.checked));

  trackSelect.addEventListener('change', () => selectTrack(trackSelect.value));
  $('track-file').addEventListener('change', async (event) => {
    const [file] = event.target.files;
    if (file) await loadFile(file);
    event.target.value = '';
  });
  stage.addEventListener('dragover', (event) => {
    event.preventDefault();
    stage.classList.add('dragging');
  });
  stage.addEventListener('dragleave', () => stage.classList.remove('dragging'));
  stage.addEventListener('drop', async (event) => {
    event.preventDefault();
    stage.classList.remove('dragging');
    const [file] = event.dataTransfer.files;
    if (file) await loadFile(file);
  });

  const controls = setupPlannerControls(sandbox, render, $);
  setupCameraControls(sandbox, $('view'), render);
  const help = setupHelp($);
  const updateMetrics = setupMetricsPanel($('metrics'));
  const updateCosts = setupCostPanel($('costs'));
  const policyPanel = setupPolicyPanel($('policy'));
  const rlOption = $('mode').querySelector('option[value="rl"]');
  const policyChoice = $('policy-choice');
  const shieldBox = $('shield');
  // The shield's horizon (s) on the wasm side and the box in step (0: off).
  const setShield = (seconds) => {
    sandbox.setShield(seconds);
    shieldBox.checked = seconds > 0;
  };
  const timeline = setupTimeline(sandbox, $, render, {
    pause: () => race?.setPlaying(false),
    playing: () => race?.playing() ?? false,
  });
  redrawPlots = timeline.redraw;
  const showStatus = () => {
    timeline.update();
    updateMetrics(sandbox.raceMetrics(), sandbox.compareMetrics());
    updateCosts(Array.from(sandbox.candidateInfo(sandbox.chosenCandidate())));
    policyPanel.update(sandbox.policyState(), sandbox.policyHistory());
    // In RL mode the sliders follow the set the policy chose for this step.
    if ($('mode').value === 'rl') controls.showWeights();
    const [time, steps, , , v, count, feasible, fallback] = sandbox.carStatus();
    if (steps === undefined) return;
    $('status').textContent =
      `t ${time.toFixed(2)} s · ${(v * 3.6).toFixed(0)} km/h · ${feasible}/${count} feasible` +
      (fallback ? ' · FALLBACK' : '');
    share?.note();
  };
  race = setupRaceControls(sandbox, render, $, showStatus, { show: showError, clear: clearError });

  // Makes checkpoint `bytes` the policy of mode RL (→ `{ok, error}`). On failure nothing
  // changes: a policy loaded before stays, with the mode and the race, and the caller says why.
  const usePolicy = (bytes, name) => {
    try {
      sandbox.loadPolicy(bytes, name);
    } catch (error) {
      return { ok: false, error: error.message ?? String(error) };
    }
    policySource = { bytes: bytes.slice(), name };
    policyPanel.clearError();
    rlOption.disabled = false;
    policyChoice.value = policyIdOf(name);
    showStatus();
    render();
    return { ok: true, error: null };
  };

  // `usePolicy`, saying why it failed in the policy panel (the track banner is cleared by every
  // track load, so the message lives in the panel). Without a policy, RL stays disabled.
  const loadPolicyBytes = (bytes, name) => {
    const result = usePolicy(bytes, name);
    if (!result.ok) {
      policyPanel.showError(
        policySource ? `Policy not loaded, the current one stays: ${result.error}` : `RL mode unavailable: ${result.error}`,
      );
    }
    return result;
  };

  // The policy choice: a shipped policy by id. A file that fails to arrive or to read leaves the
  // loaded policy in place, and the caller's banner alone names it.
  const useShippedPolicy = async (id) => {
    const path = SHIPPED_POLICIES[id];
    if (!path) return { ok: false, error: `\`${id}\` is not a shipped policy (known: ${Object.keys(SHIPPED_POLICIES).join(', ')})` };
    try {
      return usePolicy(await fetchBytes(path), path);
    } catch (error) {
      return { ok: false, error: error.message ?? String(error) };
    }
  };

  // The shipped policy, before the first track, so the default race starts in RL mode.
  let loaded = { ok: false };
  try {
    loaded = loadPolicyBytes(await fetchBytes(POLICY_PATH), POLICY_PATH);
  } catch (error) {
    policyPanel.showError(`RL mode unavailable: ${error.message ?? error}`);
  }
  if (loaded.ok) controls.setMode('rl');
  // Data out: the trace so far, named after the track and the run's digest.
  const traceName = (ext) => `overtake-${sandbox.trackId()}-${sandbox.raceState()?.digest ?? 'none'}.${ext}`;
  $('export-csv').addEventListener('click', () => download(sandbox.traceCsv(), traceName('csv'), 'text/csv'));
  $('export-json').addEventListener('click', () =>
    download(sandbox.traceJson(), traceName('json'), 'application/json'),
  );
  // Compare: a ghost ego in another mode on the same scenario, from the start to this step.
  const compareSelect = $('compare');
  const setCompare = (name) => {
    try {
      sandbox.setCompare(name);
    } catch (error) {
      compareSelect.value = '';
      sandbox.setCompare('');
      showError(error.message ?? String(error));
      return false;
    }
    compareSelect.value = name;
    showStatus();
    render();
    return true;
  };
  compareSelect.addEventListener('change', () => setCompare(compareSelect.value));
  // A mode change re-plans the step: the policy panel shows the new choice at once.
  $('mode').addEventListener('change', showStatus);
  $('weights').addEventListener('input', showStatus);

  const index = JSON.parse(await fetchText('tracks/index.json'));
  for (const entry of index.tracks) {
    const option = document.createElement('option');
    option.value = entry.file;
    option.textContent = entry.name;
    trackSelect.append(option);
  }
  trackSelect.disabled = false;
  await selectTrack(index.tracks[0].file);

  // What a classroom link (`&hide=…`) hides: the controls a teacher wants left alone.
  const GROUPS = {
    track: ['#track-select', 'label[for=track-select]', 'label.file-button'],
    mode: ['#mode', 'label[for=mode]', '#weights', '#policy-choice', 'label[for=policy-choice]', '#shield-label'],
    compare: ['#compare', 'label[for=compare]'],
    scenario: ['#scenario-form'],
  };
  let hiddenGroups = [];
  const hideGroups = (groups) => {
    hiddenGroups = Object.keys(GROUPS).filter((g) => groups.includes(g));
    for (const [group, selectors] of Object.entries(GROUPS)) {
      for (const el of document.querySelectorAll(selectors.join(','))) el.hidden = hiddenGroups.includes(group);
    }
  };
  const showInfeasible = $('show-infeasible');
  const follow = $('follow');
  const setToggle = (box, on, apply) => {
    box.checked = on;
    apply(on);
  };
  share = setupShare({
    sandbox,
    $,
    Sandbox,
    tracks: index.tracks,
    selectTrack,
    controls,
    race,
    banner: { show: showError, clear: clearError },
    policyId: () => policyIdOf(sandbox.policyState()?.name),
    setShield,
    useShippedPolicy,
    shippedPolicies: Object.keys(SHIPPED_POLICIES),
    compare: () => sandbox.compareMode(),
    setCompare,
    view: {
      follow: () => follow.checked,
      infeasible: () => showInfeasible.checked,
      raceline: () => showRaceline.checked,
      hidden: () => hiddenGroups,
      set: (options) => {
        if (options.hide !== undefined) hideGroups(options.hide);
        if (options.follow !== undefined) setToggle(follow, options.follow, (on) => sandbox.setFollow(on));
        if (options.infeasible !== undefined) {
          setToggle(showInfeasible, options.infeasible, (on) => sandbox.setShowInfeasible(on));
        }
        if (options.raceline !== undefined) setShowRaceline(options.raceline);
        render();
      },
    },
  });
  for (const box of [showInfeasible, follow, showRaceline]) box.addEventListener('change', () => share.note());
  // The shield box: on, mode RL's choices are checked SHIELD_S ahead (the race re-plans now).
  shieldBox.addEventListener('change', () => {
    setShield(shieldBox.checked ? SHIELD_S : 0);
    showStatus();
    render();
    share.note();
  });
  // Picking a shipped policy makes it mode RL's and races in RL; one that does not load is named
  // in the banner and the current policy stays.
  policyChoice.addEventListener('change', async () => {
    const id = policyChoice.value;
    const result = await useShippedPolicy(id);
    if (!result.ok) {
      policyChoice.value = policyIdOf(sandbox.policyState()?.name);
      showError(`Policy \`${id}\` not loaded, the current one stays: ${result.error}`);
      return;
    }
    clearError();
    if ($('mode').value !== 'rl') controls.setMode('rl');
    share.note();
  });
  // A shared link: its race replaces the default one; a bad link says why and the default runs.
  if (location.hash.length > 1) {
    try {
      await share.open(location.hash);
    } catch (error) {
      showError(`Link not opened: ${error.message ?? error}`);
    }
  }
  share.note();
  const trainPanel = setupTrainPanel($, { loadPolicy: loadPolicyBytes, usePolicy });
  // The evaluation runs on shipped tracks (embedded in the wasm), named by their file's stem.
  const shippedId = () => {
    const match = /^tracks\/([A-Za-z0-9_-]+)\.json$/.exec(loadedLabel ?? '');
    if (!match || !index.tracks.some((t) => t.file === `${match[1]}.json`)) {
      throw new Error(`track ${loadedLabel ?? '(none)'} is not a shipped track: choose one in the Track list`);
    }
    return match[1];
  };
  const evalPanel = setupEvalPanel($, { trackId: shippedId, policy: () => policySource,
    shield: () => sandbox.policyState().shield_s ?? 0 });

  // Test hooks (used by tests/page): read-only views plus the same actions the controls take.
  window.overtake = {
    track: () => ({
      name: sandbox.trackName(),
      length_m: sandbox.trackLength(),
      file: currentFile,
      raceline_lap_time_s: sandbox.racelineLapTime(),
      raceline_problem: sandbox.racelineProblem(),
    }),
    edgeProbePoints: (count) => Array.from(sandbox.edgeProbePoints(count)),
    racelineProbe: (count) => Array.from(sandbox.racelineProbe(count)),
    selectTrack,
    loadTrackText,
    setShowRaceline,
    setFollow: (on) => {
      $('follow').checked = on;
      sandbox.setFollow(on);
      render();
    },
    pause: () => race.setPlaying(false),
    play: () => race.setPlaying(true),
    stepOnce: () => race.stepOnce(),
    status: () => Array.from(sandbox.carStatus()),
    chosenTrajectory: () => Array.from(sandbox.chosenTrajectory()),
    chosenCandidate: () => sandbox.chosenCandidate(),
    candidateInfo: (i) => Array.from(sandbox.candidateInfo(i)),
    candidatePointPx: (i, k) => Array.from(sandbox.candidatePointPx(i, k)),
    setMode: (name) => {
      controls.setMode(name);
      showStatus();
    },
    setWeights: (values) => {
      controls.setWeights(values);
      showStatus();
    },
    weights: () => Array.from(sandbox.weights()),
    // The RL policy: {name, library, active, selection, probabilities, history, colours,
    // error} (history: the chosen library index per step, -1 outside RL mode).
    policy: () => ({
      ...sandbox.policyState(),
      history: Array.from(sandbox.policyHistory()),
      colours: SET_COLOURS,
      error: $('policy-error').hidden ? null : $('policy-error').textContent,
    }),
    // Loads checkpoint bytes (an array of byte values) as the policy: {ok, error}.
    loadPolicy: (bytes, name = 'policy.safetensors') => loadPolicyBytes(Uint8Array.from(bytes), name),
    // The strip chart's plot area in device px: {x, y, width, height}.
    policyPlotArea: () => policyPanel.plotArea(),
    // The race: {step, time_s, digest} (plus end), the metrics object, the scenario link.
    state: () => sandbox.raceState(),
    metrics: () => sandbox.raceMetrics(),
    link: () => sandbox.scenarioLink(),
    scenario: () => sandbox.scenarioForm(),
    // Promise: resolves to the new state, rejects with the error (message names the field).
    setScenario: (values) => race.setScenario(values),
    // Promise of {digest, collision, overtakes, ...}: the scenario from its start to its end.
    runToEnd: () => race.runToEnd(),
    reset: () => race.reset(),
    setSpeed: (value) => race.setSpeed(value),
    // Sharing: opens a page link (address, hash or bare v1. link) as the page does on load,
    // resolving to the state (rejects naming the field); the address that replays this race
    // (with `at`, the current step).
    openLink: (text) => share.open(text),
    pageLink: (withStep = true) => share.address(withStep ? sandbox.raceState()?.step ?? null : null),
    // The help overlay: whether it is open.
    helpOpen: () => help.isOpen(),
    // Benchmark (scripts/bench-page): wall ms of each of `count` redraws of the current frame.
    renderTimes: (count) => {
      const times = [];
      for (let i = 0; i < count; i += 1) {
        const t0 = performance.now();
        render();
        times.push(performance.now() - t0);
      }
      return times;
    },
    // The view's zoom and pan: [zoom, pan_x, pan_y] (CSS px); back to the fitted view.
    camera: () => Array.from(sandbox.camera()),
    resetCamera: () => {
      sandbox.resetCamera();
      render();
    },
    // Compare: turns the ghost on in mode `name` ('' off): whether it could; its metrics.
    setCompare,
    compareMetrics: () => sandbox.compareMetrics(),
    // CSS-pixel centre [x, y] of the ghost ego as last drawn ([] when off).
    ghostProbe: () => Array.from(sandbox.ghostProbe()),
    // CSS-pixel centres [x0, y0, ...] of the opponents as last drawn.
    opponentProbe: () => Array.from(sandbox.opponentProbe()),
    // CSS-pixel [x, y, r, ...] of the collision markers as last drawn.
    collisionProbe: () => Array.from(sandbox.collisionProbe()),
    // The recorded history: {length, cursor, live} (plus first, last, max frames kept, bytes).
    history: () => timeline.info(),
    // Pauses and shows recorded step `step` (the live end or later: live again); returns
    // {step, time_s, ego: {s, n, v}} of the step shown. Nothing is simulated.
    scrubTo: (step) => timeline.scrubTo(step),
    // The history plots in device px of #history-plot: {x, y, width, height, rows, cursorX}.
    plotsArea: () => timeline.plotsArea(),
    // CSS-pixel [x, y] of the ego as last drawn (live, or at the replayed step).
    egoProbe: () => Array.from(sandbox.egoProbe()),
    // Training in the worker: Promise of {updates, env_steps, logs} once `steps` env steps are
    // done; trainingState() → {state, updates, env_steps, total_steps, setup_ms,
    // mean_update_ms, error}.
    train: ({ steps }) => trainPanel.train({ steps }),
    trainingState: () => trainPanel.state(),
    // The campaign in the worker on the loaded shipped track: Promise of {rows} (the fields of
    // `overtake campaign --json`); evaluationState() → {state, done, total, mean_scenario_ms, ...}.
    evaluate: ({ scenarios, opponent, modes }) => evalPanel.evaluate({ scenarios, opponent, modes }),
    evaluationState: () => evalPanel.state(),
  };
  $('loading').hidden = true;
  window.__ready = true;
}

start().catch((error) => {
  $('loading').textContent = `Overtake could not start: ${error.message ?? error}`;
  console.error(error);
});

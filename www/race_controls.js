// Race controls: the scenario form (opponent kind, start gap, lateral offset, seed) with
// Apply / Reset, and the clock that advances the race: play / pause, single step, speed
// (1×, 4×, as fast as possible), reset, and run-to-end in chunks. Text goes through
// textContent only.

import { STEP_S } from './race_timing.js';

/** Longest a frame may spend stepping at "as fast as possible", ms: keeps ~60 frames/s. */
const MAX_FRAME_MS = 12;
/** Longest a run-to-end chunk steps before yielding to the page, ms. */
const CHUNK_MS = 40;
/** Longest real-time gap one frame may catch up, s (a background tab resumes calmly). */
const MAX_FRAME_GAP_S = 0.25;

/**
 * Wires the race controls to `sandbox`. `render(fraction)` redraws; `onStep()` refreshes the
 * status and metrics; `banner` is `{ show(message), clear() }` for scenario errors.
 */
export function setupRaceControls(sandbox, render, $, onStep, banner) {
  const form = $('scenario-form');
  const fields = { kind: $('opp-kind'), gap: $('opp-gap'), offset: $('opp-offset'), seed: $('seed') };
  const play = $('play');
  const speedSelect = $('speed');
  let playing = true;
  let speed = 1;
  let carried = 0;
  let last = null;
  let busy = false;
  // Counts rebuilds of the race, so a run-to-end notices the race it runs was replaced.
  let generation = 0;

  const over = () => sandbox.stepRace(0);

  const setPlaying = (on) => {
    // Play resumes from the live end: leave a replayed step first.
    if (on && sandbox.historyInfo()?.live === false) {
      sandbox.scrubTo(Infinity);
      onStep();
      render(0);
    }
    playing = on;
    play.textContent = on ? 'Pause' : 'Play';
    last = null;
  };

  const setSpeed = (value) => {
    speed = value === 'max' ? 'max' : Number(value) || 1;
    speedSelect.value = String(speed);
  };

  /** Shows the scenario of the race in the form (after a track load or a rebuild). */
  const fillForm = () => {
    const f = sandbox.scenarioForm();
    if (!f) return;
    fields.kind.value = f.kind;
    fields.gap.value = String(f.gap);
    fields.offset.value = String(f.offset);
    fields.seed.value = f.seed;
  };

  /** The race was replaced: restart the step clock and redraw. */
  const rebuilt = () => {
    generation += 1;
    carried = 0;
    last = null;
    onStep();
    render(0);
  };

  /** Rebuilds the race from the form; on a bad value shows the banner and keeps the race. */
  const applyForm = () => {
    try {
      sandbox.setScenario(fields.kind.value, fields.gap.value, fields.offset.value, fields.seed.value);
    } catch (error) {
      const message = error.message ?? String(error);
      banner.show(`Scenario not applied: ${message}`);
      throw new Error(message);
    }
    banner.clear();
    fillForm();
    rebuilt();
  };

  /** Sets the form to `{kind, gap, offset, seed}` (absent keys keep their value) and applies it. */
  const setScenario = (values = {}) =>
    new Promise((resolve) => {
      for (const key of Object.keys(fields)) {
        if (values[key] !== undefined) fields[key].value = String(values[key]);
      }
      applyForm();
      resolve(sandbox.raceState());
    });

  const reset = () => {
    sandbox.resetRace();
    rebuilt();
  };

  const stepOnce = () => {
    if (busy) return;
    sandbox.step();
    carried = 0;
    onStep();
    render(0);
  };

  /** Steps the race `count` more steps (Infinity: to its end) in chunks, so the page keeps
   * drawing and answering; rejects naming `what` if the race is rebuilt meanwhile. */
  const stepInChunks = async (count, what) => {
    const mine = generation;
    let left = count;
    while (left > 0 && !over()) {
      const start = performance.now();
      while (left > 0 && performance.now() - start < CHUNK_MS) {
        left -= 1;
        if (sandbox.stepRace(1)) break;
      }
      onStep();
      render(0);
      await new Promise((resolve) => setTimeout(resolve, 0));
      if (generation !== mine) throw new Error(`${what} interrupted: the race was rebuilt`);
    }
  };

  /** Runs the current scenario from its start to its end, and leaves the final state on screen
   * (paused). */
  let running = null;
  const runChunks = async () => {
    if (!sandbox.raceState()) throw new Error(`no race on this track: ${sandbox.racelineProblem()}`);
    setPlaying(false);
    reset();
    await stepInChunks(Infinity, 'run to end');
    const state = sandbox.raceState();
    const metrics = sandbox.raceMetrics();
    return { ...state, collision: metrics.collision, overtakes: metrics.overtakes, metrics };
  };
  const runToEnd = () => {
    if (running) return running;
    busy = true;
    running = runChunks().finally(() => {
      busy = false;
      running = null;
    });
    return running;
  };

  /** Steps the race, paused, until step `target` (or its end); resolves to the race state there. */
  const runTo = async (target) => {
    setPlaying(false);
    busy = true;
    try {
      await stepInChunks(target - sandbox.raceState().step, 'run');
    } finally {
      busy = false;
    }
    return sandbox.raceState();
  };

  form.addEventListener('submit', (event) => {
    event.preventDefault();
    try {
      applyForm();
    } catch {
      // The banner already says what is wrong.
    }
  });
  $('reset').addEventListener('click', () => {
    if (!busy) reset();
  });
  speedSelect.addEventListener('change', () => setSpeed(speedSelect.value));
  play.addEventListener('click', () => setPlaying(!playing));
  $('step').addEventListener('click', () => {
    setPlaying(false);
    stepOnce();
  });
  window.addEventListener('keydown', (event) => {
    const typing = event.target.closest?.('input[type=text], input[type=number], textarea, select');
    if (event.code === 'Space' && !typing) {
      event.preventDefault();
      setPlaying(!playing);
    }
  });

  // 1× and 4×: whole steps as simulated time accrues, the cars drawn between two steps by the
  // fraction elapsed. Max: as many steps as fit in a frame's budget. Paused, or during a
  // run-to-end (which draws itself), frames draw nothing.
  const frame = (now) => {
    if (playing && !busy) {
      const gap = last === null ? 0 : Math.min((now - last) / 1000, MAX_FRAME_GAP_S);
      last = now;
      let stepped = false;
      if (speed === 'max') {
        const start = performance.now();
        while (!sandbox.stepRace(1) && performance.now() - start < MAX_FRAME_MS);
        carried = 0;
        stepped = true;
      } else {
        carried += gap * speed;
        const count = Math.floor(carried / STEP_S);
        if (count > 0) {
          carried -= count * STEP_S;
          sandbox.stepRace(count);
          stepped = true;
        }
      }
      if (stepped) onStep();
      if (over()) {
        carried = 0;
        setPlaying(false);
      }
      render(carried / STEP_S);
    }
    requestAnimationFrame(frame);
  };
  requestAnimationFrame(frame);

  return {
    setPlaying,
    playing: () => playing,
    setSpeed,
    stepOnce,
    reset,
    /** A new track (and its default race) was loaded. */
    trackLoaded: () => {
      fillForm();
      rebuilt();
    },
    setScenario,
    runTo,
    runToEnd,
    busy: () => busy,
  };
}

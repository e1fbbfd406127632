// The race's timeline: the scrub bar ("Time") over the recorded history, the Left/Right keys
// that step its cursor while paused, and the history plots kept in step with it. Scrubbing
// replays recorded frames (the Sandbox draws them; nothing is simulated) and pauses the race;
// Play resumes from the live end. Text goes through textContent only.

import { STRIDE, setupHistoryPlots } from './history_plots.js';
import { STEP_S } from './race_timing.js';

/**
 * Wires the scrub bar and the plots to `sandbox`. `render(fraction)` redraws the race view;
 * `clock` is `{ pause(), playing() }` of the race controls. Returns `{ update(), scrubTo(step), info(), plotsArea(), redraw() }`:
 * `update()` after every change of the race (a step, a re-plan, a reset).
 */
export function setupTimeline(sandbox, $, render, clock) {
  const scrub = $('scrub');
  const timeText = $('scrub-time');
  // The series from the oldest kept step on, fetched incrementally (see `sync`).
  let data = [];
  let first = 0;

  const info = () => sandbox.historyInfo();

  /** Brings `data` up to the recorded history: only the steps not fetched yet, plus the last
   * one fetched (a live re-plan re-records its step). A reset or a dropped oldest refetches. */
  const sync = (h) => {
    if (!h) {
      data = [];
      return;
    }
    // At the bound the oldest steps go: drop them here too rather than fetch everything.
    if (h.first > first && h.first < first + data.length / STRIDE) {
      data.splice(0, (h.first - first) * STRIDE);
      first = h.first;
    }
    const fetched = data.length / STRIDE;
    if (h.first !== first || fetched === 0 || first + fetched - 1 > h.last) {
      first = h.first;
      data = Array.from(sandbox.historySeries(first));
      return;
    }
    const from = first + fetched - 1;
    data.length = (from - first) * STRIDE;
    for (const v of sandbox.historySeries(from)) data.push(v);
  };

  const seconds = (step) => `${(step * STEP_S).toFixed(2)} s`;

  /** Shows the history's range and cursor in the bar and redraws the plots. */
  const show = (h) => {
    scrub.disabled = !h;
    $('plots').hidden = !h;
    if (h) {
      scrub.min = String(h.first);
      scrub.max = String(h.last);
      scrub.value = String(h.cursor);
      const where = h.live ? 'live' : `replay · step ${h.cursor}`;
      timeText.textContent = `${seconds(h.cursor)} / ${seconds(h.last)} · ${where}`;
      scrub.setAttribute('aria-valuetext', timeText.textContent);
    } else {
      timeText.textContent = '—';
    }
    plots.draw(data, h);
  };

  /** Pauses and shows recorded `step` (the live end or later: live); returns what is shown. */
  const scrubTo = (step) => {
    clock.pause();
    const shown = sandbox.scrubTo(step);
    render(0);
    show(info());
    return shown;
  };

  const plots = setupHistoryPlots($('plots'), $('history-plot'), scrubTo);

  const update = () => {
    const h = info();
    sync(h);
    show(h);
  };

  scrub.addEventListener('input', () => scrubTo(Number(scrub.value)));
  window.addEventListener('keydown', (event) => {
    if (event.code !== 'ArrowLeft' && event.code !== 'ArrowRight') return;
    // Typing, or a focused control that uses the arrows itself (the sliders, this bar).
    if (event.target.closest?.('input, textarea, select, [contenteditable]')) return;
    const h = info();
    if (!h || clock.playing()) return;
    event.preventDefault();
    scrubTo(h.cursor + (event.code === 'ArrowLeft' ? -1 : 1));
  });

  return {
    update,
    scrubTo,
    info,
    plotsArea: () => plots.area(),
    redraw: () => plots.redraw(),
  };
}

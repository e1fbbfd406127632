// Planner controls: mode and the five log-scale weight sliders, fan toggles, and the hover
// breakdown of a candidate's cost terms. Text goes through textContent only.

export const TERMS = [
  ['rl', 'w_rl', 'raceline'],
  ['v', 'w_v', 'velocity'],
  ['a', 'w_a', 'acceleration'],
  ['pr', 'w_pr', 'proximity'],
  ['c', 'w_c', 'collision'],
];
const CHECKS = ['curvature', 'speed', 'track limits', 'engine', 'gg limit'];
/** Slider range: log10 of the weight. */
const LOG_MIN = -2;
const LOG_MAX = 9;

export const fmt = (x) => (Math.abs(x) >= 1e4 || (Math.abs(x) < 0.01 && x !== 0) ? x.toExponential(1) : x.toPrecision(3));

/** Wires the controls to `sandbox`; `render(fraction)` redraws. Returns the control API. */
export function setupPlannerControls(sandbox, render, $) {
  const sliders = [];
  const weightsBox = $('weights');
  for (const [key, name, title] of TERMS) {
    const label = document.createElement('label');
    label.title = `${title} weight (log scale)`;
    const text = document.createElement('span');
    text.textContent = name;
    const input = document.createElement('input');
    Object.assign(input, { type: 'range', min: LOG_MIN, max: LOG_MAX, step: 0.1, id: `w-${key}` });
    input.setAttribute('aria-label', `${name}, ${title} weight, log10`);
    const out = document.createElement('output');
    out.htmlFor = input.id;
    label.append(text, input, out);
    weightsBox.append(label);
    sliders.push({ input, out });
  }
  const showWeights = () => {
    sandbox.weights().forEach((w, i) => {
      sliders[i].input.value = String(Math.log10(Math.max(w, 10 ** LOG_MIN)));
      sliders[i].out.textContent = fmt(w);
    });
  };
  const mode = $('mode');
  const setMode = (name) => {
    if (name !== 'custom') sandbox.setMode(name);
    mode.value = name;
    showWeights();
    render();
  };
  /** Shows mode `name` as selected without touching the race (it is already in that mode). */
  const showMode = (name) => {
    mode.value = name;
    showWeights();
    render();
  };
  const setWeights = (values) => {
    sandbox.setWeights(Float64Array.from(values));
    mode.value = 'custom';
    showWeights();
    render();
  };
  mode.addEventListener('change', () => setMode(mode.value));
  for (const { input } of sliders) {
    input.addEventListener('input', () => setWeights(sliders.map((s) => 10 ** Number(s.input.value))));
  }
  showWeights();

  $('show-infeasible').addEventListener('change', (e) => {
    sandbox.setShowInfeasible(e.target.checked);
    render();
  });
  $('follow').addEventListener('change', (e) => {
    sandbox.setFollow(e.target.checked);
    render();
  });

  // Hover: the nearest drawn candidate's weighted cost terms.
  const canvas = $('view');
  const tooltip = $('tooltip');
  const describe = (index) => {
    const info = sandbox.candidateInfo(index);
    if (info.length === 0) return '';
    const lines = TERMS.map(([, name], i) => `${name.padEnd(5)} ${fmt(info[i])}`);
    if (info[6] === 1) lines.push(`total ${fmt(info[5])}`);
    else lines.push(`infeasible: ${CHECKS[info[7]]} at point ${info[8]}`);
    if (index === sandbox.chosenCandidate()) lines.unshift('chosen trajectory');
    return lines.join('\n');
  };
  canvas.addEventListener('pointermove', (event) => {
    const index = sandbox.candidateAt(event.offsetX, event.offsetY);
    if (index < 0) {
      tooltip.hidden = true;
      return;
    }
    tooltip.textContent = describe(index);
    tooltip.style.left = `${event.offsetX + 14}px`;
    tooltip.style.top = `${event.offsetY + 14}px`;
    tooltip.hidden = false;
  });
  canvas.addEventListener('pointerleave', () => {
    tooltip.hidden = true;
  });
  return { setMode, showMode, setWeights, showWeights, describe };
}

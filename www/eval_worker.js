// Module Web Worker that runs the Table I campaign (the wasm `Evaluation`) one scenario at a
// time off the main thread, reporting progress after each, so the race keeps animating.
//
// In:  {type: 'run', track, scenarios, seed, opponent, modes, policy, policyName, shieldS}
//      (shieldS: the lookahead shield's horizon in s over mode rl, null or 0 when off)
// Out: {type: 'progress', done, total, ms} | {type: 'rows', rows, selector} | {type: 'error', message}
//      (selector: what drove mode rl, e.g. `overtake-rl.safetensors + shield 4 s`; '' without rl)
import init, { Evaluation } from './pkg/overtake.js';

self.onmessage = async ({ data }) => {
  try {
    if (data.type !== 'run') throw new Error(`eval worker: unknown message type ${JSON.stringify(data.type)}`);
    await init();
    const evaluation = new Evaluation(data.track, data.scenarios, data.seed, data.opponent,
      data.modes.join(','), data.policy ?? new Uint8Array(), data.policyName ?? '', data.shieldS ?? undefined);
    self.postMessage({ type: 'progress', done: 0, total: evaluation.total(), ms: 0 });
    for (;;) {
      const started = performance.now();
      if (!evaluation.runNext()) break;
      self.postMessage({ type: 'progress', done: evaluation.done(), total: evaluation.total(),
        ms: performance.now() - started });
    }
    self.postMessage({ type: 'rows', rows: JSON.parse(evaluation.rows()), selector: evaluation.selectorName() });
  } catch (error) {
    self.postMessage({ type: 'error', message: error?.message ?? String(error) });
  }
};

// Module Web Worker that runs PPO (the wasm `Training`) off the main thread, so the race keeps
// animating while it learns. One update per turn of the loop; between updates it yields to the
// message queue, so pause, resume, stop and checkpoint requests are answered within an update.
//
// In:  {type: 'start', steps, seed} | {type: 'pause'} | {type: 'resume'} | {type: 'stop'}
//      | {type: 'checkpoint', id}
// Out: {type: 'ready', ms} (setups built) | {type: 'log', line, envSteps, totalSteps, ms}
//      | {type: 'state', state} | {type: 'checkpoint', id, bytes} | {type: 'error', message}
import init, { Training } from './pkg/overtake.js';

let training = null;
let paused = false;
let stopped = false;
let looping = false;

const post = (message, transfer = []) => self.postMessage(message, transfer);
const fail = (error) => post({ type: 'error', message: error?.message ?? String(error) });
// A macrotask turn: messages that arrived during the update are handled before the next one.
const yieldToMessages = () => new Promise((resolve) => setTimeout(resolve, 0));

async function loop() {
  if (looping) return;
  looping = true;
  try {
    while (training && !training.done() && !paused && !stopped) {
      const started = performance.now();
      const line = training.update();
      post({ type: 'log', line, envSteps: training.envSteps(), totalSteps: training.totalSteps(),
        ms: performance.now() - started });
      await yieldToMessages();
    }
    if (training) post({ type: 'state', state: stopped ? 'stopped' : training.done() ? 'done' : 'paused' });
  } catch (error) {
    fail(error);
  } finally {
    looping = false;
  }
}

self.onmessage = async ({ data }) => {
  try {
    switch (data.type) {
      case 'start': {
        await init();
        const started = performance.now();
        training = new Training(data.steps, data.seed);
        post({ type: 'ready', ms: performance.now() - started });
        post({ type: 'state', state: 'running' });
        loop();
        break;
      }
      case 'pause':
        paused = true;
        break;
      case 'resume':
        paused = false;
        if (!stopped) {
          post({ type: 'state', state: 'running' });
          loop();
        }
        break;
      case 'stop':
        stopped = true;
        if (!looping && training) post({ type: 'state', state: 'stopped' });
        break;
      case 'checkpoint': {
        if (!training) throw new Error('no training run to save');
        const bytes = training.checkpoint();
        post({ type: 'checkpoint', id: data.id, bytes, envSteps: training.envSteps() }, [bytes.buffer]);
        break;
      }
      default:
        throw new Error(`train worker: unknown message type ${JSON.stringify(data.type)}`);
    }
  } catch (error) {
    fail(error);
  }
};

// @ts-check
// One worker of the Experiment tab's pool: runs whole trials without drawing. Each TRIAL message
// (protocol.js: its config, with the run seed S, and the trial index) runs that trial (seed
// S + trial) with the core's run_trial, as `mpopi run --trials N --seed S` does, and replies
// RESULT (the fields of the CLI's JSON trial line) or ERROR (fatal: the wasm module panicked).
import init, { run_trial, take_panic } from './pkg/mpopi.js';
import { FromExperiment } from './protocol.js';
import { errorText } from './format.js';

/** @typedef {import('./protocol.js').TrialMessage} TrialMessage */
/** @typedef {import('./protocol.js').TrialResult} TrialResult */
/** @typedef {import('./protocol.js').FromExperimentMessage} FromExperimentMessage */

const ready = init();
let dead = false;

/** @param {FromExperimentMessage} msg */
function reply(msg) { self.postMessage(msg); }

self.onmessage = async (/** @type {MessageEvent<TrialMessage>} */ event) => {
  const { job, config, trial } = event.data;
  /** @param {string} error @param {boolean} fatal */
  const fail = (error, fatal) => reply({ type: FromExperiment.ERROR, job, error, fatal });
  try {
    await ready;
  } catch (e) {
    fail(`this browser cannot run the planner: ${errorText(e)}`, true);
    return;
  }
  if (dead) { fail('this worker crashed earlier', true); return; }
  const t0 = performance.now();
  try {
    const result = /** @type {TrialResult} */ (run_trial(config, trial));
    reply({ type: FromExperiment.RESULT, job, result, ms: performance.now() - t0 });
  } catch (e) {
    if (e instanceof WebAssembly.RuntimeError) {
      dead = true;
      let message = null;
      try { message = take_panic(); } catch { /* the instance is gone */ }
      fail(`the planner crashed (wasm panic): ${message || e.message}`, true);
    } else {
      fail(errorText(e), false);
    }
  }
};

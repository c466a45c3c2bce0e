// One worker of the Experiment tab's pool: runs whole trials without drawing. Each message
// { job, config, trial } (config: the Controller's config, see protocol.js, with the run seed S)
// runs trial `trial` (seed S + trial) with the core's run_trial, as `mpopi run --trials N
// --seed S` does, and replies { job, result } (result: the fields of the CLI's JSON trial line)
// or { job, error, fatal } (fatal: the wasm module panicked; the page replaces this worker).
import init, { run_trial, take_panic } from './pkg/mpopi.js';

const ready = init();
let dead = false;

self.onmessage = async (event) => {
  const { job, config, trial } = event.data;
  try {
    await ready;
  } catch (e) {
    self.postMessage({ job, error: `this browser cannot run the planner: ${e && e.message ? e.message : e}`, fatal: true });
    return;
  }
  if (dead) { self.postMessage({ job, error: 'this worker crashed earlier', fatal: true }); return; }
  const t0 = performance.now();
  try {
    const result = run_trial(config, trial);
    self.postMessage({ job, result, ms: performance.now() - t0 });
  } catch (e) {
    if (e instanceof WebAssembly.RuntimeError) {
      dead = true;
      let message = null;
      try { message = take_panic(); } catch { /* the instance is gone */ }
      self.postMessage({ job, error: `the planner crashed (wasm panic): ${message || e.message}`, fatal: true });
    } else {
      self.postMessage({ job, error: e && e.message ? e.message : String(e), fatal: false });
    }
  }
};

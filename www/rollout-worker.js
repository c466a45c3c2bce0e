// @ts-check
// One rollout worker of a side's pool (pool.js): a RolloutWorker, the core's replica of the
// side's world, that replays the side's world log and rolls out the pieces of batches it is
// sent. A MuJoCo robot's replica steps this worker's own simulator (mujoco-sim.js, loaded at
// init). Messages: { type: 'init', config } → { type: 'ready' } or { type: 'error' };
// { type: 'roll', job, log, controls, horizon, record } → { type: 'rolled', job, costs,
// penalised, traces, ms: the time the replay and rollouts took here } (transferred) or { type: 'error', job, message }.
import init, * as wasm from './pkg/mpopi.js';
import { errorText } from './format.js';
import { installCore, world } from './core.js';

const ready = init().then(() => installCore(wasm));
/** @type {wasm.RolloutWorker|null} */
let replica = null;

// One message at a time, in order.
let queue = Promise.resolve();
self.onmessage = (/** @type {MessageEvent<any>} */ event) => { queue = queue.then(() => handle(event.data)); };

/** @param {any} msg */
async function handle(msg) {
  try {
    await ready;
    if (msg.type === 'init') {
      if (replica) replica.free();
      const env = msg.config.env;
      if (world(env).needs_mujoco) {
        const { installMujoco, PAGE_MUJOCO_JS } = await import('./mujoco-sim.js');
        await installMujoco(PAGE_MUJOCO_JS, (name) => wasm.mujoco_model_xml(name), [env]);
      }
      replica = new wasm.RolloutWorker(msg.config);
      self.postMessage({ type: 'ready' });
    } else if (msg.type === 'roll') {
      if (!replica) throw new Error('no world yet (init first)');
      const t0 = performance.now();
      replica.apply(msg.log);
      const r = /** @type {{ costs: Float64Array, penalised: Uint8Array, traces: Float32Array }} */ (replica.roll_out(msg.controls, msg.horizon, msg.record));
      const ms = performance.now() - t0;
      self.postMessage({ type: 'rolled', job: msg.job, costs: r.costs, penalised: r.penalised, traces: r.traces, ms },
        { transfer: [r.costs.buffer, r.penalised.buffer, r.traces.buffer] });
    } else if (msg.type === 'throw') {
      throw new Error(msg.message); // test hook: a worker that fails
    }
  } catch (e) {
    let message = errorText(e);
    if (e instanceof WebAssembly.RuntimeError) {
      try { message = `wasm panic: ${wasm.take_panic() || e.message}`; } catch { /* the instance is gone */ }
    }
    self.postMessage({ type: 'error', job: msg.job ?? null, message });
  }
}

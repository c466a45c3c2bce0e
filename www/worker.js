// @ts-check
// One controller's module worker: owns the wasm Controller (environment + planner), steps it
// at the requested pace and posts frames as transferred typed arrays. Protocol: protocol.js.
import init, * as wasm from './pkg/mpopi.js';
import { ToWorker, FromWorker, DEFAULT_TRACE_CAP, transferables } from './protocol.js';
import { installCore, world } from './core.js';
import { errorText } from './format.js';
import { RolloutPool } from './pool.js';

/** @typedef {import('./protocol.js').SideId} SideId */
/** @typedef {import('./protocol.js').ToWorkerMessage} ToWorkerMessage */
/** @typedef {import('./protocol.js').FromWorkerBody} FromWorkerBody */
/** @typedef {import('./protocol.js').FrameBody} FrameBody */
/** @typedef {import('./protocol.js').ControllerApi} ControllerApi */
/** @typedef {import('./protocol.js').ControllerInfo} ControllerInfo */
/** @typedef {import('./protocol.js').Iteration} Iteration */
/** @typedef {import('./mujoco-worker.js').MujocoExtras} MujocoExtras */

// The module uses 128-bit wasm SIMD (every current browser has it); an engine without it cannot
// compile the module, and the page then shows this message instead of a race.
const ready = init().then(() => installCore(wasm)).catch((e) => {
  throw new Error(`this browser cannot run the planner: its WebAssembly needs 128-bit SIMD `
    + `(Chrome/Edge 91+, Firefox 89+, Safari 16.4+, node 16.4+). ${errorText(e)}`);
});

/** @type {SideId} */
let id = 'a';
let epoch = 0;        // of the last INIT, echoed in every message (frames of a replaced controller are dropped)
let seq = 0;          // of the last RUN/PAUSE/STEP, echoed in STATE (stale STATEs are dropped)
/** @type {ControllerApi|null} the wasm Controller, or a MuJoCo replay */
let ctl = null;
let dead = false;     // the module panicked: refuse everything
let running = false;
let speed = 1;
let limit = Infinity;
let until = Infinity;
let cap = DEFAULT_TRACE_CAP;
let paceS = 0.1;      // real-time pace: wall seconds per control step at speed 1 (INIT's pace_s)
/** @type {MujocoExtras|null} a MuJoCo scenario's extras (mujoco-worker.js, loaded only then) */
let mujoco = null;
/** @type {RolloutPool|null} the rollout workers of this side (pool.js), when INIT asks for more than one */
let pool = null;
let nextAt = 0;
let scheduled = false;

// Zero-delay scheduling between steps (setTimeout would clamp to 4 ms); messages from the main
// thread are handled between two steps.
const channel = new MessageChannel();
// A step runs in the same queue as the messages, so none is handled while the planner is mid-step
// (a pooled step awaits its rollout workers).
channel.port1.onmessage = () => { scheduled = false; queue = queue.then(tick); };
/** @param {number} delayMs */
function schedule(delayMs) {
  if (scheduled) return;
  scheduled = true;
  if (delayMs > 1) setTimeout(() => channel.port2.postMessage(0), delayMs);
  else channel.port2.postMessage(0);
}

/** @param {FromWorkerBody} msg @param {Transferable[]} transfer */
function post(msg, transfer = []) { self.postMessage({ id, epoch, ...msg }, { transfer }); }

/** @param {unknown} e */
function fail(e, extra = {}) {
  if (e instanceof PoolError) {
    dead = true;
    running = false;
    post({ type: FromWorker.ERROR, fatal: true, message: e.message });
  } else if (e instanceof WebAssembly.RuntimeError) {
    let message = null;
    try { message = wasm.take_panic(); } catch { /* the instance is gone */ }
    dead = true;
    running = false;
    post({ type: FromWorker.ERROR, fatal: true, message: `the planner crashed (wasm panic): ${message || e.message}` });
  } else {
    post({ type: FromWorker.ERROR, fatal: false, message: errorText(e), ...extra });
  }
}

function sendState() {
  post({ type: FromWorker.STATE, seq, running, done: ctl ? ctl.done() : false, steps: ctl ? ctl.steps() : 0 });
}

/** @param {ControllerApi} c @param {number} msPerStep */
function frame(c, msPerStep) {
  const t0 = performance.now();
  const n = c.iterations();
  /** @type {FrameBody} */
  const msg = {
    type: FromWorker.FRAME,
    step: c.steps(),
    digest: c.digest(),
    stats: c.stats(),
    state: c.state(),
    planned: c.planned(),
    iteration: n > 0 ? /** @type {Iteration} */ (c.iteration(n - 1, cap)) : null,
    msPerStep,
    msFrame: 0,
    batches: n > 0 ? /** @type {import('./protocol.js').Batches|null} */ (c.batches()) : null,
  };
  if (mujoco) msg.bodies = mujoco.bodies(msg.state);
  if (pool) msg.pool = { ...pool.rule.stats };
  msg.msFrame = performance.now() - t0;
  post(msg, transferables(msg));
}

/** The rollout pool failed (at INIT, or mid-step, where the planner cannot go on): the side
 *  stops, and the message says where. */
class PoolError extends Error {}

/** @param {ControllerApi} c */
async function stepOnce(c) {
  post({ type: FromWorker.PLANNING, step: c.steps() + 1 });
  const t0 = performance.now();
  if (pool) {
    await pool.step(/** @type {import('./pool.js').PooledController} */ (/** @type {unknown} */ (c))).catch((e) => {
      throw e instanceof WebAssembly.RuntimeError ? e : new PoolError(`${errorText(e)}: this side stopped mid-step (press Reset)`);
    });
  } else {
    c.step();
  }
  if (c.settings_changed()) post({ type: FromWorker.INFO, info: c.info() });
  frame(c, performance.now() - t0);
}

async function tick() {
  if (!running || !ctl || dead) return;
  if (ctl.done() || ctl.steps() >= until) {
    running = false;
    sendState();
    return;
  }
  if (ctl.steps() >= limit) return; // resumed by LIMIT
  const now = performance.now();
  if (nextAt === 0) nextAt = now;
  if (Number.isFinite(speed) && now < nextAt - 1) {
    schedule(nextAt - now);
    return;
  }
  try {
    await stepOnce(ctl);
    if (Number.isFinite(speed)) {
      // Keep to the ideal timeline (so timer slop and one slow step are caught up), but never
      // build up more than two periods of debt.
      const period = (1000 * paceS) / speed;
      nextAt = Math.max(nextAt + period, performance.now() - 2 * period);
    }
  } catch (e) {
    running = false;
    fail(e);
    sendState();
    return;
  }
  schedule(0);
}

/** The rollout workers this side plans with, as INIT asks (`pool`) and the run allows: a replay
 *  plans nothing, and a time budget stops between chunks, so both run here alone.
 *  @param {import('./protocol.js').InitMessage} msg @param {ControllerInfo} info @returns {import('./protocol.js').PoolInfo} */
function poolSize(msg, info) {
  const asked = Math.max(1, msg.pool ?? 1);
  if (asked === 1) return { size: 1, asked, why: 'one worker asked' };
  if (info.replay) return { size: 1, asked, why: 'replay' };
  if (info.time_budget_ms != null) return { size: 1, asked, why: 'time budget' };
  return { size: asked, asked, why: '' };
}

// One message at a time, in order (INIT of a MuJoCo scenario awaits the simulator's loading).
let queue = Promise.resolve();
self.onmessage = (/** @type {MessageEvent<ToWorkerMessage>} */ event) => { queue = queue.then(() => handle(event.data)); };

/** @param {ToWorkerMessage} msg */
async function handle(msg) {
  await ready;
  if (dead) return; // the page was told once (ERROR fatal) and replaces this worker at Reset
  try {
    switch (msg.type) {
      case ToWorker.INIT: {
        id = msg.id;
        epoch = msg.epoch;
        paceS = msg.pace_s;
        running = false;
        if (ctl) { ctl.free(); ctl = null; }
        if (pool) { pool.close(); pool = null; }
        mujoco = null;
        if (world(msg.config.env).needs_mujoco) {
          mujoco = await (await import('./mujoco-worker.js')).makeMujocoController(msg.config);
          ctl = mujoco.ctl;
        } else {
          ctl = new wasm.Controller(msg.config);
        }
        const info = /** @type {ControllerInfo} */ (ctl.info());
        info.pool = poolSize(msg, info);
        if (info.pool.size > 1) {
          pool = new RolloutPool(info.pool.size, msg.config);
          await pool.ready.catch((e) => { throw new PoolError(`${errorText(e)}: this side could not start its rollout workers (press Reset)`); });
        }
        post({ type: FromWorker.READY, info: mujoco ? mujoco.info(info) : info });
        frame(ctl, 0);
        break;
      }
      case ToWorker.RUN:
        seq = msg.seq;
        if (!ctl) break;
        speed = msg.speed;
        limit = msg.limit;
        until = msg.until;
        if (!running) {
          running = true;
          nextAt = 0;
          sendState();
        }
        schedule(0);
        break;
      case ToWorker.PAUSE:
        seq = msg.seq;
        running = false;
        sendState();
        break;
      case ToWorker.STEP:
        seq = msg.seq;
        running = false;
        if (ctl && !ctl.done()) await stepOnce(ctl);
        sendState();
        break;
      case ToWorker.LIMIT:
        limit = msg.limit;
        if (running) schedule(0);
        break;
      case ToWorker.SPEED:
        speed = msg.speed;
        nextAt = 0;
        break;
      case ToWorker.SET:
        cap = Math.max(1, msg.cap | 0);
        break;
      case ToWorker.INSPECT: {
        if (!ctl || ctl.iterations() === 0) {
          post({ type: FromWorker.INSPECTION, step: ctl ? ctl.steps() : 0, iterations: [] });
          break;
        }
        /** @type {FromWorkerBody} */
        const out = { type: FromWorker.INSPECTION, step: ctl.steps(), iterations: ctl.inspect(msg.cap), planTerms: ctl.plan_terms() };
        post(out, transferables(out));
        break;
      }
      case ToWorker.REPLAN: {
        if (!ctl) break;
        /** @type {FromWorkerBody} */
        const out = { type: FromWorker.REPLANNED, step: ctl.steps(), result: /** @type {import('./protocol.js').Replan} */ (ctl.replan(msg.planner, msg.cap)) };
        post(out, transferables(out));
        break;
      }
      case ToWorker.LENS: {
        if (!ctl) break;
        const step = ctl.steps();
        /** @type {FromWorkerBody} */
        let out;
        try {
          const range = msg.range ? Float64Array.from(msg.range) : undefined;
          out = { type: FromWorker.LENS, step, lens: /** @type {import('./protocol.js').Lens} */ (ctl.lens(msg.plane, msg.cells, range)) };
        } catch (e) {
          out = { type: FromWorker.LENS, step, lens: null, error: errorText(e) };
        }
        post(out, transferables(out));
        break;
      }
      case ToWorker.LENS_PAIR: {
        if (!ctl) break;
        const step = ctl.steps();
        /** @type {FromWorkerBody} */
        let out;
        try {
          out = { type: FromWorker.LENS_PAIR, step, pair: /** @type {any} */ (ctl.lens_pair(msg.planner, msg.cells)) };
        } catch (e) {
          out = { type: FromWorker.LENS_PAIR, step, pair: null, error: errorText(e) };
        }
        post(out, transferables(out));
        break;
      }
      case ToWorker.COVARIANCE: {
        if (!ctl) break;
        const images = [];
        for (let i = 0; i < ctl.iterations(); i++) images.push(/** @type {import('./protocol.js').CovarianceImage} */ (ctl.correlation(i, msg.size)));
        /** @type {FromWorkerBody} */
        const out = { type: FromWorker.COVARIANCE, step: ctl.steps(), images };
        post(out, transferables(out));
        break;
      }
      case ToWorker.CHANGE:
        if (!ctl) break;
        try { ctl.change(msg.step, msg.assignment); } catch (e) { fail(e, { scope: 'change' }); }
        break;
      case ToWorker.DISTURB:
        if (ctl) ctl.disturb(msg.step, msg.value);
        break;
      case ToWorker.PANIC:
        wasm.trigger_panic_for_test(msg.message);
        break;
      case ToWorker.POOL_FAULT:
        if (!pool) break;
        if (msg.how === 'terminate') pool.kill(msg.index);
        else pool.sabotage(msg.index);
        break;
      default:
        post({ type: FromWorker.ERROR, fatal: false, message: `unknown message type '${/** @type {{ type: string }} */ (msg).type}'` });
    }
  } catch (e) {
    fail(e);
  }
}

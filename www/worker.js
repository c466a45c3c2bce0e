// One controller's module worker: owns the wasm Controller (environment + planner), steps it
// at the requested pace and posts frames as transferred typed arrays. Protocol: protocol.js.
import init, { Controller, take_panic, trigger_panic_for_test } from './pkg/mpopi.js';
import { ToWorker, FromWorker, CONTROL_PERIOD_S, DEFAULT_TRACE_CAP, transferables } from './protocol.js';

// The module uses 128-bit wasm SIMD (every current browser has it); an engine without it cannot
// compile the module, and the page then shows this message instead of a race.
const ready = init().catch((e) => {
  throw new Error(`this browser cannot run the planner: its WebAssembly needs 128-bit SIMD `
    + `(Chrome/Edge 91+, Firefox 89+, Safari 16.4+, node 16.4+). ${e && e.message ? e.message : e}`);
});

let id = '?';
let epoch = 0;        // of the last INIT, echoed in every message (frames of a replaced controller are dropped)
let seq = 0;          // of the last RUN/PAUSE/STEP, echoed in STATE (stale STATEs are dropped)
let ctl = null;       // the wasm Controller
let dead = false;     // the module panicked: refuse everything
let running = false;
let speed = 1;
let limit = Infinity;
let until = Infinity;
let cap = DEFAULT_TRACE_CAP;
let periodS = CONTROL_PERIOD_S; // real-time pace: seconds per control step (MuJoCo: 0.05)
let mujoco = null;    // a MuJoCo scenario's extras (mujoco-worker.js, loaded only then), or null
let nextAt = 0;
let scheduled = false;

// Zero-delay scheduling between steps (setTimeout would clamp to 4 ms); messages from the main
// thread are handled between two steps.
const channel = new MessageChannel();
channel.port1.onmessage = () => { scheduled = false; tick(); };
function schedule(delayMs) {
  if (scheduled) return;
  scheduled = true;
  if (delayMs > 1) setTimeout(() => channel.port2.postMessage(0), delayMs);
  else channel.port2.postMessage(0);
}

function post(msg, transfer = []) { self.postMessage({ id, epoch, ...msg }, transfer); }

function fail(e, extra = {}) {
  if (e instanceof WebAssembly.RuntimeError) {
    let message = null;
    try { message = take_panic(); } catch { /* the instance is gone */ }
    dead = true;
    running = false;
    post({ type: FromWorker.ERROR, fatal: true, message: `the planner crashed (wasm panic): ${message || e.message}` });
  } else {
    post({ type: FromWorker.ERROR, fatal: false, message: e && e.message ? e.message : String(e), ...extra });
  }
}

function sendState() {
  post({ type: FromWorker.STATE, seq, running, done: ctl ? ctl.done() : false, steps: ctl ? ctl.steps() : 0 });
}

function frame(msPerStep) {
  const t0 = performance.now();
  const n = ctl.iterations();
  const msg = {
    type: FromWorker.FRAME,
    step: ctl.steps(),
    digest: ctl.digest(),
    stats: ctl.stats(),
    state: ctl.state(),
    planned: ctl.planned(),
    iteration: n > 0 ? ctl.iteration(n - 1, cap) : null,
    msPerStep,
  };
  if (mujoco) msg.bodies = mujoco.bodies(msg.state);
  msg.msFrame = performance.now() - t0;
  post(msg, mujoco ? [...transferables(msg), msg.bodies.buffer] : transferables(msg));
}

function stepOnce() {
  post({ type: FromWorker.PLANNING, step: ctl.steps() + 1 });
  const t0 = performance.now();
  ctl.step();
  if (ctl.settings_changed()) post({ type: FromWorker.INFO, info: ctl.info() });
  frame(performance.now() - t0);
}

function tick() {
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
    stepOnce();
    if (Number.isFinite(speed)) {
      // Keep to the ideal timeline (so timer slop and one slow step are caught up), but never
      // build up more than two periods of debt.
      const period = (1000 * periodS) / speed;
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

// One message at a time, in order (INIT of a MuJoCo scenario awaits the simulator's loading).
let queue = Promise.resolve();
self.onmessage = (event) => { queue = queue.then(() => handle(event.data)); };

async function handle(msg) {
  await ready;
  if (dead) return; // the page was told once (ERROR fatal) and replaces this worker at Reset
  try {
    switch (msg.type) {
      case ToWorker.INIT: {
        id = msg.id || id;
        epoch = msg.epoch ?? epoch;
        running = false;
        if (ctl) { ctl.free(); ctl = null; }
        mujoco = null;
        const { env } = msg.config || {};
        if (env === 'half-cheetah' || env === 'ant') {
          mujoco = await (await import('./mujoco-worker.js')).makeMujocoController(msg.config);
          ctl = mujoco.ctl;
        } else {
          ctl = new Controller(msg.config);
        }
        const info = mujoco ? mujoco.info(ctl.info()) : ctl.info();
        periodS = mujoco ? info.control_period_s : CONTROL_PERIOD_S;
        post({ type: FromWorker.READY, info });
        frame(0);
        break;
      }
      case ToWorker.RUN:
        seq = msg.seq ?? seq;
        if (!ctl) break;
        speed = msg.speed ?? 1;
        limit = msg.limit ?? Infinity;
        until = msg.until ?? Infinity;
        if (!running) {
          running = true;
          nextAt = 0;
          sendState();
        }
        schedule(0);
        break;
      case ToWorker.PAUSE:
        seq = msg.seq ?? seq;
        running = false;
        sendState();
        break;
      case ToWorker.STEP:
        seq = msg.seq ?? seq;
        running = false;
        if (ctl && !ctl.done()) stepOnce();
        sendState();
        break;
      case ToWorker.LIMIT:
        limit = msg.limit ?? Infinity;
        if (running) schedule(0);
        break;
      case ToWorker.SPEED:
        speed = msg.speed ?? 1;
        nextAt = 0;
        break;
      case ToWorker.SET:
        if (msg.cap != null) cap = Math.max(1, msg.cap | 0);
        break;
      case ToWorker.INSPECT: {
        if (!ctl || ctl.iterations() === 0) {
          post({ type: FromWorker.INSPECTION, step: ctl ? ctl.steps() : 0, iterations: [] });
          break;
        }
        const out = { type: FromWorker.INSPECTION, step: ctl.steps(), iterations: ctl.inspect(msg.cap ?? cap), planTerms: ctl.plan_terms() };
        post(out, transferables(out));
        break;
      }
      case ToWorker.REPLAN: {
        if (!ctl) break;
        const out = { type: FromWorker.REPLANNED, step: ctl.steps(), result: ctl.replan(msg.planner, msg.cap ?? cap) };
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
        trigger_panic_for_test(msg.message || 'test panic');
        break;
      default:
        post({ type: FromWorker.ERROR, fatal: false, message: `unknown message type '${msg.type}'` });
    }
  } catch (e) {
    fail(e);
  }
}

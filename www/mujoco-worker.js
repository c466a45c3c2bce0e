// @ts-check
// The worker's side of a MuJoCo scenario (loaded by worker.js only when one is chosen): loads
// MuJoCo's wasm build (vendor/mujoco_wasm.js, copied there by scripts/build-web.sh) and the
// robot's model, then builds either the live wasm Controller (the Rust planner drives the JS
// simulator of mujoco-sim.js) or, with `config.replay`, a ReplayController that plays a committed
// native run (www/data/ENV-METHOD-seedS.json, made by examples/mujoco-replay.rs) at the same
// pace and through the same view. Both add to the protocol: info.geoms (geomInfo) and
// frame.bodies (the geom poses of the frame's qpos).
import { Controller, mujoco_model_xml } from './pkg/mpopi.js';
import { installMujoco, geomInfo, geomPoses, PAGE_MUJOCO_JS } from './mujoco-sim.js';
import { StatLayout } from './protocol.js';

/** @typedef {import('./protocol.js').ControllerApi} ControllerApi */
/** @typedef {import('./protocol.js').ControllerInfo} ControllerInfo */
/** @typedef {import('./protocol.js').Config} Config */
/** @typedef {import('./protocol.js').StatName} StatName */
/**
 * A committed native run (www/data/ENV-METHOD-seedS.json): its settings, digest, and per step
 * the reward and qpos.
 * @typedef {{ seed: number, mujoco: string, digest: string, steps: number, dt: number, nq: number,
 *   samples: number, ais_iterations: number, reward: number[], qpos: number[] }} NativeRun
 */
/**
 * The controller of a MuJoCo config and what the worker adds to READY (info.geoms) and FRAME
 * (bodies: the geom poses of a qpos).
 * @typedef {{ ctl: ControllerApi, info: (info: ControllerInfo) => ControllerInfo, bodies: (state: Float32Array) => Float32Array }} MujocoExtras
 */

/** A committed native run played back step by step (no planner: JS only counts steps).
 *  @implements {ControllerApi} */
class ReplayController {
  /** @param {Controller} ctl @param {NativeRun} run */
  constructor(ctl, run) {
    this.ctl = ctl; // the live Controller of the same settings, for info() only
    this.run = run;
    this.t = 0;
    /** @type {ControllerInfo} */
    const info = ctl.info();
    this.layout = new StatLayout(info.stat_names, info.env);
    this.dt = run.dt;
    this.total = 0;
  }
  /** @returns {ControllerInfo} */
  info() {
    /** @type {ControllerInfo} */
    const info = this.ctl.info();
    info.replay = { seed: this.run.seed, mujoco: this.run.mujoco, digest: this.run.digest, steps: this.run.steps };
    info.label = `${info.label} (replay)`;
    return info;
  }
  steps() { return this.t; }
  done() { return this.t >= this.run.steps; }
  digest() { return `${this.run.digest} (native, ${this.run.steps} steps)`; }
  step() {
    if (this.done()) throw new Error('the replay is over: press Reset to start again');
    this.total += this.run.reward[this.t];
    this.t += 1;
    return this.run.reward[this.t - 1];
  }
  /** @param {number} t */
  qposAt(t) { const n = this.run.nq; return this.run.qpos.slice(t * n, (t + 1) * n); }
  state() { return Float32Array.from(this.qposAt(this.t)); }
  stats() {
    const out = new Float64Array(this.layout.names.length).fill(NaN);
    /** @param {StatName} k @param {number} v */
    const set = (k, v) => { out[this.layout.at(k)] = v; };
    const t = this.t, x = this.qposAt(t)[0];
    set('steps', t); set('time_s', t * this.dt);
    set('reward', t ? this.run.reward[t - 1] : 0); set('total_reward', this.total);
    set('done', this.done() ? 1 : 0); set('success', 1);
    set('samples', this.run.samples); set('ais_iterations', this.run.ais_iterations);
    set('speed', t ? (x - this.qposAt(t - 1)[0]) / this.dt : 0); set('position', x); set('kick', 0);
    return out;
  }
  planned() { return new Float32Array(0); }
  iterations() { return 0; }
  /** @returns {object} */
  iteration() { throw new Error('a replay has no AIS iterations: choose the live scenario to look inside a step'); }
  inspect() { return []; }
  disturb() { throw new Error('a replay of a native run cannot be pushed: choose the live scenario'); }
  settings_changed() { return false; }
  plan_terms() { return new Float64Array(0); }
  /** @returns {object} */
  replan() { throw new Error('a replay has nothing to re-plan: choose the live scenario'); }
  /** @returns {object} */
  batches() { throw new Error('a replay has no batches: choose the live scenario'); }
  /** @returns {object} */
  lens() { throw new Error('a replay has no batches to see through the lens: choose the live scenario'); }
  /** @returns {object} */
  lens_pair() { throw new Error('a replay has no batches to see through the lens: choose the live scenario'); }
  /** @returns {object} */
  correlation() { throw new Error('a replay has no proposal to show: choose the live scenario'); }
  change() { throw new Error('a replay of a native run cannot change its settings: choose the live scenario'); }
  free() { this.ctl.free(); }
}

/** The controller of a MuJoCo config and the extras the worker adds to READY and FRAME.
 *  @param {Config} config @returns {Promise<MujocoExtras>} */
export async function makeMujocoController(config) {
  const env = config.env;
  await installMujoco(PAGE_MUJOCO_JS, (name) => mujoco_model_xml(name), [env]);
  const live = new Controller(config);
  /** @type {ControllerApi} */
  let ctl = live;
  if (config.replay) {
    const file = `./data/${env}-${config.planner.method}-seed${config.seed}.json`;
    const res = await fetch(new URL(file, import.meta.url));
    if (!res.ok) {
      live.free();
      throw new Error(`no native replay for ${env} with ${config.planner.method}, seed ${config.seed} (${file}: ${res.status}); choose the live scenario`);
    }
    /** @type {NativeRun} */
    const run = await res.json();
    /** @type {ControllerInfo} */
    const info = live.info();
    if (run.samples !== info.samples || run.ais_iterations !== info.ais_iterations) {
      live.free();
      throw new Error(`the native replay ${file} ran K ${run.samples} × L ${run.ais_iterations}, not these settings`);
    }
    ctl = new ReplayController(live, run);
  }
  const geoms = geomInfo(env);
  return {
    ctl,
    info: (info) => Object.assign(info, { geoms }),
    bodies: (state) => geomPoses(env, state),
  };
}

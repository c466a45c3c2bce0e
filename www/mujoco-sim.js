// @ts-check
// The MuJoCo simulator the Rust core drives (src/wasm/mujoco.rs), over the official WebAssembly
// build (npm mujoco-js 0.0.7 = MuJoCo 3.3.8). It keeps no state of the world: the core passes
// MuJoCo's full integration state (mj_getState, mjSTATE_INTEGRATION) into every call, and each
// call loads it into a scratch MjData, steps FRAME_SKIP substeps per control and writes back
// what the reward needs. Functions the core imports live on globalThis.mpopiMujoco.
//
//   const sim = await installMujoco(specifier, xmlOf, ['half-cheetah']);
//   // specifier: where mujoco_wasm.js is (import() resolves it from this file);
//   // xmlOf(name): the model XML (the core's mujoco_model_xml).

/** @typedef {import('./types/mujoco-js.js').MujocoModule} MujocoModule */
/** @typedef {import('./types/mujoco-js.js').MjModel} MjModel */
/** @typedef {import('./types/mujoco-js.js').MjData} MjData */
/** @typedef {import('./types/mujoco-js.js').DoubleBuffer} DoubleBuffer */
/**
 * One robot: its model, a scratch MjData for stepping and one for drawing, reused buffers.
 * @typedef {{ name: string, model: MjModel, data: MjData, view: MjData, nstate: number, torso: number,
 *   buffer: DoubleBuffer, spec: number, nq: number, nv: number, nu: number,
 *   v?: { qpos: Float64Array, qvel: Float64Array, ctrl: Float64Array, xpos: Float64Array } }} Sim
 */

export const ROBOTS = ['half-cheetah', 'ant']; // index = the core's robot id (Robot::ALL)
export const FRAME_SKIP = 5;
export const READING_LEN = 6; // qpos[0], finite (1/0), qpos[2], torso x, y, z
/** Where the page's workers load MuJoCo from (scripts/build-web.sh copies it there; resolved
 *  from this file, as installMujoco's specifier is). */
export const PAGE_MUJOCO_JS = './vendor/mujoco_wasm.js';

/** @type {MujocoModule|null} */
let mujoco = null;
/** @type {Sim[]} */
const sims = [];
let simMs = 0; // wall time spent inside step and rollout calls (simTimeMs), for the benchmark

/** The loaded module (installMujoco first). */
function mj() {
  if (!mujoco) throw new Error('MuJoCo is not loaded (installMujoco)');
  return mujoco;
}

/** @param {MujocoModule} mj @param {string} name @param {string} xml @param {number} spec @returns {Sim} */
function makeSim(mj, name, xml, spec) {
  const path = `/mpopi/${name}.xml`;
  mj.FS.writeFile(path, xml);
  const model = mj.MjModel.loadFromXML(path);
  const data = new mj.MjData(model);
  const view = new mj.MjData(model);
  const nstate = mj.mj_stateSize(model, spec);
  const torso = mj.mj_name2id(model, mj.mjtObj.mjOBJ_BODY.value, 'torso');
  const buffer = new mj.DoubleBuffer(nstate);
  return { name, model, data, view, nstate, torso, buffer, spec, nq: model.nq, nv: model.nv, nu: model.nu };
}

/** Typed-array views of `data` (made again if the MuJoCo heap grew and detached them). @param {Sim} sim */
function views(sim) {
  if (!sim.v || sim.v.qpos.buffer.byteLength === 0) {
    const d = sim.data;
    sim.v = { qpos: d.qpos, qvel: d.qvel, ctrl: d.ctrl, xpos: d.xpos };
  }
  return sim.v;
}

/** Writes the reading of the scratch data's state into out[at .. at + READING_LEN].
 *  @param {Sim} sim @param {Float64Array} out @param {number} at */
function read(sim, out, at) {
  const { qpos, qvel, xpos } = views(sim);
  let finite = true;
  for (let i = 0; i < sim.nq; i++) if (!Number.isFinite(qpos[i])) finite = false;
  for (let i = 0; i < sim.nv; i++) if (!Number.isFinite(qvel[i])) finite = false;
  const t = 3 * sim.torso;
  out[at] = qpos[0];
  out[at + 1] = finite ? 1 : 0;
  out[at + 2] = qpos[2];
  out[at + 3] = xpos[t];
  out[at + 4] = xpos[t + 1];
  out[at + 5] = xpos[t + 2];
}

/** @param {number} robot */
function simOf(robot) {
  const sim = sims[robot];
  if (!sim) throw new Error(`the ${ROBOTS[robot] ?? `robot ${robot}`} model is not loaded (installMujoco)`);
  return sim;
}

/** @param {Sim} sim @param {Float64Array} state */
function saveState(sim, state) {
  mj().mj_getState(sim.model, sim.data, sim.buffer, sim.spec);
  state.set(sim.buffer.GetView());
}

/** @param {Sim} sim @param {Float64Array} ctrlSource @param {number} at */
function advance(sim, ctrlSource, at) {
  const { ctrl } = views(sim);
  for (let j = 0; j < sim.nu; j++) ctrl[j] = ctrlSource[at + j];
  for (let s = 0; s < FRAME_SKIP; s++) mj().mj_step(sim.model, sim.data);
}

/** The functions src/wasm/mujoco.rs imports (js_namespace = mpopiMujoco). */
const api = {
  /** @param {number} robot @param {Float64Array} out */
  dims(robot, out) {
    const sim = simOf(robot);
    out[0] = sim.nstate;
    out[1] = sim.nq;
    out[2] = sim.nv;
    out[3] = sim.model.opt.timestep;
  },
  /** @param {number} robot @param {Float64Array} state @param {Float64Array} reading */
  reset(robot, state, reading) {
    const sim = simOf(robot);
    mj().mj_resetData(sim.model, sim.data);
    mj().mj_forward(sim.model, sim.data);
    saveState(sim, state);
    read(sim, reading, 0);
  },
  /** @param {number} robot @param {Float64Array} state @param {Float64Array} ctrl @param {Float64Array} reading */
  step(robot, state, ctrl, reading) {
    const t0 = performance.now();
    const sim = simOf(robot);
    mj().mj_setState(sim.model, sim.data, state, sim.spec);
    advance(sim, ctrl, 0);
    saveState(sim, state);
    read(sim, reading, 0);
    simMs += performance.now() - t0;
  },
  /** @param {number} robot @param {Float64Array} state @param {Float64Array} controls @param {number} horizon @param {Float64Array} out */
  rollout(robot, state, controls, horizon, out) {
    const t0 = performance.now();
    const sim = simOf(robot);
    const samples = controls.length / (horizon * sim.nu);
    for (let k = 0; k < samples; k++) {
      mj().mj_setState(sim.model, sim.data, state, sim.spec);
      for (let t = 0; t < horizon; t++) {
        advance(sim, controls, (k * horizon + t) * sim.nu);
        read(sim, out, (k * horizon + t) * READING_LEN);
      }
    }
    simMs += performance.now() - t0;
  },
};

/** Milliseconds spent inside the simulator's step and rollout calls so far (the rest of a
 *  planner step is the core's work and the crossings). */
export function simTimeMs() { return simMs; }

/** Loads MuJoCo (once) and the models of `robots`, and installs globalThis.mpopiMujoco.
 *  @param {string} specifier @param {(name: string) => string} xmlOf */
export async function installMujoco(specifier, xmlOf, robots = ROBOTS) {
  if (!mujoco) {
    const { default: load } = /** @type {{ default: import('./types/mujoco-js.js').LoadMujoco }} */ (await import(specifier));
    mujoco = await load();
    mujoco.FS.mkdir('/mpopi');
    mujoco.FS.mount(mujoco.MEMFS, { root: '.' }, '/mpopi');
  }
  const m = mujoco;
  const spec = m.mjtState.mjSTATE_INTEGRATION.value;
  for (const name of robots) {
    const id = ROBOTS.indexOf(name);
    if (id < 0) throw new Error(`unknown robot '${name}' (expected ${ROBOTS.join(' or ')})`);
    if (!sims[id]) sims[id] = makeSim(m, name, xmlOf(name), spec);
  }
  /** @type {any} */ (globalThis).mpopiMujoco = api;
  return { mujoco: m, sims, api };
}

/** The static drawing facts of `name`: per geom its type (MuJoCo's mjtGeom), size (3) and rgba
 *  (4), as the model sizes them, and which limb it belongs to: `limb`, the index of the body
 *  hanging from the root body (the torso) whose chain holds it (-1: the torso's own geoms, e.g.
 *  HalfCheetah's head), and `back`, 1 for a geom of a limb attached behind the torso's centre
 *  (its mean rest position lies at negative x in the torso's frame; the robots face +x).
 *  @param {string} name @returns {import('./protocol.js').Geoms} */
export function geomInfo(name) {
  const sim = simOf(ROBOTS.indexOf(name));
  const m = sim.model;
  const parent = Array.from(m.body_parentid), bodyOf = Array.from(m.geom_bodyid);
  const root = sim.torso;
  /** The child of the root body that `b` descends from, or -1 (the root itself, or the world). @param {number} b */
  const limbBody = (b) => {
    while (b > 0 && parent[b] !== root) b = parent[b];
    return b > 0 ? b : -1;
  };
  const bodies = [...new Set(bodyOf.map(limbBody).filter((b) => b >= 0))].sort((x, y) => x - y);
  const limb = Int32Array.from(bodyOf, (b) => bodies.indexOf(limbBody(b)));
  // Rest pose (qpos0): where each limb's geoms sit relative to the torso, along the torso's x.
  const d = sim.view;
  const q = d.qpos, q0 = m.qpos0;
  for (let i = 0; i < sim.nq; i++) q[i] = q0[i];
  mj().mj_kinematics(m, d);
  const pos = d.geom_xpos, xpos = d.xpos, xmat = d.xmat;
  const ax = [xmat[9 * root], xmat[9 * root + 3], xmat[9 * root + 6]]; // the torso's x axis in the world
  const offset = bodies.map(() => ({ sum: 0, n: 0 }));
  for (let g = 0; g < m.ngeom; g++) {
    if (limb[g] < 0) continue;
    let dx = 0;
    for (let i = 0; i < 3; i++) dx += (pos[3 * g + i] - xpos[3 * root + i]) * ax[i];
    offset[limb[g]].sum += dx;
    offset[limb[g]].n += 1;
  }
  const back = Uint8Array.from(limb, (l) => (l >= 0 && offset[l].sum / offset[l].n < 0 ? 1 : 0));
  return {
    ngeom: m.ngeom,
    type: Int32Array.from(m.geom_type),
    size: Float32Array.from(m.geom_size),
    rgba: Float32Array.from(m.geom_rgba),
    limb,
    back,
  };
}

/** Geom poses of robot `name` at generalised positions `qpos` (mj_kinematics on a drawing
 *  MjData): Float32Array ngeom × 12 = position (3) then the rotation matrix (9, row-major).
 *  @param {string} name @param {ArrayLike<number>} qpos */
export function geomPoses(name, qpos) {
  const sim = simOf(ROBOTS.indexOf(name));
  const d = sim.view;
  const q = d.qpos;
  for (let i = 0; i < sim.nq; i++) q[i] = qpos[i];
  mj().mj_kinematics(sim.model, d);
  const pos = d.geom_xpos;
  const mat = d.geom_xmat;
  const n = sim.model.ngeom;
  const out = new Float32Array(12 * n);
  for (let g = 0; g < n; g++) {
    for (let i = 0; i < 3; i++) out[12 * g + i] = pos[3 * g + i];
    for (let i = 0; i < 9; i++) out[12 * g + 3 + i] = mat[9 * g + i];
  }
  return out;
}

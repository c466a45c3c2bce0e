// How far the page's MuJoCo (mujoco-js 0.0.7 = 3.3.8 wasm) and the CLI's (3.3.7 native) part on
// whole planned runs: runs the page's Controller (www/pkg, the worker's code path) for the same
// settings and seed as a native run written by examples/mujoco-replay.rs, and compares the
// rewards step by step. When the native file holds its actions (mujoco-replay ... actions), the
// same actions are also replayed open loop on one wasm MjData (HalfCheetah's reward), which
// separates the simulators' own drift from what the planner makes of it. Prints one JSON line
// per run (docs/mujoco-drift.md holds the figures).
//   node scripts/mujoco-drift.mjs [--open-loop-only] www/data/half-cheetah-mppi-seed1.json [...]
import { readFileSync } from 'node:fs';
import init, { Controller, mujoco_model_xml } from '../www/pkg/mpopi.js';
import { installMujoco } from '../www/mujoco-sim.js';

await init({ module_or_path: readFileSync(new URL('../www/pkg/mpopi_bg.wasm', import.meta.url)) });
const { mujoco } = await installMujoco('../node_modules/mujoco-js/dist/mujoco_wasm.js', mujoco_model_xml);

/** HalfCheetah-v4 rewards of `actions` (m per step) on one MjData from the reset state. */
function openLoop(actions, m) {
  mujoco.FS.writeFile('/mpopi/drift.xml', mujoco_model_xml('half-cheetah'));
  const model = mujoco.MjModel.loadFromXML('/mpopi/drift.xml');
  const data = new mujoco.MjData(model);
  mujoco.mj_forward(model, data);
  const rewards = [];
  for (let t = 0; t < actions.length / m; t++) {
    const before = data.qpos[0];
    let ctrlCost = 0;
    for (let j = 0; j < m; j++) { data.ctrl[j] = actions[t * m + j]; ctrlCost += actions[t * m + j] * actions[t * m + j]; }
    for (let i = 0; i < 5; i++) mujoco.mj_step(model, data);
    rewards.push((data.qpos[0] - before) / (model.opt.timestep * 5) - 0.1 * ctrlCost);
  }
  return rewards;
}

const openOnly = process.argv.includes('--open-loop-only');
for (const file of process.argv.slice(2).filter((a) => a !== '--open-loop-only')) {
  const native = JSON.parse(readFileSync(file, 'utf8'));
  const ctl = new Controller({
    env: native.env, seed: native.seed, max_steps: native.steps,
    planner: { method: native.planner, samples: native.samples, ais_iterations: native.ais_iterations },
  });
  const S = Object.fromEntries(ctl.info().stat_names.map((n, i) => [n, i]));
  const rewards = [];
  const t0 = performance.now();
  while (!ctl.done() && !openOnly) { ctl.step(); rewards.push(ctl.stats()[S.reward]); }
  const seconds = (performance.now() - t0) / 1000;
  const diff = rewards.map((r, i) => Math.abs(r - native.reward[i]));
  const first = (pred, d = diff) => { const i = d.findIndex(pred); return i < 0 ? null : i + 1; };
  const sum = (a) => a.reduce((s, v) => s + v, 0);
  let open = null;
  if (native.actions && native.env === 'half-cheetah') {
    const r = openLoop(native.actions, native.actions.length / native.steps);
    const d = r.map((v, i) => Math.abs(v - native.reward[i]));
    open = {
      first_step_reward_differs: first((x) => x !== 0, d), first_step_reward_differs_1e_6: first((x) => x > 1e-6, d),
      max_step_difference: Math.max(...d), max_step_difference_first_50: Math.max(...d.slice(0, 50)),
      total_difference: sum(r) - native.total_reward,
    };
  }
  console.log(JSON.stringify({
    env: native.env, planner: native.planner, samples: native.samples, ais_iterations: native.ais_iterations, seed: native.seed,
    steps: rewards.length, wasm_digest: ctl.digest(), native_digest: native.digest,
    first_step_reward_differs: first((d) => d !== 0),
    first_step_reward_differs_1e_6: first((d) => d > 1e-6),
    first_step_reward_differs_1e_2: first((d) => d > 1e-2),
    wasm_total: sum(rewards), native_total: native.total_reward, total_difference: sum(rewards) - native.total_reward,
    open_loop: open, wasm_seconds: seconds, wasm_rewards: rewards,
  }));
  ctl.free();
}

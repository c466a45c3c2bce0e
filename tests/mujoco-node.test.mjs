// The page's MuJoCo path in node: the core's planner (www/pkg, as built by scripts/build-web.sh)
// driving the JS simulator of www/mujoco-sim.js over npm mujoco-js (MuJoCo 3.3.8 wasm).
//   node --test tests/mujoco-node.test.mjs      (after bash scripts/build-web.sh)
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import init, { Controller, mujoco_model_xml, mujoco_rollout_check } from '../www/pkg/mpopi.js';
import { installMujoco } from '../www/mujoco-sim.js';

await init({ module_or_path: readFileSync(new URL('../www/pkg/mpopi_bg.wasm', import.meta.url)) });
const { mujoco } = await installMujoco('../node_modules/mujoco-js/dist/mujoco_wasm.js', mujoco_model_xml);

/** A small HalfCheetah race side (CE 16×3, T = 12) for `steps` control steps. */
function run(seed, steps, method = 'ce', disturb = null) {
  const ctl = new Controller({
    env: 'half-cheetah', seed, max_steps: steps, disturb,
    planner: { method, samples: 16, ais_iterations: method === 'mppi' ? 1 : 3, horizon: 12 },
  });
  const S = Object.fromEntries(ctl.info().stat_names.map((n, i) => [n, i]));
  const actions = [], rewards = [], digests = [];
  while (!ctl.done()) {
    ctl.step();
    actions.push(Array.from(ctl.action()));
    rewards.push(ctl.stats()[S.reward]);
    digests.push(ctl.digest());
  }
  const out = { actions, rewards, digests, iterations: ctl.iterations(), info: ctl.info() };
  ctl.free();
  return out;
}

test('a batch of rollouts equals stepping clones of the world, to the bit', () => {
  assert.equal(mujoco_rollout_check('half-cheetah', 20, 25, 7), 0);
  assert.equal(mujoco_rollout_check('ant', 8, 15, 7), 0);
});

test('a seeded run in the JS simulator replays to the bit (same digest twice), another seed differs', () => {
  const a = run(1, 6), b = run(1, 6), c = run(2, 6);
  assert.equal(a.digests.length, 6);
  assert.deepEqual(a.digests, b.digests);
  assert.notEqual(a.digests[5], c.digests[5]);
  assert.equal(a.iterations, 3);
  assert.equal(a.info.env, 'half-cheetah');
  assert.equal(a.info.control_period_s, 0.05);
});

test('a push before step 2 changes the run from there on, and the pushed run replays', () => {
  const calm = run(4, 4, 'mppi'), pushed = run(4, 4, 'mppi', '2:kick:3'), again = run(4, 4, 'mppi', '2:kick:3');
  assert.deepEqual(pushed.digests, again.digests);
  assert.deepEqual(pushed.digests.slice(0, 2), calm.digests.slice(0, 2));
  assert.notEqual(pushed.digests[2], calm.digests[2]);
  // Shoved back by 3 m/s: the step after the push moves the cheetah slower than the calm run's.
  assert.ok(pushed.rewards[2] < calm.rewards[2] - 1, `${pushed.rewards[2]} vs ${calm.rewards[2]}`);
});

test('the rewards the core saw equal one MjData stepped straight through with the same actions', () => {
  const { actions, rewards } = run(3, 8, 'mppi');
  // The reference: gymnasium's HalfCheetah-v4 step on one MjData, no state copied in between.
  mujoco.FS.writeFile('/mpopi/check.xml', mujoco_model_xml('half-cheetah'));
  const model = mujoco.MjModel.loadFromXML('/mpopi/check.xml');
  const data = new mujoco.MjData(model);
  mujoco.mj_forward(model, data);
  actions.forEach((a, t) => {
    const before = data.qpos[0];
    a.forEach((v, j) => { data.ctrl[j] = v; });
    for (let i = 0; i < 5; i++) mujoco.mj_step(model, data);
    const ctrlCost = 0.1 * a.reduce((s, v) => s + v * v, 0);
    const reward = (data.qpos[0] - before) / (model.opt.timestep * 5) - ctrlCost;
    assert.equal(Object.is(reward, rewards[t]), true, `step ${t + 1}: ${reward} vs ${rewards[t]}`);
  });
  data.delete();
  model.delete();
});

test('a MuJoCo config with bad settings or an unknown robot fails with a readable message', () => {
  assert.throws(() => new Controller({ env: 'half-cheetah', seed: 1, planner: { method: 'ce', samples: 0 } }), /samples/);
  assert.throws(() => new Controller({ env: 'hopper', seed: 1, planner: { method: 'ce' } }), /invalid env: got "hopper", expected one of: .*half-cheetah, ant/);
});

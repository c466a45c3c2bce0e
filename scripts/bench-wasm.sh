#!/usr/bin/env bash
# The car workloads of `mpopi bench`, timed inside the page's wasm module (simd128) in node, one
# thread, with the batched (SIMD lanes) and the reference (clone and step) rollouts; then the
# page's MuJoCo planner steps (HalfCheetah, Table II's MPPI 250 and CE 50x5) beside a bare loop of
# the same number of mj_step calls in the same MuJoCo wasm build (npm mujoco-js 0.0.7), and the
# time spent inside the simulator's calls (the same controls: what the rest costs).
#   scripts/bench-wasm.sh [--quick]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build-web.sh >/dev/null
STEPS=30
[ "${1:-}" = "--quick" ] && STEPS=5
node --input-type=module -e "
import { readFileSync } from 'node:fs';
import init, { bench_car, bench_mujoco, mujoco_model_xml } from './www/pkg/mpopi.js';
import { installMujoco, simTimeMs } from './www/mujoco-sim.js';
await init({ module_or_path: readFileSync('./www/pkg/mpopi_bg.wasm') });
const steps = $STEPS;
console.log('mpopi wasm bench (node ' + process.version + ', simd128, one thread): median ms per control step over ' + steps + ' steps');
console.log('workload'.padEnd(22) + 'planner'.padEnd(10) + 'K x L'.padStart(9) + 'batched'.padStart(10) + 'reference'.padStart(11) + 'speedup'.padStart(9));
const rows = [[1, 'mppi', 1125, 1], [1, 'mppi', 1000, 1], [1, 'ce', 200, 5], [1, 'cma', 200, 5],
              [4, 'mppi', 1500, 1], [4, 'mppi', 1000, 1], [4, 'ce', 200, 5], [4, 'mu-sigma', 200, 5], [4, 'cma', 200, 5]];
for (const [cars, method, k, l] of rows) {
  const batched = bench_car(cars, method, k, l, steps, false);
  const reference = bench_car(cars, method, k, l, steps, true);
  console.log(('car racing, ' + cars + ' car(s)').padEnd(22) + method.padEnd(10) + (k + 'x' + l).padStart(9) +
    batched.toFixed(2).padStart(10) + reference.toFixed(2).padStart(11) + ((reference / batched).toFixed(2) + 'x').padStart(9));
}
const { mujoco } = await installMujoco('../node_modules/mujoco-js/dist/mujoco_wasm.js', mujoco_model_xml, ['half-cheetah']);
mujoco.FS.writeFile('/mpopi/bench.xml', mujoco_model_xml('half-cheetah'));
const model = mujoco.MjModel.loadFromXML('/mpopi/bench.xml');
const data = new mujoco.MjData(model);
/** Milliseconds of n mj_step calls on one MjData, controls sin(0.01 i + j) changed every 5. */
function bare(n) {
  mujoco.mj_resetData(model, data);
  mujoco.mj_forward(model, data);
  const ctrl = data.ctrl;
  const t0 = performance.now();
  for (let i = 0; i < n; i++) {
    if (i % 5 === 0) for (let j = 0; j < model.nu; j++) ctrl[j] = Math.sin(0.01 * i + j);
    mujoco.mj_step(model, data);
  }
  return performance.now() - t0;
}
const mjSteps = Math.max(2, Math.min(steps, 5));
console.log('');
console.log('MuJoCo HalfCheetah (mujoco-js 0.0.7 = 3.3.8 wasm, T = 50): mean ms per control step (plan and step) over its first ' + mjSteps + ' steps, recording off');
console.log('(in sim: ms per step inside the JS simulator calls; overhead: planner / in sim; bare loop: as many mj_step calls with controls sin(0.01 i + j))');
console.log('planner'.padEnd(10) + 'K x L'.padStart(9) + 'planner'.padStart(10) + 'in sim'.padStart(9) + 'mj_steps'.padStart(10) + 'bare loop'.padStart(11) + 'overhead'.padStart(10) + 'steps/s'.padStart(9));
for (const [method, k, l] of [['mppi', 250, 1], ['ce', 50, 5]]) {
  const sim0 = simTimeMs();
  const ms = bench_mujoco('half-cheetah', method, k, l, mjSteps);
  const inSim = (simTimeMs() - sim0) / mjSteps;
  const n = k * l * 50 * 5 + 5; // every rollout's substeps and the real step
  const loop = Math.min(bare(n), bare(n));
  console.log(method.padEnd(10) + (k + 'x' + l).padStart(9) + ms.toFixed(1).padStart(10) + inSim.toFixed(1).padStart(9) + String(n).padStart(10) + loop.toFixed(1).padStart(11) +
    ((ms / inSim).toFixed(2) + 'x').padStart(10) + (1000 / ms).toFixed(2).padStart(9));
}
"

#!/usr/bin/env bash
# The car workloads of `mpopi bench`, timed inside the page's wasm module (simd128) in node, one
# thread, with the batched (SIMD lanes) and the reference (clone and step) rollouts.
#   scripts/bench-wasm.sh [--quick]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build-web.sh >/dev/null
STEPS=30
[ "${1:-}" = "--quick" ] && STEPS=5
node --input-type=module -e "
import { readFileSync } from 'node:fs';
import init, { bench_car } from './www/pkg/mpopi.js';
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
"

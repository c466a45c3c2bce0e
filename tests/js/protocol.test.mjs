// @ts-check
// The protocol's stat names against the core: every controller's stats start with RUN_STATS and
// go on with its world's own (worlds()), whose names are WORLD_STATS; a name a layout lacks throws.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { wasm } from './load-core.mjs';
import { RUN_STATS, WORLD_STATS, StatLayout, transferables } from '../../www/protocol.js';
import { worlds } from '../../www/core.js';
import { statLayout } from '../../www/worlds.js';

test('RUN_STATS, then the world\'s stats, are every controller\'s stat_names', () => {
  for (const w of worlds().filter((x) => !x.needs_mujoco)) {
    const ctl = new wasm.Controller({ env: w.name, seed: '1', planner: { method: 'ce', samples: 10, ais_iterations: 2, horizon: 3 } });
    const names = ctl.info().stat_names;
    assert.deepEqual(names, [...RUN_STATS, ...w.stats.map((s) => s.name)], w.name);
    assert.equal(ctl.stats().length, names.length, w.name);
    assert.deepEqual(statLayout(w).names, names, w.name);
    ctl.free();
  }
});

test('WORLD_STATS are the names of every world\'s own stats, and no others', () => {
  const core = new Set(worlds().flatMap((w) => w.stats.map((s) => s.name)));
  assert.deepEqual([...new Set(WORLD_STATS)].sort(), [...core].sort());
  for (const name of RUN_STATS) assert.ok(!core.has(name), `${name} is a run stat, not a world's`);
});

test('a stat the layout lacks fails loudly, naming the world and its stats', () => {
  const layout = new StatLayout(['steps', 'position', 'velocity'], 'mountain-car');
  assert.equal(layout.get([3, 0.5, 0.01], 'position'), 0.5);
  assert.equal(layout.has('laps'), false);
  assert.throws(() => layout.get([3, 0.5, 0.01], 'laps'), /mountain-car has no stat 'laps' \(its stats: steps, position, velocity\)/);
});

test('transferables lists every typed array of a frame, an inspection and a re-plan', () => {
  const it = () => ({ index: 0, count: 1, final: true, samples: 1, kept: 1, thinned: false, ess: 1, minCost: 0, selected: 0, selectedTotal: 0, elites: 0,
    sample: new Uint32Array(1), traces: new Float32Array(2), info: new Float32Array(4), weights: new Float32Array(1), mean: new Float32Array(2), terms: new Float64Array(2), cost: new Float64Array(1) });
  const frame = { type: /** @type {const} */ ('frame'), step: 1, digest: '', msPerStep: 0, msFrame: 0, stats: new Float64Array(1), state: new Float32Array(1), planned: new Float32Array(1), iteration: it(), bodies: new Float32Array(12), batches: null };
  assert.equal(transferables(frame).length, 4 + 7);
  const batches = { samples: new Float64Array(2), best: new Float64Array(2), median: new Float64Array(2), clean: new Float64Array(2), costs: new Float64Array(8) };
  assert.equal(transferables({ ...frame, batches }).length, 4 + 7 + 5);
  assert.equal(transferables({ type: 'inspection', step: 1, iterations: [it(), it()], planTerms: new Float64Array(1) }).length, 1 + 14);
  const result = { step: 1, label: '', method: 'ce', samples: 1, ais_iterations: 1, horizon: 1, iterations: [it()], planned: new Float32Array(1), planTerms: new Float64Array(1) };
  assert.equal(transferables({ type: 'replanned', step: 1, result }).length, 2 + 7);
  assert.equal(transferables({ type: 'planning', step: 1 }).length, 0);
});

// @ts-check
// The page's per-world presentation (www/worlds.js's table of the modules under www/worlds/)
// against the core's tables: every world has one (generic where the page has no entry), every
// module under www/worlds/ is registered in the table, every summary row, chart and HUD text
// reads only stats its world has, with a real controller's frame, and the Experiment tab's rows
// read only fields the core's trials have.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { wasm } from './load-core.mjs';
import { worlds, world } from '../../www/core.js';
import { presentation, checkPresentations, offeredWorlds, statLayout, DRAWN_VIEWS } from '../../www/worlds.js';
import { StatLayout } from '../../www/protocol.js';
import fs from 'node:fs';

test('every presentation runs against the core\'s tables', () => {
  assert.doesNotThrow(checkPresentations);
});

test('every world module under www/worlds/ is registered in worlds.js', () => {
  const table = fs.readFileSync(new URL('../../www/worlds.js', import.meta.url), 'utf8');
  const modules = fs.readdirSync(new URL('../../www/worlds/', import.meta.url)).filter((f) => f.endsWith('.js') && f !== 'common.js');
  assert.ok(modules.length >= 5);
  for (const f of modules) assert.match(table, new RegExp(`from '\\./worlds/${f.replace('.', '\\.')}'`), `worlds.js imports worlds/${f}`);
});

test('the offered worlds are those the page draws, the 2-D lesson among them', () => {
  assert.deepEqual(offeredWorlds().map((w) => w.name), worlds().filter((w) => DRAWN_VIEWS.includes(w.view)).map((w) => w.name));
  assert.ok(offeredWorlds().some((w) => w.name === 'car-racing'));
  const valley = world('valley');
  assert.equal(valley.view, 'plane');
  assert.ok(offeredWorlds().includes(valley), 'the page draws the plane (plane-view.js)');
  const p = presentation('valley');
  for (const s of ['to_go', 'off_floor']) assert.ok(p.charts.some((c) => c.stat === s), `a chart of ${s}`);
  assert.equal(p.pace_s, 1, 'one hop a second at ×1');
});

test('every row, chart and HUD text reads a real frame of its world', () => {
  for (const w of worlds().filter((x) => !x.needs_mujoco)) {
    const ctl = new wasm.Controller({ env: w.name, seed: '1', planner: { method: 'ce', samples: 10, ais_iterations: 2, horizon: 4 } });
    ctl.step();
    const info = ctl.info(), stats = ctl.stats();
    const layout = new StatLayout(info.stat_names, w.name);
    /** @param {import('../../www/protocol.js').StatName} name */
    const v = (name) => layout.get(stats, name);
    const page = presentation(w.name);
    for (const row of page.summary) {
      const text = row.text({ v, info, msEma: 2, rolloutsPerSecond: 100, digest: ctl.digest() });
      assert.equal(typeof text, 'string', `${w.name} ${row.label}`);
      assert.ok(!text.includes('undefined'), `${w.name} ${row.label}: ${text}`);
    }
    // Every chart reads a stat of the world's frames, or (clean) the frames' batches.
    for (const chart of page.charts) assert.ok(chart.stat === 'clean' ? ctl.batches() !== null : layout.has(chart.stat), `${w.name} chart ${chart.stat}`);
    assert.match(page.over(v), /over|goal|out of time/, w.name);
    assert.match(page.clock(v('time_s')), /\d/, w.name);
    ctl.free();
  }
});

test('the Experiment tab reads only fields the core\'s trials have', () => {
  for (const w of worlds().filter((x) => !x.needs_mujoco)) {
    const config = { env: w.name, seed: '1', ...(w.max_steps_settable ? { max_steps: 12 } : {}), planner: { method: 'ce', samples: 10, ais_iterations: 2, horizon: 4 } };
    const r = /** @type {import('../../www/protocol.js').TrialResult} */ (wasm.run_trial(config, 0));
    const page = presentation(w.name).experiment;
    for (const row of page.rows) {
      if (row.kind !== 'mean' || row.value) continue;
      assert.ok(row.field in r, `${w.name}: the trial has ${row.field} (${Object.keys(r).join(', ')})`);
    }
    for (const p of page.plots) assert.ok(p.field in r, `${w.name}: the trial has ${p.field}`);
    for (const row of page.rows) if (row.kind === 'mean' && row.value) assert.equal(typeof row.value(r), 'number', `${w.name} ${row.label}`);
    assert.equal(typeof page.cell(r), 'string');
  }
});

test('a layout is the run\'s stats, then the world\'s', () => {
  const w = world('mountain-car');
  assert.deepEqual(statLayout(w).names.slice(-2), ['position', 'velocity']);
});

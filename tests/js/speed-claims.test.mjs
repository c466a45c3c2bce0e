// The page speeds the README states are the ones scripts/page-speed.mjs measured
// (results/speed/SCENARIO.json), as the scenario texts are generated from them.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
/** The slower side's steps per second of a measured scenario, as the texts round it. @param {string} id */
const rate = (id) => {
  const m = JSON.parse(fs.readFileSync(path.join(ROOT, 'results', 'speed', `${id}.json`), 'utf8'));
  const r = Math.min(m.steps_per_s.a, m.steps_per_s.b);
  return { text: r.toFixed(r < 1 ? 2 : 1), m };
};

test('the README’s live MuJoCo speeds are the measured ones', () => {
  const readme = fs.readFileSync(path.join(ROOT, 'README.md'), 'utf8').replace(/\s+/g, ' ');
  const cheetah = rate('half-cheetah-live'), ant = rate('ant-live');
  assert.ok(readme.includes(`HalfCheetah ran about ${cheetah.text} control steps per second per side and Ant about ${ant.text}`), 'the rates');
  assert.ok(readme.includes(`on this ${cheetah.m.cores}-core machine (one worker a side)`));
  assert.equal(cheetah.m.pool.a, 1);
  assert.equal(ant.m.cores, cheetah.m.cores);
  assert.ok(readme.includes(cheetah.m.command.replace(/^node scripts\/page-speed\.mjs /, '')), cheetah.m.command);
});

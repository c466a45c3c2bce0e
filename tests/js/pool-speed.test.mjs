// docs/performance.md's rollout-pool table and its fits are results/speed/pool.json's figures
// (written by scripts/pool-speed.mjs), made again here by scripts/pool-table.mjs.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { poolSection } from '../../scripts/pool-table.mjs';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');

test('the pool table and its fits in docs/performance.md come from results/speed/pool.json', () => {
  const data = JSON.parse(fs.readFileSync(path.join(ROOT, 'results', 'speed', 'pool.json'), 'utf8'));
  const docs = fs.readFileSync(path.join(ROOT, 'docs', 'performance.md'), 'utf8');
  const m = docs.match(/<!-- pool-speed:begin -->\n([\s\S]*?)<!-- pool-speed:end -->/);
  assert.ok(m, 'the pool-speed markers');
  assert.equal(m[1], poolSection(data));
  assert.equal(data.cores, 2, 'measured on this 2-core machine, as the section says');
});

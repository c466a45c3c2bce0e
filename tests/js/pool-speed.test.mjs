// docs/performance.md's rollout-pool table and its fit are results/speed/pool.json's figures
// (written by scripts/pool-speed.mjs), recomputed here.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');

test('the pool table and its fit in docs/performance.md come from results/speed/pool.json', () => {
  /** @type {{ cores: number, rows: { run: string, pool: number, ms_per_step: number }[] }} */
  const data = JSON.parse(fs.readFileSync(path.join(ROOT, 'results', 'speed', 'pool.json'), 'utf8'));
  const runs = [...new Set(data.rows.map((r) => r.run))];
  /** @param {string} run @param {number} p */
  const ms = (run, p) => { const row = data.rows.find((r) => r.run === run && r.pool === p); assert.ok(row, `${run} with ${p}`); return row.ms_per_step; };
  let table = '| run | 1 worker | 2 workers | 3 workers |\n|---|---:|---:|---:|\n';
  for (const run of runs) {
    const one = ms(run, 1);
    const cell = (/** @type {number} */ p) => `${ms(run, p).toFixed(1)} ms (${(one / ms(run, p)).toFixed(2)}×)`;
    table += `| ${run} | ${one.toFixed(1)} ms | ${cell(2)} | ${cell(3)} |\n`;
  }
  const big = runs[0];
  const r = 2 * (ms(big, 1) - ms(big, 2)), s = ms(big, 1) - r;
  const at = [4, 8, 16].map((p) => s + r / p);
  const fit = `\nFitting step = s + r/p to MPPI 1536's 1- and 2-worker figures gives s = ${s.toFixed(1)} ms that no worker\n`
    + `shares and r = ${r.toFixed(1)} ms of rollouts: 4, 8 and 16 workers would then take ${at.map((x) => x.toFixed(1)).join(', ').replace(/, (?=[^,]*$)/, ' and ')} ms\n`
    + `(${at.map((x) => `${(ms(big, 1) / x).toFixed(2)}×`).join(', ').replace(/, (?=[^,]*$)/, ' and ')}).\n`;
  const docs = fs.readFileSync(path.join(ROOT, 'docs', 'performance.md'), 'utf8');
  const m = docs.match(/<!-- pool-speed:begin -->\n([\s\S]*?)<!-- pool-speed:end -->/);
  assert.ok(m, 'the pool-speed markers');
  assert.equal(m[1], table + fit);
  assert.equal(data.cores, 2, 'measured on this 2-core machine, as the section says');
});

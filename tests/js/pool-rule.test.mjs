// The rollout pool's rule (www/pool.js SplitRule): a batch goes to the pool while pooled
// batches have cost less wall time per sample than kept ones, each way's first batch is a
// warm-up, and the slower way is tried again every PROBE_EVERY batches.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { SplitRule, PROBE_EVERY } from '../../www/pool.js';

/** Drives `rule` for `n` batches of 100 samples costing `pooledMs` or `keptMs`; the ways taken.
 *  @param {SplitRule} rule @param {number} n @param {number} pooledMs @param {number} keptMs */
function drive(rule, n, pooledMs, keptMs) {
  const ways = [];
  for (let i = 0; i < n; i++) {
    const pooled = rule.pool();
    rule.took(pooled, 100, pooled ? pooledMs : keptMs, pooled ? 2 : NaN);
    ways.push(pooled);
  }
  return ways;
}

test('it tries both ways, skipping each warm-up, then takes the faster and probes the other', () => {
  const rule = new SplitRule();
  const ways = drive(rule, 4 + 2 * PROBE_EVERY, 50, 100);
  assert.deepEqual(ways.slice(0, 4), [true, true, false, false], 'two pooled, then two kept');
  assert.ok(ways.slice(4).filter((w) => !w).length <= 2, 'then pooled, but for a probe now and then');
  assert.equal(rule.stats.pooled_ms_per_sample, 0.5);
  assert.equal(rule.stats.kept_ms_per_sample, 1);
  assert.equal(rule.stats.overhead_ms, 2);
  // Where keeping is faster, batches stay but for a probe.
  const small = drive(new SplitRule(), 4 + 2 * PROBE_EVERY, 100, 10);
  assert.equal(small.slice(4).filter((w) => w).length, 2, 'one pooled probe every PROBE_EVERY batches');
});

test('a warm-up batch does not count: a slow first pooled batch does not send the rest home', () => {
  const rule = new SplitRule();
  rule.took(rule.pool(), 100, 10000, 1); // the workers' first batch: compiling, loading
  const ways = drive(rule, 20, 50, 100);
  assert.ok(ways.slice(3).every((w) => w), JSON.stringify(ways));
});

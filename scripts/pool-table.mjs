// @ts-check
// docs/performance.md's rollout-pool section, made from results/speed/pool.json (written by
// scripts/pool-speed.mjs, which rewrites the section; tests/js/pool-speed.test.mjs checks it):
// per run its ms per step with 1, 2 and 3 workers, how many batches the rule sent out with 2 and
// their overhead, and for the runs fitted, step = s + r/p and what the page's automatic pool
// (⌊(cores − 1)/2⌋ workers a side) would then give on 4, 8 and 16 cores.

/** @typedef {{ run: string, pool: number, ms_per_step: number, batches_pooled?: number, batches_kept?: number, overhead_ms?: number|null }} PoolRow */
/** @typedef {{ cores: number, rows: PoolRow[] }} PoolData */

/** The runs whose step time is fitted (every batch of theirs goes out). */
export const FITTED = ['car-racing, 4 cars, MPPI 1536', 'HalfCheetah, MPPI 250'];

/** The page's automatic pool per side on a machine of `cores` (page-state.js autoPool). @param {number} cores */
export const autoPool = (cores) => Math.max(1, Math.floor((cores - 1) / 2));

/** The section between the pool-speed markers. @param {PoolData} data */
export function poolSection(data) {
  const runs = [...new Set(data.rows.map((r) => r.run))];
  /** @param {string} run @param {number} p */
  const row = (run, p) => {
    const r = data.rows.find((x) => x.run === run && x.pool === p);
    if (!r) throw new Error(`${run} with ${p} workers is not measured`);
    return r;
  };
  let text = '| run | 1 worker | 2 workers | 3 workers | batches sent out (2 workers) | overhead per pooled batch |\n|---|---:|---:|---:|---:|---:|\n';
  for (const run of runs) {
    const one = row(run, 1).ms_per_step;
    const cell = (/** @type {number} */ p) => `${row(run, p).ms_per_step.toFixed(1)} ms (${(one / row(run, p).ms_per_step).toFixed(2)}×)`;
    const two = row(run, 2);
    const sent = `${two.batches_pooled} of ${(two.batches_pooled ?? 0) + (two.batches_kept ?? 0)}`;
    const over = two.overhead_ms == null ? '—' : `${two.overhead_ms.toFixed(1)} ms`;
    text += `| ${run} | ${one.toFixed(1)} ms | ${cell(2)} | ${cell(3)} | ${sent} | ${over} |\n`;
  }
  text += '\n';
  for (const run of FITTED) {
    const t1 = row(run, 1).ms_per_step, t2 = row(run, 2).ms_per_step;
    const r = 2 * (t1 - t2), s = t1 - r;
    const at = [4, 8, 16].map((c) => ({ c, p: autoPool(c), t: s + r / autoPool(c) }));
    text += `- ${run}: fitting step = s + r/p to its 1- and 2-worker figures gives s = ${s.toFixed(1)} ms that no worker shares and `
      + `r = ${r.toFixed(1)} ms of rollouts; the page's automatic pool in a race would then take `
      + `${at.map(({ c, p, t }) => `${t.toFixed(1)} ms (${(t1 / t).toFixed(2)}×) on ${c} cores (${p} worker${p > 1 ? 's' : ''} a side)`).join(', ').replace(/, (?=[^,]*$)/, ' and ')}.\n`;
  }
  return text;
}

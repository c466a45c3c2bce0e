// @ts-check
// A side's rollout pool: `size` module workers (rollout-worker.js), each a replica of the side's
// world, roll out the pieces of every batch the side's Controller draws; the Controller takes
// them back in sample order, so a run has the same bits for any pool size as with none
// (src/pool.rs, tests/pool.rs). A worker that fails or is terminated rejects the step with a
// message naming it; the side then stops (its planner is mid-step and cannot go on).
//
// Whether a batch goes to the pool at all is measured, not guessed (SplitRule): the pool keeps
// the wall time per sample of the batches it rolled out (drawing, sending, rolling, merging)
// and of those the side's worker rolled out itself, and sends a batch out only while that has
// been the faster way. A batch of a single piece always stays (a worker could only add the
// round trip). Either way the bits are the same.

/** The part of the wasm Controller a pooled step drives. @typedef {Pick<import('./pkg/mpopi.js').Controller,
 *  'begin_step' | 'ask' | 'draw_batch' | 'roll_here' | 'pieces' | 'take_rollouts' | 'tell' | 'end_step' | 'horizon' | 'log_since' | 'log_len'>} PooledController */
/** A rolled piece, and the ms its worker spent on it. @typedef {{ costs: Float64Array, penalised: Uint8Array, traces: Float32Array, ms: number }} Rolled */
/** What the pool measured so far: batches sent out and kept, the mean wall ms per sample of
 *  each way, and the mean overhead of a pooled batch (its wall time after drawing, less its
 *  slowest worker's time). @typedef {{ pooled: number, kept: number, pooled_ms_per_sample: number, kept_ms_per_sample: number, overhead_ms: number }} PoolStats */

/** After this many batches one way, the next goes the other way once, to measure it again. */
export const PROBE_EVERY = 24;

/** The measured rule: a batch goes to the pool while pooled batches have cost less wall time
 *  per sample than batches kept in the side's worker. Until both are measured it tries each;
 *  the first batch each way warms its code up and is counted but not measured. */
export class SplitRule {
  constructor() {
    /** @type {PoolStats} */
    this.stats = { pooled: 0, kept: 0, pooled_ms_per_sample: NaN, kept_ms_per_sample: NaN, overhead_ms: NaN };
    this.run = 0; // batches in a row the same way
    this.last = true; // whether the last batch was pooled
  }
  /** Whether the next batch goes to the pool. */
  pool() {
    const s = this.stats;
    if (Number.isNaN(s.pooled_ms_per_sample)) return true;
    if (Number.isNaN(s.kept_ms_per_sample)) return false;
    const faster = s.pooled_ms_per_sample <= s.kept_ms_per_sample;
    return this.run >= PROBE_EVERY ? !this.last : faster;
  }
  /** A batch of `samples` went (`pooled`) or stayed, taking `ms` of wall time (and, pooled,
   *  `overhead` ms beyond its slowest worker). @param {boolean} pooled @param {number} samples @param {number} ms @param {number} overhead */
  took(pooled, samples, ms, overhead = NaN) {
    const s = this.stats;
    /** A running mean that follows the last 8 batches. @param {number} old @param {number} x */
    const mean = (old, x) => (Number.isFinite(old) ? old + (x - old) / 8 : x);
    if (pooled) {
      if (s.pooled++) {
        s.pooled_ms_per_sample = mean(s.pooled_ms_per_sample, ms / samples);
        s.overhead_ms = mean(s.overhead_ms, overhead);
      }
    } else if (s.kept++) {
      s.kept_ms_per_sample = mean(s.kept_ms_per_sample, ms / samples);
    }
    this.run = pooled === this.last ? this.run + 1 : 1;
    this.last = pooled;
  }
}
/** @typedef {{ resolve: (r: Rolled) => void, reject: (e: Error) => void }} Pending */
/** One worker of the pool. @typedef {{ worker: Worker, applied: number, pending: Map<number, Pending>, dead: string|null }} Member */

export class RolloutPool {
  /** @param {number} size @param {unknown} config the side's Controller configuration */
  constructor(size, config) {
    this.size = size;
    this.job = 0;
    this.rule = new SplitRule();
    /** @type {Member[]} */
    this.members = Array.from({ length: size }, (_, i) => this.spawn(i));
    /** @type {Promise<void>[]} */
    const acks = this.members.map((m) => new Promise((resolve, reject) => {
      m.pending.set(-1, { resolve: () => resolve(), reject });
      m.worker.postMessage({ type: 'init', config });
    }));
    /** Settles once every worker has built its replica (rejects naming one that could not). */
    this.ready = Promise.all(acks).then(() => undefined);
  }

  /** Worker `i`, wired to settle its jobs. @param {number} i @returns {Member} */
  spawn(i) {
    const worker = new Worker(new URL('./rollout-worker.js', import.meta.url), { type: 'module' });
    /** @type {Member} */
    const m = { worker, applied: 0, pending: new Map(), dead: null };
    worker.onmessage = (/** @type {MessageEvent<any>} */ e) => {
      const msg = e.data;
      // A worker that fails fails every job it holds (its replica may be behind the side's world).
      if (msg.type === 'error') { this.kill(i, `failed: ${msg.message}`); return; }
      const key = msg.type === 'ready' ? -1 : msg.job;
      const p = m.pending.get(key);
      if (!p) return;
      m.pending.delete(key);
      p.resolve(msg);
    };
    worker.onerror = (e) => { e.preventDefault(); this.kill(i, `failed: ${e.message || 'its script did not load'}`); };
    return m;
  }

  /** Worker `i` is gone (`why`): every job it holds, and every later one, fails with that.
   *  @param {number} i @param {string} why */
  kill(i, why = 'was terminated') {
    const m = this.members[i];
    if (m.dead) return;
    m.dead = `rollout worker ${i + 1} of ${this.size} ${why}`;
    m.worker.terminate();
    for (const p of m.pending.values()) p.reject(new Error(m.dead));
    m.pending.clear();
  }

  /** Test hook: make worker `i` throw on its next message. @param {number} i */
  sabotage(i) { this.members[i].worker.postMessage({ type: 'throw', message: 'test failure of a rollout worker' }); }

  /** Rolls samples [start, end) of `controls` out on worker `i`, after replaying the side's log.
   *  @param {number} i @param {PooledController} ctl @param {Float64Array} controls @param {number} n values per sample
   *  @param {number} start @param {number} end @returns {Promise<Rolled>} */
  roll(i, ctl, controls, n, start, end) {
    const m = this.members[i];
    if (m.dead) return Promise.reject(new Error(m.dead));
    const job = ++this.job;
    const log = ctl.log_since(m.applied);
    m.applied = ctl.log_len();
    const piece = controls.slice(start * n, end * n);
    return new Promise((resolve, reject) => {
      m.pending.set(job, { resolve, reject });
      m.worker.postMessage({ type: 'roll', job, log, controls: piece, horizon: ctl.horizon(), record: true }, [log.buffer, piece.buffer]);
    });
  }

  /** One control step with every batch rolled out by the pool; the reward. @param {PooledController} ctl */
  async step(ctl) {
    ctl.begin_step();
    for (let it = ctl.ask(); it >= 0; it = ctl.ask()) {
      const pieces = ctl.pieces(this.size);
      const samples = pieces[pieces.length - 1];
      const split = pieces.length > 2; // more than one piece: [start, end] pairs
      const t0 = performance.now();
      if (!split || !this.rule.pool()) {
        ctl.roll_here(it);
        if (split) this.rule.took(false, samples, performance.now() - t0);
      } else {
        const controls = ctl.draw_batch(it);
        const t1 = performance.now();
        const n = controls.length / samples;
        const jobs = [];
        for (let i = 0; 2 * i < pieces.length; i++) jobs.push(this.roll(i, ctl, controls, n, pieces[2 * i], pieces[2 * i + 1]));
        const rolled = await Promise.all(jobs);
        rolled.forEach((r, i) => ctl.take_rollouts(pieces[2 * i], pieces[2 * i + 1], r.costs, r.penalised, r.traces));
        const t2 = performance.now();
        this.rule.took(true, samples, t2 - t0, t2 - t1 - Math.max(...rolled.map((r) => r.ms)));
      }
      ctl.tell();
    }
    return ctl.end_step();
  }

  /** Ends every worker. */
  close() { this.members.forEach((m) => { m.dead ??= 'was closed'; m.worker.terminate(); }); }
}

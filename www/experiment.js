// @ts-check
// The Experiment tab: runs N seeds of both sides' settings to the end of their episodes, without
// drawing, on a pool of module workers (experiment-worker.js), and fills a live table: completion
// (Wilson 95 % interval) or steps to the goal, lap times and reward per step (mean with the
// normal 95 % interval mean ± 1.96·SE), a plot of every seed's outcome, and one row per seed that
// opens it in the race. Trial i uses seed S + i and the core's run_trial, so every number equals
// `mpopi run ... --trials N --seed S --json` (the commands are shown). What the table shows of
// each world is worlds.js's (presentation(env).experiment).
import { fmt } from './format.js';
import { THEME, FONT } from './draw-common.js';
import { ToExperiment, FromExperiment } from './protocol.js';
import { method, adapts, world } from './core.js';
import { presentation, trialNumber, rewardMeasure } from './worlds.js';

/** @typedef {import('./protocol.js').SideId} SideId */
/** @typedef {import('./protocol.js').Config} Config */
/** @typedef {import('./protocol.js').TrialResult} TrialResult */
/** @typedef {import('./protocol.js').FromExperimentMessage} FromExperimentMessage */
/** @typedef {import('./protocol.js').TrialMessage} TrialMessage */
/** @typedef {import('./worlds.js').ExperimentRow} ExperimentRow */
/** @typedef {import('./form.js').Form} Form */
/** @typedef {import('./form.js').SideForm} SideForm */
/** A mean with its normal 95 % interval. @typedef {{ n: number, mean: number, std: number, lo: number, hi: number }} MeanCI */
/** One side's finished trials: the count, the successes, their Wilson interval and each row's mean. @typedef {{ n: number, k: number, wilson: [number, number], means: Record<string, MeanCI|null> }} Summary */
/**
 * The tab's elements.
 * @typedef {{ seeds: HTMLInputElement, first: HTMLInputElement, run: HTMLButtonElement, error: HTMLElement,
 *   progress: HTMLProgressElement, status: HTMLElement, summary: HTMLElement, plot: HTMLCanvasElement, rows: HTMLElement,
 *   rowsHead: HTMLElement, rowsNote: HTMLElement, csv: HTMLButtonElement, link: HTMLButtonElement, linkNote: HTMLElement,
 *   linkOut: HTMLAnchorElement, cli: HTMLElement }} ExperimentEls
 */
/**
 * What the tab asks of the race: the applied form, a side's config, the CLI command and the
 * link of an experiment, the page's budget of workers (the race's: both sides' rollout
 * workers), and to pause the race or open one seed in it.
 * @typedef {{ form: () => Form, configOf: (form: Form, side: SideId) => Config,
 *   command: (form: Form, side: SideId, n: number) => string, link: (form: Form, n: number, seed: string) => string,
 *   workers: () => number, onStart: () => void, openSeed: (seed: string) => void }} ExperimentHooks
 */
/**
 * A run of the tab.
 * @typedef {object} Run
 * @property {Form} form
 * @property {string} env
 * @property {number} n
 * @property {Record<SideId, Config>} configs
 * @property {{ side: SideId, trial: number }[]} jobs
 * @property {number} next
 * @property {number} done
 * @property {boolean} running
 * @property {boolean} [stopped]
 * @property {number} t0
 * @property {number} [ms]
 * @property {Record<SideId, (TrialResult|null)[]>} results
 * @property {Map<Worker, { j: number, since: number }>} busy
 * @property {string|null} error
 * @property {Record<SideId, string>} labels
 */

/** Mean with its normal 95 % interval over the finite values (as the CLI's summary), or null.
 *  @param {(number|null|undefined)[]} values @returns {MeanCI|null} */
export function meanCI(values) {
  const v = /** @type {number[]} */ (values.filter((x) => x != null && Number.isFinite(x)));
  const n = v.length;
  if (!n) return null;
  const mean = v.reduce((a, b) => a + b, 0) / n;
  const std = n > 1 ? Math.sqrt(v.reduce((a, b) => a + (b - mean) * (b - mean), 0) / (n - 1)) : 0;
  const half = (1.96 * std) / Math.sqrt(n);
  return { n, mean, std, lo: mean - half, hi: mean + half };
}

/** Wilson 95 % interval of k successes in n. @param {number} k @param {number} n @returns {[number, number]} */
export function wilson(k, n, z = 1.96) {
  if (!n) return [0, 1];
  const p = k / n, d = 1 + (z * z) / n;
  const c = (p + (z * z) / (2 * n)) / d, h = (z * Math.sqrt((p * (1 - p)) / n + (z * z) / (4 * n * n))) / d;
  return [Math.max(0, c - h), Math.min(1, c + h)];
}

/** @param {[number, number]} x @param {[number, number]} y */
const overlap = (x, y) => x[0] <= y[1] && y[0] <= x[1];

/** A summary row's verdict: a side is better only where the two 95 % intervals are apart.
 *  @param {[number, number]} a @param {[number, number]} b @param {boolean} aAhead */
export function verdictText(a, b, aAhead) {
  return overlap(a, b) ? 'no clear difference, intervals overlap' : `${aAhead ? 'A' : 'B'} better, 95 % intervals apart`;
}

/** A mean row's value of one trial. @param {ExperimentRow & { kind: 'mean' }} row @param {TrialResult} r */
function value(row, r) { return row.value ? row.value(r) : trialNumber(r, row.field); }

/** The summary of one side's finished trials under the table's `rows`.
 *  @param {(TrialResult|null)[]} results @param {ExperimentRow[]} rows @returns {Summary} */
export function summarize(results, rows) {
  const done = /** @type {TrialResult[]} */ (results.filter(Boolean));
  const k = done.filter((r) => r.success).length;
  /** @type {Record<string, MeanCI|null>} */
  const means = {};
  for (const row of rows) if (row.kind === 'mean') means[row.field] = meanCI(done.map((r) => value(row, r)));
  return { n: done.length, k, wilson: wilson(k, done.length), means };
}

export class Experiment {
  /** @param {ExperimentEls} els @param {ExperimentHooks} hooks */
  constructor(els, hooks) {
    this.els = els;
    this.hooks = hooks;
    /** @type {Worker[]} */
    this.workers = [];
    /** @type {Run|null} */
    this.state = null;
    /** @type {ReturnType<typeof setInterval>|undefined} */
    this.timer = undefined;
    els.run.onclick = () => (this.running() ? this.stop() : this.start());
    els.csv.onclick = () => this.downloadCsv();
    els.link.onclick = () => this.copyLink();
    els.seeds.oninput = els.first.oninput = () => this.describe();
    els.rows.addEventListener('click', (e) => {
      const tr = e.target instanceof Element ? e.target.closest('tr[data-seed]') : null;
      if (tr instanceof HTMLElement && tr.dataset.seed) hooks.openSeed(tr.dataset.seed);
    });
    this.describe();
  }

  running() { return !!(this.state && this.state.running); }

  /** N and S as typed, or an error message. @returns {{ n: number, seed: string, error?: undefined } | { error: string }} */
  params() {
    const n = Number(this.els.seeds.value), s = String(this.els.first.value).trim();
    if (!Number.isInteger(n) || n < 1 || n > 1000) return { error: 'Seeds: a whole number from 1 to 1000.' };
    if (!/^[0-9]+$/.test(s)) return { error: 'First seed: a whole number ≥ 0.' };
    return { n, seed: s };
  }

  /** The form of the experiment: the race's applied settings with the first seed S. @param {string} seed @returns {Form} */
  formOf(seed) { const f = JSON.parse(JSON.stringify(this.hooks.form())); f.seed = seed; return f; }

  /** Shows the CLI commands of the experiment as set up now (or as run). */
  describe() {
    const st = this.state;
    const p = st && st.running ? { n: st.n, seed: st.form.seed } : this.params();
    this.els.error.textContent = p.error || '';
    if (p.error !== undefined) return;
    const form = st && st.running ? st.form : this.formOf(p.seed);
    this.els.cli.textContent = SIDES.map((id) => `# ${id.toUpperCase()}\n${this.hooks.command(form, id, p.n)}`).join('\n');
  }

  /** Trial workers for `jobs` trials: the race's budget of workers (it is paused while the
   *  tab runs), so the tab never uses more cores than the race would. @param {number} jobs */
  poolSize(jobs) {
    return Math.max(1, Math.min(jobs, this.hooks.workers()));
  }

  start() {
    const p = this.params();
    if (p.error !== undefined) { this.els.error.textContent = p.error; return false; }
    const env = this.formOf(p.seed).env;
    // The trial workers run the core alone; a MuJoCo world's simulator lives in the race workers.
    if (world(env).needs_mujoco) {
      this.els.error.textContent = 'MuJoCo trials take minutes each in a tab: run them with the commands below (native, built with --features mujoco).';
      return false;
    }
    this.stop(true);
    this.hooks.onStart();
    const form = this.formOf(p.seed);
    const configs = { a: this.hooks.configOf(form, 'a'), b: this.hooks.configOf(form, 'b') };
    /** @type {{ side: SideId, trial: number }[]} */
    const jobs = [];
    for (let i = 0; i < p.n; i++) for (const side of SIDES) jobs.push({ side, trial: i });
    this.state = {
      form, env, n: p.n, configs, jobs, next: 0, done: 0, running: true, t0: performance.now(),
      results: { a: new Array(p.n).fill(null), b: new Array(p.n).fill(null) }, busy: new Map(), error: null,
      labels: { a: labelOf(form.a), b: labelOf(form.b) },
    };
    const size = this.poolSize(jobs.length);
    for (let w = 0; w < size; w++) this.spawn();
    this.timer = setInterval(() => this.render(), 500);
    this.describe();
    this.render();
    return true;
  }

  spawn() {
    const w = new Worker(new URL('./experiment-worker.js', import.meta.url), { type: 'module' });
    w.onmessage = (/** @type {MessageEvent<FromExperimentMessage>} */ e) => this.onResult(w, e.data);
    w.onerror = (e) => this.fail(`an experiment worker failed: ${e.message || 'unknown error'}`);
    this.workers.push(w);
    this.feed(w);
  }

  /** @param {Worker} w */
  feed(w) {
    const st = this.state;
    if (!st || !st.running || st.next >= st.jobs.length) return;
    const j = st.next++;
    const job = st.jobs[j];
    st.busy.set(w, { j, since: performance.now() });
    /** @type {TrialMessage} */
    const msg = { type: ToExperiment.TRIAL, job: j, config: st.configs[job.side], trial: job.trial };
    w.postMessage(msg);
  }

  /** @param {Worker} w @param {FromExperimentMessage} msg */
  onResult(w, msg) {
    const st = this.state;
    if (!st || !st.running) return;
    st.busy.delete(w);
    if (msg.type === FromExperiment.ERROR) { this.fail(msg.error); return; }
    const job = st.jobs[msg.job];
    st.results[job.side][job.trial] = msg.result;
    st.done += 1;
    if (st.done === st.jobs.length) this.finish();
    else this.feed(w);
    this.render();
  }

  /** @param {string} message */
  fail(message) {
    if (!this.state) return;
    this.state.error = message;
    this.finish();
  }

  finish() {
    const st = this.state;
    if (!st) return;
    st.running = false;
    st.ms = performance.now() - st.t0;
    for (const w of this.workers) w.terminate();
    this.workers = [];
    clearInterval(this.timer);
    this.render();
  }

  /** Stops the workers; the finished trials stay in the table. */
  stop(silent = false) {
    if (!this.state || !this.running()) return;
    this.state.stopped = !silent;
    this.finish();
  }

  // --- output --------------------------------------------------------------------------------

  render() {
    const st = this.state;
    const els = this.els;
    els.run.textContent = this.running() ? 'Stop' : 'Run';
    els.csv.disabled = els.link.disabled = !st;
    if (!st) return;
    const total = st.jobs.length;
    els.progress.max = total;
    els.progress.value = st.done;
    const t = ((st.running ? performance.now() : st.t0 + (st.ms ?? 0)) - st.t0) / 1000;
    let text = `${st.done} of ${total} trials · ${this.workers.length || this.poolSize(total)} workers · ${t.toFixed(0)} s`;
    if (st.running) {
      const now = [...st.busy.values()].map(({ j, since }) => `${st.jobs[j].side.toUpperCase()} seed ${seedOf(st, st.jobs[j].trial)} ${((performance.now() - since) / 1000).toFixed(0)} s`);
      if (now.length) text += ` · running ${now.join(', ')}`;
    } else if (st.error) text += ` · stopped: ${st.error}`;
    else if (st.stopped) text += ' · stopped';
    else text += ' · done';
    els.status.textContent = text;
    this.renderSummary(st);
    this.renderRows(st);
    this.plot(st);
  }

  /** @param {Run} st */
  summaries(st) {
    const rows = presentation(st.env).experiment.rows;
    return { a: summarize(st.results.a, rows), b: summarize(st.results.b, rows) };
  }

  /** @param {Run} st */
  renderSummary(st) {
    const sum = this.summaries(st);
    const rows = presentation(st.env).experiment.rows;
    const head = `<tr><th></th><th class="c-a">A · ${st.labels.a}</th><th class="c-b">B · ${st.labels.b}</th></tr>`;
    const body = rows.map((row) => {
      let a, b, verdict = '';
      if (row.kind === 'rate') {
        a = rateText(sum.a); b = rateText(sum.b);
        if (sum.a.n > 1 && sum.b.n > 1) verdict = verdictText(sum.a.wilson, sum.b.wilson, sum.a.k / sum.a.n > sum.b.k / sum.b.n);
      } else {
        const x = sum.a.means[row.field], y = sum.b.means[row.field];
        a = ciText(x, row.digits, sum.a.n); b = ciText(y, row.digits, sum.b.n);
        if (x && y && x.n > 1 && y.n > 1) verdict = verdictText([x.lo, x.hi], [y.lo, y.hi], (row.better === 'low') === (x.mean < y.mean));
      }
      return `<tr><td>${row.label}${verdict ? `<span class="verdict">${verdict}</span>` : ''}</td><td>${a}</td><td>${b}</td></tr>`;
    }).join('');
    const html = `<thead>${head}</thead><tbody>${body}</tbody>`;
    if (this.els.summary.innerHTML !== html) this.els.summary.innerHTML = html;
  }

  /** @param {Run} st */
  renderRows(st) {
    const page = presentation(st.env).experiment;
    const reward = rewardMeasure(st.env);
    /** @param {TrialResult|null} r */
    const cell = (r) => {
      if (!r) return '<td class="pending">…</td>';
      const main = page.cell(r);
      const mark = r.success ? '<span class="ok">✓</span>' : '<span class="bad">✗</span>';
      const v = reward.value(r);
      return `<td title="digest ${r.digest} · ${reward.label} ${fmt(v, reward.digits)} · ${r.steps} steps">${mark} ${main} <span class="rps">${fmt(v, reward.digits)}</span></td>`;
    };
    const html = st.results.a.map((_, i) => {
      const seed = seedOf(st, i);
      return `<tr data-seed="${seed}" title="Open seed ${seed} in the race"><td>${seed}</td>${cell(st.results.a[i])}${cell(st.results.b[i])}<td class="open">▶</td></tr>`;
    }).join('');
    if (this.els.rows.innerHTML !== html) this.els.rows.innerHTML = html;
    this.els.rowsHead.innerHTML = `<tr><th>seed</th><th class="c-a">A</th><th class="c-b">B</th><th></th></tr>`;
    this.els.rowsNote.textContent = page.note;
  }

  /** Per-seed outcome of both sides (worlds.js: e.g. the 2-lap time or the steps to the goal); a
   *  missing outcome (lap not completed, goal not reached) is drawn as × on the top edge. @param {Run} st */
  plot(st) {
    const canvas = this.els.plot;
    const dpr = Math.min(2, window.devicePixelRatio || 1);
    const w = Math.max(120, canvas.clientWidth), h = Math.max(60, canvas.clientHeight);
    if (canvas.width !== Math.round(w * dpr)) canvas.width = Math.round(w * dpr);
    if (canvas.height !== Math.round(h * dpr)) canvas.height = Math.round(h * dpr);
    const ctx = canvas.getContext('2d');
    if (!ctx) return;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, w, h);
    const plots = presentation(st.env).experiment.plots;
    /** @param {string} f */
    const has = (f) => SIDES.some((side) => st.results[side].some((r) => r && r[f] != null));
    const { field, title } = plots.find((p) => has(p.field)) || plots[0];
    /** @param {TrialResult|null} r */
    const of = (r) => (r ? trialNumber(r, field) : null);
    const vals = [];
    for (const side of SIDES) for (const r of st.results[side]) { const v = of(r); if (v != null) vals.push(v); }
    const L = 40, R = 8, T = 12, B = 16;
    ctx.font = `10px ${FONT}`;
    ctx.fillStyle = '#8b949e';
    ctx.textBaseline = 'middle';
    ctx.fillText(title, L, 6);
    if (!vals.length) return;
    let lo = Math.min(...vals), hi = Math.max(...vals);
    if (hi - lo < 1e-9) { lo -= 1; hi += 1; }
    const pad = (hi - lo) * 0.1; lo -= pad; hi += pad;
    const n = st.n;
    const x = (/** @type {number} */ i, /** @type {SideId} */ side) => L + ((i + 0.5) / n) * (w - L - R) + (side === 'a' ? -3 : 3);
    const y = (/** @type {number} */ v) => T + 6 + (1 - (v - lo) / (hi - lo)) * (h - T - B - 6);
    ctx.strokeStyle = '#30363d';
    ctx.beginPath(); ctx.moveTo(L, T + 6); ctx.lineTo(L, h - B); ctx.lineTo(w - R, h - B); ctx.stroke();
    ctx.fillStyle = '#8b949e';
    ctx.textAlign = 'right';
    ctx.fillText(fmt(hi - pad, 1), L - 4, y(hi - pad));
    ctx.fillText(fmt(lo + pad, 1), L - 4, y(lo + pad));
    ctx.textAlign = 'center';
    ctx.fillText(`seeds ${seedOf(st, 0)}–${seedOf(st, n - 1)}`, (L + w - R) / 2, h - 6);
    ctx.textAlign = 'left';
    for (const side of SIDES) {
      ctx.fillStyle = ctx.strokeStyle = THEME[side];
      const m = meanCI(st.results[side].map(of));
      if (m) { ctx.globalAlpha = 0.18; ctx.fillRect(L, y(m.hi), w - L - R, Math.max(1, y(m.lo) - y(m.hi))); ctx.globalAlpha = 1; }
      st.results[side].forEach((r, i) => {
        if (!r) return;
        const v = of(r);
        if (v == null) {
          const cx = x(i, side), cy = T + 6;
          ctx.lineWidth = 1.5; ctx.beginPath(); ctx.moveTo(cx - 3, cy - 3); ctx.lineTo(cx + 3, cy + 3); ctx.moveTo(cx + 3, cy - 3); ctx.lineTo(cx - 3, cy + 3); ctx.stroke();
        } else {
          ctx.beginPath(); ctx.arc(x(i, side), y(v), 3, 0, 2 * Math.PI);
          if (r.success) ctx.fill(); else { ctx.lineWidth = 1.5; ctx.stroke(); }
        }
      });
    }
  }

  csvText() {
    const st = this.state;
    if (!st) return '';
    const omit = presentation(st.env).experiment.omit;
    // The world's reward measure (rewardMeasure): its columns replace the CLI's where it has any.
    const measure = Object.entries(rewardMeasure(st.env).columns ?? {});
    const fixed = ['side', 'planner', 'trial', 'seed', 'digest', 'success', 'steps', 'total_reward', 'reward_per_step'].filter((k) => !omit.includes(k));
    /** @type {string[]} */
    const extra = [];
    for (const side of SIDES) for (const r of st.results[side]) if (r) for (const k of Object.keys(r)) if (![...fixed, ...omit, ...extra].includes(k)) extra.push(k);
    const lines = [[...fixed, ...measure.map(([k]) => k), ...extra].join(',')];
    for (const side of SIDES) {
      st.results[side].forEach((r) => {
        if (!r) return;
        lines.push([side, ...fixed.slice(1).map((k) => r[k]), ...measure.map(([, f]) => f(r)), ...extra.map((k) => r[k])].map((v) => (v == null ? '' : String(v))).join(','));
      });
    }
    return lines.join('\n') + '\n';
  }

  downloadCsv() {
    const st = this.state;
    if (!st) return;
    const a = document.createElement('a');
    a.href = URL.createObjectURL(new Blob([this.csvText()], { type: 'text/csv' }));
    a.download = `mpopi-experiment-${st.env}-${st.form.a.method}-vs-${st.form.b.method}-seeds${st.form.seed}-${seedOf(st, st.n - 1)}.csv`;
    document.body.append(a);
    a.click();
    setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 1000);
  }

  /** A link that opens this experiment and runs it again. */
  permalink() {
    const st = this.state;
    const p = st ? { n: st.n, seed: st.form.seed } : this.params();
    if (p.error !== undefined) return null;
    return `${location.origin}${location.pathname}?${this.hooks.link(this.hooks.form(), p.n, p.seed)}`;
  }

  async copyLink() {
    const url = this.permalink();
    if (!url) return;
    this.els.linkOut.href = url;
    this.els.linkOut.textContent = url;
    this.els.linkOut.hidden = false;
    try { await navigator.clipboard.writeText(url); this.els.linkNote.textContent = 'Copied: opening it reruns this experiment.'; }
    catch { this.els.linkNote.textContent = 'Opening this link reruns this experiment:'; }
  }

  /** For tests: the state as plain data (each side's summary: n, k, wilson and every row's mean by its field). */
  snapshot() {
    const st = this.state;
    if (!st) return { running: false, n: 0, done: 0 };
    const sum = this.summaries(st);
    /** @param {Summary} s */
    const flat = ({ means, ...rest }) => ({ ...rest, ...means });
    return { running: st.running, n: st.n, seed: st.form.seed, done: st.done, total: st.jobs.length, error: st.error,
      workers: this.poolSize(st.jobs.length), results: st.results, summary: { a: flat(sum.a), b: flat(sum.b) }, csv: this.csvText() };
  }
}

const SIDES = /** @type {const} */ (['a', 'b']);

/** @param {Run} st @param {number} i */
function seedOf(st, i) { return (BigInt(st.form.seed) + BigInt(i)).toString(); }

/** A side's planner in a few characters: the method's short name and K (× L). @param {SideForm} s */
function labelOf(s) {
  const name = method(s.method).short;
  return adapts(s.method) ? `${name} ${s.samples}×${s.ais_iterations}` : `${name} ${s.samples}`;
}

/** @param {Summary} s */
function rateText(s) {
  if (!s.n) return '—';
  const [lo, hi] = s.wilson;
  // One seed is no sample: no interval.
  if (s.n < 2) return `${s.k}/${s.n}<small>one seed: no interval</small>`;
  return `${s.k}/${s.n}<small>[${(100 * lo).toFixed(0)}, ${(100 * hi).toFixed(0)}] %</small>`;
}

/** @param {MeanCI|null} x @param {number} digits @param {number} n */
function ciText(x, digits, n) {
  if (!x) return n ? `— <small>none of ${n}</small>` : '—';
  const of = x.n < n ? ` (${x.n} of ${n})` : '';
  if (x.n < 2) return `${x.mean.toFixed(digits)}<small>one seed: no interval${of}</small>`;
  return `${x.mean.toFixed(digits)}<small>[${x.lo.toFixed(digits)}, ${x.hi.toFixed(digits)}]${of}</small>`;
}

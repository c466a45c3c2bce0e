// The Experiment tab: runs N seeds of both sides' settings to the end of their episodes, without
// drawing, on a pool of module workers (experiment-worker.js), and fills a live table: completion
// (Wilson 95 % interval) or steps to the goal, lap times and reward per step (mean with the
// normal 95 % interval mean ± 1.96·SE), a plot of every seed's outcome, and one row per seed that
// opens it in the race. Trial i uses seed S + i and the core's run_trial, so every number equals
// `mpopi run ... --trials N --seed S --json` (the commands are shown).
import { fmt } from './charts.js';
import { THEME } from './render.js';

const FONT = '"Inter", "Segoe UI", system-ui, sans-serif';

/** Mean with its normal 95 % interval over the finite values (as the CLI's summary), or null. */
export function meanCI(values) {
  const v = values.filter((x) => x != null && Number.isFinite(x));
  const n = v.length;
  if (!n) return null;
  const mean = v.reduce((a, b) => a + b, 0) / n;
  const std = n > 1 ? Math.sqrt(v.reduce((a, b) => a + (b - mean) * (b - mean), 0) / (n - 1)) : 0;
  const half = (1.96 * std) / Math.sqrt(n);
  return { n, mean, std, lo: mean - half, hi: mean + half };
}

/** Wilson 95 % interval of k successes in n. */
export function wilson(k, n, z = 1.96) {
  if (!n) return [0, 1];
  const p = k / n, d = 1 + (z * z) / n;
  const c = (p + (z * z) / (2 * n)) / d, h = (z * Math.sqrt((p * (1 - p)) / n + (z * z) / (4 * n * n))) / d;
  return [Math.max(0, c - h), Math.min(1, c + h)];
}

const overlap = (x, y) => x[0] <= y[1] && y[0] <= x[1];

/** Rows of the summary table per environment: [label, kind, field, digits, better]. */
const ROWS = {
  'car-racing': [
    ['Clean 2 laps', 'rate'],
    ['Lap 1 (s)', 'mean', 'lap_1_time', 1, 'low'],
    ['2 laps (s)', 'mean', 'lap_2_time', 1, 'low'],
    ['Reward / step', 'mean', 'reward_per_step', 2, 'high'],
    ['Violations β+trk+col', 'mean', 'violations', 1, 'low'],
  ],
  'mountain-car': [
    ['Goal reached', 'rate'],
    ['Steps to goal', 'mean', 'steps_to_goal', 1, 'low'],
    ['Reward / step w/o bonus', 'mean', 'reward_per_step_no_bonus', 3, 'high'],
  ],
};

function value(r, field) {
  if (field === 'violations') return (r.beta_violations ?? 0) + (r.track_violations ?? 0) + (r.collision_violations ?? 0);
  // MountainCar's 100 000 for the goal swamps the −1 per step: the reward without it.
  if (field === 'reward_per_step_no_bonus') return r.steps ? (r.total_reward - (r.success ? 100000 : 0)) / r.steps : null;
  return r[field];
}

/** The summary of one side's finished trials: { n, k, wilson, [field]: meanCI }. */
export function summarize(results, env) {
  const done = results.filter(Boolean);
  const out = { n: done.length, k: done.filter((r) => r.success).length };
  out.wilson = wilson(out.k, out.n);
  for (const [, kind, field] of ROWS[env]) if (kind === 'mean') out[field] = meanCI(done.map((r) => value(r, field)));
  return out;
}

export class Experiment {
  /** `els`: the tab's elements; `hooks`: { form() → the applied form, configOf(form, side),
   *  command(form, side, n) → CLI text, query(form, extra) → query string, onStart(), openSeed(seed) }. */
  constructor(els, hooks) {
    this.els = els;
    this.hooks = hooks;
    this.workers = [];
    this.state = null;
    els.run.onclick = () => (this.running() ? this.stop() : this.start());
    els.csv.onclick = () => this.downloadCsv();
    els.link.onclick = () => this.copyLink();
    els.seeds.oninput = els.first.oninput = () => this.describe();
    els.rows.addEventListener('click', (e) => {
      const tr = e.target.closest('tr[data-seed]');
      if (tr) hooks.openSeed(tr.dataset.seed);
    });
    this.describe();
  }

  running() { return !!(this.state && this.state.running); }

  /** N and S as typed, or an error message. */
  params() {
    const n = Number(this.els.seeds.value), s = String(this.els.first.value).trim();
    if (!Number.isInteger(n) || n < 1 || n > 1000) return { error: 'Seeds: a whole number from 1 to 1000.' };
    if (!/^[0-9]+$/.test(s)) return { error: 'First seed: a whole number ≥ 0.' };
    return { n, seed: s };
  }

  /** The form of the experiment: the race's applied settings with the first seed S. */
  formOf(seed) { const f = JSON.parse(JSON.stringify(this.hooks.form())); f.seed = seed; return f; }

  /** Shows the CLI commands of the experiment as set up now (or as run). */
  describe() {
    const p = this.running() ? { n: this.state.n, seed: this.state.form.seed } : this.params();
    this.els.error.textContent = p.error || '';
    if (p.error) return;
    const form = this.running() ? this.state.form : this.formOf(p.seed);
    this.els.cli.textContent = ['a', 'b'].map((id) => `# ${id.toUpperCase()}\n${this.hooks.command(form, id, p.n)}`).join('\n');
  }

  poolSize(jobs) {
    return Math.max(1, Math.min(jobs, Math.max(2, navigator.hardwareConcurrency || 2)));
  }

  start() {
    const p = this.params();
    if (p.error) { this.els.error.textContent = p.error; return false; }
    const env = this.formOf(p.seed).env;
    if (env === 'half-cheetah' || env === 'ant') {
      this.els.error.textContent = 'MuJoCo trials take minutes each in a tab: run them with the commands below (native, built with --features mujoco).';
      return false;
    }
    this.stop(true);
    this.hooks.onStart();
    const form = this.formOf(p.seed);
    const configs = { a: this.hooks.configOf(form, 'a'), b: this.hooks.configOf(form, 'b') };
    const jobs = [];
    for (let i = 0; i < p.n; i++) for (const side of ['a', 'b']) jobs.push({ side, trial: i });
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
    w.onmessage = (e) => this.onResult(w, e.data);
    w.onerror = (e) => this.fail(`an experiment worker failed: ${e.message || 'unknown error'}`);
    this.workers.push(w);
    this.feed(w);
  }

  feed(w) {
    const st = this.state;
    if (!st || !st.running || st.next >= st.jobs.length) return;
    const j = st.next++;
    const job = st.jobs[j];
    st.busy.set(w, { j, since: performance.now() });
    w.postMessage({ job: j, config: st.configs[job.side], trial: job.trial });
  }

  onResult(w, msg) {
    const st = this.state;
    if (!st || !st.running) return;
    st.busy.delete(w);
    if (msg.error) { this.fail(msg.error); return; }
    const job = st.jobs[msg.job];
    st.results[job.side][job.trial] = msg.result;
    st.done += 1;
    if (st.done === st.jobs.length) this.finish();
    else this.feed(w);
    this.render();
  }

  fail(message) {
    if (!this.state) return;
    this.state.error = message;
    this.finish();
  }

  finish() {
    const st = this.state;
    st.running = false;
    st.ms = performance.now() - st.t0;
    for (const w of this.workers) w.terminate();
    this.workers = [];
    clearInterval(this.timer);
    this.render();
  }

  /** Stops the workers; the finished trials stay in the table. */
  stop(silent = false) {
    if (!this.running()) return;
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
    const t = ((st.running ? performance.now() : st.t0 + st.ms) - st.t0) / 1000;
    let text = `${st.done} of ${total} trials · ${this.workers.length || this.poolSize(total)} workers · ${t.toFixed(0)} s`;
    if (st.running) {
      const now = [...st.busy.values()].map(({ j, since }) => `${st.jobs[j].side.toUpperCase()} seed ${seedOf(st, st.jobs[j].trial)} ${((performance.now() - since) / 1000).toFixed(0)} s`);
      if (now.length) text += ` · running ${now.join(', ')}`;
    } else if (st.error) text += ` · stopped: ${st.error}`;
    else if (st.stopped) text += ' · stopped';
    else text += ' · done';
    els.status.textContent = text;
    this.renderSummary();
    this.renderRows();
    this.plot();
  }

  summaries() {
    const st = this.state;
    return { a: summarize(st.results.a, st.env), b: summarize(st.results.b, st.env) };
  }

  renderSummary() {
    const st = this.state;
    const sum = this.summaries();
    const rows = ROWS[st.env];
    const head = `<tr><th></th><th class="c-a">A · ${st.labels.a}</th><th class="c-b">B · ${st.labels.b}</th></tr>`;
    const body = rows.map(([label, kind, field, digits, better]) => {
      let a, b, verdict = '';
      if (kind === 'rate') {
        a = rateText(sum.a); b = rateText(sum.b);
        if (sum.a.n > 1 && sum.b.n > 1) verdict = overlap(sum.a.wilson, sum.b.wilson) ? 'overlap: no difference' : `${sum.a.k / sum.a.n > sum.b.k / sum.b.n ? 'A' : 'B'} better`;
      } else {
        const x = sum.a[field], y = sum.b[field];
        a = ciText(x, digits, sum.a.n); b = ciText(y, digits, sum.b.n);
        if (x && y && x.n > 1 && y.n > 1) {
          verdict = overlap([x.lo, x.hi], [y.lo, y.hi]) ? 'overlap: no difference'
            : `${(better === 'low') === (x.mean < y.mean) ? 'A' : 'B'} better`;
        }
      }
      return `<tr><td>${label}${verdict ? `<span class="verdict">${verdict}</span>` : ''}</td><td>${a}</td><td>${b}</td></tr>`;
    }).join('');
    const html = `<thead>${head}</thead><tbody>${body}</tbody>`;
    if (this.els.summary.innerHTML !== html) this.els.summary.innerHTML = html;
  }

  renderRows() {
    const st = this.state;
    const car = st.env === 'car-racing';
    const cell = (r) => {
      if (!r) return '<td class="pending">…</td>';
      const main = car ? (r.lap_2_time != null ? `${r.lap_2_time.toFixed(1)} s` : `${r.laps} lap${r.laps === 1 ? '' : 's'}`) : (r.success ? `${r.steps_to_goal} steps` : 'no goal');
      const mark = r.success ? '<span class="ok">✓</span>' : '<span class="bad">✗</span>';
      return `<td title="digest ${r.digest} · reward/step ${fmt(r.reward_per_step, 2)} · ${r.steps} steps">${mark} ${main} <span class="rps">${fmt(r.reward_per_step, 1)}</span></td>`;
    };
    const html = st.results.a.map((_, i) => {
      const seed = seedOf(st, i);
      return `<tr data-seed="${seed}" title="Open seed ${seed} in the race"><td>${seed}</td>${cell(st.results.a[i])}${cell(st.results.b[i])}<td class="open">▶</td></tr>`;
    }).join('');
    if (this.els.rows.innerHTML !== html) this.els.rows.innerHTML = html;
    this.els.rowsHead.innerHTML = `<tr><th>seed</th><th class="c-a">A</th><th class="c-b">B</th><th></th></tr>`;
    this.els.rowsNote.textContent = car
      ? '✓ clean 2 laps · time for 2 laps (or laps driven) · small: reward per step. Click a row to race that seed.'
      : '✓ goal reached · steps to the goal · small: reward per step. Click a row to race that seed.';
  }

  /** Per-seed outcome of both sides: 2-lap time (car) or steps to the goal; a missing outcome
   *  (lap not completed, goal not reached) is drawn as × on the top edge. */
  plot() {
    const st = this.state;
    const canvas = this.els.plot;
    const dpr = Math.min(2, window.devicePixelRatio || 1);
    const w = Math.max(120, canvas.clientWidth), h = Math.max(60, canvas.clientHeight);
    if (canvas.width !== Math.round(w * dpr)) canvas.width = Math.round(w * dpr);
    if (canvas.height !== Math.round(h * dpr)) canvas.height = Math.round(h * dpr);
    const ctx = canvas.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, w, h);
    const has = (f) => ['a', 'b'].some((side) => st.results[side].some((r) => r && r[f] != null));
    const field = st.env === 'car-racing' ? (has('lap_2_time') || !has('reward_per_step') ? 'lap_2_time' : 'reward_per_step') : 'steps_to_goal';
    const vals = [];
    for (const side of ['a', 'b']) for (const r of st.results[side]) if (r && r[field] != null) vals.push(r[field]);
    const L = 40, R = 8, T = 12, B = 16;
    ctx.font = `10px ${FONT}`;
    ctx.fillStyle = '#8b949e';
    ctx.textBaseline = 'middle';
    ctx.fillText({ lap_2_time: '2 laps (s) per seed · × unfinished', reward_per_step: 'reward/step per seed (none finished)', steps_to_goal: 'steps to goal per seed · × no goal' }[field], L, 6);
    if (!vals.length) return;
    let lo = Math.min(...vals), hi = Math.max(...vals);
    if (hi - lo < 1e-9) { lo -= 1; hi += 1; }
    const pad = (hi - lo) * 0.1; lo -= pad; hi += pad;
    const n = st.n;
    const x = (i, side) => L + ((i + 0.5) / n) * (w - L - R) + (side === 'a' ? -3 : 3);
    const y = (v) => T + 6 + (1 - (v - lo) / (hi - lo)) * (h - T - B - 6);
    ctx.strokeStyle = '#30363d';
    ctx.beginPath(); ctx.moveTo(L, T + 6); ctx.lineTo(L, h - B); ctx.lineTo(w - R, h - B); ctx.stroke();
    ctx.fillStyle = '#8b949e';
    ctx.textAlign = 'right';
    ctx.fillText(fmt(hi - pad, 1), L - 4, y(hi - pad));
    ctx.fillText(fmt(lo + pad, 1), L - 4, y(lo + pad));
    ctx.textAlign = 'center';
    ctx.fillText(`seeds ${seedOf(st, 0)}–${seedOf(st, n - 1)}`, (L + w - R) / 2, h - 6);
    ctx.textAlign = 'left';
    for (const side of ['a', 'b']) {
      ctx.fillStyle = ctx.strokeStyle = THEME[side];
      const m = meanCI(st.results[side].map((r) => (r ? r[field] : null)));
      if (m) { ctx.globalAlpha = 0.18; ctx.fillRect(L, y(m.hi), w - L - R, Math.max(1, y(m.lo) - y(m.hi))); ctx.globalAlpha = 1; }
      st.results[side].forEach((r, i) => {
        if (!r) return;
        if (r[field] == null) {
          const cx = x(i, side), cy = T + 6;
          ctx.lineWidth = 1.5; ctx.beginPath(); ctx.moveTo(cx - 3, cy - 3); ctx.lineTo(cx + 3, cy + 3); ctx.moveTo(cx + 3, cy - 3); ctx.lineTo(cx - 3, cy + 3); ctx.stroke();
        } else {
          ctx.beginPath(); ctx.arc(x(i, side), y(r[field]), 3, 0, 2 * Math.PI);
          if (r.success) ctx.fill(); else { ctx.lineWidth = 1.5; ctx.stroke(); }
        }
      });
    }
  }

  csvText() {
    const st = this.state;
    if (!st) return '';
    // MountainCar's count is steps to goal (the reference's cnt − 1, as everywhere on the page),
    // so its CSV has that column and not the action count beside it.
    const omit = st.env === 'mountain-car' ? ['steps'] : [];
    const fixed = ['side', 'planner', 'trial', 'seed', 'digest', 'success', 'steps', 'total_reward', 'reward_per_step'].filter((k) => !omit.includes(k));
    const extra = [];
    for (const side of ['a', 'b']) for (const r of st.results[side]) if (r) for (const k of Object.keys(r)) if (![...fixed, ...omit, ...extra].includes(k)) extra.push(k);
    const lines = [[...fixed, ...extra].join(',')];
    for (const side of ['a', 'b']) {
      st.results[side].forEach((r) => {
        if (!r) return;
        lines.push([side, ...fixed.slice(1).map((k) => r[k]), ...extra.map((k) => r[k])].map((v) => (v == null ? '' : String(v))).join(','));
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
    if (p.error) return null;
    const q = this.hooks.query(this.hooks.form(), { tab: 'experiment', exp: p.n, exp_seed: p.seed, paused: 1 });
    return `${location.origin}${location.pathname}?${q}`;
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

  /** For tests: the state as plain data. */
  snapshot() {
    const st = this.state;
    if (!st) return { running: false, n: 0, done: 0 };
    const sum = this.summaries();
    return { running: st.running, n: st.n, seed: st.form.seed, done: st.done, total: st.jobs.length, error: st.error,
      workers: this.poolSize(st.jobs.length), results: st.results, summary: sum, csv: this.csvText() };
  }
}

function seedOf(st, i) { return (BigInt(st.form.seed) + BigInt(i)).toString(); }

function labelOf(s) {
  const name = { mppi: 'MPPI', ce: 'CE', cma: 'CMA-ES', pmc: 'PMC', mu: 'μ', 'mu-sigma': 'μΣ' }[s.method] || s.method;
  return s.method === 'mppi' ? `${name} ${s.samples}` : `${name} ${s.samples}×${s.ais_iterations}`;
}

function rateText(s) {
  if (!s.n) return '—';
  const [lo, hi] = s.wilson;
  // One seed is no sample: no interval.
  if (s.n < 2) return `${s.k}/${s.n}<small>one seed: no interval</small>`;
  return `${s.k}/${s.n}<small>[${(100 * lo).toFixed(0)}, ${(100 * hi).toFixed(0)}] %</small>`;
}

function ciText(x, digits, n) {
  if (!x) return n ? `— <small>none of ${n}</small>` : '—';
  const of = x.n < n ? ` (${x.n} of ${n})` : '';
  if (x.n < 2) return `${x.mean.toFixed(digits)}<small>one seed: no interval${of}</small>`;
  return `${x.mean.toFixed(digits)}<small>[${x.lo.toFixed(digits)}, ${x.hi.toFixed(digits)}]${of}</small>`;
}

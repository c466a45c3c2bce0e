// @ts-check
// The race's exports: the canvas as PNG, the per-step metrics of both controllers as CSV.
import { app, sides, stepsShown } from './page-state.js';
import { world } from './core.js';
import { sideSchedule } from './form.js';

/** Downloads `blob` as `name`. @param {string} name @param {Blob} blob */
export function download(name, blob) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.append(a);
  a.click();
  setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 1000);
}

/** The exports' file name: world, cars, methods, seed and step. */
export function fileStem() {
  const f = app.applied;
  return `mpopi-${f.env}${world(f.env).cars ? `-${f.cars}car` : ''}-${f.a.method}-vs-${f.b.method}-seed${f.seed}-step${stepsShown()}`;
}

/** Per-step metrics of both controllers as CSV text. */
export function csvText() {
  const names = (app.sides.a.info || app.sides.b.info || { stat_names: [] }).stat_names;
  const lines = [['controller', 'planner', ...names, 'ms_per_step', 'digest', 'set'].join(',')];
  for (const s of sides()) {
    if (!s.info) continue;
    const h = s.history;
    // The parameter changes of the run's schedule that took effect at each step (FIELD=VALUE;…).
    /** @type {Map<number, string[]>} */
    const changes = new Map();
    for (const e of sideSchedule(app.applied.disturb, s.id).split(',')) {
      const m = /^(\d+):set:(.*)$/.exec(e.trim());
      if (m) changes.set(Number(m[1]), [...(changes.get(Number(m[1])) || []), m[2]]);
    }
    for (let i = 0; i < h.steps.length; i++) {
      const row = [s.id, s.info.method];
      for (const n of names) { const v = h.cols[n] ? h.cols[n][i] : NaN; row.push(Number.isFinite(v) ? String(v) : ''); }
      row.push(h.ms[i].toFixed(3), h.digest[i], (changes.get(h.steps[i] - 1) || []).join(';'));
      lines.push(row.join(','));
    }
  }
  return lines.join('\n') + '\n';
}

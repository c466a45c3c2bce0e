// @ts-check
// Car racing's presentation (world `car-racing`, drawn by render.js on the track): the summary's
// laps, lap times, speed and drift and violation counts, its charts, why a race ended, the default
// race (the paper's single-car point) and its Experiment tab (clean two laps and their times).
import { generic, BUDGET, stepsTime, TOTAL, perStep, ESS, msPerStep, WORKERS, ROLLOUTS, DIGEST, REWARD, ESS_CHART, CLEAN_CHART, trialNumber } from './common.js';
import { fmt } from '../format.js';

/** @typedef {import('../core.js').WorldInfo} WorldInfo */
/** @typedef {import('./common.js').WorldPage} WorldPage */

/** @param {WorldInfo} w @returns {WorldPage} */
export function carRacing(w) {
  return {
    ...generic(w),
    summary: [
      BUDGET, stepsTime(w, 1), TOTAL,
      perStep('Total reward divided by steps: speed bonus minus distance from the centre line, minus penalties'),
      {
        label: 'Laps', tip: 'Laps counted at the start line; in brackets the slowest car’s share of a lap, by distance',
        text: ({ v }) => { const laps = v('laps'), progress = v('progress_laps'); return `${laps}${Number.isFinite(progress) ? ` (${(100 * progress).toFixed(0)} %)` : ''}`; },
      },
      {
        label: 'Lap times', tip: 'Time of lap 1, then of lap 2',
        text: ({ v }) => {
          const l1 = v('lap1_time'), l2 = v('lap2_time');
          if (!Number.isFinite(l1)) return '—';
          return Number.isFinite(l2) ? `${l1.toFixed(1)} s, ${(l2 - l1).toFixed(1)} s` : `${l1.toFixed(1)} s`;
        },
      },
      { label: 'Speed · |β|', tip: 'Mean speed over the cars and the largest drift angle β', text: ({ v }) => `${fmt(v('speed'), 1)} m/s · ${fmt(v('beta_deg'), 1)}°` },
      {
        label: 'Steps β·trk·col', tip: 'Violations: steps with some car drifting past |β| = 45° / some car off the track / two cars within 4 m',
        text: ({ v }) => `${v('viol_beta')} / ${v('viol_track')} / ${v('viol_collision')}`,
      },
      ESS, msPerStep(1), WORKERS, ROLLOUTS, DIGEST,
    ],
    // The running clean share takes the cumulative reward's place (the table gives the total).
    charts: [
      REWARD,
      { stat: 'speed', title: 'Speed (m/s, mean over cars)', digits: 1 },
      { stat: 'beta_deg', title: '|β| drift angle (°, max over cars)', digits: 1 },
      CLEAN_CHART,
      ESS_CHART,
    ],
    // Why an episode ended, in a few words (short enough for every HUD width).
    over: (v) => {
      const success = v('success'), laps = v('laps'), steps = v('steps');
      const beta = v('viol_beta'), track = v('viol_track'), collision = v('viol_collision');
      if (success) return `over: ${laps} laps, clean`;
      if (laps >= 2) return `over: ${laps} laps, ${beta + track + collision} violation steps`;
      if (track > 10) return 'over: off track > 1 s';
      if (beta > 50) return 'over: drifting > 5 s';
      return `over: step cap ${steps}`;
    },
    clock: (t) => `t = ${fmt(t, 1)} s`,
    // The paper's single-car point: MPOPI reaches MPPI's peak with 375 samples × 3 iterations.
    race: { a: { samples: 1125, ais_iterations: 1, horizon: 50 }, b: { samples: 375, ais_iterations: 3, horizon: 50 } },
    noiseHelp: ['Std of the noise on the steering command (range −1…1) per time step.',
      'Std of the noise on the throttle/brake pedal (−1 brake … +1 throttle).'],
    capHelp: `Control steps before the race stops (default ${w.max_steps} = ${w.max_steps * w.control_period_s} s); 2 laps end it sooner.`,
    experiment: {
      rows: [
        { label: 'Clean 2 laps', kind: 'rate' },
        { label: 'Lap 1 (s)', kind: 'mean', field: 'lap_1_time', digits: 1, better: 'low' },
        { label: '2 laps (s)', kind: 'mean', field: 'lap_2_time', digits: 1, better: 'low' },
        { label: 'Reward / step', kind: 'mean', field: 'reward_per_step', digits: 2, better: 'high' },
        {
          label: 'Violations β+trk+col', kind: 'mean', field: 'violations', digits: 1, better: 'low',
          value: (r) => (trialNumber(r, 'beta_violations') ?? 0) + (trialNumber(r, 'track_violations') ?? 0) + (trialNumber(r, 'collision_violations') ?? 0),
        },
      ],
      cell: (r) => {
        const t = trialNumber(r, 'lap_2_time'), laps = trialNumber(r, 'laps');
        return t != null ? `${t.toFixed(1)} s` : `${laps} lap${laps === 1 ? '' : 's'}`;
      },
      note: '✓ clean 2 laps · time for 2 laps (or laps driven) · small: reward per step. Click a row to race that seed.',
      plots: [{ field: 'lap_2_time', title: '2 laps (s) per seed · × unfinished' }, { field: 'reward_per_step', title: 'reward/step per seed (none finished)' }],
      omit: [],
    },
  };
}

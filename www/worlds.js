// @ts-check
// The page's presentation of each world, one module per world under www/worlds/ registered in
// PAGES by the core's world name (core.js worlds()): the summary table's rows, the live charts,
// the HUD's words for an episode that is over, the foot line's clock, the default race of the
// Settings tab, the noise rows' help, the episode cap's help, the pace of real time and the
// Experiment tab's table (the WorldPage type and the rows worlds share: worlds/common.js). A
// world of the core without an entry gets a generic one built from its stats. Also the world
// views the page draws, so the worlds it offers. checkPresentations() runs every entry against
// the core's tables at start (and tests/js does), so an entry that reads a stat the core renamed,
// or names a world the core no longer has, stops the page with that name instead of blanking a
// row.
import { world, worlds, methods } from './core.js';
import { RUN_STATS, StatLayout } from './protocol.js';
import { generic, trialNumber } from './worlds/common.js';
import { carRacing } from './worlds/car-racing.js';
import { mountainCar } from './worlds/mountain-car.js';
import { robot } from './worlds/robot.js';
import { valley } from './worlds/valley.js';
import { cartPole } from './worlds/cart-pole.js';

export { trialNumber };

/** @typedef {import('./core.js').WorldInfo} WorldInfo */
/** @typedef {import('./protocol.js').ControllerInfo} ControllerInfo */
/** @typedef {import('./protocol.js').StatName} StatName */
/** @typedef {import('./protocol.js').TrialResult} TrialResult */
/** @typedef {import('./worlds/common.js').WorldPage} WorldPage */
/** @typedef {import('./worlds/common.js').StatReader} StatReader */
/** @typedef {import('./worlds/common.js').RowContext} RowContext */
/** @typedef {import('./worlds/common.js').ExperimentRow} ExperimentRow */
/** @typedef {import('./worlds/common.js').RewardMeasure} RewardMeasure */

/** The entries, by the core's world name: a world's presentation is its module and one line here. */
const PAGES = /** @type {Record<string, (w: WorldInfo) => WorldPage>} */ ({
  'car-racing': carRacing,
  'mountain-car': mountainCar,
  'half-cheetah': robot,
  ant: robot,
  valley,
  'cart-pole': cartPole,
});

/** The world views the page draws (render.js; 'robot': mujoco-view.js; 'plane': plane-view.js; 'cart-pole':
 *  cart-pole-view.js). A world whose view is not here is not offered: the Settings menu and links leave it out. */
export const DRAWN_VIEWS = ['track', 'hill', 'robot', 'plane', 'cart-pole'];

/** The worlds the page offers, in the core's order. */
export function offeredWorlds() { return worlds().filter((w) => DRAWN_VIEWS.includes(w.view)); }

/** The CLI's reward per step: the Experiment tab's measure of a world that names no other. @type {RewardMeasure} */
export const CLI_REWARD = { label: 'reward per step', digits: 2, value: (r) => trialNumber(r, 'reward_per_step') };

/** The reward measure of world `name`'s Experiment tab. @param {string} name @returns {RewardMeasure} */
export function rewardMeasure(name) { return presentation(name).experiment.reward ?? CLI_REWARD; }

/** @type {Map<string, WorldPage>} */
const built = new Map();

/** The page's presentation of world `name` (generic when it has no entry). @param {string} name */
export function presentation(name) {
  let p = built.get(name);
  if (!p) {
    const w = world(name);
    p = (PAGES[name] || generic)(w);
    built.set(name, p);
  }
  return p;
}

/** The stats layout a world's controllers report: RUN_STATS, then the world's own. @param {WorldInfo} w */
export function statLayout(w) { return new StatLayout([...RUN_STATS, ...w.stats.map((s) => s.name)], w.name); }

/** Runs every presentation against the core's tables; throws, naming the world and the row,
 *  for an entry of a world the core lacks or a row, chart or HUD text that reads a stat the
 *  world does not have. */
export function checkPresentations() {
  for (const name of Object.keys(PAGES)) {
    if (!worlds().some((w) => w.name === name)) throw new Error(`worlds.js has a presentation of '${name}', a world the core does not have`);
  }
  for (const w of worlds()) {
    const page = presentation(w.name);
    const layout = statLayout(w);
    const stats = new Float64Array(layout.names.length);
    /** @type {StatReader} */
    const v = (name) => layout.get(stats, name);
    const m = methods()[0];
    /** @type {ControllerInfo} */
    const info = {
      env: w.name, cars: 1, seed: '1', max_steps: null, method: m.name, label: m.label, samples: 1, ais_iterations: 1,
      effective_samples: 1, horizon: 1, trace_len: w.trace_len, action_dim: w.channels.length, car_state_len: 0,
      stat_names: layout.names, disturb: '', cost_terms: [], time_budget_ms: 1, control_period_s: w.control_period_s,
      settings: { method: m.name, samples: 1, ais_iterations: 1, horizon: 1, lambda: 1, action_std: [1] },
    };
    const where = (/** @type {string} */ what, /** @type {() => unknown} */ f) => {
      try { f(); } catch (e) { throw new Error(`worlds.js, ${w.name}, ${what}: ${e instanceof Error ? e.message : e}`); }
    };
    for (const row of page.summary) where(`summary row '${row.label}'`, () => row.text({ v, info, msEma: 1, rolloutsPerSecond: 1, digest: '' }));
    for (const chart of page.charts) if (chart.stat !== 'clean') { const stat = chart.stat; where(`chart '${chart.title}'`, () => layout.at(stat)); }
    where('HUD line of an episode that is over', () => page.over(v));
  }
}

// @ts-check
// Every URL parameter of the page in one declarative table (PROPS), read and written here only:
// for each its name, how a link's text is parsed (or why it is refused), its default, how it is
// written back, whether it is a field of the race (the form: env, cars, …), of one side's
// planner (a.samples, …) or of the page (speed, view, …), and whether Copy link carries it; a
// page parameter it carries says how its value is read from the live page (`live`, of a LiveView
// that address-bar.js's updateUrl fills), so the address bar and Copy link write every one of them.
//
// Reading a link (readLink): a parameter the table does not know, or a value it refuses, is
// named in the page's note and left out, so it takes its default; with nothing left, the page
// opens its opening race. A link that names a scenario applies its fields on top of that preset;
// one without a scenario but with race fields applies them to the world's default race (car
// racing's without `env`). A race the core refuses (validate()) is named field by field, and the
// page opens its opening race instead, keeping the link's values in the Settings form to fix.
import { findWorld, isMethod } from './core.js';
import { MAX_POOL } from './protocol.js';
import { offeredWorlds } from './worlds.js';
import {
  SIDES, SCENARIOS, openingScenario, defaultForm, scenarioForm, sideDefaults, cloneForm, formParams, formNoise, validateForm,
  movedRocks,
} from './form.js';
import { cut, echoCut } from './format.js';

/** @typedef {import('./form.js').Form} Form */
/** @typedef {import('./form.js').Scenario} Scenario */
/** @typedef {import('./core.js').WorldInfo} WorldInfo */

/** The Speed menu: multiples of real time (Infinity: as fast as it goes). */
export const SPEEDS = [
  { value: 0.25, text: '×0.25' }, { value: 0.5, text: '×0.5' }, { value: 1, text: '×1 (real time)' },
  { value: 2, text: '×2' }, { value: 4, text: '×4' }, { value: Infinity, text: 'as fast as it goes' },
];
/** The View menu: the camera. */
export const VIEWS = /** @type {const} */ ([
  { value: 'auto', text: 'auto' }, { value: 'track', text: 'whole track' }, { value: 'closeup', text: 'close-ups' },
]);
/** The inspector's views of a paused step ('': the world with its sampled futures). */
export const INSPECT_VIEWS = /** @type {const} */ ([
  { value: '', text: 'futures in the world' }, { value: 'lens', text: 'lens: a 2-D plane of the plans' },
  { value: 'covariance', text: 'covariance across time' },
]);
/** The name of an inspector view of a paused step, one of INSPECT_VIEWS' values.
 *  @typedef {typeof INSPECT_VIEWS[number]['value']} InspectView */
/** The side column's tabs ('numbers' only on a laptop: elsewhere the metrics have their own column). */
const TABS = /** @type {const} */ (['numbers', 'explain', 'settings', 'experiment']);

/** @typedef {typeof VIEWS[number]['value']} ViewName */
/** @typedef {typeof TABS[number]} TabName */

/**
 * How the page shows the race (the page's own URL parameters).
 * @typedef {object} PageParams
 * @property {string|null} scenario     the preset the link names (its form is the base of the race fields)
 * @property {TabName|null} tab         null: the layout's own (Numbers on a laptop, else How it works)
 * @property {number|null} exp          run the Experiment tab with this many seeds at start
 * @property {string|null} exp_seed     its first seed
 * @property {boolean} paused           open paused
 * @property {number|null} steps        run this many steps, then pause
 * @property {number} speed
 * @property {ViewName} view
 * @property {InspectView} inspect   while paused: the lens or the covariance view
 * @property {'a'|'b'|'own'} lens_from   whose state the lens plans both methods from ('own': each its own)
 * @property {[number, number][]|null} lens_axes   the lens's two named coordinates, [t, channel] each (null: automatic)
 * @property {number|null} cores     rollout workers per side (null: from the machine's cores, page-state.js poolSize)
 */

/** @typedef {{ value: unknown } | { error: string }} Parsed */

/**
 * What Copy link reads of the live page (address-bar.js's updateUrl fills it from the page state):
 * the linked page parameters' values are each a `live` of it.
 * @typedef {object} LiveView
 * @property {string|null} scenario   the preset the applied race matches (any seed)
 * @property {boolean} playing
 * @property {number} step            the larger control step the sides show
 * @property {InspectView} inspect
 * @property {'a'|'b'|'own'} lensFrom
 * @property {[number, number][]|null} lensAxes
 * @property {number|null} cores     the rollout workers per side the link set (null: the machine's)
 */

/**
 * A parameter of the page: `parse` the link's text (or say why not), `write` a value back.
 * @typedef {object} PageField
 * @property {keyof PageParams} name
 * @property {'page'} scope
 * @property {(text: string) => Parsed} parse
 * @property {unknown} default
 * @property {(value: any) => string|null} write   null: left out of the link
 */
/** A page parameter; one Copy link carries (`link: true`) says how its value is read from the
 *  live page (`live`), so none can be left out of the link.
 *  @typedef {PageField & ({ link: true, live: (view: LiveView) => unknown } | { link: false })} PageProp */
/**
 * A field of the race's form: applies (`read`) when the link's world has it (`refuse`: why
 * not), written from the form (`write`; null: left out). Its default is the base race's value.
 * The core checks the values themselves (validate()).
 * @typedef {object} FormProp
 * @property {string} name
 * @property {'race'|'planner'} scope
 * @property {true} link
 * @property {(text: string, w: WorldInfo) => string|null} refuse
 * @property {(form: Form, text: string) => void} read
 * @property {(form: Form) => string|null} write
 */
/** @typedef {PageProp | FormProp} Prop */

/** @param {readonly (string|number)[]} allowed */
const oneOf = (allowed) => `not one of ${allowed.join(', ')}`;
/** @param {string} text @returns {Parsed} */
const whole = (text) => (/^[1-9][0-9]*$/.test(text) ? { value: Number(text) } : { error: 'not a whole number ≥ 1' });
const always = () => null;
/** @param {string} text */
const trimmed = (text) => String(text ?? '').trim();
/** The step a paused page shows (null: playing, or not started). @param {LiveView} v */
const pausedAt = (v) => (!v.playing && v.step > 0 ? v.step : null);

/** @type {PageProp[]} */
const PAGE_PROPS = [
  {
    name: 'scenario', scope: 'page', link: true, default: null, live: (v) => v.scenario,
    parse: (t) => (SCENARIOS.some((x) => x.id === t) ? { value: t } : { error: 'no such scenario' }),
    write: (v) => v,
  },
  {
    name: 'tab', scope: 'page', link: false, default: null,
    parse: (t) => (TABS.some((x) => x === t) ? { value: t } : { error: oneOf(TABS) }),
    write: (v) => v,
  },
  { name: 'exp', scope: 'page', link: false, default: null, parse: whole, write: (v) => (v == null ? null : String(v)) },
  {
    name: 'exp_seed', scope: 'page', link: false, default: null,
    parse: (t) => (/^[0-9]+$/.test(t) ? { value: t } : { error: 'not a whole number ≥ 0' }),
    write: (v) => v,
  },
  {
    name: 'paused', scope: 'page', link: true, default: false, live: (v) => pausedAt(v) != null,
    parse: (t) => (t === '0' || t === '1' ? { value: t === '1' } : { error: 'not 0 or 1' }),
    write: (v) => (v ? '1' : null),
  },
  {
    name: 'steps', scope: 'page', link: true, default: null, live: pausedAt,
    parse: whole, write: (v) => (v == null ? null : String(v)),
  },
  {
    name: 'speed', scope: 'page', link: false, default: 1,
    parse: (t) => {
      const s = SPEEDS.find((x) => speedText(x.value) === t);
      return s ? { value: s.value } : { error: oneOf(SPEEDS.map((x) => speedText(x.value))) };
    },
    write: (v) => (v === 1 ? null : speedText(v)),
  },
  {
    name: 'view', scope: 'page', link: false, default: 'auto',
    parse: (t) => (VIEWS.some((x) => x.value === t) ? { value: t } : { error: oneOf(VIEWS.map((x) => x.value)) }),
    write: (v) => (v === 'auto' ? null : v),
  },
  {
    name: 'inspect', scope: 'page', link: true, default: '', live: (v) => v.inspect,
    parse: (t) => (INSPECT_VIEWS.some((x) => x.value === t && t) ? { value: t } : { error: oneOf(INSPECT_VIEWS.filter((x) => x.value).map((x) => x.value)) }),
    write: (v) => v || null,
  },
  {
    name: 'cores', scope: 'page', link: true, default: null, live: (v) => v.cores,
    parse: (t) => (/^[1-9][0-9]*$/.test(t) && Number(t) <= MAX_POOL ? { value: Number(t) } : { error: `not a whole number from 1 to ${MAX_POOL}` }),
    write: (v) => (v == null ? null : String(v)),
  },
  {
    name: 'lens_from', scope: 'page', link: true, default: 'a', live: (v) => v.lensFrom,
    parse: (t) => (['a', 'b', 'own'].includes(t) ? { value: t } : { error: oneOf(['a', 'b', 'own']) }),
    write: (v) => (v === 'a' ? null : v),
  },
  {
    name: 'lens_axes', scope: 'page', link: true, default: null, live: (v) => v.lensAxes,
    parse: (t) => {
      const m = /^(\d+):(\d+),(\d+):(\d+)$/.exec(t);
      if (!m) return { error: 'not T:CHANNEL,T:CHANNEL (two entries of the plan: time step and channel)' };
      const v = [[Number(m[1]), Number(m[2])], [Number(m[3]), Number(m[4])]];
      return v[0][0] === v[1][0] && v[0][1] === v[1][1] ? { error: 'the same entry twice' } : { value: v };
    },
    write: (v) => (v ? v.map((/** @type {number[]} */ e) => `${e[0]}:${e[1]}`).join(',') : null),
  },
];

/** A speed as the link and the Speed menu write it ('max': as fast as it goes). @param {number} v */
export function speedText(v) { return v === Infinity ? 'max' : String(v); }

/** Why the page cannot run world `name` (null: it can). @param {string} name */
function refuseWorld(name) {
  const w = findWorld(name);
  if (!w) return oneOf(offeredWorlds().map((x) => x.name));
  return offeredWorlds().includes(w) ? null : `the page has no view of ${w.label} yet`;
}

/** The race's own fields, before both sides' planner fields. @type {FormProp[]} */
const RACE_HEAD = [
  {
    name: 'env', scope: 'race', link: true,
    refuse: (t) => refuseWorld(t),
    // The world is chosen before every other field applies (readLink, formOf): its default race
    // is the base they apply to.
    read: () => {},
    write: (form) => form.env,
  },
  {
    name: 'cars', scope: 'race', link: true,
    refuse: (_, w) => (w.cars ? null : `${w.label} has no cars`),
    read: (form, t) => { form.cars = t; },
    write: (form) => (findWorld(form.env)?.cars ? trimmed(form.cars) : null),
  },
  { name: 'seed', scope: 'race', link: true, refuse: always, read: (form, t) => { form.seed = t; }, write: (form) => trimmed(form.seed) },
  {
    name: 'max_steps', scope: 'race', link: true,
    refuse: (_, w) => (w.max_steps_settable ? null : `${w.label}'s episodes have a fixed length (${w.max_steps} steps)`),
    read: (form, t) => { form.max_steps = t; },
    write: (form) => (findWorld(form.env)?.max_steps_settable && trimmed(form.max_steps) !== '' ? trimmed(form.max_steps) : null),
  },
  {
    // The 2-D lesson's rocks, where a learner dragged them (the core checks they lie on the map).
    name: 'rocks', scope: 'race', link: true,
    refuse: (t, w) => (w.name !== 'valley' ? `${w.label} has no rocks` : /^\s*-?[\d.]+\s*,\s*-?[\d.]+(\s*\/\s*-?[\d.]+\s*,\s*-?[\d.]+){2}\s*$/.test(t) ? null : 'not three rock centres x,y/x,y/x,y'),
    read: (form, t) => { form.rocks = t; },
    write: (form) => movedRocks(form),
  },
];

/** The race's fields after both sides' planner fields. @type {FormProp[]} */
const RACE_TAIL = [
  {
    name: 'lock', scope: 'race', link: true,
    refuse: (t) => (t === '0' || t === '1' ? null : 'not 0 or 1'),
    read: (form, t) => { form.lock = t === '1'; },
    write: (form) => (form.lock ? '1' : '0'),
  },
  {
    name: 'budget', scope: 'race', link: true,
    refuse: (t) => (t === 'samples' || t === 'time' ? null : 'not samples or time'),
    read: (form, t) => { form.budget = t === 'time' ? 'time' : 'samples'; },
    write: (form) => (form.budget === 'time' ? 'time' : null),
  },
  {
    name: 'budget_ms', scope: 'race', link: true, refuse: always,
    read: (form, t) => { form.budget_ms = t; },
    write: (form) => (form.budget === 'time' ? trimmed(form.budget_ms) : null),
  },
  {
    name: 'disturb', scope: 'race', link: true, refuse: always,
    read: (form, t) => { form.disturb = t; },
    write: (form) => (trimmed(form.disturb) !== '' ? trimmed(form.disturb) : null),
  },
];

/** One side's planner fields: the method, then every form parameter of the core's params() (the
 *  noise as one comma-separated action_std). @param {'a'|'b'} side @returns {FormProp[]} */
function plannerProps(side) {
  return [
    {
      name: `${side}.method`, scope: 'planner', link: true, refuse: always,
      // A new method takes its own reference defaults before the link's other fields.
      read: (form, t) => {
        if (t === form[side].method) return;
        if (isMethod(t)) form[side] = sideDefaults(form.env, t, Number(form.cars) || 1);
        else form[side].method = t; // the core names it
      },
      write: (form) => form[side].method,
    },
    ...formParams().filter((p) => p.name !== 'method').map((p) => /** @type {FormProp} */ ({
      name: `${side}.${p.name}`, scope: 'planner', link: true, refuse: always,
      read: (form, t) => {
        if (p.name !== 'action_std') { form[side][p.name] = t; return; }
        const parts = t.split(',');
        formNoise(/** @type {WorldInfo} */ (findWorld(form.env))).forEach((k, i) => { form[side][k] = parts[i] ?? parts[0] ?? ''; });
      },
      write: (form) => (p.name === 'action_std'
        ? formNoise(/** @type {WorldInfo} */ (findWorld(form.env))).map((k) => trimmed(form[side][k])).join(',')
        : trimmed(form[side][p.name])),
    })),
  ];
}

/** Every URL parameter, in the order a link writes them. @returns {Prop[]} */
export function props() {
  return [...RACE_HEAD, ...SIDES.flatMap(plannerProps), ...RACE_TAIL, ...PAGE_PROPS];
}

/** The page's defaults (a link without page parameters). @returns {PageParams} */
export function defaultPage() {
  return /** @type {PageParams} */ (Object.fromEntries(PAGE_PROPS.map((p) => [p.name, p.default])));
}

/**
 * What a link asks for.
 * @typedef {object} Link
 * @property {Form} form           the race to run: the link's, or the opening race when the core refuses the link's
 * @property {PageParams} page
 * @property {string[]} ignored    parameters left out: `name=value (why)`, values cut
 * @property {Form|null} refused   the link's race when the core refused it (for the Settings form), else null
 * @property {string[]} rejected   each field the core refuses on its own: `name=value: the core's message`
 * @property {Scenario|null} fallback   the race run instead of a refused one
 */

/** Reads a query string through the table. @param {string} query @returns {Link} */
export function readLink(query) {
  const p = new URLSearchParams(query);
  const known = new Map(props().map((x) => [x.name, x]));
  /** @type {string[]} */
  const ignored = [];
  /** @param {string} k @param {string} v @param {string} why */
  const ignore = (k, v, why) => ignored.push(`${v === '' ? k : `${k}=${cut(v, 40)}`} (${why})`);
  const page = defaultPage();
  /** @type {[FormProp, string][]} */
  const fields = [];
  let env = null;
  for (const [k, v] of p) {
    const prop = known.get(k);
    if (!prop) { ignore(k, v, 'unknown'); continue; }
    if (prop.scope === 'page') {
      const r = prop.parse(v);
      if ('error' in r) ignore(k, v, r.error);
      else /** @type {Record<string, unknown>} */ (page)[prop.name] = r.value;
    } else if (prop.name === 'env') {
      const why = refuseWorld(v);
      if (why) ignore(k, v, why); else env = v;
    } else fields.push([prop, v]);
  }
  const scenario = page.scenario ? /** @type {Scenario} */ (SCENARIOS.find((x) => x.id === page.scenario)) : null;
  const base = scenario ? scenarioForm(scenario) : null;
  // A link without env: the scenario's world, else the opening race's.
  const w = /** @type {WorldInfo} */ (findWorld(env ?? (base ? base.env : openingScenario().env)));
  const applies = fields.filter(([prop, v]) => {
    const why = prop.refuse(v, w);
    if (why) ignore(prop.name, v, why);
    return !why;
  });
  // Nothing of the race in the link: the scenario it names, else the opening race.
  if (env == null && applies.length === 0) {
    const form = base || scenarioForm(openingScenario());
    return { form, page, ignored, refused: null, rejected: [], fallback: null };
  }
  const form = formOf(w, applies, base);
  const errors = validateForm(form);
  if (!errors.a && !errors.b) return { form, page, ignored, refused: null, rejected: [], fallback: null };
  const rejected = [];
  /** @type {Set<FormProp>} */
  const bad = new Set();
  for (const [prop, v] of applies) {
    const alone = formOf(w, applies.filter(([x]) => x.name === 'cars' || x === prop), base);
    const errs = validateForm(alone);
    const err = errs.a || errs.b;
    // The core's message whole (it names every bad entry of a disturb list, each cut); only the
    // page's own echo of the value, and a long value the core repeats, are cut.
    if (err) { rejected.push(`${prop.name}=${cut(v, 40)}: ${echoCut(err.message)}`); bad.add(prop); }
  }
  if (!rejected.length) rejected.push(String((errors.a || errors.b)?.message));
  // A link that names a scenario keeps it: only the refused fields are dropped.
  if (scenario && bad.size) {
    const kept = formOf(w, applies.filter(([prop]) => !bad.has(prop)), base);
    const still = validateForm(kept);
    if (!still.a && !still.b) return { form: kept, page, ignored, refused: form, rejected, fallback: scenario };
  }
  const fallback = openingScenario();
  return { form: scenarioForm(fallback), page, ignored, refused: form, rejected, fallback };
}

/** The form of world `w` with `fields` applied: on top of `base` (a scenario's form) when its
 *  world and cars agree with the link's, else on the world's default race.
 *  @param {WorldInfo} w @param {[FormProp, string][]} fields @param {Form|null} base */
function formOf(w, fields, base) {
  const carsText = fields.find(([x]) => x.name === 'cars')?.[1] ?? (base && base.env === w.name ? String(base.cars) : '1');
  const cars = Number(carsText);
  const useBase = base && base.env === w.name && (!w.cars || String(base.cars) === carsText.trim());
  const form = useBase ? cloneForm(base) : defaultForm(w.name, Number.isInteger(cars) && w.cars && cars >= w.cars[0] && cars <= w.cars[1] ? cars : 1);
  if (w.cars) form.cars = carsText;
  for (const [prop, v] of fields) prop.read(form, v);
  return form;
}

/** The query string of `form` and the page parameters in `page` (each written where it is not
 *  its default); Copy link's URL is linkOf(applied, livePage(view)). @param {Form} form @param {Partial<PageParams>} page */
export function linkOf(form, page = {}) {
  const q = new URLSearchParams();
  for (const prop of props()) {
    const v = prop.scope === 'page' ? (prop.name in page ? prop.write(page[prop.name]) : null) : prop.write(form);
    if (v != null) q.set(prop.name, v);
  }
  return q.toString();
}

/** Every URL parameter Copy link carries. */
export function linkedProps() { return props().filter((x) => x.link); }

/** The page parameters Copy link carries, each as the live page `view` shows it (its `live`).
 *  @param {LiveView} view @returns {Partial<PageParams>} */
export function livePage(view) {
  return Object.fromEntries(PAGE_PROPS.flatMap((p) => (p.link ? [[p.name, p.live(view)]] : [])));
}

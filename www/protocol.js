// @ts-check
// The message protocol between the page and its workers, in one place: main.js's transport ↔
// each controller's module worker (worker.js), and the Experiment tab ↔ its pool of trial
// workers (experiment-worker.js). Every message is a typedef below; both ends use them.
//
// One worker per controller ("a" = left/orange, "b" = right/blue). The worker owns the wasm
// `Controller` (src/wasm/controller.rs): the environment, the planner and its recording. The main thread
// never holds simulation state; it draws the latest frame and sends control messages.
// Every worker → main message carries the worker's `id` and the `epoch` of the INIT it answers
// (so frames of a replaced controller can be dropped).
// Typed arrays in worker → main messages are fresh copies and are *transferred* (listed in the
// postMessage transfer list), never serialised as JSON.

/** @typedef {'a'|'b'} SideId */

/** Messages the main thread sends to a race worker (`type` field). */
export const ToWorker = Object.freeze({
  INIT: 'init',
  RUN: 'run',
  PAUSE: 'pause',
  STEP: 'step',
  LIMIT: 'limit',
  SPEED: 'speed',
  INSPECT: 'inspect',
  SET: 'set',
  DISTURB: 'disturb',
  CHANGE: 'change',
  REPLAN: 'replan',
  LENS: 'lens',
  LENS_PAIR: 'lens_pair',
  COVARIANCE: 'covariance',
  PANIC: 'panic',
  POOL_FAULT: 'pool_fault',
});

/**
 * Build a new Controller from `config`, dropping the old one; the worker stays paused. Replies
 * READY then FRAME (step 0), or ERROR. `pace_s`: wall seconds per control step at speed 1.
 * `pool`: rollout workers to plan with (pool.js; 1 or absent: none, the side's own worker rolls out).
 * @typedef {{ type: 'init', id: SideId, epoch: number, config: Config, pace_s: number, pool?: number }} InitMessage
 */
/**
 * Play. `seq`: a number the page increases with every RUN/PAUSE/STEP; STATE echoes the latest,
 * so stale STATEs can be told apart. `speed`: multiple of real time (1 = one control step per
 * INIT's `pace_s`); `Infinity` = as fast as it goes. `limit`: do not take step number limit+1
 * until a LIMIT message raises it (keeps both controllers in step; Infinity = free). `until`:
 * pause by itself after this many steps (Infinity = never).
 * @typedef {{ type: 'run', seq: number, speed: number, limit: number, until: number }} RunMessage
 */
/** Stop after the step in progress; replies STATE. @typedef {{ type: 'pause', seq: number }} PauseMessage */
/** Take exactly one control step and stay paused; replies FRAME then STATE. @typedef {{ type: 'step', seq: number }} StepMessage */
/** Raise (or lower) the lockstep limit of RUN. @typedef {{ type: 'limit', limit: number }} LimitMessage */
/** Change the simulation speed while playing (live). @typedef {{ type: 'speed', speed: number }} SpeedMessage */
/**
 * Send every AIS iteration of the last control step; replies INSPECTION. `cap`: most sampled
 * trajectories per iteration (thinned evenly by weight rank).
 * @typedef {{ type: 'inspect', cap: number }} InspectMessage
 */
/** Live option: trajectories per iteration in FRAMEs (default DEFAULT_TRACE_CAP). @typedef {{ type: 'set', cap: number }} SetMessage */
/**
 * Schedule a push (a kick of `value`, src/disturb.rs) before control step `step` (0-based: when
 * `step` steps have been taken); ERROR if that step is past.
 * @typedef {{ type: 'disturb', step: number, value: number }} DisturbMessage
 */
/**
 * Change planner parameters (`FIELD=VALUE[,...]`, src/disturb.rs) from control step `step` on,
 * part of the run's schedule (`STEP:set:FIELD=VALUE`); ERROR (with scope 'change') if the step
 * is past or the planner would refuse the value (nothing changes).
 * @typedef {{ type: 'change', step: number, assignment: string }} ChangeMessage
 */
/**
 * Re-plan the last control step on a copy, from the same state and nominal plan, with `planner`
 * (e.g. the other side's settings); replies REPLANNED. The race is not touched.
 * @typedef {{ type: 'replan', planner: PlannerConfig, cap: number }} ReplanMessage
 */
/**
 * The last control step through the lens (Controller.lens): every batch on a plane of sequence
 * space, with the costs of a `cells` × `cells` grid of it; `plane` null: the plane in which the
 * proposal moved and changed most; `range` [a0, a1, b0, b1] or null (the points with a margin).
 * Replies LENS. The race is not touched.
 * @typedef {{ type: 'lens', plane: LensPlane|null, cells: number, range: number[]|null }} LensMessage
 */
/**
 * The lens of one state (Controller.lens_pair): the last step as planned, and planned again by a
 * copy with `planner` settings (the other side's) from the same state, on one plane (along the two
 * plans' difference) over one grid of `cells` × `cells` sequences. Replies LENS_PAIR. The race is
 * not touched.
 * @typedef {{ type: 'lens_pair', planner: PlannerConfig, cells: number }} LensPairMessage
 */
/**
 * Every batch's proposal of the last control step as a correlation image of at most `size`
 * pixels a side (Controller.correlation); replies COVARIANCE.
 * @typedef {{ type: 'covariance', size: number }} CovarianceMessage
 */
/** Test hook: make the wasm module panic with `message`. @typedef {{ type: 'panic', message: string }} PanicMessage */
/** Test hook: make rollout worker `index` throw on its next job, or terminate it. @typedef {{ type: 'pool_fault', index: number, how: 'throw'|'terminate' }} PoolFaultMessage */
/** The rollout workers a side plans with: `size` (1: none, its own worker rolls out), the
 *  `asked` size, and `why` it is smaller in a word or two ('replay': a committed run, nothing planned;
 *  'time budget': the clock stops between chunks there). @typedef {{ size: number, asked: number, why: string }} PoolInfo */

/**
 * @typedef {InitMessage | RunMessage | PauseMessage | StepMessage | LimitMessage | SpeedMessage
 *   | InspectMessage | SetMessage | DisturbMessage | ChangeMessage | ReplanMessage | LensMessage
 *   | LensPairMessage | CovarianceMessage | PanicMessage | PoolFaultMessage} ToWorkerMessage
 */

/** Messages a race worker sends to the main thread (`type` field). */
export const FromWorker = Object.freeze({
  READY: 'ready',
  FRAME: 'frame',
  INSPECTION: 'inspection',
  REPLANNED: 'replanned',
  INFO: 'info',
  STATE: 'state',
  PLANNING: 'planning',
  LENS: 'lens',
  LENS_PAIR: 'lens_pair',
  COVARIANCE: 'covariance',
  ERROR: 'error',
});

/** The Controller is built. @typedef {{ type: 'ready', info: ControllerInfo }} ReadyBody */
/**
 * One control step's result (step 0: right after INIT, before any step).
 * - digest: running FNV-1a digest of actions and rewards, 16 hex digits (as the CLI's)
 * - msPerStep: wall time of plan + env step, measured with performance.now() in the worker
 * - msFrame: wall time spent building this frame's arrays
 * - stats: one value per info.stat_names entry: RUN_STATS, then the world's own (worlds())
 * - state: car racing: car_state_len (6) values per car: x, y (m), ψ (rad), |v| (m/s), β (rad),
 *   δ (rad); MountainCar: [x, v, sin(3x)]; MuJoCo: qpos
 * - planned: T × trace_len, the planned (weighted-mean) trajectory
 * - iteration: the final AIS batch of this step, or null at step 0
 * - bodies (MuJoCo only): ngeom × 12, each geom's position (3) and row-major rotation (9) at
 *   this qpos (mj_kinematics in the worker), for the side view
 * - batches: every batch of this step at a glance, for the cost-per-batch chart (null at step 0
 *   and in a replay)
 * - pool (a side with rollout workers): what its rule measured, and how many batches it sent
 * @typedef {{ type: 'frame', step: number, digest: string, msPerStep: number, msFrame: number,
 *   stats: Float64Array, state: Float32Array, planned: Float32Array, iteration: Iteration|null,
 *   bodies?: Float32Array, batches: Batches|null, pool?: import('./pool.js').PoolStats }} FrameBody
 */
/**
 * All batches of the last control step; `planTerms`: the plan's cost terms (info.cost_terms)
 * then its total (absent when there was no step).
 * @typedef {{ type: 'inspection', step: number, iterations: Iteration[], planTerms?: Float64Array }} InspectionBody
 */
/** A REPLAN's answer. @typedef {{ type: 'replanned', step: number, result: Replan }} ReplannedBody */
/** A LENS's answer (null, with `error`, when the step could not be seen so). @typedef {{ type: 'lens', step: number, lens: Lens|null, error?: string }} LensBody */
/** The other method's lens of one state: a Lens with the copy's method. @typedef {Lens & { label: string, method: string, samples: number, ais_iterations: number }} OtherLens */
/** A LENS_PAIR's answer (null, with `error`, when it could not be made). @typedef {{ type: 'lens_pair', step: number, pair: { own: Lens, other: OtherLens }|null, error?: string }} LensPairBody */
/** A COVARIANCE's answer: one image per batch of the step. @typedef {{ type: 'covariance', step: number, images: CovarianceImage[] }} CovarianceBody */
/** A scheduled parameter change took effect: the new Controller.info(). @typedef {{ type: 'info', info: ControllerInfo }} InfoBody */
/**
 * The worker started or stopped playing (seq: of the RUN/PAUSE/STEP it answers).
 * @typedef {{ type: 'state', seq: number, running: boolean, done: boolean, steps: number }} StateBody
 */
/**
 * The worker starts planning control step `step` (the `step` of the FRAME that will follow);
 * the page times it, to show a side that is still planning.
 * @typedef {{ type: 'planning', step: number }} PlanningBody
 */
/**
 * A call failed. `fatal`: the wasm module panicked (message = the panic message); the worker is
 * unusable and must be replaced. `scope` 'change': a CHANGE was refused.
 * @typedef {{ type: 'error', message: string, fatal: boolean, scope?: string }} ErrorBody
 */
/**
 * @typedef {ReadyBody | FrameBody | InspectionBody | ReplannedBody | InfoBody | StateBody
 *   | PlanningBody | LensBody | LensPairBody | CovarianceBody | ErrorBody} FromWorkerBody
 */
/** @typedef {FromWorkerBody & { id: SideId, epoch: number }} FromWorkerMessage */

/** Messages the Experiment tab sends to a trial worker. */
export const ToExperiment = Object.freeze({ TRIAL: 'trial' });
/** Messages a trial worker sends back. */
export const FromExperiment = Object.freeze({ RESULT: 'result', ERROR: 'error' });

/**
 * Run trial `trial` of `config` (seed = config.seed + trial) with the core's run_trial, as
 * `mpopi run --trials N --seed S` does; `job` is echoed in the answer.
 * @typedef {{ type: 'trial', job: number, config: Config, trial: number }} TrialMessage
 */
/**
 * The trial's outcome (the fields of the CLI's JSON trial line) and its wall time.
 * @typedef {{ type: 'result', job: number, result: TrialResult, ms: number }} TrialResultMessage
 */
/**
 * The trial failed; `fatal`: the wasm module panicked (this worker is unusable).
 * @typedef {{ type: 'error', job: number, error: string, fatal: boolean }} TrialErrorMessage
 */
/** @typedef {TrialResultMessage | TrialErrorMessage} FromExperimentMessage */

/**
 * One trial's outcome from run_trial: `{ trial, seed, planner, total_reward, steps,
 * reward_per_step, success, digest, ...the world's metrics }` (null where one does not apply).
 * @typedef {{ trial: number, seed: string, planner: string, total_reward: number, steps: number,
 *   reward_per_step: number, success: boolean, digest: string } & Record<string, number|string|boolean|null>} TrialResult
 */

/**
 * A planner's settings as the core reports them (Controller.info().settings, default_settings).
 * @typedef {{ method: string, samples: number, ais_iterations: number, horizon: number,
 *   lambda: number, action_std: number[] } & Record<string, string|number|number[]|null>} PlannerSettings
 */
/**
 * The planner part of a config: the settings form's values, numbers where they read as numbers
 * (otherwise the text, so that the core names the problem); missing fields take the reference
 * defaults.
 * @typedef {{ method: string } & Record<string, string|number|(string|number)[]>} PlannerConfig
 */
/**
 * The `config` of INIT, as Controller::new and validate() in src/wasm/config.rs take it.
 * `replay` (MuJoCo): play the committed native run of these settings (www/data/); `disturb`:
 * the schedule `STEP:kick:VALUE,...,STEP:set:FIELD=VALUE,...`; `time_budget_ms`: a same-time
 * race (MPPI's batch grows to 8192 samples in that time, MPOPI stops its AIS iterations when it
 * is spent); `rocks` (the 2-D lesson): its rocks moved, `x,y/x,y/x,y`.
 * @typedef {{ env: string, seed: string, planner: PlannerConfig, cars?: number|string,
 *   replay?: boolean, max_steps?: number|string, disturb?: string, time_budget_ms?: number|string, rocks?: string }} Config
 */
/**
 * validate()'s answer for an invalid config: the field and the core's learner-readable message.
 * @typedef {{ scope: 'env'|'planner', parameter: string, message: string }} ConfigError
 */

/**
 * Controller.info(): static facts about a controller (src/wasm/controller.rs), plus, from
 * www/mujoco-worker.js, `geoms` (MuJoCo) and `replay` (a replayed native run: no planning).
 * @typedef {object} ControllerInfo
 * @property {string} env           the world (core.js worlds())
 * @property {number} cars
 * @property {string} seed
 * @property {number|null} max_steps
 * @property {string} method
 * @property {string} label
 * @property {number} samples
 * @property {number} ais_iterations
 * @property {number} effective_samples
 * @property {number} horizon
 * @property {number} trace_len
 * @property {number} action_dim
 * @property {number} car_state_len
 * @property {string[]} stat_names   the layout of FRAME.stats: RUN_STATS, then the world's stats
 * @property {string} disturb        the schedule
 * @property {string[]} cost_terms   the names a sample's cost splits into (empty: not split)
 * @property {Record<string, [string, string]>} [term_help]   what each cost term means, by name: [a few words, a
 *   sentence], written by the core from the constants its reward uses
 * @property {number|null} time_budget_ms   null: same samples
 * @property {number} control_period_s
 * @property {PlannerSettings} settings
 * @property {PoolInfo} [pool]       the rollout workers it plans with (the worker sets it at READY)
 * @property {Geoms} [geoms]
 * @property {{ seed: number, mujoco: string, digest: string, steps: number }} [replay]
 */
/**
 * The static drawing facts of a MuJoCo model: per geom its type (mjtGeom), size (3) and rgba (4),
 * its limb (the torso's child body whose chain holds it; -1: the torso's own) and whether that
 * limb is attached behind the torso (back = 1), for shading (mujoco-sim.js geomInfo).
 * @typedef {{ ngeom: number, type: Int32Array, size: Float32Array, rgba: Float32Array, limb: Int32Array,
 *   back: Uint8Array }} Geoms
 */

/**
 * An ITERATION object (Controller.iteration, built in src/wasm/frames.rs): one AIS batch.
 * @typedef {object} Iteration
 * @property {number} index          0-based ℓ
 * @property {number} count          batches drawn this step
 * @property {boolean} final         this batch formed U
 * @property {number} samples        K
 * @property {number} kept           trajectories sent
 * @property {boolean} thinned       kept < K
 * @property {number} ess            1/Σw² of this batch's λ-weights
 * @property {number} minCost
 * @property {number} selected       distinct samples the AIS step chose (core.js MethodInfo.chosen)
 * @property {number} selectedTotal  with multiplicity
 * @property {number} elites         CE/CMA elite count, else 0
 * @property {Uint32Array} sample    each kept trajectory's sample number k
 * @property {Float32Array} traces   kept × T × trace_len, ordered worst-ranked → best
 * @property {Float32Array} info     kept × INFO_STRIDE = [rank (0 best … 1 worst), weight, times selected, cost]
 * @property {Float32Array} weights  K: every sample's weight, for the histogram
 * @property {Float32Array} mean     T × trace_len: the proposal mean U′ of this batch, rolled out
 * @property {Float64Array} [terms]  INSPECTION / REPLANNED only: kept × (cost_terms + 1), each
 *   cost term, then the control cost; they sum to S_k
 * @property {Float64Array} [cost]   INSPECTION / REPLANNED only: S_k of each kept sample
 */
export const INFO_STRIDE = 4;

/**
 * Controller.replan's answer: the last step planned again by a copy with other settings.
 * @typedef {{ step: number, label: string, method: string, samples: number, ais_iterations: number,
 *   horizon: number, iterations: Iteration[], planned: Float32Array, planTerms: Float64Array }} Replan
 */

/**
 * Controller.batches(): one value per batch of the last step (K, the lowest and the median cost,
 * the samples whose rollout met no penalty), then every batch's costs one after another.
 * @typedef {{ samples: Float64Array, best: Float64Array, median: Float64Array, clean: Float64Array, costs: Float64Array }} Batches
 */
/**
 * The lens's plane: two named entries ([t, channel] each; `zero`: through 0 instead of the
 * step's U), or another side's axes (2·mT values).
 * @typedef {{ first: number[], second: number[], zero?: boolean } | { axes: Float64Array }} LensPlane
 */
/**
 * One batch through the lens: each sample's coordinates (a, b), the proposal's mean and its
 * covariance on the plane (aa, ab, bb), the costs and how often the AIS step chose each sample.
 * `clean`: how many of its samples' rollouts met no penalty.
 * @typedef {{ points: Float32Array, mean: Float64Array, cov: Float64Array, costs: Float64Array, chosen: Uint32Array, clean: number, ess: number }} LensBatch
 */
/**
 * Controller.lens(): the last step on a plane (src/lens.rs); `grid.costs` row-major by b then a;
 * `from`: the state the step was planned from (as FRAME.state).
 * @typedef {{ axes: Float64Array, origin: Float64Array, names: string[]|null, iterations: LensBatch[],
 *   plan: Float64Array, grid: { a0: number, a1: number, b0: number, b1: number, cells: number, costs: Float64Array },
 *   from: Float32Array, step: number }} Lens
 */
/**
 * Controller.correlation(): a batch's proposal as its correlation matrix, channel-major (each
 * channel's T steps together), `size` × `size` pixels averaged over blocks; `spread`: each
 * element's σ in that order (mT), `prior`: the prior's σ per channel (m).
 * @typedef {{ image: Float32Array, size: number, channels: string[], horizon: number, spread: Float64Array, prior: number[] }} CovarianceImage
 */

/**
 * What a race worker calls on its controller: the wasm Controller's methods, which
 * www/mujoco-worker.js's ReplayController implements too (a missing one is a type error).
 * @typedef {Pick<import('./pkg/mpopi.js').Controller, 'info' | 'steps' | 'done' | 'digest' | 'step'
 *   | 'state' | 'stats' | 'planned' | 'iterations' | 'iteration' | 'inspect' | 'disturb'
 *   | 'settings_changed' | 'plan_terms' | 'replan' | 'change' | 'batches' | 'lens' | 'lens_pair' | 'correlation' | 'free'>} ControllerApi
 */

/** Most rollout workers a side may have (`cores` in a link, Settings' Workers per side). */
export const MAX_POOL = 16;

/** Default number of sampled trajectories per iteration sent to the page. */
export const DEFAULT_TRACE_CAP = 200;

/** The typed arrays of a worker → main message, for the transfer list. @param {FromWorkerBody} msg */
export function transferables(msg) {
  /** @type {ArrayBuffer[]} */
  const out = [];
  /** @param {ArrayBufferView|null|undefined} a */
  const add = (a) => { if (a && a.buffer instanceof ArrayBuffer && !out.includes(a.buffer)) out.push(a.buffer); };
  /** @param {Iteration|null} it */
  const addIter = (it) => { if (it) for (const a of [it.traces, it.info, it.weights, it.mean, it.sample, it.terms, it.cost]) add(a); };
  if (msg.type === 'frame') {
    for (const a of [msg.stats, msg.state, msg.planned, msg.bodies]) add(a);
    addIter(msg.iteration);
    if (msg.batches) for (const a of Object.values(msg.batches)) add(a);
  }
  /** @param {Lens} l */
  const addLens = (l) => {
    for (const a of [l.axes, l.origin, l.plan, l.grid.costs, l.from]) add(a);
    for (const it of l.iterations) for (const a of [it.points, it.mean, it.cov, it.costs, it.chosen]) add(a);
  };
  if (msg.type === 'lens' && msg.lens) addLens(msg.lens);
  // The pair's two lenses share one grid (one array, listed once).
  if (msg.type === 'lens_pair' && msg.pair) { addLens(msg.pair.own); addLens(msg.pair.other); }
  if (msg.type === 'covariance') for (const im of msg.images) add(im.image);
  if (msg.type === 'inspection') { add(msg.planTerms); msg.iterations.forEach(addIter); }
  if (msg.type === 'replanned') { add(msg.result.planned); add(msg.result.planTerms); msg.result.iterations.forEach(addIter); }
  return out;
}

/** The run's own stats, first in every Controller's info().stat_names (the core's RUN_STATS, in
 *  order); the world's own stats (worlds()[i].stats) follow them. */
export const RUN_STATS = /** @type {const} */ (['steps', 'time_s', 'reward', 'total_reward', 'done', 'success', 'iterations',
  'rollouts', 'ess', 'min_cost', 'degenerate', 'samples', 'ais_iterations', 'kick']);

/** Every world's own stats, the names the page may read besides RUN_STATS (tests/js/protocol
 *  checks both lists against the core, so a renamed stat fails there and in the type check). */
export const WORLD_STATS = /** @type {const} */ (['laps', 'lap1_time', 'lap2_time', 'speed', 'speed_max', 'beta_deg',
  'distance', 'viol_beta', 'viol_track', 'viol_collision', 'progress_laps', 'cars', 'position', 'velocity',
  'x', 'y', 'to_go', 'off_floor', 'angle_deg']);

/** @typedef {typeof RUN_STATS[number] | typeof WORLD_STATS[number]} StatName */

/** The stats layout of one controller (info.stat_names): reads a stat by name, and throws for a
 *  name the layout lacks, so a missing or renamed stat fails loudly instead of blanking a row. */
export class StatLayout {
  /** @param {string[]} names @param {string} env */
  constructor(names, env) {
    this.names = names;
    this.env = env;
    /** @type {Map<string, number>} */
    this.index = new Map(names.map((n, i) => [n, i]));
  }

  /** Whether this layout has stat `name`. @param {StatName} name */
  has(name) { return this.index.has(name); }

  /** Where stat `name` sits in a FRAME's stats. @param {StatName} name */
  at(name) {
    const i = this.index.get(name);
    if (i === undefined) throw new Error(`${this.env} has no stat '${name}' (its stats: ${this.names.join(', ')})`);
    return i;
  }

  /** Stat `name` of a FRAME's `stats`. @param {ArrayLike<number>} stats @param {StatName} name */
  get(stats, name) { return stats[this.at(name)]; }
}

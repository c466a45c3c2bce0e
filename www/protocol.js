// The message protocol between the page (main.js) and each controller's module worker
// (worker.js). Every field is documented here, in one place.
//
// One worker per controller ("a" = left/orange, "b" = right/blue). The worker owns the wasm
// `Controller` (src/wasm/controller.rs): the environment, the planner and its recording. The main thread
// never holds simulation state; it draws the latest frame and sends control messages.
// Every worker → main message carries the worker's `id` and the `epoch` of the INIT it answers
// (so frames of a replaced controller can be dropped).
// Typed arrays in worker → main messages are fresh copies and are *transferred* (listed in the
// postMessage transfer list), never serialised as JSON.

/** Messages the main thread sends to a worker (`type` field). */
export const ToWorker = Object.freeze({
  /** { type, id: 'a'|'b', epoch, config } — build a new Controller from `config` (see below), dropping
   *  the old one; the worker stays paused. Replies READY then FRAME (step 0), or ERROR. */
  INIT: 'init',
  /** { type, seq, speed, limit, until } — play. `seq`: a number the page increases with every
   *  RUN/PAUSE/STEP; STATE echoes the latest, so stale STATEs can be told apart. `speed`: multiple of real time (1 = 10 control steps
   *  per second, the car's 0.1 s control period); `Infinity` = as fast as it goes. `limit`: do
   *  not take step number limit+1 until a LIMIT message raises it (keeps both controllers in
   *  step; Infinity = free). `until`: pause by itself after this many steps (Infinity = never). */
  RUN: 'run',
  /** { type, seq } — stop after the step in progress; replies STATE. */
  PAUSE: 'pause',
  /** { type, seq } — take exactly one control step and stay paused; replies FRAME then STATE. */
  STEP: 'step',
  /** { type, limit } — raise (or lower) the lockstep limit of RUN. */
  LIMIT: 'limit',
  /** { type, speed } — change the simulation speed while playing (live). */
  SPEED: 'speed',
  /** { type, cap } — send every AIS iteration of the last control step; replies INSPECTION.
   *  `cap`: most sampled trajectories per iteration (thinned evenly by weight rank). */
  INSPECT: 'inspect',
  /** { type, cap } — live option: trajectories per iteration in FRAMEs (default 200). */
  SET: 'set',
  /** { type, step, value } — schedule a push (a kick of `value`, src/disturb.rs) before control
   *  step `step` (0-based: when `step` steps have been taken); ERROR if that step is past. */
  DISTURB: 'disturb',
  /** { type, step, assignment } — change a planner parameter (`FIELD=VALUE`, src/disturb.rs) from
   *  control step `step` on, part of the run's schedule (`STEP:set:FIELD=VALUE`); ERROR (with
   *  scope 'change') if the step is past or the planner would refuse the value (nothing changes). */
  CHANGE: 'change',
  /** { type, planner, cap } — re-plan the last control step on a copy, from the same state and
   *  nominal plan, with `planner` (PlannerSettings, e.g. the other side's); replies REPLANNED.
   *  The race is not touched. */
  REPLAN: 'replan',
  /** { type, message } — test hook: make the wasm module panic with `message`. */
  PANIC: 'panic',
});

/** Messages a worker sends to the main thread (`type` field). */
export const FromWorker = Object.freeze({
  /** { type, id, info } — the Controller is built. `info` is Controller.info():
   *  { env: 'car-racing'|'mountain-car'|'half-cheetah'|'ant', cars, seed (string), max_steps, method, label, samples,
   *    ais_iterations, effective_samples, horizon, trace_len, action_dim, car_state_len,
   *    disturb (the schedule, STEP:kick:VALUE,...,STEP:set:FIELD=VALUE,...), time_budget_ms (null: same samples),
   *    cost_terms: string[] (the names a sample's cost splits into; empty: not split),
   *    control_period_s (simulated seconds per control step; MuJoCo's 0.05 paces its RUN),
   *    MuJoCo only (www/mujoco-worker.js): geoms { ngeom, type: Int32Array, size: Float32Array
   *    (3 per geom), rgba: Float32Array (4 per geom) } and, for a replay, replay { seed, mujoco,
   *    digest, steps } (the native run played; no planning, no AIS iterations),
   *    stat_names: string[] (the layout of `stats` below), settings: PlannerSettings } */
  READY: 'ready',
  /** { type, id, step, digest, msPerStep, msFrame, stats, state, planned, iteration }
   *  - step: control steps taken (0 right after INIT, before any step)
   *  - digest: running FNV-1a digest of actions and rewards, 16 hex digits (as the CLI's)
   *  - msPerStep: wall time of plan + env step, measured with performance.now() in the worker
   *  - msFrame: wall time spent building this frame's arrays
   *  - stats: Float64Array, one value per info.stat_names entry (NaN where not applicable):
   *      steps, time_s, reward, total_reward, done, success, iterations, rollouts, ess,
   *      min_cost, degenerate, samples, ais_iterations, laps, lap1_time, lap2_time, speed,
   *      speed_max, beta_deg, distance, viol_beta, viol_track, viol_collision, progress_laps,
   *      position, velocity, cars, kick (the push applied before this step, 0: none)
   *  - state: Float32Array. Car racing: car_state_len (6) values per car: x, y (m), ψ (rad),
   *      |v| (m/s), β (rad), δ (rad). MountainCar: [x, v, sin(3x)]. MuJoCo: qpos.
   *  - planned: Float32Array, T × trace_len: the planned (weighted-mean) trajectory
   *      (car: x, y of every car at each future step; MountainCar: x at each future step)
   *  - iteration: the final AIS batch of this step (an ITERATION object, below) or null at step 0
   *  - bodies (MuJoCo only): Float32Array ngeom × 12, each geom's position (3) and row-major
   *      rotation (9) at this qpos (mj_kinematics in the worker), for the side view
   *  Transfer list: every typed array's buffer. */
  FRAME: 'frame',
  /** { type, id, step, iterations: ITERATION[], planTerms } — all batches of the last control
   *  step; `planTerms`: Float64Array, the plan's cost terms (info.cost_terms) then its total. */
  INSPECTION: 'inspection',
  /** { type, id, step, result } — a REPLAN's answer: result = { step, label, method, samples,
   *  ais_iterations, horizon, iterations: ITERATION[], planned, planTerms } (Controller.replan). */
  REPLANNED: 'replanned',
  /** { type, id, info } — a scheduled parameter change took effect: the new Controller.info(). */
  INFO: 'info',
  /** { type, id, seq, running, done, steps } — the worker started or stopped playing (seq: of the
   *  RUN/PAUSE/STEP it answers). */
  STATE: 'state',
  /** { type, id, step } — the worker starts planning control step `step` (the `step` of the FRAME
   *  that will follow). The page times it, to show a side that is still planning. */
  PLANNING: 'planning',
  /** { type, id, message, fatal, scope?, parameter? } — a call failed. `fatal`: the wasm module
   *  panicked (message = the panic message); the worker is unusable and must be replaced. */
  ERROR: 'error',
});

/** An ITERATION object (Controller.iteration, built in src/wasm/frames.rs):
 *  { index (0-based ℓ), count (batches drawn this step), final (this batch formed U),
 *    samples (K), kept (trajectories sent), thinned (kept < K), ess (1/Σw² of this batch's
 *    λ-weights), minCost, selected (distinct samples the AIS step chose: elites/resampled),
 *    selectedTotal (with multiplicity), elites (CE/CMA elite count, else 0),
 *    sample: Uint32Array kept (each kept trajectory's sample number k),
 *    traces: Float32Array kept × T × trace_len, ordered worst-ranked → best (draw in order),
 *    info: Float32Array kept × 4 = [rank (0 best … 1 worst), weight, times selected, cost],
 *    weights: Float32Array K (every sample's weight, for the histogram),
 *    mean: Float32Array T × trace_len (the proposal mean U′ of this batch, rolled out),
 *    and in INSPECTION / REPLANNED only: terms: Float64Array kept × (cost_terms + 1) (each cost
 *    term of info.cost_terms, then the control cost; they sum to S_k), cost: Float64Array kept
 *    (S_k in full precision) } */
export const INFO_STRIDE = 4;

/** The `config` of INIT, as Controller::new and validate() in src/wasm/config.rs take it:
 *  { env: 'car-racing'|'mountain-car'|'half-cheetah'|'ant', cars: 1..6 (car only), seed: number|string,
 *    replay?: true (MuJoCo: play the committed native run of these settings, www/data/),
 *    max_steps?: number (car only; default 2500), disturb?: 'STEP:kick:VALUE,...' (pushes),
 *    time_budget_ms?: number (a same-time race: MPPI's batch grows to 8192 samples in that time,
 *    MPOPI stops its AIS iterations when it is spent), planner: PlannerSettings } where
 *  PlannerSettings = { method: 'mppi'|'mu'|'mu-sigma'|'pmc'|'ce'|'cma', horizon, samples,
 *    ais_iterations, lambda, alpha, action_std: number[] (one per action channel: steer, pedal
 *    per car), lambda_ais, elite_fraction, cov_estimator: 'mle'|'lw'|'ss'|'rblw'|'oas',
 *    cma_sigma, max_rollouts?: number }. Missing planner fields take the reference defaults. */
export const CONTROL_PERIOD_S = 0.1;

/** Default number of sampled trajectories per iteration sent to the page. */
export const DEFAULT_TRACE_CAP = 200;

/** The typed arrays of a FRAME or INSPECTION message, for the transfer list. */
export function transferables(msg) {
  const out = [];
  const add = (a) => { if (a && a.buffer instanceof ArrayBuffer) out.push(a.buffer); };
  const addIter = (it) => { if (it) for (const k of ['traces', 'info', 'weights', 'mean', 'sample', 'terms', 'cost']) add(it[k]); };
  for (const k of ['stats', 'state', 'planned', 'planTerms']) add(msg[k]);
  addIter(msg.iteration);
  if (msg.iterations) msg.iterations.forEach(addIter);
  if (msg.result) { add(msg.result.planned); add(msg.result.planTerms); msg.result.iterations.forEach(addIter); }
  return out;
}

/** Index of every stat name: `const S = statIndex(info.stat_names); stats[S.ess]`. */
export function statIndex(names) {
  return Object.fromEntries(names.map((n, i) => [n, i]));
}

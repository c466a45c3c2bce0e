//! The [`Controller`]: one side of the race (an environment and its planner) that a worker steps.

use super::config::{js_error, parse_config, planner_settings, PageWorld};
use super::frames::iteration_object;
use super::{get, set};
use crate::env::car::entry::CAR_SNAPSHOT_LEN;
use crate::env::Environment;
use crate::episode::Episode;
use crate::lens::{
    batch_figures, correlation_image, grid_costs, spread_by_channel, BatchFigures, Grid, Plane, PlaneChoice,
};
use crate::planner::{Ask, IterationRecord, Progress, Rollouts, StepRecord};
use crate::pool::{encode, pieces};
use crate::settings::PlannerSettings;
use crate::world::WorldSpec;
use js_sys::{Array, Float32Array, Float64Array, Object, Uint32Array, Uint8Array};
use wasm_bindgen::prelude::*;
use web_sys::{Performance, WorkerGlobalScope};

/// Names of the run's values at the head of [`Controller::stats`], in order; the world's own
/// stats follow (its registry entry's `stats`; `info().stat_names` lists them all).
pub const RUN_STATS: [&str; 14] = [
    "steps",          // control steps taken
    "time_s",         // simulated seconds (steps × the world's control period)
    "reward",         // reward of the last step
    "total_reward",   // cumulative reward
    "done",           // 1 once the episode is over
    "success",        // 1 if the finished episode counts as a success
    "iterations",     // AIS batches drawn in the last control step (≤ L)
    "rollouts",       // rollouts used in the last control step (K × iterations)
    "ess",            // effective sample size 1/Σw² of the final weights
    "min_cost",       // lowest cost of the final batch
    "degenerate",     // 1 if every final cost was non-finite
    "samples",        // K
    "ais_iterations", // L
    "kick",           // size of the push applied before the last control step (0: none)
];

/// Values per car in [`Controller::state`] for car racing: x, y, ψ, |v|, β, δ.
pub const CAR_STATE_LEN: usize = CAR_SNAPSHOT_LEN;

/// One side of the race: an environment and its planner, stepped by the page's worker.
#[wasm_bindgen]
pub struct Controller {
    /// The run: world, planner, schedule, digest and totals, stepped by the loop the CLI's
    /// trials run too.
    run: Episode<PageWorld>,
    spec: WorldSpec,
    seed: u64,
    max_steps: Option<usize>,
    time_budget_ms: Option<f64>,
    kick: f64,
    /// The world and the nominal U the last control step was planned from (for its inspection
    /// and the one-state re-plan).
    before: Option<(PageWorld, Vec<f64>)>,
    /// A scheduled parameter change took effect at the last step (`info()` has changed).
    changed: bool,
}

/// The worker's clock in milliseconds: `performance.now()` of the worker scope (or of the
/// window / node global elsewhere, e.g. in tests).
fn now_ms() -> Option<f64> {
    let global = js_sys::global();
    if let Some(scope) = global.dyn_ref::<WorkerGlobalScope>() {
        return scope.performance().map(|p| p.now());
    }
    let perf = js_sys::Reflect::get(&global, &JsValue::from_str("performance")).ok()?;
    perf.dyn_into::<Performance>().ok().map(|p| p.now())
}

#[wasm_bindgen]
impl Controller {
    /// Builds a controller from `{ env, cars, seed, max_steps?, planner: {...} }`: resets the
    /// environment from `seed` and seeds the planner with `seed`, as the CLI's trial 0 does.
    /// Missing planner fields take the environment's reference defaults for that method.
    #[wasm_bindgen(constructor)]
    pub fn new(config: JsValue) -> Result<Controller, JsError> {
        let c = parse_config(&config).map_err(js_error)?;
        let world: PageWorld = c.spec.build().map_err(js_error)?;
        let mut run = Episode::new(&world, c.settings, c.seed, c.schedule).map_err(|e| JsError::new(&e.to_string()))?;
        run.planner.set_recording(true);
        Ok(Controller {
            run,
            spec: c.spec,
            seed: c.seed,
            max_steps: c.max_steps,
            time_budget_ms: c.time_budget_ms,
            kick: 0.0,
            before: None,
            changed: false,
        })
    }

    /// Schedules a push of `value` (see `crate::disturb`) before control step `step` (0-based:
    /// when `step` steps have been taken). Fails for a step already planned or a bad value.
    pub fn disturb(&mut self, step: usize, value: f64) -> Result<(), JsError> {
        self.run.schedule_kick(step, value).map_err(|m| JsError::new(&m))
    }

    /// Schedules planner parameter changes, `FIELD=VALUE[,...]` (see `crate::disturb`), from
    /// control step `step` on. Fails for a step already planned, or a value the planner would refuse
    /// there; then the schedule is unchanged.
    pub fn change(&mut self, step: usize, assignment: &str) -> Result<(), JsError> {
        self.run.schedule_changes(step, assignment).map_err(|m| JsError::new(&m))
    }

    /// Whether a scheduled parameter change took effect at the last control step (then
    /// `info()` describes the new settings).
    pub fn settings_changed(&self) -> bool {
        self.changed
    }

    /// The disturbance schedule as `STEP:kick:VALUE,...` (the URL's and the CLI's `--disturb`).
    pub fn schedule(&self) -> String {
        self.run.schedule.to_string()
    }

    /// Plans one control step, applies the action and returns the step's reward. Fails once the
    /// episode is over.
    pub fn step(&mut self) -> Result<f64, JsError> {
        self.prepare_step()?;
        // A time budget plans against the clock from now: (budget, start) in ms.
        let clock = match self.time_budget_ms {
            None => None,
            Some(budget) => Some((
                budget,
                now_ms().ok_or_else(|| JsError::new("no performance.now() clock here: a time budget needs one"))?,
            )),
        };
        Ok(self.run.act(|p, world| match clock {
            Some((budget, t0)) => {
                let mut stop = |_: &Progress| now_ms().is_none_or(|t| t - t0 >= budget);
                p.plan_anytime(world, &mut stop);
            }
            None => {
                p.plan(world);
            }
        }))
    }

    /// Starts a control step whose batches the page's rollout pool rolls out: the schedule's
    /// push and changes, then the planner's first ask. Then, while [`Controller::ask`] names a
    /// batch: [`Controller::draw_batch`], the pieces to the pool, [`Controller::take_rollouts`]
    /// for each, [`Controller::tell`]; then [`Controller::end_step`]. The same bits as `step()`.
    pub fn begin_step(&mut self) -> Result<(), JsError> {
        if self.time_budget_ms.is_some() {
            return Err(JsError::new("a time-budgeted run plans in its side's own worker, not in the rollout pool"));
        }
        self.prepare_step()?;
        self.run.planner.begin_step(&self.run.env);
        Ok(())
    }

    /// The batch ℓ the step under way needs rolled out next, or −1 once it is planned.
    pub fn ask(&self) -> i32 {
        match self.run.planner.ask() {
            Ask::Batch { iteration, .. } => iteration as i32,
            Ask::Done => -1,
        }
    }

    /// Draws batch `iteration` and returns its control sequences, K × (T·m).
    pub fn draw_batch(&mut self, iteration: usize) -> Float64Array {
        Float64Array::from(self.run.planner.draw_batch(iteration))
    }

    /// Draws the asked batch `iteration` and rolls it out here, in the side's own worker (the
    /// pool's rule keeps a batch here when that has been faster): the same bits as the pool's.
    pub fn roll_here(&mut self, iteration: usize) {
        let k = self.run.planner.settings().samples;
        self.run.planner.roll_out(&self.run.env, iteration, 0..k);
    }

    /// The pieces of the asked batch for `workers` rollout workers: [start, end, start, end, …].
    pub fn pieces(&self, workers: usize) -> Uint32Array {
        let ranges = pieces(self.run.planner.settings().samples, workers);
        let flat: Vec<u32> = ranges.iter().flat_map(|r| [r.start as u32, r.end as u32]).collect();
        Uint32Array::from(&flat[..])
    }

    /// Takes back the rollouts of samples `start..end` (`RolloutWorker::roll_out`'s answer).
    pub fn take_rollouts(
        &mut self,
        start: usize,
        end: usize,
        costs: Float64Array,
        penalised: Uint8Array,
        traces: Float32Array,
    ) -> Result<(), JsError> {
        let rollouts = Rollouts {
            costs: costs.to_vec(),
            penalised: penalised.to_vec().into_iter().map(|b| b != 0).collect(),
            traces: traces.to_vec(),
        };
        self.run.planner.take_rollouts(start..end, &rollouts).map_err(|m| JsError::new(&m))
    }

    /// The asked batch is rolled out: the planner updates its proposal, or plans the step.
    pub fn tell(&mut self) {
        self.run.planner.tell(&self.run.env, false);
    }

    /// Takes the planned step: applies its action, returns its reward.
    pub fn end_step(&mut self) -> Result<f64, JsError> {
        if self.ask() != -1 {
            return Err(JsError::new("the control step is not planned yet: roll out every batch it asks for first"));
        }
        Ok(self.run.apply_action())
    }

    /// T: the horizon the asked batch is rolled out over.
    pub fn horizon(&self) -> usize {
        self.run.planner.settings().horizon
    }

    /// The world log from entry `from` on (`RolloutWorker::apply` replays it).
    pub fn log_since(&self, from: usize) -> Float64Array {
        Float64Array::from(&encode(&self.run.log[from.min(self.run.log.len())..])[..])
    }

    /// Entries in the world log.
    pub fn log_len(&self) -> usize {
        self.run.log.len()
    }

    /// Whether the episode is over (car: 2 laps, a violation limit or the step cap;
    /// MountainCar: goal or 200 steps).
    pub fn done(&self) -> bool {
        self.run.env.done()
    }

    /// Control steps taken.
    pub fn steps(&self) -> usize {
        self.run.steps
    }

    /// The running FNV-1a digest over every action value and reward, as 16 hex digits (the
    /// CLI's `digest` for a run of the same number of steps).
    pub fn digest(&self) -> String {
        format!("{:016x}", self.run.digest.value())
    }

    /// The last action applied (2 per car: steer, pedal; MountainCar: force).
    pub fn action(&self) -> Float64Array {
        Float64Array::from(&self.run.action[..])
    }

    /// Static facts about this controller: `{ env, cars, seed, max_steps, method, label,
    /// samples, ais_iterations, effective_samples, horizon, trace_len, action_dim, stat_names,
    /// car_state_len, disturb, cost_terms, term_help (each cost term's name → [a few words, a
    /// sentence] on what it means), time_budget_ms, control_period_s (simulated seconds per
    /// control step: car 0.1, MuJoCo 0.05, MountainCar 1), settings }`.
    pub fn info(&self) -> Result<JsValue, JsError> {
        let s = self.run.planner.settings();
        let o = Object::new();
        set(&o, "env", &JsValue::from_str(self.run.env.name()));
        set(&o, "cars", &JsValue::from_f64(self.run.env.cars() as f64));
        set(&o, "seed", &JsValue::from_str(&self.seed.to_string()));
        set(&o, "max_steps", &self.max_steps.map_or(JsValue::NULL, |m| JsValue::from_f64(m as f64)));
        set(&o, "method", &JsValue::from_str(s.method.name()));
        set(&o, "label", &JsValue::from_str(s.method.label()));
        set(&o, "samples", &JsValue::from_f64(s.samples as f64));
        set(&o, "ais_iterations", &JsValue::from_f64(s.ais_iterations as f64));
        set(&o, "effective_samples", &JsValue::from_f64(s.effective_samples() as f64));
        set(&o, "horizon", &JsValue::from_f64(s.horizon as f64));
        set(&o, "trace_len", &JsValue::from_f64(self.trace_len() as f64));
        set(&o, "action_dim", &JsValue::from_f64(self.action_dim() as f64));
        set(&o, "car_state_len", &JsValue::from_f64(CAR_STATE_LEN as f64));
        let world_stats = self.run.env.info().stats.iter().map(|s| s.name);
        let names: Array = RUN_STATS.iter().copied().chain(world_stats).map(JsValue::from_str).collect();
        set(&o, "stat_names", &names);
        set(&o, "disturb", &JsValue::from_str(&self.run.schedule.to_string()));
        let terms: Array = self.cost_terms().iter().map(|n| JsValue::from_str(n)).collect();
        set(&o, "cost_terms", &terms);
        let help = Object::new();
        for h in self.run.env.term_help() {
            set(&help, h.name, &Array::of2(&JsValue::from_str(&h.short), &JsValue::from_str(&h.sentence)));
        }
        set(&o, "term_help", &help);
        set(&o, "time_budget_ms", &self.time_budget_ms.map_or(JsValue::NULL, JsValue::from_f64));
        set(&o, "control_period_s", &JsValue::from_f64(self.control_period_s()));
        set(&o, "settings", &serde_wasm_bindgen::to_value(s).map_err(|e| JsError::new(&e.to_string()))?);
        Ok(o.into())
    }

    /// Per-step metrics: [`RUN_STATS`], then the world's stats (`info().stat_names` lists them).
    pub fn stats(&self) -> Float64Array {
        Float64Array::from(&self.stats_vec()[..])
    }

    /// The drawable state. Car racing: [`CAR_STATE_LEN`] values per car (x, y in m, ψ in rad,
    /// |v| in m/s, β in rad, δ in rad). MountainCar: [x, v, sin(3x)]. MuJoCo: qpos (the
    /// worker draws the bodies from it with `mj_kinematics`).
    pub fn state(&self) -> Float32Array {
        let mut out = Vec::new();
        self.run.env.snapshot(&mut out);
        Float32Array::from(&out[..])
    }

    /// Number of AIS batches recorded for the last control step (0 before the first step).
    pub fn iterations(&self) -> usize {
        self.record().map_or(0, |r| r.iterations.len())
    }

    /// The planned (weighted-mean) trajectory of the last control step: T × trace_len values
    /// (car: x, y per car per time step; MountainCar: x per time step).
    pub fn planned(&self) -> Float32Array {
        Float32Array::from(self.record().map_or(&[][..], |r| &r.planned[..]))
    }

    /// One AIS iteration of the last control step, with at most `cap` sampled trajectories
    /// (chosen evenly by weight rank when K > cap). See `frames::iteration_object` for the layout.
    pub fn iteration(&self, index: usize, cap: usize) -> Result<Object, JsError> {
        let rec = self.record().ok_or_else(|| JsError::new("nothing recorded yet: take a step first"))?;
        let it = rec.iterations.get(index).ok_or_else(|| {
            JsError::new(&format!(
                "iteration {index} does not exist (the last step drew {} batches)",
                rec.iterations.len()
            ))
        })?;
        Ok(iteration_object(rec, it, index, cap, self.run.planner.settings()).0)
    }

    /// Every AIS iteration of the last control step, as an array of [`Controller::iteration`]
    /// objects, each kept sample's cost split into its terms (see [`Controller::with_terms`]).
    pub fn inspect(&self, cap: usize) -> Result<Array, JsError> {
        let rec = self.record().ok_or_else(|| JsError::new("nothing recorded yet: take a step first"))?;
        Ok(self.inspection(rec, self.run.planner.settings(), cap))
    }

    /// The plan of the last control step rolled out from the state it was planned from, split
    /// into cost terms: Float64Array of `info().cost_terms` values, then the total (its sum).
    pub fn plan_terms(&self) -> Result<Float64Array, JsError> {
        let rec = self.record().ok_or_else(|| JsError::new("nothing recorded yet: take a step first"))?;
        Ok(self.plan_terms_of(rec))
    }

    /// The last control step planned again by a copy with `planner` settings (`{ method, ... }`,
    /// as in a configuration) from the same state and the same nominal plan U, with the same
    /// noise streams; the race is not touched. Returns `{ step, label, method, samples,
    /// ais_iterations, horizon, iterations (as `inspect`), planned }`.
    pub fn replan(&self, planner: JsValue, cap: usize) -> Result<Object, JsError> {
        let (world, nominal) =
            self.before.as_ref().ok_or_else(|| JsError::new("nothing to re-plan yet: take a step first"))?;
        let (settings, _) = planner_settings(&self.spec, &planner, false, "").map_err(js_error)?;
        let other = self.run.planner.replan_last(world, nominal, settings).map_err(|e| JsError::new(&e.to_string()))?;
        let rec = other.record().ok_or_else(|| JsError::new("the re-plan recorded nothing"))?;
        let s = other.settings();
        let o = Object::new();
        set(&o, "step", &JsValue::from_f64(self.run.steps as f64));
        set(&o, "label", &JsValue::from_str(s.method.label()));
        set(&o, "method", &JsValue::from_str(s.method.name()));
        set(&o, "samples", &JsValue::from_f64(s.samples as f64));
        set(&o, "ais_iterations", &JsValue::from_f64(s.ais_iterations as f64));
        set(&o, "horizon", &JsValue::from_f64(s.horizon as f64));
        set(&o, "iterations", &self.inspection(rec, s, cap));
        set(&o, "planned", &Float32Array::from(&rec.planned[..]));
        set(&o, "planTerms", &self.plan_terms_of(rec));
        Ok(o)
    }

    /// The last step's batches at a glance, for the page's cost-per-batch chart: `{ samples,
    /// best, median, clean (Float64Array of one value per batch: K, the lowest and the median
    /// cost, the samples whose rollout met no penalty), costs (Float64Array: every batch's
    /// costs one after another, sample order) }`.
    pub fn batches(&self) -> Result<Object, JsError> {
        let rec = self.record().ok_or_else(|| JsError::new("nothing recorded yet: take a step first"))?;
        let figures = batch_figures(rec);
        let o = Object::new();
        let column =
            |f: &dyn Fn(&BatchFigures) -> f64| Float64Array::from(&figures.iter().map(f).collect::<Vec<_>>()[..]);
        set(&o, "samples", &column(&|b| b.samples as f64));
        set(&o, "best", &column(&|b| b.best));
        set(&o, "median", &column(&|b| b.median));
        set(&o, "clean", &column(&|b| b.clean as f64));
        let costs: Vec<f64> = rec.iterations.iter().flat_map(|it| it.costs.iter().copied()).collect();
        set(&o, "costs", &Float64Array::from(&costs[..]));
        Ok(o)
    }

    /// The lens: every batch of the last step on a plane of the mT-dimensional sequence space,
    /// with the costs of a `cells` × `cells` grid of the plane rolled out from the state the
    /// step was planned from. `plane` is `null` (the plane in which this step's proposal moved
    /// and changed most, through its U), `{ first: [t, channel], second: [t, channel],
    /// zero?: true }` (two named entries, through U or through 0) or `{ axes: Float64Array }`
    /// (2·mT values: another side's axes, through this side's U); `range`, when given, is
    /// `[a0, a1, b0, b1]`, else the grid covers every point drawn with a margin. Returns `{ axes,
    /// origin (Float64Array), names ([2] or null), iterations: [{ points (Float32Array, 2 per
    /// sample), mean (Float64Array 2), cov (Float64Array 3: aa, ab, bb), costs (Float64Array),
    /// chosen (Uint32Array) }], plan (Float64Array 2), grid: { a0, a1, b0, b1, cells, costs
    /// (Float64Array, row-major by b then a) }, from (Float32Array: the state the step was
    /// planned from, as `state()` lays it out), step }`. The race is not touched.
    pub fn lens(&self, plane: JsValue, cells: usize, range: JsValue) -> Result<Object, JsError> {
        let rec = self.record().ok_or_else(|| JsError::new("nothing recorded yet: take a step first"))?;
        let (world, _) = self.before.as_ref().ok_or_else(|| JsError::new("nothing recorded yet: take a step first"))?;
        let m = self.run.env.action_dim();
        let (plane, names) = self.lens_plane(rec, &plane, m)?;
        let (iterations, plan, points) = lens_batches(rec, &plane);
        let grid = if range.is_undefined() || range.is_null() {
            Grid::around(&points, cells)
        } else {
            Grid::over(&Float64Array::new(&range).to_vec(), cells)
        }
        .map_err(|m| JsError::new(&m))?;
        let g = grid_object(world, &plane, &grid, self.run.planner.settings().horizon);
        Ok(self.lens_object(&plane, names, iterations, plan, &g))
    }

    /// The lens of one state: the last step as planned (this side's method) and the same step
    /// planned again by a copy with `planner` settings from the same state, nominal U and noise
    /// streams (as [`Controller::replan`]), both on one plane ([`Plane::between`]: along the
    /// difference of the two plans, then the two last batches' widest spread) over one grid of
    /// `cells` × `cells` sequences rolled out once from that state, so the two clouds differ only
    /// by the method. Returns `{ own, other }`, each as [`Controller::lens`] returns, sharing the
    /// same `grid` object, and `other` with the copy's `label`, `method`, `samples`,
    /// `ais_iterations`. The race is not touched.
    pub fn lens_pair(&self, planner: JsValue, cells: usize) -> Result<Object, JsError> {
        let rec = self.record().ok_or_else(|| JsError::new("nothing recorded yet: take a step first"))?;
        let (world, nominal) =
            self.before.as_ref().ok_or_else(|| JsError::new("nothing recorded yet: take a step first"))?;
        Grid::check_cells(cells).map_err(|m| JsError::new(&m))?;
        let (settings, _) = planner_settings(&self.spec, &planner, false, "").map_err(js_error)?;
        let horizon = self.run.planner.settings().horizon;
        if settings.horizon != horizon {
            return Err(JsError::new(&format!(
                "one state's lens needs both methods to plan the same horizon: T = {horizon} here, {} for the other",
                settings.horizon
            )));
        }
        let copy = self.run.planner.replan_last(world, nominal, settings).map_err(|e| JsError::new(&e.to_string()))?;
        let theirs = copy.record().ok_or_else(|| JsError::new("the re-plan recorded nothing"))?;
        let plane = Plane::between(rec, theirs).ok_or_else(|| JsError::new("the step recorded no batch"))?;
        let (own_its, own_plan, mut points) = lens_batches(rec, &plane);
        let (their_its, their_plan, their_points) = lens_batches(theirs, &plane);
        points.extend(their_points);
        let grid = Grid::around(&points, cells).map_err(|m| JsError::new(&m))?;
        let g = grid_object(world, &plane, &grid, horizon);
        let own = self.lens_object(&plane, None, own_its, own_plan, &g);
        let other = self.lens_object(&plane, None, their_its, their_plan, &g);
        let s = copy.settings();
        set(&other, "label", &JsValue::from_str(s.method.label()));
        set(&other, "method", &JsValue::from_str(s.method.name()));
        set(&other, "samples", &JsValue::from_f64(s.samples as f64));
        set(&other, "ais_iterations", &JsValue::from_f64(s.ais_iterations as f64));
        let o = Object::new();
        set(&o, "own", &own);
        set(&o, "other", &other);
        Ok(o)
    }

    /// A lens object (see [`Controller::lens`]) of batches already projected, on `grid`.
    fn lens_object(
        &self,
        plane: &Plane,
        names: Option<[String; 2]>,
        iterations: Array,
        plan: [f64; 2],
        grid: &Object,
    ) -> Object {
        let o = Object::new();
        let axes: Vec<f64> = plane.axes.iter().flatten().copied().collect();
        set(&o, "axes", &Float64Array::from(&axes[..]));
        set(&o, "origin", &Float64Array::from(&plane.origin[..]));
        set(&o, "names", &names.map_or(JsValue::NULL, |[a, b]| Array::of2(&a.into(), &b.into()).into()));
        set(&o, "iterations", &iterations);
        set(&o, "plan", &Float64Array::from(&plan[..]));
        set(&o, "grid", grid);
        let mut from = Vec::new();
        if let Some((world, _)) = self.before.as_ref() {
            world.snapshot(&mut from);
        }
        set(&o, "from", &Float32Array::from(&from[..]));
        set(&o, "step", &JsValue::from_f64(self.run.steps as f64));
        o
    }

    /// The name of entry (t, channel) of a plan: "car 2 pedal at t = 10", "hop x at t = 0".
    pub fn coordinate_name(&self, t: usize, channel: usize) -> String {
        format!("{} at t = {t}", self.run.env.info().channel_name(channel))
    }

    /// The proposal of batch `iteration` of the last step as a correlation image: `{ image
    /// (Float32Array, size × size, row-major), size, channels (names, in the image's order:
    /// channel-major, each channel's T time steps together), horizon, spread (Float64Array of
    /// mT: each element's σ in that order), prior (the prior's σ per channel) }`; blocks averaged
    /// when mT > `size`.
    pub fn correlation(&self, iteration: usize, size: usize) -> Result<Object, JsError> {
        let rec = self.record().ok_or_else(|| JsError::new("nothing recorded yet: take a step first"))?;
        let it = rec.iterations.get(iteration).ok_or_else(|| {
            JsError::new(&format!(
                "iteration {iteration} does not exist (the last step drew {} batches)",
                rec.iterations.len()
            ))
        })?;
        let p = it.proposal.as_ref().ok_or_else(|| JsError::new("this batch recorded no proposal"))?;
        let m = self.run.env.action_dim();
        let (image, size) = correlation_image(p, m, size.clamp(1, 2000));
        let o = Object::new();
        set(&o, "image", &Float32Array::from(&image[..]));
        set(&o, "size", &JsValue::from_f64(size as f64));
        let names: Array = (0..m).map(|c| JsValue::from_str(&self.run.env.info().channel_name(c))).collect();
        set(&o, "channels", &names);
        set(&o, "horizon", &JsValue::from_f64(rec.horizon as f64));
        set(&o, "spread", &Float64Array::from(&spread_by_channel(p, m)[..]));
        let prior: Array = self.run.planner.settings().action_std.iter().map(|&s| JsValue::from_f64(s)).collect();
        set(&o, "prior", &prior);
        Ok(o)
    }
}

/// Every batch of `rec` on `plane` as the lens's `iterations` (each sample as the proposal drew
/// it, U′ + ε_k, before the rollout clamped it), the plan's point, and every point drawn.
fn lens_batches(rec: &StepRecord, plane: &Plane) -> (Array, [f64; 2], Vec<[f64; 2]>) {
    let n = rec.iterations[0].mean.len();
    let mut all: Vec<[f64; 2]> = Vec::new();
    let iterations: Array = rec
        .iterations
        .iter()
        .map(|it| {
            let points: Vec<[f64; 2]> = it.drawn().chunks_exact(n).map(|x| plane.project(x)).collect();
            all.extend(&points);
            let mean = plane.project(&it.mean);
            all.push(mean);
            let cov = it.proposal.as_ref().map_or([f64::NAN; 3], |p| plane.project_covariance(p));
            let o = Object::new();
            let flat: Vec<f32> = points.iter().flat_map(|p| [p[0] as f32, p[1] as f32]).collect();
            set(&o, "points", &Float32Array::from(&flat[..]));
            set(&o, "mean", &Float64Array::from(&mean[..]));
            set(&o, "cov", &Float64Array::from(&cov[..]));
            set(&o, "costs", &Float64Array::from(&it.costs[..]));
            set(&o, "chosen", &js_sys::Uint32Array::from(&it.selected[..]));
            let clean = it.penalised.iter().filter(|&&p| !p).count();
            set(&o, "clean", &JsValue::from_f64(clean as f64));
            set(&o, "ess", &JsValue::from_f64(it.ess));
            JsValue::from(o)
        })
        .collect();
    let plan = plane.project(&rec.plan);
    all.push(plan);
    (iterations, plan, all)
}

/// The lens's `grid` object: its ranges, size and the cost of every point's sequence rolled out
/// from `world` (the state the step was planned from).
fn grid_object(world: &PageWorld, plane: &Plane, grid: &Grid, horizon: usize) -> Object {
    let costs = grid_costs(world, plane, grid, horizon);
    let g = Object::new();
    for (k, v) in [("a0", grid.a.0), ("a1", grid.a.1), ("b0", grid.b.0), ("b1", grid.b.1), ("cells", grid.cells as f64)]
    {
        set(&g, k, &JsValue::from_f64(v));
    }
    set(&g, "costs", &Float64Array::from(&costs[..]));
    g
}

impl Controller {
    /// The lens's plane from the page's request (see [`Controller::lens`]) and its axes' names.
    fn lens_plane(&self, rec: &StepRecord, spec: &JsValue, m: usize) -> Result<(Plane, Option<[String; 2]>), JsError> {
        let choice = if spec.is_undefined() || spec.is_null() {
            PlaneChoice::Auto
        } else if !get(spec, "axes").is_undefined() {
            PlaneChoice::Axes(Float64Array::new(&get(spec, "axes")).to_vec())
        } else {
            let entry = |key: &str| -> Result<(usize, usize), JsError> {
                let v = Float64Array::new(&get(spec, key)).to_vec();
                match v[..] {
                    [t, c] if t >= 0.0 && c >= 0.0 && t.fract() == 0.0 && c.fract() == 0.0 => {
                        Ok((t as usize, c as usize))
                    }
                    _ => Err(JsError::new(&format!("invalid {key}: expected [t, channel], two whole numbers"))),
                }
            };
            PlaneChoice::Coordinates {
                first: entry("first")?,
                second: entry("second")?,
                zero: get(spec, "zero").as_bool() == Some(true),
            }
        };
        let (plane, named) = choice.plane(rec, m).map_err(|e| JsError::new(&e))?;
        Ok((plane, named.map(|[a, b]| [self.coordinate_name(a.0, a.1), self.coordinate_name(b.0, b.1)])))
    }

    /// Every iteration of `rec` as inspection objects, with their samples' cost terms.
    fn inspection(&self, rec: &StepRecord, s: &PlannerSettings, cap: usize) -> Array {
        rec.iterations
            .iter()
            .enumerate()
            .map(|(i, it)| {
                let (o, samples) = iteration_object(rec, it, i, cap, s);
                self.with_terms(&o, rec, it, i, &samples);
                JsValue::from(o)
            })
            .collect()
    }

    /// Adds to an inspected iteration `terms` (Float64Array, kept × (terms + 1): each cost term
    /// of `info().cost_terms`, then the control cost; their sum is S_k) and `cost` (Float64Array,
    /// kept: S_k in full precision), both in the order of `traces`.
    fn with_terms(&self, o: &Object, rec: &StepRecord, it: &IterationRecord, index: usize, samples: &[usize]) {
        let Some((world, _)) = &self.before else { return };
        let width = self.cost_terms().len() + 1;
        let mut terms = Vec::with_capacity(samples.len() * width);
        let mut cost = Vec::with_capacity(samples.len());
        for &k in samples {
            match rec.sample_terms(world, index, k) {
                Some(t) => {
                    terms.extend_from_slice(&t.terms);
                    terms.push(t.control_cost);
                }
                None => terms.extend(std::iter::repeat_n(f64::NAN, width)),
            }
            cost.push(it.costs.get(k).copied().unwrap_or(f64::NAN));
        }
        set(o, "terms", &Float64Array::from(&terms[..]));
        set(o, "cost", &Float64Array::from(&cost[..]));
    }

    fn plan_terms_of(&self, rec: &StepRecord) -> Float64Array {
        let Some((world, _)) = &self.before else { return Float64Array::new_with_length(0) };
        let t = rec.plan_terms(world);
        let mut out = t.terms;
        out.push(t.cost);
        Float64Array::from(&out[..])
    }

    /// What every control step starts with: the episode must go on; the schedule's push and
    /// changes; the world and U it is planned from, kept for its inspection.
    fn prepare_step(&mut self) -> Result<(), JsError> {
        if self.done() {
            return Err(JsError::new("the episode is over: press Reset to start again"));
        }
        self.kick = self.run.schedule.kick_at(self.run.steps);
        self.changed = self.run.prepare().map_err(|e| JsError::new(&e.to_string()))?;
        self.before = Some((self.run.env.clone(), self.run.planner.nominal().to_vec()));
        Ok(())
    }

    fn cost_terms(&self) -> &'static [&'static str] {
        self.run.env.cost_terms()
    }

    fn record(&self) -> Option<&StepRecord> {
        self.run.planner.record().filter(|r| !r.iterations.is_empty())
    }

    fn trace_len(&self) -> usize {
        self.run.env.trace_len()
    }

    fn control_period_s(&self) -> f64 {
        self.run.env.control_period_s()
    }

    fn action_dim(&self) -> usize {
        self.run.env.action_dim()
    }

    fn stats_vec(&self) -> Vec<f64> {
        let st = self.run.planner.status();
        let s = self.run.planner.settings();
        let b = |x: bool| if x { 1.0 } else { 0.0 };
        let mut v = vec![
            self.run.steps as f64,
            self.run.steps as f64 * self.run.env.control_period_s(),
            self.run.reward,
            self.run.total_reward,
            b(self.run.env.done()),
            b(self.run.env.success()),
            st.iterations as f64,
            st.rollouts as f64,
            st.ess,
            st.min_cost,
            b(st.degenerate),
            s.samples as f64,
            s.ais_iterations as f64,
            self.kick,
        ];
        self.run.env.stats(&mut v);
        debug_assert_eq!(v.len(), RUN_STATS.len() + self.run.env.info().stats.len());
        v
    }
}

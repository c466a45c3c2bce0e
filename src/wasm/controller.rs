//! The [`Controller`]: one side of the race (an environment and its planner) that a worker steps.

use super::config::{parse_config, planner_settings, EnvKind};
use super::frames::iteration_object;
use super::mujoco::MujocoWeb;
use super::set;
use crate::disturb::Schedule;
use crate::env::car::CarRacing;
use crate::env::mountain_car::MountainCar;
use crate::env::Environment;
use crate::experiment::Digest;
use crate::planner::{IterationRecord, Planner, Progress, StepRecord};
use crate::settings::PlannerSettings;
use js_sys::{Array, Float32Array, Float64Array, Object};
use wasm_bindgen::prelude::*;
use web_sys::{Performance, WorkerGlobalScope};

/// The environment a controller drives.
#[derive(Clone)]
enum World {
    Car(Box<CarRacing>),
    Mountain(MountainCar),
    Mujoco(Box<MujocoWeb>),
}

/// Names of the values in [`Controller::stats`], in order. Values that do not apply to the
/// environment are NaN (e.g. `speed` for MountainCar, `position` for car racing).
pub const STAT_NAMES: [&str; 28] = [
    "steps",          // control steps taken
    "time_s",         // simulated seconds (car: steps × 0.1 s; MuJoCo: × 0.05 s; MountainCar: steps)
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
    "laps",           // laps counted (car)
    "lap1_time",      // seconds from the start when lap 1 was completed (car)
    "lap2_time",      // seconds from the start when lap 2 was completed (car)
    "speed",          // mean |v| over the cars, m/s (car); forward speed of the last step (MuJoCo)
    "speed_max",      // largest |v| over the cars, m/s (car)
    "beta_deg",       // largest |β| over the cars, degrees (car)
    "distance",       // largest distance from the centre line, m (car)
    "viol_beta",      // steps with some |β| > 45° (car)
    "viol_track",     // steps with some car off the track (car)
    "viol_collision", // steps with two cars within 4 m (car)
    "progress_laps",  // laps driven by the slowest car, by arc length (car)
    "position",       // x (MountainCar; MuJoCo: the reward's forward position)
    "velocity",       // v (MountainCar)
    "cars",           // number of cars (MountainCar: 1)
    "kick",           // size of the push applied before the last control step (0: none)
];

/// Values per car in [`Controller::state`] for car racing: x, y, ψ, |v|, β, δ.
pub const CAR_STATE_LEN: usize = 6;

/// One side of the race: an environment and its planner, stepped by the page's worker.
#[wasm_bindgen]
pub struct Controller {
    world: World,
    planner: Planner,
    kind: EnvKind,
    cars: usize,
    seed: u64,
    max_steps: Option<usize>,
    digest: Digest,
    steps: usize,
    reward: f64,
    total_reward: f64,
    action: Vec<f64>,
    schedule: Schedule,
    time_budget_ms: Option<f64>,
    kick: f64,
    /// The world and the nominal U the last control step was planned from (for its inspection
    /// and the one-state re-plan).
    before: Option<(World, Vec<f64>)>,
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
        let c = parse_config(&config)?;
        let (world, planner) = match c.kind {
            EnvKind::CarRacing => {
                let mut env = CarRacing::new(c.cars).map_err(|m| JsError::new(&m))?;
                if let Some(s) = c.max_steps {
                    env = env.with_max_steps(s);
                }
                env.reset(c.seed);
                let planner = Planner::new(&env, c.settings, c.seed).map_err(|e| JsError::new(&e.to_string()))?;
                (World::Car(Box::new(env)), planner)
            }
            EnvKind::MountainCar => {
                let mut env = MountainCar::new();
                env.reset(c.seed);
                let planner = Planner::new(&env, c.settings, c.seed).map_err(|e| JsError::new(&e.to_string()))?;
                (World::Mountain(env), planner)
            }
            EnvKind::Mujoco(robot) => {
                let mut env = MujocoWeb::new(robot).map_err(|m| JsError::new(&m))?;
                if let Some(s) = c.max_steps {
                    env = env.with_max_steps(s);
                }
                env.reset(c.seed);
                let planner = Planner::new(&env, c.settings, c.seed).map_err(|e| JsError::new(&e.to_string()))?;
                (World::Mujoco(Box::new(env)), planner)
            }
        };
        let mut planner = planner;
        planner.set_recording(true);
        Ok(Controller {
            world,
            planner,
            kind: c.kind,
            cars: c.cars,
            seed: c.seed,
            max_steps: c.max_steps,
            digest: Digest::new(),
            steps: 0,
            reward: 0.0,
            total_reward: 0.0,
            action: Vec::new(),
            schedule: c.schedule,
            time_budget_ms: c.time_budget_ms,
            kick: 0.0,
            before: None,
            changed: false,
        })
    }

    /// Schedules a push of `value` (see `crate::disturb`) before control step `step` (0-based:
    /// when `step` steps have been taken). Fails for a step already planned or a bad value.
    pub fn disturb(&mut self, step: usize, value: f64) -> Result<(), JsError> {
        if step < self.steps {
            return Err(JsError::new(&format!(
                "invalid disturb: step {step} is already past ({} steps taken)",
                self.steps
            )));
        }
        let one = Schedule::parse(&format!("{step}:kick:{value}")).map_err(|m| JsError::new(&m))?;
        let mut all = self.schedule.clone();
        for d in one.entries() {
            all.push(*d);
        }
        // Re-parse to apply the schedule's own limits.
        self.schedule = Schedule::parse(&all.to_string()).map_err(|m| JsError::new(&m))?;
        Ok(())
    }

    /// Schedules planner parameter changes, `FIELD=VALUE[,...]` (see `crate::disturb`), from
    /// control step `step` on. Fails for a step already planned, or a value the planner would refuse
    /// there; then the schedule is unchanged.
    pub fn change(&mut self, step: usize, assignment: &str) -> Result<(), JsError> {
        if step < self.steps {
            return Err(JsError::new(&format!(
                "invalid change: step {step} is already past ({} steps taken)",
                self.steps
            )));
        }
        let entries: Vec<String> = assignment.split(',').map(|a| format!("{step}:set:{}", a.trim())).collect();
        let one = Schedule::parse(&entries.join(",")).map_err(|m| JsError::new(&m))?;
        let mut all = self.schedule.clone();
        for c in one.changes() {
            all.push_change(c.clone());
        }
        let all = Schedule::parse(&all.to_string()).map_err(|m| JsError::new(&m))?;
        // Checked from the settings in force now: earlier changes are already applied.
        all.check_from(self.steps, self.planner.settings(), self.kind.action_dim(self.cars))
            .map_err(|e| JsError::new(&e.to_string()))?;
        self.schedule = all;
        Ok(())
    }

    /// Whether a scheduled parameter change took effect at the last control step (then
    /// `info()` describes the new settings).
    pub fn settings_changed(&self) -> bool {
        self.changed
    }

    /// The disturbance schedule as `STEP:kick:VALUE,...` (the URL's and the CLI's `--disturb`).
    pub fn schedule(&self) -> String {
        self.schedule.to_string()
    }

    /// Plans one control step, applies the action and returns the step's reward. Fails once the
    /// episode is over.
    pub fn step(&mut self) -> Result<f64, JsError> {
        if self.done() {
            return Err(JsError::new("the episode is over: press Reset to start again"));
        }
        self.kick = self.schedule.kick_at(self.steps);
        match &mut self.world {
            World::Car(e) => self.schedule.apply(e.as_mut(), self.steps),
            World::Mountain(e) => self.schedule.apply(e, self.steps),
            World::Mujoco(e) => self.schedule.apply(e.as_mut(), self.steps),
        };
        let m = self.kind.action_dim(self.cars);
        let changed = self.schedule.settings_at(self.steps, self.planner.settings(), m);
        if let Some(next) = changed.map_err(|e| JsError::new(&e.to_string()))? {
            let next = match &self.world {
                World::Car(e) => self.planner.continued(e.as_ref(), next),
                World::Mountain(e) => self.planner.continued(e, next),
                World::Mujoco(e) => self.planner.continued(e.as_ref(), next),
            };
            self.planner = next.map_err(|e| JsError::new(&e.to_string()))?;
        }
        self.changed = self.schedule.changes().iter().any(|c| c.step == self.steps);
        self.before = Some((self.world.clone(), self.planner.nominal().to_vec()));
        self.action.clear();
        match self.time_budget_ms {
            None => match &self.world {
                World::Car(e) => self.action.extend_from_slice(self.planner.plan(e.as_ref())),
                World::Mountain(e) => self.action.extend_from_slice(self.planner.plan(e)),
                World::Mujoco(e) => self.action.extend_from_slice(self.planner.plan(e.as_ref())),
            },
            Some(budget) => {
                let t0 =
                    now_ms().ok_or_else(|| JsError::new("no performance.now() clock here: a time budget needs one"))?;
                let mut stop = |_: &Progress| now_ms().is_none_or(|t| t - t0 >= budget);
                match &self.world {
                    World::Car(e) => self.action.extend_from_slice(self.planner.plan_anytime(e.as_ref(), &mut stop)),
                    World::Mountain(e) => self.action.extend_from_slice(self.planner.plan_anytime(e, &mut stop)),
                    World::Mujoco(e) => self.action.extend_from_slice(self.planner.plan_anytime(e.as_ref(), &mut stop)),
                }
            }
        }
        for &a in &self.action {
            self.digest.push(a);
        }
        let r = match &mut self.world {
            World::Car(e) => e.step(&self.action),
            World::Mountain(e) => e.step(&self.action),
            World::Mujoco(e) => e.step(&self.action),
        };
        self.digest.push(r);
        self.steps += 1;
        self.reward = r;
        self.total_reward += r;
        Ok(r)
    }

    /// Whether the episode is over (car: 2 laps, a violation limit or the step cap;
    /// MountainCar: goal or 200 steps).
    pub fn done(&self) -> bool {
        match &self.world {
            World::Car(e) => e.done(),
            World::Mountain(e) => e.done(),
            World::Mujoco(e) => e.done(),
        }
    }

    /// Control steps taken.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The running FNV-1a digest over every action value and reward, as 16 hex digits (the
    /// CLI's `digest` for a run of the same number of steps).
    pub fn digest(&self) -> String {
        format!("{:016x}", self.digest.value())
    }

    /// The last action applied (2 per car: steer, pedal; MountainCar: force).
    pub fn action(&self) -> Float64Array {
        Float64Array::from(&self.action[..])
    }

    /// Static facts about this controller: `{ env, cars, seed, max_steps, method, label,
    /// samples, ais_iterations, effective_samples, horizon, trace_len, action_dim, stat_names,
    /// car_state_len, disturb, time_budget_ms, control_period_s (simulated seconds per control
    /// step: car 0.1, MuJoCo 0.05, MountainCar 1), settings }`.
    pub fn info(&self) -> Result<JsValue, JsError> {
        let s = self.planner.settings();
        let o = Object::new();
        set(&o, "env", &JsValue::from_str(self.kind.name()));
        set(&o, "cars", &JsValue::from_f64(self.cars as f64));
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
        let names: Array = STAT_NAMES.iter().map(|n| JsValue::from_str(n)).collect();
        set(&o, "stat_names", &names);
        set(&o, "disturb", &JsValue::from_str(&self.schedule.to_string()));
        let terms: Array = self.cost_terms().iter().map(|n| JsValue::from_str(n)).collect();
        set(&o, "cost_terms", &terms);
        set(&o, "time_budget_ms", &self.time_budget_ms.map_or(JsValue::NULL, JsValue::from_f64));
        set(&o, "control_period_s", &JsValue::from_f64(self.control_period_s()));
        set(&o, "settings", &serde_wasm_bindgen::to_value(s).map_err(|e| JsError::new(&e.to_string()))?);
        Ok(o.into())
    }

    /// Per-step metrics in the order of [`STAT_NAMES`] (`info().stat_names`).
    pub fn stats(&self) -> Float64Array {
        Float64Array::from(&self.stats_vec()[..])
    }

    /// The drawable state. Car racing: [`CAR_STATE_LEN`] values per car (x, y in m, ψ in rad,
    /// |v| in m/s, β in rad, δ in rad). MountainCar: [x, v, sin(3x)]. MuJoCo: qpos (the
    /// worker draws the bodies from it with `mj_kinematics`).
    pub fn state(&self) -> Float32Array {
        let mut out = Vec::new();
        match &self.world {
            World::Car(e) => {
                for c in e.cars() {
                    out.extend([c.x, c.y, c.psi, c.speed(), c.beta(), c.delta].map(|v| v as f32));
                }
            }
            World::Mountain(e) => {
                out.extend([e.position, e.velocity, MountainCar::height(e.position)].map(|v| v as f32));
            }
            World::Mujoco(e) => out.extend(e.qpos().iter().map(|&v| v as f32)),
        }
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
        Ok(iteration_object(rec, it, index, cap, self.planner.settings()).0)
    }

    /// Every AIS iteration of the last control step, as an array of [`Controller::iteration`]
    /// objects, each kept sample's cost split into its terms (see [`Controller::with_terms`]).
    pub fn inspect(&self, cap: usize) -> Result<Array, JsError> {
        let rec = self.record().ok_or_else(|| JsError::new("nothing recorded yet: take a step first"))?;
        Ok(self.inspection(rec, self.planner.settings(), cap))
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
        let settings = planner_settings(self.kind, self.cars, &planner, false)?;
        let other = match world {
            World::Car(e) => self.planner.replan_last(e.as_ref(), nominal, settings),
            World::Mountain(e) => self.planner.replan_last(e, nominal, settings),
            World::Mujoco(e) => self.planner.replan_last(e.as_ref(), nominal, settings),
        };
        let other = other.map_err(|e| JsError::new(&e.to_string()))?;
        let rec = other.record().ok_or_else(|| JsError::new("the re-plan recorded nothing"))?;
        let s = other.settings();
        let o = Object::new();
        set(&o, "step", &JsValue::from_f64(self.steps as f64));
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
}

impl Controller {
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
            let split = match world {
                World::Car(e) => rec.sample_terms(e.as_ref(), index, k),
                World::Mountain(e) => rec.sample_terms(e, index, k),
                World::Mujoco(e) => rec.sample_terms(e.as_ref(), index, k),
            };
            match split {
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
        let t = match world {
            World::Car(e) => rec.plan_terms(e.as_ref()),
            World::Mountain(e) => rec.plan_terms(e),
            World::Mujoco(e) => rec.plan_terms(e.as_ref()),
        };
        let mut out = t.terms;
        out.push(t.cost);
        Float64Array::from(&out[..])
    }

    fn cost_terms(&self) -> &'static [&'static str] {
        match &self.world {
            World::Car(e) => e.cost_terms(),
            World::Mountain(e) => e.cost_terms(),
            World::Mujoco(e) => e.cost_terms(),
        }
    }

    fn record(&self) -> Option<&StepRecord> {
        self.planner.record().filter(|r| !r.iterations.is_empty())
    }

    fn trace_len(&self) -> usize {
        match &self.world {
            World::Car(e) => e.trace_len(),
            World::Mountain(e) => e.trace_len(),
            World::Mujoco(e) => e.trace_len(),
        }
    }

    fn control_period_s(&self) -> f64 {
        match &self.world {
            World::Car(e) => e.params().dt,
            World::Mountain(_) => 1.0,
            World::Mujoco(e) => e.dt(),
        }
    }

    fn action_dim(&self) -> usize {
        match &self.world {
            World::Car(e) => e.action_dim(),
            World::Mountain(e) => e.action_dim(),
            World::Mujoco(e) => e.action_dim(),
        }
    }

    fn stats_vec(&self) -> Vec<f64> {
        let st = self.planner.status();
        let s = self.planner.settings();
        let nan = f64::NAN;
        let b = |x: bool| if x { 1.0 } else { 0.0 };
        let (done, success) = match &self.world {
            World::Car(e) => (e.done(), e.success()),
            World::Mountain(e) => (e.done(), e.success()),
            World::Mujoco(e) => (e.done(), e.success()),
        };
        let mut v = vec![
            self.steps as f64,
            match &self.world {
                World::Car(e) => self.steps as f64 * e.params().dt,
                World::Mountain(_) => self.steps as f64,
                World::Mujoco(e) => self.steps as f64 * e.dt(),
            },
            self.reward,
            self.total_reward,
            b(done),
            b(success),
            st.iterations as f64,
            st.rollouts as f64,
            st.ess,
            st.min_cost,
            b(st.degenerate),
            s.samples as f64,
            s.ais_iterations as f64,
        ];
        match &self.world {
            World::Car(e) => {
                let n = e.num_cars();
                let dt = e.params().dt;
                let lap = |k: usize| e.lap_steps().get(k).map_or(nan, |&st| st as f64 * dt);
                let speeds = (0..n).map(|i| e.speed(i));
                let viol = e.violations();
                v.extend([
                    e.laps() as f64,
                    lap(0),
                    lap(1),
                    speeds.clone().sum::<f64>() / n as f64,
                    speeds.fold(0.0, f64::max),
                    (0..n).map(|i| e.beta(i).abs()).fold(0.0, f64::max).to_degrees(),
                    (0..n).map(|i| e.distance(i)).fold(0.0, f64::max),
                    viol.beta as f64,
                    viol.track as f64,
                    viol.collision as f64,
                    (0..n).map(|i| e.progress_laps(i)).fold(f64::MAX, f64::min),
                    nan,
                    nan,
                    n as f64,
                ]);
            }
            World::Mountain(e) => {
                v.extend([nan; 11]);
                v.extend([e.position, e.velocity, 1.0]);
            }
            World::Mujoco(e) => {
                v.extend([nan; 3]);
                v.extend([e.forward_speed(), nan, nan, nan, nan, nan, nan, nan]);
                v.extend([e.x(), nan, 1.0]);
            }
        }
        v.push(self.kick);
        debug_assert_eq!(v.len(), STAT_NAMES.len());
        v
    }
}

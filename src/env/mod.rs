//! Environments: the worlds a planner controls. One trait, one type per world.
//!
//! Environments know nothing of planners. The planner hands a batch of sampled control
//! sequences to [`Environment::rollout`]; by default each is rolled out on a clone stepped
//! through the horizon ([`rollout_by_steps`], the reference path), so `Clone` must be cheap
//! (plain fixed-size values, no heap growth in `step`). A world may batch it (car racing does,
//! in SIMD lanes) as long as the result is the same to the bit.
//!
//! [`registry`] holds what a world implements and fills in to join the registry of worlds
//! ([`crate::world`], which sits above the worlds and lists them).

pub mod car;
pub mod cart_pole;
pub mod mountain_car;
pub mod mujoco;
pub mod point_mass;
pub mod registry;
pub mod valley;

/// A named scalar outcome of one episode (e.g. `steps`, `max_speed`), for tables and JSON.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Metric {
    /// snake_case name, used as the JSON field and the table column.
    pub name: &'static str,
    /// The value; `None` when it does not apply (e.g. a lap that was never completed).
    pub value: Option<f64>,
}

/// What one of a world's [`Environment::cost_terms`] means, for the page's sample card: each
/// term is its share of a sample's cost S (cost = −reward), summed over the sample's steps.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TermHelp {
    /// The term's name, as [`Environment::cost_terms`] gives it.
    pub name: &'static str,
    /// What it is in a few words (the card's line).
    pub short: String,
    /// What it is in a sentence (the card's tooltip).
    pub sentence: String,
}

impl TermHelp {
    /// The help of term `name`.
    pub fn new(name: &'static str, short: impl Into<String>, sentence: impl Into<String>) -> TermHelp {
        TermHelp { name, short: short.into(), sentence: sentence.into() }
    }
}

/// `v` as the help texts write a number: at most six decimals, trailing zeros dropped, and from
/// 10 000 up its thousands grouped by spaces ("5000", "11 000", "1 000 000", "0.1").
pub fn prose_number(v: f64) -> String {
    let text = format!("{}", (v.abs() * 1e6).round() / 1e6);
    let (int, frac) = text.split_once('.').unwrap_or((&text, ""));
    let mut out = String::from(if v < 0.0 && text != "0" { "−" } else { "" });
    for (i, digit) in int.chars().enumerate() {
        if int.len() > 4 && i > 0 && (int.len() - i).is_multiple_of(3) {
            out.push(' ');
        }
        out.push(digit);
    }
    if !frac.is_empty() {
        out.push('.');
        out.push_str(frac);
    }
    out
}

/// A controllable world: state, step, reward (= −cost), termination.
pub trait Environment: Clone + Send + Sync {
    /// Number of action channels m applied at one control step.
    fn action_dim(&self) -> usize;
    /// Inclusive bounds (low, high) of action channel `channel`; actions are clamped to this box
    /// before they enter the dynamics (the paper's map g).
    fn action_bounds(&self, channel: usize) -> (f64, f64);
    /// Restarts the episode; any randomness in the initial state is drawn from `seed`.
    fn reset(&mut self, seed: u64);
    /// Applies one action (already inside the bounds) for one control period and returns the
    /// reward r(x_{t+1}) evaluated after the step. Must not allocate.
    fn step(&mut self, action: &[f64]) -> f64;
    /// Whether the episode has ended (goal, failure limit or step cap). Rollouts ignore it.
    fn done(&self) -> bool;
    /// Whether the finished episode counts as a success (MountainCar: goal reached; car racing:
    /// two laps with zero violations).
    fn success(&self) -> bool;
    /// Number of `f32` values `trace` appends: the drawable projection of one state.
    fn trace_len(&self) -> usize;
    /// Appends the drawable projection of the current state (e.g. x, y of every car) to `out`.
    fn trace(&self, out: &mut Vec<f32>);
    /// Episode outcomes beyond reward and step count, reported per trial by experiments.
    fn metrics(&self) -> Vec<Metric>;
    /// An outside push of size `value` between two control steps (see [`crate::disturb`]); a
    /// world without one ignores it.
    fn kick(&mut self, value: f64) {
        let _ = value;
    }

    /// Names of the terms a step's cost (−reward) splits into, for teaching; empty (the default)
    /// when the world does not split it.
    fn cost_terms(&self) -> &'static [&'static str] {
        &[]
    }

    /// What each of [`Environment::cost_terms`] means, in their order, written from the
    /// constants the reward uses; empty (the default) when the world does not split its cost.
    fn term_help(&self) -> Vec<TermHelp> {
        Vec::new()
    }

    /// [`Environment::step`] that also adds each term's share of the step's cost to `terms` (one
    /// slot per [`Environment::cost_terms`] name). Returns the same reward as `step`, to the bit.
    fn step_terms(&mut self, action: &[f64], terms: &mut [f64]) -> f64 {
        let _ = terms;
        self.step(action)
    }

    /// Names of the [`Environment::cost_terms`] that are penalties (a rule broken, not a price
    /// of moving well: a collision, a drift past the limit); none by default.
    fn penalty_terms(&self) -> &'static [&'static str] {
        &[]
    }

    /// [`Environment::rollout`] that also marks in `penalised` each sample whose rollout met a
    /// penalty at some step; the same costs and traces to the bit. By default a world without
    /// penalty terms rolls out as `rollout` and marks none; one with them steps each sample
    /// with [`Environment::step_terms`] ([`rollout_penalised_by_steps`]).
    fn rollout_penalised(
        &self,
        controls: &[f64],
        horizon: usize,
        costs: &mut [f64],
        traces: Option<&mut Vec<f32>>,
        penalised: &mut [bool],
    ) {
        if self.penalty_terms().is_empty() {
            self.rollout(controls, horizon, costs, traces);
            penalised.iter_mut().for_each(|p| *p = false);
        } else {
            rollout_penalised_by_steps(self, controls, horizon, costs, traces, penalised);
        }
    }

    /// Rolls out `costs.len()` control sequences from the current state: `controls` holds them
    /// one after another (each `horizon` × `action_dim` values, already inside the action box);
    /// `costs[k]` gets −Σ_t r_t of sequence k, and `traces`, when given, gets each rollout's
    /// trace appended, sequence-major. Must equal [`rollout_by_steps`] to the bit.
    fn rollout(&self, controls: &[f64], horizon: usize, costs: &mut [f64], traces: Option<&mut Vec<f32>>) {
        rollout_by_steps(self, controls, horizon, costs, traces);
    }
}

/// Rolls one control sequence (`horizon` × `action_dim` values, inside the action box) out on a
/// clone of `env` and returns its cost −Σ_t r_t, the same bits as [`rollout_by_steps`]; each
/// term's share of that cost is added to `terms` (see [`Environment::cost_terms`]).
pub fn rollout_terms<E: Environment>(env: &E, controls: &[f64], horizon: usize, terms: &mut [f64]) -> f64 {
    let m = env.action_dim();
    let mut sim = env.clone();
    let mut total = 0.0;
    for t in 0..horizon {
        total -= sim.step_terms(&controls[t * m..(t + 1) * m], terms);
    }
    total
}

/// [`rollout_by_steps`] that also marks each sample whose rollout met a penalty (a step at which
/// one of [`Environment::penalty_terms`] took a share of the cost), by stepping with
/// [`Environment::step_terms`]: the same costs and traces to the bit.
pub fn rollout_penalised_by_steps<E: Environment>(
    env: &E,
    controls: &[f64],
    horizon: usize,
    costs: &mut [f64],
    mut traces: Option<&mut Vec<f32>>,
    penalised: &mut [bool],
) {
    let m = env.action_dim();
    let names = env.cost_terms();
    let penalty: Vec<usize> = (0..names.len()).filter(|&i| env.penalty_terms().contains(&names[i])).collect();
    let mut terms = vec![0.0; names.len()];
    for (k, (cost, flag)) in costs.iter_mut().zip(penalised.iter_mut()).enumerate() {
        let mut sim = env.clone();
        let mut total = 0.0;
        terms.iter_mut().for_each(|t| *t = 0.0);
        for t in 0..horizon {
            let at = (k * horizon + t) * m;
            total -= sim.step_terms(&controls[at..at + m], &mut terms);
            if let Some(out) = traces.as_mut() {
                sim.trace(out);
            }
        }
        *cost = total;
        *flag = penalty.iter().any(|&i| terms[i] != 0.0);
    }
}

/// The reference rollout: each sequence on its own clone of `env`, one `step` per control.
pub fn rollout_by_steps<E: Environment>(
    env: &E,
    controls: &[f64],
    horizon: usize,
    costs: &mut [f64],
    mut traces: Option<&mut Vec<f32>>,
) {
    let m = env.action_dim();
    for (k, cost) in costs.iter_mut().enumerate() {
        let mut sim = env.clone();
        let mut total = 0.0;
        for t in 0..horizon {
            let at = (k * horizon + t) * m;
            total -= sim.step(&controls[at..at + m]);
            if let Some(out) = traces.as_mut() {
                sim.trace(out);
            }
        }
        *cost = total;
    }
}

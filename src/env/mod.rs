//! Environments: the worlds a planner controls. One trait, one type per world.
//!
//! Environments know nothing of planners; the planner clones an environment once per sampled
//! control sequence and steps the clone through the horizon, so `Clone` must be cheap (plain
//! fixed-size values, no heap growth in `step`).

pub mod car;
pub mod mountain_car;
pub mod point_mass;

/// A named scalar outcome of one episode (e.g. `steps`, `max_speed`), for tables and JSON.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Metric {
    /// snake_case name, used as the JSON field and the table column.
    pub name: &'static str,
    /// The value; `None` when it does not apply (e.g. a lap that was never completed).
    pub value: Option<f64>,
}

/// A controllable world: state, step, reward (= −cost), termination.
pub trait Environment: Clone + Send {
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
}

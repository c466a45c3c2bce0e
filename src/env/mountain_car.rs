//! MountainCar, the continuous variant the MPOPIS reference ran (facts §4.1): an engine of
//! [`POWER`], a goal at [`GOAL_POSITION`] reached moving right, an inelastic left wall, a
//! [`MAX_STEPS`] cap, and the paper's reward r = [`GOAL_BONUS`]·\[goal\] + |v| − [`TIME_COST`] (the
//! time cost dropped once the episode is over).

use super::{prose_number, Environment, Metric, TermHelp};
use crate::env::registry::{Kind, Layout, Registered, Stat, View, WorldInfo, CAR_WORK};
use rand::RngExt;
use serde_json::Value;

/// Engine power: v gains 0.0015·a per step.
pub const POWER: f64 = 0.0015;
/// Gravity term: v loses 0.0025·cos(3x) per step.
pub const GRAVITY: f64 = 0.0025;
/// Position bounds [−1.2, 0.6].
pub const POSITION_RANGE: (f64, f64) = (-1.2, 0.6);
/// Speed bound: |v| ≤ 0.07.
pub const MAX_SPEED: f64 = 0.07;
/// Goal position: x ≥ 0.45 with v ≥ 0.
pub const GOAL_POSITION: f64 = 0.45;
/// Episode cap in steps.
pub const MAX_STEPS: u32 = 200;
/// Reward of the step that reaches the goal.
pub const GOAL_BONUS: f64 = 100_000.0;
/// Cost of every step until the episode is over (the reward's −1).
pub const TIME_COST: f64 = 1.0;

/// The MountainCar world: position x, velocity v, and the step counter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MountainCar {
    /// Position x ∈ [−1.2, 0.6].
    pub position: f64,
    /// Velocity v ∈ [−0.07, 0.07].
    pub velocity: f64,
    /// Steps taken in this episode.
    pub steps: u32,
}

impl Default for MountainCar {
    fn default() -> Self {
        MountainCar { position: -0.5, velocity: 0.0, steps: 0 }
    }
}

impl MountainCar {
    /// A car at rest at x = −0.5 (call `reset` for a seeded start).
    pub fn new() -> MountainCar {
        MountainCar::default()
    }

    /// Whether the goal is reached: x ≥ 0.45 with v ≥ 0.
    pub fn at_goal(&self) -> bool {
        self.position >= GOAL_POSITION && self.velocity >= 0.0
    }

    /// One step of the dynamics; returns the reward's terms (goal bonus, |v|, −1 or 0 once over)
    /// whose sum, in this order, is the step's reward.
    fn advance(&mut self, action: &[f64]) -> (f64, f64, f64) {
        let a = action[0].clamp(-1.0, 1.0);
        self.velocity =
            (self.velocity + POWER * a - GRAVITY * libm::cos(3.0 * self.position)).clamp(-MAX_SPEED, MAX_SPEED);
        self.position = (self.position + self.velocity).clamp(POSITION_RANGE.0, POSITION_RANGE.1);
        if self.position == POSITION_RANGE.0 && self.velocity < 0.0 {
            self.velocity = 0.0;
        }
        self.steps += 1;
        let goal = if self.at_goal() { GOAL_BONUS } else { 0.0 };
        (goal, self.velocity.abs(), if self.done() { 0.0 } else { -TIME_COST })
    }

    /// Height of the hill at x, sin(3x): what the page draws.
    pub fn height(x: f64) -> f64 {
        libm::sin(3.0 * x)
    }
}

impl Environment for MountainCar {
    fn action_dim(&self) -> usize {
        1
    }

    fn action_bounds(&self, _channel: usize) -> (f64, f64) {
        (-1.0, 1.0)
    }

    /// Starts at rest at x₀ ~ U[−0.6, −0.4), drawn from `seed` (the start-state stream).
    fn reset(&mut self, seed: u64) {
        let mut rng = crate::random::stream(seed, crate::random::Domain::Start);
        *self = MountainCar { position: rng.random_range(-0.6..-0.4), velocity: 0.0, steps: 0 };
    }

    /// The force is clamped to [−1, 1] first, as in gymnasium's MountainCarContinuous (planners
    /// clamp already; a caller stepping the world directly gets the same dynamics).
    fn step(&mut self, action: &[f64]) -> f64 {
        let (goal, speed, time) = self.advance(action);
        goal + speed + time
    }

    /// Terms: the goal bonus (−100000 once), the speed bonus (−|v|) and the time cost (+1).
    fn cost_terms(&self) -> &'static [&'static str] {
        &["goal bonus", "speed bonus", "time"]
    }

    fn term_help(&self) -> Vec<TermHelp> {
        let (goal, time) = (prose_number(GOAL_BONUS), prose_number(TIME_COST));
        vec![
            TermHelp::new(
                "goal bonus",
                format!("−{goal} for reaching the goal"),
                format!("reaching the goal earns {goal} (a cost of −{goal})"),
            ),
            TermHelp::new("speed bonus", "−|v|", "the reward adds the speed |v| every step"),
            TermHelp::new(
                "time",
                format!("{time} per step"),
                format!("every step costs {time} until the episode is over"),
            ),
        ]
    }

    fn step_terms(&mut self, action: &[f64], terms: &mut [f64]) -> f64 {
        let (goal, speed, time) = self.advance(action);
        terms[0] -= goal;
        terms[1] -= speed;
        terms[2] -= time;
        goal + speed + time
    }

    fn done(&self) -> bool {
        self.at_goal() || self.steps >= MAX_STEPS
    }

    fn success(&self) -> bool {
        self.at_goal()
    }

    /// Adds 0.01·`value` to the velocity, within the speed limit.
    fn kick(&mut self, value: f64) {
        self.velocity = (self.velocity + 0.01 * value).clamp(-MAX_SPEED, MAX_SPEED);
    }

    fn trace_len(&self) -> usize {
        1
    }

    /// Pushes the position x (the page computes the height).
    fn trace(&self, out: &mut Vec<f32>) {
        out.push(self.position as f32);
    }

    fn metrics(&self) -> Vec<Metric> {
        vec![
            // The reference reports cnt − 1: the goal on the n-th action reads n − 1; never, 199.
            Metric { name: "steps_to_goal", value: Some(self.steps as f64 - 1.0) },
            Metric { name: "reached_goal", value: Some(if self.at_goal() { 1.0 } else { 0.0 }) },
        ]
    }
}

/// MountainCar's row of [`crate::world::WORLDS`].
pub const INFO: WorldInfo = WorldInfo {
    kind: Kind::MountainCar,
    name: "mountain-car",
    version: 1,
    label: "MountainCar",
    about:
        "gymnasium's continuous MountainCar: an underpowered car must swing up to the flag at x = 0.45 within 200 steps",
    tag: "mc",
    view: View::Hill,
    layout: Layout::StepsToGoal,
    cars: None,
    max_steps: MAX_STEPS as usize,
    max_steps_settable: false,
    control_period_s: 1.0,
    clamps_itself: false,
    channels: &["force"],
    stats: &[
        Stat { name: "position", label: "position x", unit: "" },
        Stat { name: "velocity", label: "velocity v", unit: "" },
    ],
    trace: "position x",
    trace_len: 1,
    work: CAR_WORK,
    needs_mujoco: false,
};

impl Registered for MountainCar {
    fn info(&self) -> &'static WorldInfo {
        &INFO
    }
    fn max_steps(&self) -> usize {
        MAX_STEPS as usize
    }
    fn stats(&self, out: &mut Vec<f64>) {
        out.extend([self.position, self.velocity]);
    }
    fn state_fields(&self) -> Vec<(&'static str, Value)> {
        vec![("position", Value::from(self.position)), ("velocity", Value::from(self.velocity))]
    }
    /// [x, v, sin(3x)]: position, velocity and the hill's height there.
    fn snapshot(&self, out: &mut Vec<f32>) {
        out.extend([self.position, self.velocity, MountainCar::height(self.position)].map(|v| v as f32));
    }
}

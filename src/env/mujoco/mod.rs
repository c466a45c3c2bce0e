//! MuJoCo worlds of the paper's Table II: gymnasium's HalfCheetah-v4 and Ant-v4.
//!
//! This module holds what both simulators share: the two robots' model files, action boxes and
//! reward rules (gymnasium v4, frame_skip 5, reset noise 0, Ant without termination). The
//! simulation itself is MuJoCo's: natively the C library through `mujoco-rs` (`native`, behind
//! the `mujoco` cargo feature), in the page the official WebAssembly build driven from the
//! worker. Either one reports, per control step, the [`Reading`] before and after its
//! `frame_skip` substeps, and [`Robot::reward`] turns that into the step's reward.
//!
//! Model files: `data/mujoco/*.xml`, byte-exact from gymnasium 1.4.0 (MIT, © 2016 OpenAI,
//! © 2022 Farama Foundation; `data/mujoco/gymnasium-LICENSE.txt`).

pub mod entry;
#[cfg(all(feature = "mujoco", not(target_arch = "wasm32")))]
pub mod native;

use super::{prose_number, TermHelp};

/// Control steps of one Table II episode (the paper's 250).
pub const EPISODE_STEPS: usize = 250;

/// MuJoCo substeps per control step (gymnasium v4's `frame_skip` for both robots).
pub const FRAME_SKIP: usize = 5;

/// Ant is healthy with its torso height `qpos[2]` in this range (m, both ends included).
pub const HEALTHY_HEIGHT: (f64, f64) = (0.2, 1.0);

/// Ant's reward for every step that ends healthy.
pub const HEALTHY_REWARD: f64 = 1.0;

/// One of the two Table II robots.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Robot {
    /// HalfCheetah-v4: a planar runner, 6 motors, reward = forward speed − 0.1·|a|².
    HalfCheetah,
    /// Ant-v4: a quadruped, 8 motors, reward = forward speed + healthy − 0.5·|a|².
    Ant,
}

/// What a simulator reads off its state for the reward: the forward position and health.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reading {
    /// HalfCheetah: `qpos[0]`; Ant: the torso body's `xpos[0]` as MuJoCo leaves it after the step.
    pub x: f64,
    /// Every entry of (qpos, qvel) is finite and, for Ant, qpos\[2\] lies in [`HEALTHY_HEIGHT`].
    pub healthy: bool,
}

impl Robot {
    /// Both robots, in the order the CLI lists them.
    pub const ALL: [Robot; 2] = [Robot::HalfCheetah, Robot::Ant];

    /// The environment's name on the command line and in result lines.
    pub fn name(self) -> &'static str {
        match self {
            Robot::HalfCheetah => "half-cheetah",
            Robot::Ant => "ant",
        }
    }

    /// The robot for a CLI name, if it is one.
    pub fn parse(name: &str) -> Option<Robot> {
        Robot::ALL.into_iter().find(|r| r.name() == name)
    }

    /// The model file (MJCF XML) as gymnasium ships it.
    pub fn model_xml(self) -> &'static str {
        match self {
            Robot::HalfCheetah => include_str!("../../../data/mujoco/half_cheetah.xml"),
            Robot::Ant => include_str!("../../../data/mujoco/ant.xml"),
        }
    }

    /// Number of motors m (= the action dimension).
    pub fn action_dim(self) -> usize {
        match self {
            Robot::HalfCheetah => 6,
            Robot::Ant => 8,
        }
    }

    /// Measured single-core seconds of one control step (5 `mj_step`s) of native MuJoCo 3.3.7 on
    /// this project's machine, for time estimates: HalfCheetah 35 µs, Ant 250 µs.
    pub fn seconds_per_step(self) -> f64 {
        match self {
            Robot::HalfCheetah => 35e-6,
            Robot::Ant => 250e-6,
        }
    }

    /// Weight of the control cost Σa² in the reward.
    pub fn ctrl_cost_weight(self) -> f64 {
        match self {
            Robot::HalfCheetah => 0.1,
            Robot::Ant => 0.5,
        }
    }

    /// Whether (qpos, qvel) is a healthy state: finite, and for Ant a torso height in [`HEALTHY_HEIGHT`].
    pub fn healthy(self, qpos: &[f64], qvel: &[f64]) -> bool {
        self.healthy_given(qpos.iter().chain(qvel).all(|v| v.is_finite()), qpos[2])
    }

    /// The same rule from its two inputs: whether every entry of (qpos, qvel) is finite, and
    /// `qpos[2]` (Ant's torso height; unused for HalfCheetah).
    pub fn healthy_given(self, finite: bool, qpos2: f64) -> bool {
        match self {
            Robot::HalfCheetah => finite,
            Robot::Ant => finite && (HEALTHY_HEIGHT.0..=HEALTHY_HEIGHT.1).contains(&qpos2),
        }
    }

    /// The reward of one control step of length `dt` with `action` (as given to the step),
    /// in gymnasium v4's order of operations.
    pub fn reward(self, before: Reading, after: Reading, dt: f64, action: &[f64]) -> f64 {
        let x_velocity = (after.x - before.x) / dt;
        let ctrl_cost = self.ctrl_cost_weight() * sum_of_squares(action);
        match self {
            Robot::HalfCheetah => x_velocity - ctrl_cost,
            Robot::Ant => (x_velocity + if after.healthy { HEALTHY_REWARD } else { 0.0 }) - ctrl_cost,
        }
    }

    /// A push of size `value` as changes of qvel (index, added velocity): HalfCheetah is shoved
    /// back by `value` m/s with 0.3·`value` rad/s of pitch; Ant sideways by `value` m/s with
    /// 0.3·`value` rad/s of yaw, as a car is.
    pub fn kick(self, value: f64) -> [(usize, f64); 2] {
        match self {
            Robot::HalfCheetah => [(0, -value), (2, 0.3 * value)],
            Robot::Ant => [(1, value), (5, 0.3 * value)],
        }
    }

    /// Names of the terms one step's cost (−reward) splits into, for the page's sample card.
    pub fn cost_terms(self) -> &'static [&'static str] {
        match self {
            Robot::HalfCheetah => &["forward speed", "control"],
            Robot::Ant => &["forward speed", "healthy", "control"],
        }
    }

    /// What each of [`Robot::cost_terms`] means, in their order, written from the constants
    /// [`Robot::reward`] uses.
    pub fn term_help(self) -> Vec<TermHelp> {
        let forward = TermHelp::new(
            "forward speed",
            "− the torso’s forward speed",
            "the reward adds the torso’s forward speed every step",
        );
        let weight = prose_number(self.ctrl_cost_weight());
        let control = TermHelp::new(
            "control",
            format!("{weight}·Σa²"),
            format!("the reward subtracts {weight}·Σa² of the motor commands every step"),
        );
        match self {
            Robot::HalfCheetah => vec![forward, control],
            Robot::Ant => {
                let reward = prose_number(HEALTHY_REWARD);
                let (low, high) = (prose_number(HEALTHY_HEIGHT.0), prose_number(HEALTHY_HEIGHT.1));
                let healthy = TermHelp::new(
                    "healthy",
                    format!("−{reward} per step at a healthy height"),
                    format!(
                        "the reward adds {reward} every step the torso stays at a healthy height ({low} to {high} m)"
                    ),
                );
                vec![forward, healthy, control]
            }
        }
    }

    /// Adds each term's share of the cost −[`Robot::reward`] (same inputs) to `terms`, in the
    /// order of [`Robot::cost_terms`]: −forward speed, −1 while healthy (Ant), the control cost.
    pub fn add_cost_terms(self, before: Reading, after: Reading, dt: f64, action: &[f64], terms: &mut [f64]) {
        terms[0] -= (after.x - before.x) / dt;
        if self == Robot::Ant && after.healthy {
            terms[1] -= HEALTHY_REWARD;
        }
        if let Some(control) = terms.last_mut() {
            *control += self.ctrl_cost_weight() * sum_of_squares(action);
        }
    }
}

/// An episode's bookkeeping, shared by both simulators: the step cap, the steps taken, where
/// the forward position started and how many steps ended healthy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Episode {
    /// The episode cap in control steps.
    pub max_steps: usize,
    /// Control steps taken since the reset.
    pub steps: usize,
    /// The reward's forward position x at the reset.
    pub start_x: f64,
    /// Steps after which the state was healthy.
    pub healthy_steps: usize,
}

impl Episode {
    /// A fresh episode of [`EPISODE_STEPS`] starting at forward position `start_x`.
    pub fn new(start_x: f64) -> Episode {
        Episode { max_steps: EPISODE_STEPS, steps: 0, start_x, healthy_steps: 0 }
    }

    /// The same cap, restarted at `start_x`.
    pub fn restart(&mut self, start_x: f64) {
        *self = Episode { max_steps: self.max_steps, ..Episode::new(start_x) };
    }

    /// Counts one control step that ended `healthy`.
    pub fn count(&mut self, healthy: bool) {
        self.steps += 1;
        self.healthy_steps += usize::from(healthy);
    }

    /// Whether the cap is reached.
    pub fn done(&self) -> bool {
        self.steps >= self.max_steps
    }

    /// HalfCheetah cannot fail; Ant succeeds when it stayed healthy at every step.
    pub fn success(&self) -> bool {
        self.healthy_steps == self.steps
    }

    /// The outcomes at forward position `x` with control steps of `dt`: forward distance (m),
    /// mean forward speed (m/s) and how many steps ended healthy.
    pub fn metrics(&self, x: f64, dt: f64) -> Vec<crate::env::Metric> {
        use crate::env::Metric;
        let distance = x - self.start_x;
        vec![
            Metric { name: "forward_distance", value: Some(distance) },
            Metric { name: "mean_forward_speed", value: (self.steps > 0).then(|| distance / (self.steps as f64 * dt)) },
            Metric { name: "healthy_steps", value: Some(self.healthy_steps as f64) },
        ]
    }
}

/// Σ a² summed as numpy's `np.sum(np.square(a))` does for these lengths (pairwise: eight
/// partial sums for 8 or more values, a plain loop below), so rewards match gymnasium's bits.
pub fn sum_of_squares(a: &[f64]) -> f64 {
    if a.len() < 8 {
        return a.iter().fold(0.0, |s, v| s + v * v);
    }
    let mut r = [0.0; 8];
    let whole = a.len() - a.len() % 8;
    for block in a[..whole].chunks_exact(8) {
        for (ri, v) in r.iter_mut().zip(block) {
            *ri += v * v;
        }
    }
    let mut s = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for v in &a[whole..] {
        s += v * v;
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The terms of a step add up to its cost, for healthy and unhealthy Ant steps too.
    #[test]
    fn cost_terms_sum_to_minus_the_reward() {
        let before = Reading { x: 0.25, healthy: true };
        for robot in Robot::ALL {
            for (x, healthy) in [(0.31, true), (0.12, false), (0.25, true)] {
                let after = Reading { x, healthy };
                let action: Vec<f64> = (0..robot.action_dim()).map(|i| 0.3 * i as f64 - 0.9).collect();
                let mut terms = vec![0.0; robot.cost_terms().len()];
                robot.add_cost_terms(before, after, 0.05, &action, &mut terms);
                let cost = -robot.reward(before, after, 0.05, &action);
                let sum: f64 = terms.iter().sum();
                assert!((sum - cost).abs() <= 1e-12 * cost.abs().max(1.0), "{robot:?}: {sum} vs {cost}");
                assert!(terms[terms.len() - 1] > 0.0, "the control cost is a cost");
            }
        }
    }
}

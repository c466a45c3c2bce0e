//! CartPole, the continuous variant the MPOPIS reference's `cartpole_example.jl` controls
//! (ReinforcementLearning.jl's `CartPoleEnv(continuous = true)`, facts §4.4): a pole hinged on a
//! cart that a force of 10·a N (a ∈ [−1, 1]) pushes along a rail; explicit Euler at 50 Hz with
//! the Barto–Sutton–Anderson equations. Reward 1 for every step after which the pole is within
//! 12° of upright and the cart within 2.4 m of the centre, 0 once outside; the episode ends
//! there, or once more than 200 steps are taken, so a balanced run scores 200 in 201 steps.
//!
//! Everything the core knows of this world is here: dynamics, reward, its registry entry
//! ([`INFO`]), its planner defaults ([`defaults`]) and what it shows.

use super::{prose_number, Environment, Metric, TermHelp};
use crate::env::registry::{Kind, Layout, Registered, Stat, View, WorldInfo, CAR_WORK};
use crate::settings::{Method, PlannerSettings};
use rand::RngExt;
use serde_json::Value;

/// Gravity g (m/s²).
pub const GRAVITY: f64 = 9.8;
/// Mass of the cart (kg).
pub const MASS_CART: f64 = 1.0;
/// Mass of the pole (kg).
pub const MASS_POLE: f64 = 0.1;
/// Half the pole's length ℓ (m): its centre of mass sits ℓ above the hinge.
pub const HALF_LENGTH: f64 = 0.5;
/// Force of a full push, a = ±1 (N).
pub const FORCE_MAG: f64 = 10.0;
/// Seconds per step (one Euler step per control step).
pub const DT: f64 = 0.02;
/// The pole fails past this angle from upright: 12° (rad).
pub const ANGLE_LIMIT: f64 = 12.0 * std::f64::consts::PI / 180.0;
/// The cart fails past this distance from the centre (m).
pub const POSITION_LIMIT: f64 = 2.4;
/// Steps a balanced episode is given: it ends once more than this many are taken.
pub const MAX_STEPS: u32 = 200;
/// Half-width of the start box: x, ẋ, θ, θ̇ each ~ U(−0.05, 0.05).
pub const START_SPREAD: f64 = 0.05;

/// The CartPole world: the cart's position and speed, the pole's angle (0 upright, positive
/// leaning to +x) and angular speed, and the step counter.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CartPole {
    /// Cart position x (m).
    pub position: f64,
    /// Cart speed ẋ (m/s).
    pub velocity: f64,
    /// Pole angle θ from upright (rad).
    pub angle: f64,
    /// Pole angular speed θ̇ (rad/s).
    pub angular_velocity: f64,
    /// Steps taken in this episode.
    pub steps: u32,
}

impl CartPole {
    /// A cart at rest at the centre with the pole upright (call `reset` for a seeded start).
    pub fn new() -> CartPole {
        CartPole::default()
    }

    /// Whether the pole and the cart are inside their limits (|θ| ≤ 12°, |x| ≤ 2.4 m).
    pub fn upright(&self) -> bool {
        self.angle.abs() <= ANGLE_LIMIT && self.position.abs() <= POSITION_LIMIT
    }

    /// One explicit Euler step under force 10·a, every update from the state before the step.
    fn advance(&mut self, action: &[f64]) {
        let force = FORCE_MAG * action[0].clamp(-1.0, 1.0);
        let total_mass = MASS_CART + MASS_POLE;
        let pole_mass_length = MASS_POLE * HALF_LENGTH;
        let (sin, cos) = (libm::sin(self.angle), libm::cos(self.angle));
        let tmp = (force + pole_mass_length * self.angular_velocity * self.angular_velocity * sin) / total_mass;
        let angular_acc =
            (GRAVITY * sin - cos * tmp) / (HALF_LENGTH * (4.0 / 3.0 - MASS_POLE * cos * cos / total_mass));
        let acc = tmp - pole_mass_length * angular_acc * cos / total_mass;
        self.position += DT * self.velocity;
        self.velocity += DT * acc;
        self.angle += DT * self.angular_velocity;
        self.angular_velocity += DT * angular_acc;
        self.steps += 1;
    }
}

impl Environment for CartPole {
    fn action_dim(&self) -> usize {
        1
    }

    fn action_bounds(&self, _channel: usize) -> (f64, f64) {
        (-1.0, 1.0)
    }

    /// x, ẋ, θ, θ̇ each ~ U(−0.05, 0.05), drawn from `seed` (the start-state stream).
    fn reset(&mut self, seed: u64) {
        let mut rng = crate::random::stream(seed, crate::random::Domain::Start);
        let mut draw = || rng.random_range(-START_SPREAD..START_SPREAD);
        *self = CartPole { position: draw(), velocity: draw(), angle: draw(), angular_velocity: draw(), steps: 0 };
    }

    /// The force is clamped to [−1, 1] first (planners clamp already). The reward is 1 when the
    /// episode goes on after the step, else 0; it is read afresh at every step, as the reference
    /// does, so a rollout whose pole falls and comes back scores again.
    fn step(&mut self, action: &[f64]) -> f64 {
        self.advance(action);
        if self.done() {
            0.0
        } else {
            1.0
        }
    }

    /// One term, "upright": −1 for every step that earns the reward (the cost is −reward).
    fn cost_terms(&self) -> &'static [&'static str] {
        &["upright"]
    }

    fn term_help(&self) -> Vec<TermHelp> {
        let (angle, position) = (prose_number(ANGLE_LIMIT.to_degrees()), prose_number(POSITION_LIMIT));
        vec![TermHelp::new(
            "upright",
            "−1 per step upright",
            format!(
                "the reward is 1 for every step after which the pole is within {angle}° of upright and the cart \
                 within {position} m of the centre (a cost of −1), 0 outside"
            ),
        )]
    }

    fn step_terms(&mut self, action: &[f64], terms: &mut [f64]) -> f64 {
        let reward = self.step(action);
        terms[0] -= reward;
        reward
    }

    /// Outside the limits, or more than 200 steps taken.
    fn done(&self) -> bool {
        !self.upright() || self.steps > MAX_STEPS
    }

    /// Balanced to the end: more than 200 steps taken with the pole and cart still inside.
    fn success(&self) -> bool {
        self.upright() && self.steps > MAX_STEPS
    }

    /// Adds 0.1·`value` rad/s to the pole's angular speed: a tap on the pole.
    fn kick(&mut self, value: f64) {
        self.angular_velocity += 0.1 * value;
    }

    fn trace_len(&self) -> usize {
        2
    }

    /// Pushes the cart's x and the pole's angle θ (the page draws the pole's tip from them).
    fn trace(&self, out: &mut Vec<f32>) {
        out.extend([self.position as f32, self.angle as f32]);
    }

    fn metrics(&self) -> Vec<Metric> {
        let balanced = self.success();
        let failed = !self.upright();
        vec![
            Metric { name: "balanced", value: Some(if balanced { 1.0 } else { 0.0 }) },
            // The step after which the pole or the cart left its limits; None when neither did.
            Metric { name: "failed_at_step", value: failed.then_some(self.steps as f64) },
            // Whether that was the cart running off the rail (else the pole falling past 12°).
            Metric {
                name: "cart_off_rail",
                value: failed.then_some(if self.position.abs() > POSITION_LIMIT { 1.0 } else { 0.0 }),
            },
        ]
    }
}

/// The reference example's settings (`simulate_cartpole`, the same as its MountainCar's):
/// T = 15, λ = λ_ais = 0.1, σ = √1.5, K = 20, L = 5 (MPPI: L = 1), CE's elites 0.2 by MLE.
pub fn defaults(method: Method) -> PlannerSettings {
    PlannerSettings::mountain_car(method)
}

/// CartPole's row of [`crate::world::WORLDS`].
pub const INFO: WorldInfo = WorldInfo {
    kind: Kind::CartPole,
    name: "cart-pole",
    version: 1,
    label: "CartPole",
    about: "ReinforcementLearning.jl's continuous CartPole, the MPOPIS reference's example: push the cart to keep the pole within 12° of upright and the cart within 2.4 m for 200 steps",
    tag: "cp",
    view: View::CartPole,
    layout: Layout::Balance,
    cars: None,
    max_steps: MAX_STEPS as usize + 1,
    max_steps_settable: false,
    control_period_s: DT,
    clamps_itself: false,
    channels: &["force"],
    stats: &[
        Stat { name: "position", label: "cart x", unit: "m" },
        Stat { name: "angle_deg", label: "pole angle θ", unit: "°" },
    ],
    trace: "cart x, pole angle θ",
    trace_len: 2,
    work: CAR_WORK,
    needs_mujoco: false,
};

impl Registered for CartPole {
    fn info(&self) -> &'static WorldInfo {
        &INFO
    }
    fn max_steps(&self) -> usize {
        INFO.max_steps
    }
    fn stats(&self, out: &mut Vec<f64>) {
        out.extend([self.position, self.angle.to_degrees()]);
    }
    fn state_fields(&self) -> Vec<(&'static str, Value)> {
        vec![
            ("position", Value::from(self.position)),
            ("velocity", Value::from(self.velocity)),
            ("angle", Value::from(self.angle)),
            ("angular_velocity", Value::from(self.angular_velocity)),
        ]
    }
    /// [x, ẋ, θ, θ̇].
    fn snapshot(&self, out: &mut Vec<f32>) {
        out.extend([self.position, self.velocity, self.angle, self.angular_velocity].map(|v| v as f32));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One step from a tilted pole against the equations written out by hand.
    #[test]
    fn one_step_matches_the_equations() {
        let mut cp = CartPole { position: 0.1, velocity: -0.2, angle: 0.05, angular_velocity: 0.3, steps: 0 };
        let before = cp;
        let reward = cp.step(&[0.5]);
        let (f, mt, ml) = (5.0, 1.1, 0.05);
        let tmp = (f + ml * 0.3 * 0.3 * libm::sin(0.05)) / mt;
        let th_acc = (9.8 * libm::sin(0.05) - libm::cos(0.05) * tmp)
            / (0.5 * (4.0 / 3.0 - 0.1 * libm::cos(0.05) * libm::cos(0.05) / mt));
        let x_acc = tmp - ml * th_acc * libm::cos(0.05) / mt;
        assert_eq!(cp.position, before.position + 0.02 * before.velocity);
        assert_eq!(cp.velocity, before.velocity + 0.02 * x_acc);
        assert_eq!(cp.angle, before.angle + 0.02 * before.angular_velocity);
        assert_eq!(cp.angular_velocity, before.angular_velocity + 0.02 * th_acc);
        assert_eq!((reward, cp.steps), (1.0, 1));
    }

    /// An unpushed pole falls the way it leans; the step that takes it past 12° earns 0 and ends
    /// the episode, and a force outside [−1, 1] pushes as ±1.
    #[test]
    fn a_pole_left_alone_falls() {
        let mut cp = CartPole { angle: 0.01, ..CartPole::new() };
        let mut total = 0.0;
        while !cp.done() {
            total += cp.step(&[0.0]);
        }
        assert!(cp.angle > ANGLE_LIMIT && !cp.success());
        assert_eq!(total, (cp.steps - 1) as f64, "every step but the last earned 1");
        let metrics = cp.metrics();
        assert_eq!(metrics[1].value, Some(cp.steps as f64));
        assert_eq!(metrics[2].value, Some(0.0), "the pole fell, the cart stayed on the rail");
        let (mut a, mut b) = (CartPole::new(), CartPole::new());
        a.step(&[7.0]);
        b.step(&[1.0]);
        assert_eq!(a, b);
    }

    /// A pole held inside its limits is balanced after 201 steps with 200 earned.
    #[test]
    fn the_episode_ends_after_201_steps() {
        let mut cp = CartPole::new();
        let mut total = 0.0;
        while !cp.done() {
            total += cp.step(&[0.0]);
            cp.angle = 0.0; // held upright: only the step cap ends it
        }
        assert_eq!((cp.steps, total), (201, 200.0));
        assert!(cp.success());
        assert_eq!(cp.metrics()[1].value, None);
    }

    /// The seeded start lies in the box and depends on the seed alone.
    #[test]
    fn seeded_starts() {
        let (mut a, mut b, mut c) = (CartPole::new(), CartPole::new(), CartPole::new());
        a.reset(3);
        b.reset(3);
        c.reset(4);
        assert_eq!(a, b);
        assert_ne!(a, c);
        for v in [a.position, a.velocity, a.angle, a.angular_velocity] {
            assert!(v.abs() < START_SPREAD, "{v}");
        }
    }
}

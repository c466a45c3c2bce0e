//! The 2-D lesson: a point hops through a narrow curved valley around a rock to a flag.
//!
//! The whole plan of one control step is one hop (T = 1, two action channels), so every sampled
//! sequence is a point of the plane and its exact cost is the landscape there: the page draws the
//! landscape as a heatmap and each batch as dots, and the proposal as an ellipse (the paper's
//! idea seen as the explainers of evolution strategies show it).
//!
//! The valley's floor is the upper half of a circle of radius [`RADIUS`] about [`CENTRE`], from
//! [`START`] round to [`GOAL`]; the [`ROCK`] sits inside the bend, on the straight line between
//! them. Landing at p costs [`Valley::landscape`]: the distance still to go along the floor plus
//! a steep wall term, ((distance from the floor) / [`HALF_WIDTH`])². A greedy hop therefore wants
//! to land far along the floor and exactly on it: a narrow curved band of the hop plane.

use super::{Environment, Metric};
use crate::world::{Registered, WorldInfo, WORLDS};
use serde_json::Value;
use std::f64::consts::PI;

/// Centre of the valley's circular floor (m).
pub const CENTRE: [f64; 2] = [5.0, 1.0];
/// Radius of the floor's circle (m).
pub const RADIUS: f64 = 3.5;
/// Half-width of the valley floor (m): landing this far off the floor costs 1.
pub const HALF_WIDTH: f64 = 0.25;
/// Where the point starts: the floor's left end.
pub const START: [f64; 2] = [CENTRE[0] - RADIUS, CENTRE[1]];
/// The flag: the floor's right end.
pub const GOAL: [f64; 2] = [CENTRE[0] + RADIUS, CENTRE[1]];
/// The episode ends once the point lands within this distance of the flag (m).
pub const GOAL_RADIUS: f64 = 0.4;
/// The rock inside the bend: centre (m) and radius (m). Landing on it costs [`ROCK_COST`] more.
pub const ROCK: ([f64; 2], f64) = ([5.0, 1.6], 1.3);
/// Extra cost of landing on the rock.
pub const ROCK_COST: f64 = 50.0;
/// Largest hop per axis (m): the action box is [−REACH, REACH]².
pub const REACH: f64 = 2.0;
/// The map the page draws: x from 0 to MAP[0], y from 0 to MAP[1] (m).
pub const MAP: [f64; 2] = [10.0, 6.0];
/// The episode cap in hops.
pub const MAX_STEPS: usize = 30;
/// Length of the valley floor from start to flag (m).
pub const FLOOR_LENGTH: f64 = PI * RADIUS;

/// The point, its hops and what they cost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Valley {
    /// Position (m).
    pub position: [f64; 2],
    /// Hops taken.
    pub steps: usize,
    /// The episode cap in hops.
    pub max_steps: usize,
    /// Σ of the distance from the floor after each hop (m), for the mean.
    off_floor_sum: f64,
}

/// Where along the floor a point is, and how far from it: (distance still to go along the
/// floor, distance from the floor), both in m.
pub fn floor_coordinates(p: [f64; 2]) -> (f64, f64) {
    let (dx, dy) = (p[0] - CENTRE[0], p[1] - CENTRE[1]);
    let theta = libm::atan2(dy, dx);
    if theta >= 0.0 {
        // Above the centre line: the nearest floor point is at the same angle.
        let r = libm::sqrt(dx * dx + dy * dy);
        (theta * RADIUS, libm::fabs(r - RADIUS))
    } else {
        // Below it the nearest floor point is an end: the flag (right) or the start (left).
        let end = if dx >= 0.0 { GOAL } else { START };
        let (ex, ey) = (p[0] - end[0], p[1] - end[1]);
        (if dx >= 0.0 { 0.0 } else { FLOOR_LENGTH }, libm::sqrt(ex * ex + ey * ey))
    }
}

impl Valley {
    /// At the start, with a cap of `max_steps` hops.
    pub fn new(max_steps: usize) -> Valley {
        Valley { position: START, steps: 0, max_steps, off_floor_sum: 0.0 }
    }

    /// The cost of landing at `p`, split into its terms: (to go along the floor, the wall
    /// ((distance from the floor)/half-width)², the rock). Their sum is [`Valley::landscape`].
    pub fn terms(p: [f64; 2]) -> [f64; 3] {
        let (to_go, off) = floor_coordinates(p);
        let wall = (off / HALF_WIDTH) * (off / HALF_WIDTH);
        let (rx, ry) = (p[0] - ROCK.0[0], p[1] - ROCK.0[1]);
        let rock = if rx * rx + ry * ry <= ROCK.1 * ROCK.1 { ROCK_COST } else { 0.0 };
        [to_go, wall, rock]
    }

    /// The cost of landing at `p`: what one hop there costs (reward = −cost).
    pub fn landscape(p: [f64; 2]) -> f64 {
        let [to_go, wall, rock] = Valley::terms(p);
        to_go + wall + rock
    }

    /// Whether the point is at the flag.
    pub fn at_goal(&self) -> bool {
        let (dx, dy) = (self.position[0] - GOAL[0], self.position[1] - GOAL[1]);
        dx * dx + dy * dy <= GOAL_RADIUS * GOAL_RADIUS
    }

    fn hop(&mut self, action: &[f64]) -> [f64; 3] {
        let clamp = |v: f64| v.clamp(-REACH, REACH);
        self.position = [self.position[0] + clamp(action[0]), self.position[1] + clamp(action[1])];
        self.steps += 1;
        self.off_floor_sum += floor_coordinates(self.position).1;
        Valley::terms(self.position)
    }
}

impl Environment for Valley {
    fn action_dim(&self) -> usize {
        2
    }

    fn action_bounds(&self, _channel: usize) -> (f64, f64) {
        (-REACH, REACH)
    }

    /// Back to the start; the start is the same for every seed (the seed draws the samples).
    fn reset(&mut self, _seed: u64) {
        *self = Valley::new(self.max_steps);
    }

    /// Hops by `action` (clamped to the box) and returns −(the landscape where it lands).
    fn step(&mut self, action: &[f64]) -> f64 {
        let [to_go, wall, rock] = self.hop(action);
        -(to_go + wall + rock)
    }

    fn cost_terms(&self) -> &'static [&'static str] {
        &["to go", "off the floor", "rock"]
    }

    fn step_terms(&mut self, action: &[f64], terms: &mut [f64]) -> f64 {
        let t = self.hop(action);
        for (sum, v) in terms.iter_mut().zip(t) {
            *sum += v;
        }
        -(t[0] + t[1] + t[2])
    }

    fn done(&self) -> bool {
        self.at_goal() || self.steps >= self.max_steps
    }

    fn success(&self) -> bool {
        self.at_goal()
    }

    fn trace_len(&self) -> usize {
        2
    }

    /// Pushes the position (x, y).
    fn trace(&self, out: &mut Vec<f32>) {
        out.extend(self.position.map(|v| v as f32));
    }

    fn metrics(&self) -> Vec<Metric> {
        let mean_off = (self.steps > 0).then(|| self.off_floor_sum / self.steps as f64);
        vec![
            Metric { name: "hops_to_goal", value: self.at_goal().then_some(self.steps as f64) },
            Metric { name: "reached_goal", value: Some(if self.at_goal() { 1.0 } else { 0.0 }) },
            Metric { name: "to_go", value: Some(floor_coordinates(self.position).0) },
            Metric { name: "mean_off_floor", value: mean_off },
        ]
    }
}

impl Registered for Valley {
    fn info(&self) -> &'static WorldInfo {
        &WORLDS[4]
    }
    fn max_steps(&self) -> usize {
        self.max_steps
    }
    fn stats(&self, out: &mut Vec<f64>) {
        let (to_go, off) = floor_coordinates(self.position);
        out.extend([self.position[0], self.position[1], to_go, off]);
    }
    fn state_fields(&self) -> Vec<(&'static str, Value)> {
        vec![("position", Value::from(self.position.to_vec()))]
    }
    /// [x, y, distance to go along the floor, distance from the floor] (m).
    fn snapshot(&self, out: &mut Vec<f32>) {
        let (to_go, off) = floor_coordinates(self.position);
        out.extend([self.position[0], self.position[1], to_go, off].map(|v| v as f32));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_floor_is_cheap_and_its_end_is_cheapest() {
        assert_eq!(floor_coordinates(START), (FLOOR_LENGTH, 0.0));
        let top = [CENTRE[0], CENTRE[1] + RADIUS];
        let (to_go, off) = floor_coordinates(top);
        assert!((to_go - FLOOR_LENGTH / 2.0).abs() < 1e-12 && off < 1e-12);
        assert!(Valley::landscape(GOAL) < 1e-12);
        // Half a width off the floor costs a quarter; on the rock 50 more.
        let near = [CENTRE[0], CENTRE[1] + RADIUS + HALF_WIDTH / 2.0];
        assert!((Valley::terms(near)[1] - 0.25).abs() < 1e-12);
        assert_eq!(Valley::terms(ROCK.0)[2], ROCK_COST);
    }

    #[test]
    fn terms_sum_to_the_step_cost() {
        let mut a = Valley::new(MAX_STEPS);
        let mut b = a;
        let mut terms = [0.0; 3];
        for hop in [[0.5, 1.5], [1.0, 1.0], [-3.0, 0.2]] {
            let r = a.step(&hop);
            assert_eq!(r.to_bits(), b.step_terms(&hop, &mut terms).to_bits());
        }
        assert_eq!(a, b);
        assert_eq!(a.position[0], START[0] + 0.5 + 1.0 - REACH, "hops are clamped to the box");
    }
}

//! The 2-D lesson: a point hops along a narrow winding valley, around rocks, to a flag.
//!
//! The whole plan of one control step is one hop (T = 1, two action channels), so every sampled
//! sequence is a point of the plane and its exact cost is the landscape there: the page draws the
//! landscape as a heatmap and each batch as dots, and the proposal as an ellipse (the paper's
//! idea seen as the explainers of evolution strategies show it).
//!
//! The valley's floor is a meander of [`BENDS`] half-circles of radius [`RADIUS`], alternately
//! above and below the line y = [`BASE_Y`], from [`START`] to [`GOAL`]; a rock sits inside each
//! bend, on the straight way. Landing at p costs [`Valley::landscape`], in units of
//! [`COST_PER_METRE`]: the distance still to go along the floor plus a steep wall term,
//! ((distance from the floor) / [`HALF_WIDTH`])², plus [`ROCK_COST`] on a rock; the hop itself
//! costs [`HOP_COST`]·(its length)². The cheap hops form a narrow curved band of the hop plane
//! about 1.5 m away, which a cloud of samples around "stay put" (the shifted plan of T = 1 is
//! always 0) mostly misses: the proposal has to move and bend to it.

use super::{prose_number, Environment, Metric, TermHelp};
use crate::env::registry::{Kind, Layout, Registered, Stat, View, WorldInfo, CAR_WORK};
use serde_json::Value;
use std::f64::consts::PI;

/// Radius of every bend of the floor (m).
pub const RADIUS: f64 = 1.25;
/// The line the bends start and end on (m).
pub const BASE_Y: f64 = 3.0;
/// Number of bends: the first goes up (above [`BASE_Y`]), the next down, and so on.
pub const BENDS: usize = 3;
/// Half-width of the valley floor (m): landing this far off the floor costs 1.
pub const HALF_WIDTH: f64 = 0.25;
/// Where the point starts: the first bend's left end.
pub const START: [f64; 2] = [1.25, BASE_Y];
/// The flag: the last bend's right end.
pub const GOAL: [f64; 2] = [START[0] + 2.0 * RADIUS * BENDS as f64, BASE_Y];
/// The episode ends once the point lands within this distance of the flag (m).
pub const GOAL_RADIUS: f64 = 0.4;
/// Radius of the rock inside each bend (m), centred on the bend's centre. Landing on a rock
/// costs [`ROCK_COST`] more.
pub const ROCK_RADIUS: f64 = 0.7;
/// Extra cost of landing on a rock.
pub const ROCK_COST: f64 = 500.0;
/// The cost of one metre still to go: every term is in these units, so that the reference's
/// early stop of CE and CMA-ES (elite costs within 0.01) means a hundredth of a centimetre.
pub const COST_PER_METRE: f64 = 10.0;
/// Largest hop per axis (m): the action box is [−REACH, REACH]².
pub const REACH: f64 = 2.0;
/// Cost of a hop of length h: HOP_COST·h², so on a straight floor the best hop is
/// 1/(2·HOP_COST) = 1.5 m long.
pub const HOP_COST: f64 = 1.0 / 3.0;
/// The map the page draws: x from 0 to MAP\[0\], y from 0 to MAP\[1\] (m).
pub const MAP: [f64; 2] = [10.0, 6.0];
/// The episode cap in hops.
pub const MAX_STEPS: usize = 30;
/// Length of the valley floor from start to flag (m).
pub const FLOOR_LENGTH: f64 = PI * RADIUS * BENDS as f64;

/// The rocks where the lesson places them: one at the centre of each bend (a layout dragged on
/// the page moves them; [`Valley::with_rocks`]).
pub const ROCKS: [[f64; 2]; BENDS] = [bend(0).0, bend(1).0, bend(2).0];

/// Centre of bend `i` and whether it goes up.
pub const fn bend(i: usize) -> ([f64; 2], bool) {
    ([START[0] + RADIUS * (2 * i + 1) as f64, BASE_Y], i.is_multiple_of(2))
}

/// Where along the floor a point is, and how far from it: (distance still to go along the
/// floor, distance from the floor), both in m: the nearest point of the nearest bend.
pub fn floor_coordinates(p: [f64; 2]) -> (f64, f64) {
    let mut best = (FLOOR_LENGTH, f64::INFINITY);
    for i in 0..BENDS {
        let (c, up) = bend(i);
        let (dx, dy) = (p[0] - c[0], p[1] - c[1]);
        let theta = libm::atan2(dy, dx);
        let on_arc = if up { theta >= 0.0 } else { theta <= 0.0 };
        let (along, off) = if on_arc {
            let r = libm::sqrt(dx * dx + dy * dy);
            // Along the bend from its left end: θ runs from ±π to 0.
            ((PI - libm::fabs(theta)) * RADIUS, libm::fabs(r - RADIUS))
        } else {
            // Beyond the half-circle the nearest floor point is an end of the bend.
            let left = libm::sqrt((dx + RADIUS) * (dx + RADIUS) + dy * dy);
            let right = libm::sqrt((dx - RADIUS) * (dx - RADIUS) + dy * dy);
            if left <= right {
                (0.0, left)
            } else {
                (PI * RADIUS, right)
            }
        };
        if off < best.1 {
            best = (FLOOR_LENGTH - (PI * RADIUS * i as f64 + along), off);
        }
    }
    best
}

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
    /// Where the rocks are (their centres, m).
    pub rocks: [[f64; 2]; BENDS],
}

impl Valley {
    /// At the start, with a cap of `max_steps` hops and the rocks where the lesson places them.
    pub fn new(max_steps: usize) -> Valley {
        Valley::with_rocks(max_steps, ROCKS)
    }

    /// At the start, with the rocks at `rocks` (a layout the page's learner dragged).
    pub fn with_rocks(max_steps: usize, rocks: [[f64; 2]; BENDS]) -> Valley {
        Valley { position: START, steps: 0, max_steps, off_floor_sum: 0.0, rocks }
    }

    /// The cost of landing at `p`, split into its terms: (to go along the floor, the wall
    /// ((distance from the floor)/half-width)², the rock). Their sum is [`Valley::landscape`].
    pub fn terms(&self, p: [f64; 2]) -> [f64; 3] {
        let (to_go, off) = floor_coordinates(p);
        let to_go = COST_PER_METRE * to_go;
        let wall = COST_PER_METRE * (off / HALF_WIDTH) * (off / HALF_WIDTH);
        let on_rock = self.rocks.iter().any(|c| {
            let (rx, ry) = (p[0] - c[0], p[1] - c[1]);
            rx * rx + ry * ry <= ROCK_RADIUS * ROCK_RADIUS
        });
        let rock = if on_rock { ROCK_COST } else { 0.0 };
        [to_go, wall, rock]
    }

    /// The cost of landing at `p`: what one hop there costs (reward = −cost).
    pub fn landscape(&self, p: [f64; 2]) -> f64 {
        let [to_go, wall, rock] = self.terms(p);
        to_go + wall + rock
    }

    /// Whether the point is at the flag.
    pub fn at_goal(&self) -> bool {
        let (dx, dy) = (self.position[0] - GOAL[0], self.position[1] - GOAL[1]);
        dx * dx + dy * dy <= GOAL_RADIUS * GOAL_RADIUS
    }

    fn hop(&mut self, action: &[f64]) -> [f64; 4] {
        let clamp = |v: f64| v.clamp(-REACH, REACH);
        let (dx, dy) = (clamp(action[0]), clamp(action[1]));
        self.position = [self.position[0] + dx, self.position[1] + dy];
        self.steps += 1;
        self.off_floor_sum += floor_coordinates(self.position).1;
        let [to_go, wall, rock] = self.terms(self.position);
        [to_go, wall, rock, COST_PER_METRE * HOP_COST * (dx * dx + dy * dy)]
    }
}

impl Environment for Valley {
    fn action_dim(&self) -> usize {
        2
    }

    fn action_bounds(&self, _channel: usize) -> (f64, f64) {
        (-REACH, REACH)
    }

    /// Back to the start, the rocks kept; the start is the same for every seed (the seed draws
    /// the samples).
    fn reset(&mut self, _seed: u64) {
        *self = Valley::with_rocks(self.max_steps, self.rocks);
    }

    /// Hops by `action` (clamped to the box) and returns −(the landscape where it lands + the
    /// hop's effort).
    fn step(&mut self, action: &[f64]) -> f64 {
        let [to_go, wall, rock, effort] = self.hop(action);
        -(((to_go + wall) + rock) + effort)
    }

    fn cost_terms(&self) -> &'static [&'static str] {
        &["to go", "off the floor", "rock", "hop effort"]
    }

    fn penalty_terms(&self) -> &'static [&'static str] {
        &["rock"]
    }

    fn term_help(&self) -> Vec<TermHelp> {
        let n = prose_number;
        let (metre, half_width) = (n(COST_PER_METRE), n(HALF_WIDTH));
        let (rock, radius) = (n(ROCK_COST), n(ROCK_RADIUS));
        let (effort, best) = (format!("{metre}·h²/{}", n(1.0 / HOP_COST)), n(0.5 / HOP_COST));
        vec![
            TermHelp::new(
                "to go",
                format!("{metre} per metre still to go"),
                format!("landing costs {metre} for every metre still to go along the valley floor to the flag"),
            ),
            TermHelp::new(
                "off the floor",
                format!("{metre}·(d / {half_width} m)² at d metres off the floor"),
                format!("landing d metres from the valley floor costs {metre}·(d / {half_width})², a wall that rises steeply"),
            ),
            TermHelp::new(
                "rock",
                format!("{rock} for landing on a rock"),
                format!("landing on a rock (within {radius} m of its centre) costs {rock} more"),
            ),
            TermHelp::new(
                "hop effort",
                format!("{effort} for a hop of length h"),
                format!("each hop of length h (m) costs {effort}, so on a straight floor the best hop is {best} m long"),
            ),
        ]
    }

    fn step_terms(&mut self, action: &[f64], terms: &mut [f64]) -> f64 {
        let t = self.hop(action);
        for (sum, v) in terms.iter_mut().zip(t) {
            *sum += v;
        }
        -(((t[0] + t[1]) + t[2]) + t[3])
    }

    /// Shoves the point 0.1·`value` m up (the page's Push: 0.3 m, more than the floor is wide).
    fn kick(&mut self, value: f64) {
        self.position[1] += 0.1 * value;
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
        &INFO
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

/// The 2-D lesson's row of [`crate::world::WORLDS`].
pub const INFO: WorldInfo = WorldInfo {
    kind: Kind::Valley,
    name: "valley",
    version: 1,
    label: "2-D lesson",
    about: "a point hops along a narrow winding valley, around rocks, to a flag; its whole plan is one hop, two numbers, so every sample is a dot on the cost landscape",
    tag: "valley",
    view: View::Plane,
    layout: Layout::Lesson,
    cars: None,
    max_steps: MAX_STEPS,
    max_steps_settable: true,
    control_period_s: 1.0,
    clamps_itself: false,
    channels: &["hop x", "hop y"],
    stats: &[
        Stat { name: "x", label: "position x", unit: "m" },
        Stat { name: "y", label: "position y", unit: "m" },
        Stat { name: "to_go", label: "distance left along the valley", unit: "m" },
        Stat { name: "off_floor", label: "distance from the valley floor", unit: "m" },
    ],
    trace: "the point's position x, y after the hop (m)",
    trace_len: 2,
    work: CAR_WORK,
    needs_mujoco: false,
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_floor_is_cheap_and_its_end_is_cheapest() {
        assert_eq!(floor_coordinates(START), (FLOOR_LENGTH, 0.0));
        let (c0, _) = bend(0);
        let top = [c0[0], c0[1] + RADIUS];
        let (to_go, off) = floor_coordinates(top);
        assert!((to_go - (FLOOR_LENGTH - PI * RADIUS / 2.0)).abs() < 1e-12 && off < 1e-12);
        let (c1, up) = bend(1);
        assert!(!up);
        let bottom = [c1[0], c1[1] - RADIUS];
        assert!((floor_coordinates(bottom).0 - (FLOOR_LENGTH - 1.5 * PI * RADIUS)).abs() < 1e-12);
        let v = Valley::new(MAX_STEPS);
        assert!(v.landscape(GOAL) < 1e-12);
        // Half a width off the floor costs a quarter of a metre's cost; on a rock 500 more.
        let near = [c0[0], c0[1] + RADIUS + HALF_WIDTH / 2.0];
        assert!((v.terms(near)[1] - 0.25 * COST_PER_METRE).abs() < 1e-12);
        assert_eq!(v.terms(c1)[2], ROCK_COST);
    }

    #[test]
    fn a_moved_rock_costs_where_it_lies_now_and_stays_through_a_reset() {
        let (c1, _) = bend(1);
        let moved = [c1[0] + 1.0, c1[1] - RADIUS];
        let mut v = Valley::with_rocks(MAX_STEPS, [ROCKS[0], moved, ROCKS[2]]);
        assert_eq!(v.terms(c1)[2], 0.0, "no rock where it was");
        assert_eq!(v.terms(moved)[2], ROCK_COST);
        assert_eq!(v.terms([moved[0] + 0.9 * ROCK_RADIUS, moved[1]])[2], ROCK_COST);
        assert_eq!(v.terms([moved[0] + 1.1 * ROCK_RADIUS, moved[1]])[2], 0.0);
        v.step(&[1.0, 1.0]);
        v.reset(3);
        assert_eq!((v.position, v.steps, v.rocks[1]), (START, 0, moved));
    }

    #[test]
    fn terms_sum_to_the_step_cost() {
        let mut a = Valley::new(MAX_STEPS);
        let mut b = a;
        let mut terms = [0.0; 4];
        for hop in [[0.5, 1.5], [1.0, 1.0], [-3.0, 0.2]] {
            let r = a.step(&hop);
            assert_eq!(r.to_bits(), b.step_terms(&hop, &mut terms).to_bits());
        }
        assert_eq!(a, b);
        assert_eq!(a.position[0], START[0] + 0.5 + 1.0 - REACH, "hops are clamped to the box");
        let y = a.position[1];
        a.kick(3.0);
        assert!((a.position[1] - (y + 0.3)).abs() < 1e-12, "a push shoves the point up");
    }
}

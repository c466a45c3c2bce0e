//! A 2-D point mass (double integrator) steered toward the target (5, 3) with a quadratic cost:
//! cheap dynamics with a known optimum, a fixed synthetic workload for benchmarks and tests.

use super::{Environment, Metric};

/// Where the point should go.
pub const TARGET: [f64; 2] = [5.0, 3.0];

/// Position and velocity of the point; actions are accelerations in [−1, 1]².
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointMass {
    /// [x, y, v_x, v_y].
    pub state: [f64; 4],
}

impl PointMass {
    /// At rest at the origin.
    pub fn new() -> PointMass {
        PointMass::default()
    }
}

impl Environment for PointMass {
    fn action_dim(&self) -> usize {
        2
    }

    fn action_bounds(&self, _: usize) -> (f64, f64) {
        (-1.0, 1.0)
    }

    /// Back to rest at the origin; the start is deterministic.
    fn reset(&mut self, _seed: u64) {
        self.state = [0.0; 4];
    }

    /// Semi-implicit Euler with dt = 0.1; reward −‖p − target‖² − 0.1‖v‖².
    fn step(&mut self, a: &[f64]) -> f64 {
        let dt = 0.1;
        let s = &mut self.state;
        s[2] += a[0] * dt;
        s[3] += a[1] * dt;
        s[0] += s[2] * dt;
        s[1] += s[3] * dt;
        let (dx, dy) = (s[0] - TARGET[0], s[1] - TARGET[1]);
        -(dx * dx + dy * dy) - 0.1 * (s[2] * s[2] + s[3] * s[3])
    }

    fn done(&self) -> bool {
        false
    }

    fn success(&self) -> bool {
        false
    }

    fn trace_len(&self) -> usize {
        2
    }

    fn trace(&self, out: &mut Vec<f32>) {
        out.extend([self.state[0] as f32, self.state[1] as f32]);
    }

    fn metrics(&self) -> Vec<Metric> {
        Vec::new()
    }
}

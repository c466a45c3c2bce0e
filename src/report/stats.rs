//! The numbers of one cell: completion counts with Wilson intervals, and [`Stats`] (mean ± 1.96·SE,
//! median with its distribution-free interval) of the outcomes the report shows.

use super::load::Trial;
use crate::experiment::Stats;

const Z: f64 = 1.96;

/// Wilson 95 % score interval (z = 1.96) of `k` successes in `n` trials, clipped to [0, 1];
/// (0, 1) when n = 0.
pub fn wilson(k: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (k, n, z2) = (k as f64, n as f64, Z * Z);
    let centre = (k + z2 / 2.0) / (n + z2);
    let half = Z * (k * (n - k) / n + z2 / 4.0).sqrt() / (n + z2);
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// k of n trials had some property.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Rate {
    pub k: usize,
    pub n: usize,
}

impl Rate {
    /// k / n (0 when n = 0).
    pub fn value(self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            self.k as f64 / self.n as f64
        }
    }

    /// The Wilson 95 % interval.
    pub fn interval(self) -> (f64, f64) {
        wilson(self.k, self.n)
    }
}

/// Everything the tables and plots show for one cell.
pub(crate) struct CellStats {
    /// The trial's `success`: MountainCar goal reached; car racing 2 laps with zero violations.
    pub success: Rate,
    /// Car racing: all three violation counts zero, over the trials that report all three.
    pub zero_violations: Option<Rate>,
    /// Control steps of the episode (MountainCar: to the goal, the cap if not reached).
    pub steps: Option<Stats>,
    pub reward_per_step: Option<Stats>,
    /// Total reward of the episode (Table II's measure).
    pub total_reward: Option<Stats>,
    /// Over the trials that finished 2 laps.
    pub lap_2_time: Option<Stats>,
    pub mean_speed: Option<Stats>,
}

const VIOLATIONS: [&str; 3] = ["beta_violations", "track_violations", "collision_violations"];

impl CellStats {
    /// The statistics of a cell's trials (any order: [`Stats::of`] sorts).
    pub fn of(trials: &[Trial]) -> CellStats {
        let metric = |name: &str| Stats::of(&trials.iter().filter_map(|t| t.number(name)).collect::<Vec<f64>>());
        let judged: Vec<bool> = trials
            .iter()
            .filter_map(|t| {
                let counts: Option<Vec<f64>> = VIOLATIONS.iter().map(|v| t.number(v)).collect();
                counts.map(|c| c.iter().all(|&x| x == 0.0))
            })
            .collect();
        CellStats {
            success: Rate { k: trials.iter().filter(|t| t.success).count(), n: trials.len() },
            zero_violations: (!judged.is_empty())
                .then(|| Rate { k: judged.iter().filter(|&&clean| clean).count(), n: judged.len() }),
            steps: metric("steps"),
            reward_per_step: metric("reward_per_step"),
            total_reward: metric("total_reward"),
            lap_2_time: metric("lap_2_time"),
            mean_speed: metric("mean_speed"),
        }
    }
}

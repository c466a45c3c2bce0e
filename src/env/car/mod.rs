//! Car racing on the MPOPIS track with 1 to 6 X1 cars (mpopis-facts.md §4.2, §4.3).
//!
//! Each car is an independent single-track model ([`model`]) with Fiala tires ([`tire`]); the
//! cars share one [`track::Track`] and interact only through the reward (pairwise distance and
//! collision terms). The distance to the centre line is exact by default; the reference used the
//! coarse 48-point approximation, available as [`DistanceMode::Coarse`].

pub mod entry;
pub mod model;
pub mod tire;
pub mod track;

pub use model::{CarLanes, CarState, X1Params, BRAKE_HOLD_SPEED};
pub use tire::fiala;
pub use track::{DistanceMode, Nearest, Track, HALF_WIDTH};

use super::{prose_number, Environment, Metric, TermHelp};
use crate::lanes::{Lane, Lanes};

/// Largest supported number of cars.
pub const MAX_CARS: usize = 6;
/// Reward per m/s of each car's speed.
pub const SPEED_WEIGHT: f64 = 2.0;
/// Penalty per car whose drift angle exceeds β_limit.
pub const BETA_PENALTY: f64 = 5000.0;
/// Penalty per car whose distance from the centre line is ≥ the half-width.
pub const TRACK_PENALTY: f64 = 1_000_000.0;
/// Penalty per pair of cars closer than [`COLLISION_RADIUS`].
pub const COLLISION_PENALTY: f64 = 11_000.0;
/// Two cars collide when their centres are at most this far apart (m).
pub const COLLISION_RADIUS: f64 = 4.0;
/// Radius (m) around the origin inside which a crossing of y = 0 counts as a lap.
pub const LAP_RADIUS: f64 = 15.0;
/// Episode ends once the cumulative off-track step count exceeds this (1 s at 10 Hz).
pub const MAX_TRACK_VIOLATIONS: u32 = 10;
/// Episode ends once the cumulative drift step count exceeds this (5 s at 10 Hz).
pub const MAX_BETA_VIOLATIONS: u32 = 50;
/// Lap completions whose step index is recorded.
const LAP_RECORDS: usize = 16;

/// The reward of one step split into its terms, each field its signed contribution, in the
/// order of [`CarRacing::cost_terms`]: of one set of cars (`L = f64`, the step) or of W lanes
/// of car sets (the batched rollout). `RewardTerms::of` is the one definition of the reward.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RewardTerms<L = f64> {
    /// Σ_i [`SPEED_WEIGHT`]·|v_i|.
    pub speed: L,
    /// −Σ_i d_i (distance from the centre line).
    pub distance: L,
    /// −[`BETA_PENALTY`] × number of cars with |β| > β_limit (45° by default).
    pub beta: L,
    /// −[`TRACK_PENALTY`] × number of cars with d ≥ [`HALF_WIDTH`].
    pub track: L,
    /// −Σ_{i<j} ‖p_i − p_j‖ (multi-car only).
    pub pair_distance: L,
    /// −[`COLLISION_PENALTY`] × number of pairs with ‖p_i − p_j‖ ≤ [`COLLISION_RADIUS`] (multi-car
    /// only).
    pub collision: L,
}

impl<L: Lane> RewardTerms<L> {
    /// The terms of W lanes of car sets (cars[i] holds car i of every lane, dist[i] its distance
    /// from the centre line), β_limit given by its (sin, cos).
    #[inline(always)]
    fn of(beta_limit: (f64, f64), cars: &[CarLanes<L>], dist: &[L]) -> Self {
        let zero = L::splat(0.0);
        let (mut speed, mut distance, mut beta, mut track) = (zero, zero, zero, zero);
        let half_width = L::splat(HALF_WIDTH);
        for (c, &d) in cars.iter().zip(dist) {
            speed = speed + L::splat(SPEED_WEIGHT) * c.speed();
            distance = distance - d;
            beta = beta - L::select(c.drifting(beta_limit), L::splat(BETA_PENALTY), zero);
            let off = L::or(d.gt(half_width), d.eq(half_width));
            track = track - L::select(off, L::splat(TRACK_PENALTY), zero);
        }
        let (mut pair_distance, mut collision) = (zero, zero);
        let radius = L::splat(COLLISION_RADIUS);
        for i in 0..cars.len() {
            for j in i + 1..cars.len() {
                let (dx, dy) = (cars[i].x - cars[j].x, cars[i].y - cars[j].y);
                let dij = (dx * dx + dy * dy).sqrt();
                pair_distance = pair_distance - dij;
                let close = L::or(dij.lt(radius), dij.eq(radius));
                collision = collision - L::select(close, L::splat(COLLISION_PENALTY), zero);
            }
        }
        RewardTerms { speed, distance, beta, track, pair_distance, collision }
    }

    /// The step reward: the sum of all terms, in field order.
    #[inline(always)]
    pub fn total(&self) -> L {
        self.speed + self.distance + self.beta + self.track + self.pair_distance + self.collision
    }

    /// The penalties (β, track and collision), ≤ 0: below 0 exactly when one was met.
    #[inline(always)]
    pub fn penalties(&self) -> L {
        self.beta + self.track + self.collision
    }
}

impl RewardTerms {
    /// The terms in the order of [`CarRacing::cost_terms`].
    pub fn parts(&self) -> [f64; 6] {
        [self.speed, self.distance, self.beta, self.track, self.pair_distance, self.collision]
    }

    /// Cars with |β| > β_limit: each took [`BETA_PENALTY`], so the term is an exact multiple.
    pub fn drifting_cars(&self) -> u32 {
        (self.beta / -BETA_PENALTY) as u32
    }

    /// Cars with d ≥ [`HALF_WIDTH`] (each took [`TRACK_PENALTY`]).
    pub fn off_track_cars(&self) -> u32 {
        (self.track / -TRACK_PENALTY) as u32
    }

    /// Pairs within [`COLLISION_RADIUS`] (each took [`COLLISION_PENALTY`]).
    pub fn colliding_pairs(&self) -> u32 {
        (self.collision / -COLLISION_PENALTY) as u32
    }
}

/// What each of the six terms of [`RewardTerms::of`] means, in its order, with β_limit
/// `beta_limit` (rad): written from the constants the reward uses.
fn help(beta_limit: f64) -> [TermHelp; 6] {
    let n = prose_number;
    let (beta, limit) = (n(BETA_PENALTY), n(beta_limit.to_degrees()));
    let (track, half_width) = (n(TRACK_PENALTY), n(HALF_WIDTH));
    let (collision, radius) = (n(COLLISION_PENALTY), n(COLLISION_RADIUS));
    let speed = n(SPEED_WEIGHT);
    [
        TermHelp::new(
            "speed bonus",
            format!("−{speed}·|v| per car"),
            format!("the reward adds {speed}·|v| for each car every step (a negative cost: faster is cheaper)"),
        ),
        TermHelp::new(
            "centre distance",
            "each car’s distance from the centre line",
            "the reward subtracts each car’s distance from the centre line (m) every step",
        ),
        TermHelp::new(
            "drift β",
            format!("{beta} per car past |β| = {limit}°"),
            format!("every step, each car drifting past |β| = {limit}° costs {beta}"),
        ),
        TermHelp::new(
            "off track",
            format!("{track} per car off the track"),
            format!("every step, each car {half_width} m or more from the centre line costs {track}"),
        ),
        TermHelp::new(
            "pair distance",
            "the distances between every pair of cars, which pulls the pack together",
            format!(
                "the reward subtracts the sum of the distances between every pair of cars (m) every step, so it \
                 pulls the pack together (the reference’s term); pairs within {radius} m also cost {collision} each \
                 (the collision term)"
            ),
        ),
        TermHelp::new(
            "collision",
            format!("{collision} per pair of cars within {radius} m"),
            format!("every step, each pair of cars within {radius} m of each other costs {collision}"),
        ),
    ]
}

/// Cumulative violation counts (steps on which at least one car / pair violated).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Violations {
    /// Steps with some car's |β| > 45°.
    pub beta: u32,
    /// Steps with some car outside the track (d ≥ 15 m).
    pub track: u32,
    /// Steps with some pair of cars within 4 m.
    pub collision: u32,
}

/// The car-racing environment: 1–6 cars, action [steer1, pedal1, steer2, pedal2, …] ∈ [−1, 1].
///
/// Cloning copies a few hundred bytes; the track is shared by `&'static` reference.
#[derive(Clone, Debug)]
pub struct CarRacing {
    params: X1Params,
    track: &'static Track,
    mode: DistanceMode,
    n: usize,
    max_steps: usize,
    target_laps: u32,
    cars: [CarState; MAX_CARS],
    dist: [f64; MAX_CARS],
    progress: [f64; MAX_CARS],
    travelled: [f64; MAX_CARS],
    steps: usize,
    laps: u32,
    lap_steps: [usize; LAP_RECORDS],
    prev_min_y: f64,
    violations: Violations,
    speed_sum: f64,
    speed_max: f64,
    beta_sum: f64,
    beta_max: f64,
}

impl CarRacing {
    /// A race with `cars` cars (1..=6) at the start line, 2500-step cap, 2 laps, exact distance.
    pub fn new(cars: usize) -> Result<Self, String> {
        if !(1..=MAX_CARS).contains(&cars) {
            return Err(format!("cars must be between 1 and {MAX_CARS}, got {cars}"));
        }
        let mut env = CarRacing {
            params: X1Params::default(),
            track: Track::shared(),
            mode: DistanceMode::Exact,
            n: cars,
            max_steps: 2500,
            target_laps: 2,
            cars: [CarState::default(); MAX_CARS],
            dist: [0.0; MAX_CARS],
            progress: [0.0; MAX_CARS],
            travelled: [0.0; MAX_CARS],
            steps: 0,
            laps: 0,
            lap_steps: [0; LAP_RECORDS],
            prev_min_y: 0.0,
            violations: Violations::default(),
            speed_sum: 0.0,
            speed_max: 0.0,
            beta_sum: 0.0,
            beta_max: 0.0,
        };
        env.reset(0);
        Ok(env)
    }

    /// Sets the step cap (episode ends after this many control steps; default 2500 = 250 s).
    pub fn with_max_steps(mut self, max_steps: usize) -> Self {
        self.max_steps = max_steps;
        self
    }

    /// The step cap: the episode ends after this many control steps.
    pub fn max_steps(&self) -> usize {
        self.max_steps
    }

    /// Sets the number of laps that ends (and, with no violations, wins) the episode; default 2.
    pub fn with_laps(mut self, laps: u32) -> Self {
        self.target_laps = laps;
        self
    }

    /// Sets how the distance from the centre line is measured (default exact; the reference
    /// used [`DistanceMode::Coarse`]). Recomputes the current distances.
    pub fn with_distance_mode(mut self, mode: DistanceMode) -> Self {
        self.mode = mode;
        for i in 0..self.n {
            self.dist[i] = self.track.distance(self.cars[i].x, self.cars[i].y, mode);
        }
        self
    }

    /// Replaces the vehicle parameters (default [`X1Params::default`]).
    pub fn with_params(mut self, params: X1Params) -> Self {
        self.params = params;
        self
    }

    /// The start grid: car 1 at (0, 0); car i ≥ 2 at x = (i/2)·5 (even i) or −((i−1)/2)·5
    /// (odd i), y = 0; all heading +y (ψ = 90°) at V_x = 10 m/s.
    pub fn initial_state(i: usize) -> CarState {
        let k = i + 1; // 1-based car number
        let x = if k == 1 {
            0.0
        } else if k.is_multiple_of(2) {
            (k / 2) as f64 * 5.0
        } else {
            -(((k - 1) / 2) as f64) * 5.0
        };
        CarState::new(x, 0.0, core::f64::consts::FRAC_PI_2, 10.0)
    }

    /// Number of cars.
    pub fn num_cars(&self) -> usize {
        self.n
    }

    /// Vehicle parameters in use.
    pub fn params(&self) -> &X1Params {
        &self.params
    }

    /// Distance mode in use.
    pub fn distance_mode(&self) -> DistanceMode {
        self.mode
    }

    /// Current car states.
    pub fn cars(&self) -> &[CarState] {
        &self.cars[..self.n]
    }

    /// Speed |v| (m/s) of car `i`.
    pub fn speed(&self, i: usize) -> f64 {
        self.cars()[i].speed()
    }

    /// Drift angle β = atan2(V_y, V_x) (rad) of car `i`.
    pub fn beta(&self, i: usize) -> f64 {
        self.cars()[i].beta()
    }

    /// Distance (m) of car `i` from the centre line, as last computed (in the current mode).
    pub fn distance(&self, i: usize) -> f64 {
        self.dist[..self.n][i]
    }

    /// Arc length (m, in [0, length)) of the centre-line point nearest to car `i`.
    pub fn progress(&self, i: usize) -> f64 {
        self.progress[..self.n][i]
    }

    /// Laps driven by car `i` measured by accumulated arc-length progress (negative when going
    /// backwards); robust to the start/finish wrap.
    pub fn progress_laps(&self, i: usize) -> f64 {
        self.travelled[..self.n][i] / self.track.length()
    }

    /// Laps counted by the reference rule (crossing y = 0 upwards within 15 m of the origin).
    pub fn laps(&self) -> u32 {
        self.laps
    }

    /// Step counts (number of steps taken) at each counted lap completion (first 16 kept).
    pub fn lap_steps(&self) -> &[usize] {
        &self.lap_steps[..(self.laps as usize).min(LAP_RECORDS)]
    }

    /// Control steps taken since the last reset.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Cumulative violation counts.
    pub fn violations(&self) -> Violations {
        self.violations
    }

    /// The shared track.
    pub fn track(&self) -> &'static Track {
        self.track
    }

    /// Teleports the cars to `states` (one per car) without stepping or counting anything; the
    /// distances and progress are recomputed, and the lap detector's "previous y" is the new one.
    pub fn set_cars(&mut self, states: &[CarState]) {
        assert_eq!(states.len(), self.n, "set_cars needs one state per car");
        self.cars[..self.n].copy_from_slice(states);
        let mut min_y = f64::MAX;
        for i in 0..self.n {
            let c = self.cars[i];
            let near = self.track.nearest(c.x, c.y);
            self.progress[i] = near.progress;
            self.dist[i] = match self.mode {
                DistanceMode::Exact => near.distance,
                DistanceMode::Coarse => self.track.coarse_distance(c.x, c.y),
            };
            min_y = min_y.min(c.y);
        }
        self.prev_min_y = min_y;
    }

    /// One control step of every car: the dynamics, distances, progress, laps and violation
    /// counts; returns the step's reward terms ([`RewardTerms::total`] is the reward).
    fn advance(&mut self, action: &[f64]) -> RewardTerms {
        let n = self.n;
        debug_assert!(action.len() >= 2 * n, "action needs 2 values per car");
        let len = self.track.length();
        let mut min_y = f64::MAX;
        let mut min_r2 = f64::MAX;
        for i in 0..n {
            let c = &mut self.cars[i];
            self.params.step(c, action[2 * i], action[2 * i + 1]);
            let near = self.track.nearest(c.x, c.y);
            self.dist[i] = match self.mode {
                DistanceMode::Exact => near.distance,
                DistanceMode::Coarse => self.track.coarse_distance(c.x, c.y),
            };
            let mut ds = near.progress - self.progress[i];
            if ds > 0.5 * len {
                ds -= len;
            } else if ds < -0.5 * len {
                ds += len;
            }
            self.travelled[i] += ds;
            self.progress[i] = near.progress;
            min_y = min_y.min(c.y);
            min_r2 = min_r2.min(c.x * c.x + c.y * c.y);
            let v = c.speed();
            let b = c.beta().abs();
            self.speed_sum += v;
            self.speed_max = self.speed_max.max(v);
            self.beta_sum += b;
            self.beta_max = self.beta_max.max(b);
        }
        self.steps += 1;

        // Lap rule of the reference (multi-car: min y and min distance from the origin).
        if self.prev_min_y < 0.0 && min_y >= 0.0 && min_r2.sqrt() <= LAP_RADIUS {
            if (self.laps as usize) < LAP_RECORDS {
                self.lap_steps[self.laps as usize] = self.steps;
            }
            self.laps += 1;
        }
        self.prev_min_y = min_y;

        let t = Self::terms(&self.params, &self.cars[..n], &self.dist[..n]);
        self.violations.beta += (t.drifting_cars() > 0) as u32;
        self.violations.track += (t.off_track_cars() > 0) as u32;
        self.violations.collision += (t.colliding_pairs() > 0) as u32;
        t
    }

    /// Reward terms of hand-given states (one per car), distances measured in the env's mode.
    pub fn reward_terms(&self, states: &[CarState]) -> RewardTerms {
        assert!(states.len() <= MAX_CARS, "at most {MAX_CARS} cars");
        let mut d = [0.0; MAX_CARS];
        for (di, s) in d.iter_mut().zip(states) {
            *di = self.track.distance(s.x, s.y, self.mode);
        }
        Self::terms(&self.params, states, &d[..states.len()])
    }

    /// Reward of hand-given states: `reward_terms(states).total()`.
    pub fn reward_of(&self, states: &[CarState]) -> f64 {
        self.reward_terms(states).total()
    }

    /// The terms of one set of cars: [`RewardTerms::of`] with one lane.
    fn terms(p: &X1Params, states: &[CarState], dist: &[f64]) -> RewardTerms {
        let mut cars = [CarLanes::<f64>::splat(&CarState::default()); MAX_CARS];
        for (lanes, s) in cars.iter_mut().zip(states) {
            *lanes = CarLanes::splat(s);
        }
        RewardTerms::of(p.beta_limit_sincos(), &cars[..states.len()], dist)
    }

    /// Rolls out sampled control sequences a lane vector at a time (structure of arrays, one
    /// sample per lane): the batched form of [`crate::env::rollout_by_steps`], equal to it to
    /// the bit for every lane type. Arguments as
    /// [`Environment::rollout`].
    #[inline(always)]
    pub fn rollout_lanes<L: Lane>(
        &self,
        controls: &[f64],
        horizon: usize,
        costs: &mut [f64],
        traces: Option<&mut Vec<f32>>,
        mut penalised: Option<&mut [bool]>,
    ) {
        let n = self.n;
        let m = 2 * n;
        let seq = horizon * m;
        let count = costs.len();
        let w = L::WIDTH;
        assert_eq!(controls.len(), count * seq, "controls must hold one sequence per cost");
        let beta_limit = self.params.beta_limit_sincos();
        let mut traces = traces.map(|t| {
            let base = t.len();
            t.resize(base + count * horizon * m, 0.0);
            (t, base)
        });
        assert!(w <= 64, "at most 64 lanes");
        let (mut buf, mut xs, mut ys) = ([0.0; 64], [0.0; 64], [0.0; 64]);
        for group in (0..count).step_by(w) {
            let used = w.min(count - group);
            let sample = |j: usize| group + j.min(used - 1);
            let mut cars = [CarLanes::<L>::splat(&CarState::default()); MAX_CARS];
            for (lanes, car) in cars.iter_mut().zip(&self.cars[..n]) {
                *lanes = CarLanes::splat(car);
            }
            let mut cost = L::splat(0.0);
            let mut penalty = L::splat(0.0);
            for t in 0..horizon {
                let mut dist = [L::splat(0.0); MAX_CARS];
                for i in 0..n {
                    let at = |j: usize, c: usize| controls[sample(j) * seq + t * m + 2 * i + c];
                    buf[..w].iter_mut().enumerate().for_each(|(j, b)| *b = at(j, 0));
                    let steer = L::from_slice(&buf);
                    buf[..w].iter_mut().enumerate().for_each(|(j, b)| *b = at(j, 1));
                    let pedal = L::from_slice(&buf);
                    self.params.step_lanes(&mut cars[i], steer, pedal);
                    dist[i] = self.track.distance_lanes(cars[i].x, cars[i].y, self.mode);
                }
                let terms = RewardTerms::of(beta_limit, &cars[..n], &dist[..n]);
                cost = cost - terms.total();
                penalty = penalty + terms.penalties();
                if let Some((out, base)) = traces.as_mut() {
                    for (i, car) in cars[..n].iter().enumerate() {
                        car.x.write_to(&mut xs);
                        car.y.write_to(&mut ys);
                        for j in 0..used {
                            let at = *base + ((group + j) * horizon + t) * m + 2 * i;
                            out[at] = xs[j] as f32;
                            out[at + 1] = ys[j] as f32;
                        }
                    }
                }
            }
            cost.write_to(&mut buf);
            costs[group..group + used].copy_from_slice(&buf[..used]);
            if let Some(flags) = penalised.as_mut() {
                penalty.write_to(&mut buf);
                flags[group..group + used].iter_mut().zip(&buf[..used]).for_each(|(f, &p)| *f = p < 0.0);
            }
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    unsafe fn rollout_avx512(
        &self,
        controls: &[f64],
        horizon: usize,
        costs: &mut [f64],
        traces: Option<&mut Vec<f32>>,
        penalised: Option<&mut [bool]>,
    ) {
        self.rollout_lanes::<crate::lanes::x86::F64x8>(controls, horizon, costs, traces, penalised)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn rollout_avx2(
        &self,
        controls: &[f64],
        horizon: usize,
        costs: &mut [f64],
        traces: Option<&mut Vec<f32>>,
        penalised: Option<&mut [bool]>,
    ) {
        self.rollout_lanes::<crate::lanes::x86::F64x4>(controls, horizon, costs, traces, penalised)
    }

    /// [`CarRacing::rollout_lanes`] in the widest registers this CPU has, chosen at run time
    /// (AVX-512: 8 lanes, AVX2: 4, SSE2: 2; wasm: two simd128 registers, 4); every width gives
    /// the same bits.
    fn rollout_widest(
        &self,
        controls: &[f64],
        horizon: usize,
        costs: &mut [f64],
        traces: Option<&mut Vec<f32>>,
        penalised: Option<&mut [bool]>,
    ) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: the CPU has AVX-512F, checked just above.
                return unsafe { self.rollout_avx512(controls, horizon, costs, traces, penalised) };
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU has AVX2, checked just above.
                return unsafe { self.rollout_avx2(controls, horizon, costs, traces, penalised) };
            }
        }
        #[cfg(target_arch = "x86_64")]
        return self.rollout_lanes::<crate::lanes::x86::F64x2>(controls, horizon, costs, traces, penalised);
        #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
        return self.rollout_lanes::<crate::lanes::Pair<crate::lanes::wasm::F64x2>>(
            controls, horizon, costs, traces, penalised,
        );
        #[allow(unreachable_code)]
        self.rollout_lanes::<Lanes<4>>(controls, horizon, costs, traces, penalised)
    }
}

impl Environment for CarRacing {
    fn action_dim(&self) -> usize {
        2 * self.n
    }

    fn action_bounds(&self, _channel: usize) -> (f64, f64) {
        (-1.0, 1.0)
    }

    /// Back to the start grid with all counters cleared. Deterministic: `seed` is unused.
    fn reset(&mut self, _seed: u64) {
        let mut start = [CarState::default(); MAX_CARS];
        for (i, s) in start.iter_mut().enumerate().take(self.n) {
            *s = Self::initial_state(i);
        }
        self.cars = [CarState::default(); MAX_CARS];
        self.set_cars(&start[..self.n]);
        self.travelled = [0.0; MAX_CARS];
        self.steps = 0;
        self.laps = 0;
        self.lap_steps = [0; LAP_RECORDS];
        self.violations = Violations::default();
        self.speed_sum = 0.0;
        self.speed_max = 0.0;
        self.beta_sum = 0.0;
        self.beta_max = 0.0;
    }

    fn step(&mut self, action: &[f64]) -> f64 {
        self.advance(action).total()
    }

    /// Terms: speed bonus (−Σ 2|v|), distance from the centre line, drift (β), off-track and,
    /// with several cars, the pair-distance and collision terms.
    fn cost_terms(&self) -> &'static [&'static str] {
        const ALL: [&str; 6] = ["speed bonus", "centre distance", "drift β", "off track", "pair distance", "collision"];
        if self.n > 1 {
            &ALL
        } else {
            &ALL[..4]
        }
    }

    fn term_help(&self) -> Vec<TermHelp> {
        let names = self.cost_terms();
        help(self.params.beta_limit).into_iter().filter(|h| names.contains(&h.name)).collect()
    }

    fn step_terms(&mut self, action: &[f64], terms: &mut [f64]) -> f64 {
        let t = self.advance(action);
        for (out, part) in terms.iter_mut().zip(t.parts()) {
            *out -= part;
        }
        t.total()
    }

    /// Batched: [`CarRacing::rollout_lanes`] in the widest registers this CPU has.
    fn rollout(&self, controls: &[f64], horizon: usize, costs: &mut [f64], traces: Option<&mut Vec<f32>>) {
        self.rollout_widest(controls, horizon, costs, traces, None)
    }

    fn penalty_terms(&self) -> &'static [&'static str] {
        &["drift β", "off track", "collision"]
    }

    fn rollout_penalised(
        &self,
        controls: &[f64],
        horizon: usize,
        costs: &mut [f64],
        traces: Option<&mut Vec<f32>>,
        penalised: &mut [bool],
    ) {
        self.rollout_widest(controls, horizon, costs, traces, Some(penalised))
    }

    fn done(&self) -> bool {
        self.laps >= self.target_laps
            || self.violations.track > MAX_TRACK_VIOLATIONS
            || self.violations.beta > MAX_BETA_VIOLATIONS
            || self.steps >= self.max_steps
    }

    fn success(&self) -> bool {
        self.laps >= self.target_laps && self.violations == Violations::default()
    }

    /// Adds `value` m/s of lateral velocity V_y and 0.3·`value` rad/s of yaw rate to every car.
    fn kick(&mut self, value: f64) {
        for c in &mut self.cars[..self.n] {
            c.vy += value;
            c.r += 0.3 * value;
        }
    }

    fn trace_len(&self) -> usize {
        2 * self.n
    }

    fn trace(&self, out: &mut Vec<f32>) {
        for c in self.cars() {
            out.push(c.x as f32);
            out.push(c.y as f32);
        }
    }

    /// `laps`, `lap_1_time`/`lap_2_time` (s from the start at completion), `progress_laps`
    /// (slowest car), `mean_speed`/`max_speed` (m/s, all cars and steps), `mean_beta_deg`/
    /// `max_beta_deg` (|β|), the three violation counts and `completed` (1 = success).
    fn metrics(&self) -> Vec<Metric> {
        let samples = (self.steps * self.n) as f64;
        let lap_time = |k: usize| self.lap_steps().get(k).map(|&s| s as f64 * self.params.dt);
        let avg = |sum: f64| if self.steps > 0 { Some(sum / samples) } else { None };
        let deg = 180.0 / core::f64::consts::PI;
        let slowest = (0..self.n).map(|i| self.progress_laps(i)).fold(f64::MAX, f64::min);
        vec![
            Metric { name: "laps", value: Some(self.laps as f64) },
            Metric { name: "lap_1_time", value: lap_time(0) },
            Metric { name: "lap_2_time", value: lap_time(1) },
            Metric { name: "progress_laps", value: Some(slowest) },
            Metric { name: "mean_speed", value: avg(self.speed_sum) },
            Metric { name: "max_speed", value: Some(self.speed_max) },
            Metric { name: "mean_beta_deg", value: avg(self.beta_sum).map(|b| b * deg) },
            Metric { name: "max_beta_deg", value: Some(self.beta_max * deg) },
            Metric { name: "beta_violations", value: Some(self.violations.beta as f64) },
            Metric { name: "track_violations", value: Some(self.violations.track as f64) },
            Metric { name: "collision_violations", value: Some(self.violations.collision as f64) },
            Metric { name: "completed", value: Some(if self.success() { 1.0 } else { 0.0 }) },
        ]
    }
}

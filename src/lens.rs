//! The lens: a recorded control step seen on a plane of the mT-dimensional space of control
//! sequences, and the proposal's correlations across time.
//!
//! A [`Plane`] passes through a sequence (the step's nominal U) along two orthonormal axes; each
//! batch's samples, its proposal N(U′, Σ′) and the plan project onto it, and [`grid_costs`]
//! rolls out a grid of sequences of the plane from the state the step was planned from, with the
//! world's own rollout (the planner's), so the page can draw the cost landscape under the dots.
//! By default the plane is the one in which the proposal moved and changed most
//! ([`Plane::of_step`]); [`Plane::coordinates`] gives the plane of two named entries instead.

use crate::ais::Proposal;
use crate::env::Environment;
use crate::planner::StepRecord;

/// A plane of sequence space: `origin` + a·`axes[0]` + b·`axes[1]`, with orthonormal axes.
#[derive(Clone, Debug, PartialEq)]
pub struct Plane {
    /// The sequence at (0, 0), mT values interleaved by time step.
    pub origin: Vec<f64>,
    /// The two unit axes, orthogonal, mT values each.
    pub axes: [Vec<f64>; 2],
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

/// `v` minus its components along `basis` (unit vectors), then scaled to unit length; None when
/// nothing is left of it.
fn orthonormal(mut v: Vec<f64>, basis: &[&[f64]]) -> Option<Vec<f64>> {
    for b in basis {
        let d = dot(&v, b);
        v.iter_mut().zip(*b).for_each(|(x, b)| *x -= d * b);
    }
    let n = norm(&v);
    (n > 1e-12 && n.is_finite()).then(|| v.into_iter().map(|x| x / n).collect())
}

/// The leading direction of the spread of `rows` (deviations from their mean, orthogonal to
/// `basis`), by power iteration from the row farthest from the mean: deterministic.
fn leading_direction(rows: &[&[f64]], basis: &[&[f64]]) -> Option<Vec<f64>> {
    let n = rows.first()?.len();
    let mut mean = vec![0.0; n];
    for r in rows {
        mean.iter_mut().zip(*r).for_each(|(m, x)| *m += x / rows.len() as f64);
    }
    let devs: Vec<Vec<f64>> = rows
        .iter()
        .filter_map(|r| {
            let d: Vec<f64> = r.iter().zip(&mean).map(|(x, m)| x - m).collect();
            let mut d = d;
            for b in basis {
                let k = dot(&d, b);
                d.iter_mut().zip(*b).for_each(|(x, b)| *x -= k * b);
            }
            (norm(&d) > 0.0).then_some(d)
        })
        .collect();
    let start = devs.iter().max_by(|a, b| norm(a).total_cmp(&norm(b)))?.clone();
    let mut v = orthonormal(start, basis)?;
    for _ in 0..50 {
        let mut next = vec![0.0; n];
        for d in &devs {
            let k = dot(d, &v);
            next.iter_mut().zip(d).for_each(|(x, d)| *x += k * d);
        }
        v = orthonormal(next, basis)?;
    }
    Some(v)
}

/// The plane's second axis: the leading direction of the spread of `rows` orthogonal to `e1`, or,
/// with no spread left beside it, any unit axis orthogonal to it.
fn second_axis(rows: &[&[f64]], e1: &[f64]) -> Option<Vec<f64>> {
    let n = e1.len();
    leading_direction(rows, &[e1])
        .or_else(|| (0..n).find_map(|k| orthonormal((0..n).map(|x| if x == k { 1.0 } else { 0.0 }).collect(), &[e1])))
}

/// A lens's plane, and the two (time step, channel) entries it is spanned by when it is named so.
pub type ChosenPlane = (Plane, Option<[(usize, usize); 2]>);

/// Which plane a lens is drawn on, as the page asks for it.
#[derive(Clone, Debug, PartialEq)]
pub enum PlaneChoice {
    /// The plane in which the step's proposal moved and changed most ([`Plane::of_step`]).
    Auto,
    /// Two given axes of 2·mT values (another side's), through this step's nominal U.
    Axes(Vec<f64>),
    /// Two named entries (time step, channel), through U, or through 0 when `zero`.
    Coordinates {
        /// The first axis's entry.
        first: (usize, usize),
        /// The second axis's entry.
        second: (usize, usize),
        /// Through the origin 0 instead of U.
        zero: bool,
    },
}

impl PlaneChoice {
    /// The plane of `rec` (a world of `m` channels per step) this choice names, and the two named
    /// entries when it names them; the error says what is wrong with the choice.
    pub fn plane(&self, rec: &StepRecord, m: usize) -> Result<ChosenPlane, String> {
        let u = &rec.iterations.first().ok_or("the step recorded no batch")?.mean;
        let n = u.len();
        match self {
            PlaneChoice::Auto => {
                Plane::of_step(rec).map(|p| (p, None)).ok_or_else(|| "the step recorded no batch".into())
            }
            PlaneChoice::Axes(v) if v.len() != 2 * n => {
                Err(format!("invalid axes: got {} values, expected 2 × mT = {}", v.len(), 2 * n))
            }
            PlaneChoice::Axes(v) => Ok((Plane { origin: u.clone(), axes: [v[..n].to_vec(), v[n..].to_vec()] }, None)),
            PlaneChoice::Coordinates { first, second, zero } => {
                let origin = if *zero { vec![0.0; n] } else { u.clone() };
                Ok((Plane::coordinates(&origin, m, *first, *second)?, Some([*first, *second])))
            }
        }
    }
}

impl Plane {
    /// The plane through `origin` of two entries of the sequence, each a (time step, channel)
    /// of a world with `m` channels per step: their unit vectors.
    pub fn coordinates(
        origin: &[f64],
        m: usize,
        first: (usize, usize),
        second: (usize, usize),
    ) -> Result<Plane, String> {
        let n = origin.len();
        let index = |(t, c): (usize, usize)| {
            let i = t * m + c;
            if c >= m || i >= n {
                Err(format!("no entry at t = {t}, channel {c}: the plan has {} steps of {m} channels", n / m.max(1)))
            } else {
                Ok(i)
            }
        };
        let (i, j) = (index(first)?, index(second)?);
        if i == j {
            return Err("the lens needs two different coordinates".into());
        }
        let unit = |k: usize| (0..n).map(|x| if x == k { 1.0 } else { 0.0 }).collect::<Vec<f64>>();
        Ok(Plane { origin: origin.to_vec(), axes: [unit(i), unit(j)] })
    }

    /// The plane in which the step's proposal moved and changed most, through its nominal U (the
    /// first batch's mean): the first axis along the mean's move from the first batch to the
    /// last, the second along the leading direction of the spread of the samples the last AIS
    /// update chose (or the best fifth of the last batch by cost), orthogonal to it. When the
    /// mean did not move (MPPI, L = 1), both axes come from that spread. None for an empty record.
    pub fn of_step(rec: &StepRecord) -> Option<Plane> {
        let first = rec.iterations.first()?;
        let last = rec.iterations.last()?;
        let origin = first.mean.clone();
        let n = origin.len();
        // The rows whose spread shapes the plane: the last update's chosen samples, if any, as the
        // proposal drew them.
        let chosen = rec.iterations.iter().rev().find(|it| it.selected.iter().any(|&c| c > 0));
        let (it, keep): (_, Vec<usize>) = match chosen {
            Some(it) => (it, (0..it.costs.len()).filter(|&k| it.selected[k] > 0).collect()),
            None => (last, best_fifth(last)),
        };
        let drawn = it.drawn();
        let rows: Vec<&[f64]> = keep.iter().map(|&k| &drawn[k * n..(k + 1) * n]).collect();
        let moved: Vec<f64> = last.mean.iter().zip(&origin).map(|(a, b)| a - b).collect();
        let e1 = orthonormal(moved, &[]).or_else(|| leading_direction(&rows, &[]))?;
        let e2 = second_axis(&rows, &e1)?;
        Some(Plane { origin, axes: [e1, e2] })
    }

    /// The plane of two plans of one state (a step planned by two methods from the same state and
    /// nominal U): through U, the first axis along the difference of the two plans, the second
    /// along the leading direction of the spread of both last batches' draws, orthogonal to it;
    /// when the plans agree, both axes come from that spread. None for an empty record.
    pub fn between(own: &StepRecord, other: &StepRecord) -> Option<Plane> {
        let origin = own.iterations.first()?.mean.clone();
        let n = origin.len();
        let (a, b) = (own.iterations.last()?.drawn(), other.iterations.last()?.drawn());
        let rows: Vec<&[f64]> = a.chunks_exact(n).chain(b.chunks_exact(n)).collect();
        let apart: Vec<f64> = other.plan.iter().zip(&own.plan).map(|(x, y)| x - y).collect();
        let e1 = orthonormal(apart, &[]).or_else(|| leading_direction(&rows, &[]))?;
        let e2 = second_axis(&rows, &e1)?;
        Some(Plane { origin, axes: [e1, e2] })
    }

    /// The same axes through another origin (the other side's nominal U).
    pub fn through(&self, origin: &[f64]) -> Plane {
        Plane { origin: origin.to_vec(), axes: self.axes.clone() }
    }

    /// Coordinates (a, b) of sequence `x` on the plane: its offset from the origin along each axis.
    pub fn project(&self, x: &[f64]) -> [f64; 2] {
        let d: Vec<f64> = x.iter().zip(&self.origin).map(|(x, o)| x - o).collect();
        [dot(&d, &self.axes[0]), dot(&d, &self.axes[1])]
    }

    /// The proposal's covariance seen on the plane: (e₁ᵀΣ′e₁, e₁ᵀΣ′e₂, e₂ᵀΣ′e₂), computed from
    /// its factor (the 2 × 2 block Eᵀ Σ′ E of the projection).
    pub fn project_covariance(&self, proposal: &Proposal) -> [f64; 3] {
        let s1 = proposal.covariance_times(&self.axes[0]);
        let s2 = proposal.covariance_times(&self.axes[1]);
        [dot(&self.axes[0], &s1), dot(&self.axes[0], &s2), dot(&self.axes[1], &s2)]
    }

    /// The sequence at (a, b): origin + a·e₁ + b·e₂.
    pub fn point(&self, a: f64, b: f64) -> Vec<f64> {
        self.origin.iter().zip(&self.axes[0]).zip(&self.axes[1]).map(|((o, x), y)| o + a * x + b * y).collect()
    }
}

/// The best fifth of a batch by cost (at least two samples), ties by sample number.
fn best_fifth(it: &crate::planner::IterationRecord) -> Vec<usize> {
    let mut order: Vec<usize> = (0..it.costs.len()).collect();
    let key = |k: usize| if it.costs[k].is_finite() { it.costs[k] } else { f64::INFINITY };
    order.sort_by(|&a, &b| key(a).total_cmp(&key(b)).then(a.cmp(&b)));
    order.truncate((order.len() / 5).max(2));
    order
}

/// A grid over the plane: `cells` × `cells` points, a from `a.0` to `a.1` and b from `b.0` to
/// `b.1` (both ends included), row-major by b then a.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// Range of the first coordinate.
    pub a: (f64, f64),
    /// Range of the second coordinate.
    pub b: (f64, f64),
    /// Points per side (≥ 2).
    pub cells: usize,
}

impl Grid {
    /// The grid over `range` = [a0, a1, b0, b1] (the page's request), `cells` points a side;
    /// refuses a range that is not two increasing finite spans, or cells outside 2 to 200.
    pub fn over(range: &[f64], cells: usize) -> Result<Grid, String> {
        Grid::check_cells(cells)?;
        if range.len() != 4 || range.iter().any(|v| !v.is_finite()) || range[0] >= range[1] || range[2] >= range[3] {
            return Err("invalid range: expected [a0, a1, b0, b1] with a0 < a1 and b0 < b1".into());
        }
        Ok(Grid { a: (range[0], range[1]), b: (range[2], range[3]), cells })
    }

    /// A grid covering every finite point of `points`, with a tenth of each span as margin
    /// (−1.1 … 1.1 along a coordinate with no span), `cells` points a side.
    pub fn around(points: &[[f64; 2]], cells: usize) -> Result<Grid, String> {
        Grid::check_cells(cells)?;
        let span = |k: usize| {
            let lo = points.iter().map(|p| p[k]).filter(|v| v.is_finite()).fold(f64::INFINITY, f64::min);
            let hi = points.iter().map(|p| p[k]).filter(|v| v.is_finite()).fold(f64::NEG_INFINITY, f64::max);
            let (lo, hi) = if lo.is_finite() && hi > lo { (lo, hi) } else { (-1.0, 1.0) };
            let pad = 0.1 * (hi - lo);
            (lo - pad, hi + pad)
        };
        Ok(Grid { a: span(0), b: span(1), cells })
    }

    /// A grid size the lens accepts: 2 to 200 points a side.
    pub fn check_cells(cells: usize) -> Result<(), String> {
        if (2..=200).contains(&cells) {
            Ok(())
        } else {
            Err(format!("invalid cells: got {cells}, expected 2 to 200 points a side"))
        }
    }

    /// Coordinates of point (i, j): i along a, j along b.
    pub fn at(&self, i: usize, j: usize) -> (f64, f64) {
        let f = |(lo, hi): (f64, f64), k: usize| lo + (hi - lo) * k as f64 / (self.cells - 1) as f64;
        (f(self.a, i), f(self.b, j))
    }
}

/// The cost of every grid point's sequence, rolled out from `env` (the state the step was
/// planned from) with the world's own rollout after clamping to its action box, as the planner
/// rolls out a sample: row-major by b then a. It is the planner's S of that sequence where the
/// control cost is off (α = 1, every experiment's setting).
pub fn grid_costs<E: Environment>(env: &E, plane: &Plane, grid: &Grid, horizon: usize) -> Vec<f64> {
    let m = env.action_dim();
    let bounds: Vec<(f64, f64)> = (0..m).map(|c| env.action_bounds(c)).collect();
    let cells = grid.cells;
    let mut controls = Vec::with_capacity(cells * cells * m * horizon);
    for j in 0..cells {
        for i in 0..cells {
            let (a, b) = grid.at(i, j);
            let u = plane.point(a, b);
            controls.extend(u.iter().enumerate().map(|(k, x)| x.clamp(bounds[k % m].0, bounds[k % m].1)));
        }
    }
    let mut costs = vec![0.0; cells * cells];
    env.rollout(&controls, horizon, &mut costs, None);
    costs
}

/// The proposal's correlation matrix as a `size` × `size` image (row-major): entries reordered so
/// that each channel's time steps are together (channel-major: car 1's steering at t = 0 … T−1,
/// car 1's pedal, …), then averaged over square blocks when mT > `size`. Also returns the size
/// used (mT when that is smaller).
pub fn correlation_image(proposal: &Proposal, m: usize, size: usize) -> (Vec<f32>, usize) {
    let n = proposal.dim();
    let horizon = n / m.max(1);
    let cov = proposal.covariance();
    let index = |p: usize| channel_major(p, m, horizon);
    let size = size.clamp(1, n.max(1));
    let mut image = vec![0.0f32; size * size];
    let edge = |k: usize| k * n / size;
    for bi in 0..size {
        for bj in 0..size {
            let (mut sum, mut count) = (0.0, 0usize);
            for p in edge(bi)..edge(bi + 1) {
                for q in edge(bj)..edge(bj + 1) {
                    let (i, j) = (index(p), index(q));
                    let r = cov[(i, j)] / (cov[(i, i)] * cov[(j, j)]).sqrt();
                    if r.is_finite() {
                        sum += r;
                        count += 1;
                    }
                }
            }
            image[bi * size + bj] = if count > 0 { (sum / count as f64) as f32 } else { 0.0 };
        }
    }
    (image, size)
}

/// The sequence element (interleaved by time step) at position `p` of the channel-major order
/// the correlation image and the spread use: channel p / T at time p % T.
fn channel_major(p: usize, m: usize, horizon: usize) -> usize {
    (p % horizon) * m + p / horizon
}

/// Each element's standard deviation under the proposal, in the correlation image's order
/// (channel-major: channel c at time t is entry c·T + t): where along the horizon, and in which
/// channel, a refit narrowed or widened the cloud.
pub fn spread_by_channel(proposal: &Proposal, m: usize) -> Vec<f64> {
    let var = proposal.variances();
    let horizon = var.len() / m.max(1);
    (0..var.len()).map(|p| var[channel_major(p, m, horizon)].sqrt()).collect()
}

/// The samples of a batch the page draws, as (rank by cost, sample number) from the worst kept
/// to the best (so the best is drawn on top): every sample when there are at most `cap`, else
/// `cap` spread evenly over the ranks, the best and the worst among them.
pub fn drawn_by_rank(costs: &[f64], cap: usize) -> Vec<(usize, usize)> {
    let k = costs.len();
    let mut order = Vec::new();
    crate::ais::rank_by_cost(costs, &mut order);
    let cap = cap.max(1);
    let ranks: Vec<usize> = if k <= cap {
        (0..k).collect()
    } else if cap == 1 {
        vec![0]
    } else {
        (0..cap).map(|i| ((i as f64) * (k - 1) as f64 / (cap - 1) as f64).round() as usize).collect()
    };
    ranks.into_iter().rev().map(|rank| (rank, order[rank])).collect()
}

/// One recorded batch as the page draws it (a frame's or an inspection's iteration): the kept
/// samples from the worst-ranked to the best, and what the AIS step chose.
#[derive(Clone, Debug, PartialEq)]
pub struct DrawnBatch {
    /// Each kept sample's number k, in drawing order (worst-ranked first).
    pub samples: Vec<usize>,
    /// Their traces, kept × T × trace_len, in the same order.
    pub traces: Vec<f32>,
    /// Per kept sample: [rank fraction (0 best … 1 worst), weight, times selected, cost].
    pub info: Vec<f32>,
    /// Distinct samples the AIS step chose (elites, resampled).
    pub selected: usize,
    /// Samples chosen, with multiplicity.
    pub selected_total: u64,
    /// The lowest finite cost (∞ when none is).
    pub min_cost: f64,
}

/// The batch `it` as drawn: at most `cap` samples ([`drawn_by_rank`]), each with its trace of
/// `per` values (T × trace_len), its rank fraction, weight, selection count and cost.
pub fn drawn_batch(it: &crate::planner::IterationRecord, per: usize, cap: usize) -> DrawnBatch {
    let k = it.costs.len();
    let drawn = drawn_by_rank(&it.costs, cap);
    let denom = (k.max(2) - 1) as f64;
    let mut out = DrawnBatch {
        samples: Vec::with_capacity(drawn.len()),
        traces: Vec::with_capacity(drawn.len() * per),
        info: Vec::with_capacity(drawn.len() * 4),
        selected: it.selected.iter().filter(|&&c| c > 0).count(),
        selected_total: it.selected.iter().map(|&c| u64::from(c)).sum(),
        min_cost: it.costs.iter().copied().filter(|c| c.is_finite()).fold(f64::INFINITY, f64::min),
    };
    for &(rank, i) in &drawn {
        out.samples.push(i);
        if it.traces.len() >= (i + 1) * per {
            out.traces.extend_from_slice(&it.traces[i * per..(i + 1) * per]);
        }
        out.info.extend([
            (rank as f64 / denom) as f32,
            it.weights.get(i).copied().unwrap_or(0.0) as f32,
            it.selected.get(i).copied().unwrap_or(0) as f32,
            it.costs[i] as f32,
        ]);
    }
    out
}

/// What one batch of a recorded step shows at a glance: its best and median cost and how many
/// of its samples met no penalty (no collision, no drift past the limit, no off-track step).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BatchFigures {
    /// K.
    pub samples: usize,
    /// The lowest finite cost (∞ when none is finite).
    pub best: f64,
    /// The median of the costs, non-finite ones counted as +∞ (the mean of the middle two for
    /// an even K).
    pub median: f64,
    /// Samples whose rollout met no penalty of the world.
    pub clean: usize,
}

/// [`BatchFigures`] of every batch of `rec`, in order.
pub fn batch_figures(rec: &StepRecord) -> Vec<BatchFigures> {
    rec.iterations
        .iter()
        .map(|it| {
            let mut sorted: Vec<f64> =
                it.costs.iter().map(|&c| if c.is_finite() { c } else { f64::INFINITY }).collect();
            sorted.sort_by(f64::total_cmp);
            let k = sorted.len();
            let median = match k {
                0 => f64::NAN,
                _ if !k.is_multiple_of(2) => sorted[k / 2],
                _ => 0.5 * (sorted[k / 2 - 1] + sorted[k / 2]),
            };
            BatchFigures {
                samples: k,
                best: sorted.first().copied().unwrap_or(f64::INFINITY),
                median,
                clean: it.penalised.iter().filter(|&&p| !p).count(),
            }
        })
        .collect()
}

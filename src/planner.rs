//! The planning loop shared by MPPI and every MPOPI variant (the paper's Algorithm 1).
//!
//! Per control step: U′ ← U, Σ′ ← Σ; for ℓ = 1..L draw K sequences ε_k ~ N(0, Σ′), roll each
//! through a clone of the environment with actions clamped to the action box (the map g), cost
//! S_k = −Σ_t r_t + λ(1−α) U′ᵀΣ⁻¹(ε_k + U′ − U); between batches the AIS strategy updates
//! (U′, Σ′). The last batch alone forms U ← U′ + Σ_k w_k ε_k with w ∝ exp(−(S_k − ρ)/λ). The
//! clamped first control is sent out, the sequence shifts by one, and the freed slot gets U₀ = 0.
//! With L = 1 the strategy never runs, so every method is exactly MPPI on the same seed.
//!
//! The noise of sample k in iteration ℓ of control step s comes from its own stream
//! ([`crate::random`]), and samples are drawn and rolled out in chunks of [`CHUNK`], in parallel
//! natively (rayon, in the caller's thread pool) and one after another in wasm: a seed gives the
//! same run whatever the thread count or target.

use crate::ais::{self, effective_sample_size, softmax_weights, Ais, Batch, Flow, Proposal};
use crate::env::{rollout_by_steps, rollout_penalised_by_steps, rollout_terms, Environment};
use crate::random::{Domain, Streams};
use crate::settings::{PlannerSettings, SettingsError};
use rand::RngExt;
use rand_distr::StandardNormal;
use std::ops::Range;

/// Samples drawn and rolled out together (a multiple of every lane width): the unit of the anytime
/// path and of recorded traces; natively an unrecorded batch runs in pieces of `piece_len`.
pub const CHUNK: usize = 64;

/// Samples per parallel piece of a batch of `len` on `threads` threads: about a quarter of an
/// even share, a multiple of the widest lanes (AVX-512: 8 f64), at least 16 and at most
/// [`CHUNK`]. K = 150 or 200 is 3 or 4 chunks of 64, the last one short: on two threads one rolled
/// out two full chunks while the other had the short one, a critical path of 86 of 150 and 128
/// of 200 samples; in pieces of 24 and 32 it is 78 and 104. Bits do not depend on pieces.
#[cfg(not(target_arch = "wasm32"))]
fn piece_len(len: usize, threads: usize) -> usize {
    const LANES: usize = 8;
    let pieces = len.div_ceil(CHUNK).max(4 * threads);
    len.div_ceil(pieces).next_multiple_of(LANES).clamp(2 * LANES, CHUNK)
}

/// How the last control step's planning ended.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct StepStatus {
    /// Batches drawn (1 ≤ iterations ≤ L; fewer on early stop or an exhausted budget).
    pub iterations: usize,
    /// Rollouts used: K · iterations.
    pub rollouts: usize,
    /// Effective sample size 1/Σw² of the final weights, in [1, K] (0 when degenerate).
    pub ess: f64,
    /// Lowest cost of the final batch.
    pub min_cost: f64,
    /// Every final cost was non-finite: the nominal sequence was kept unchanged.
    pub degenerate: bool,
}

/// What the caller's anytime callback sees before each further AIS iteration.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// Batches drawn so far in this control step.
    pub iterations: usize,
    /// Rollouts used so far in this control step.
    pub rollouts: usize,
}

/// Everything one AIS iteration of the last control step did, for drawing and teaching.
#[derive(Clone, Debug, Default)]
pub struct IterationRecord {
    /// S_k of every sample.
    pub costs: Vec<f64>,
    /// The MPPI weights exp(−(S_k − ρ)/λ)/η this batch gets (the final weights on the last batch).
    pub weights: Vec<f64>,
    /// How often each sample was chosen by the AIS step (elite, resampled, or weight > 0); all 0
    /// on the last batch.
    pub selected: Vec<u32>,
    /// U′: the proposal mean this batch was drawn around.
    pub mean: Vec<f64>,
    /// Environment traces of every rollout: K × T × trace_len values, sample-major.
    pub traces: Vec<f32>,
    /// Trace of the proposal mean U′ rolled out: T × trace_len.
    pub mean_trace: Vec<f32>,
    /// The clamped controls every sample was rolled out with: K × T × m values, sample-major.
    pub controls: Vec<f64>,
    /// ε_k of every sample as the proposal drew it, before the rollout clamped U′ + ε_k to the
    /// action box: K × T × m values, sample-major (the lens draws U′ + ε_k).
    pub noise: Vec<f64>,
    /// Whether each sample's rollout met a penalty (see [`Environment::penalty_terms`]).
    pub penalised: Vec<bool>,
    /// 1/Σw² of `weights`.
    pub ess: f64,
    /// The proposal N(U′, Σ′) this batch was drawn from (U′ is also `mean`).
    pub proposal: Option<Proposal>,
}

impl IterationRecord {
    /// The sequences the proposal drew, U′ + ε_k, before any clamping: K × T × m values.
    pub fn drawn(&self) -> Vec<f64> {
        let n = self.mean.len();
        self.noise.chunks_exact(n.max(1)).flat_map(|eps| eps.iter().zip(&self.mean).map(|(e, u)| u + e)).collect()
    }
}

/// One sample's cost split into the environment's terms (see [`StepRecord::sample_terms`]).
#[derive(Clone, Debug, PartialEq)]
pub struct SampleTerms {
    /// S_k as the planner weighted it.
    pub cost: f64,
    /// −Σ_t r_t of the rollout alone (S_k without the control cost), the same bits the rollout gave.
    pub rollout_cost: f64,
    /// Each term's share of `rollout_cost`, in the order of [`crate::env::Environment::cost_terms`].
    pub terms: Vec<f64>,
    /// S_k − rollout cost: the control cost λ(1−α)·U′ᵀΣ⁻¹(ε + U′ − U) (0 when α = 1).
    pub control_cost: f64,
}

/// The recorded last control step: its iterations and the planned (weighted-mean) trajectory.
#[derive(Clone, Debug, Default)]
pub struct StepRecord {
    /// One entry per batch drawn.
    pub iterations: Vec<IterationRecord>,
    /// Trace of the new nominal sequence (before the shift) rolled out: T × trace_len.
    pub planned: Vec<f32>,
    /// Values per trace point (the environment's `trace_len`).
    pub trace_len: usize,
    /// T: control steps per sampled sequence.
    pub horizon: usize,
    /// The new nominal sequence (before the shift), clamped to the action box: T × m values.
    pub plan_controls: Vec<f64>,
    /// The same sequence as the weighted average gave it, before clamping (the lens draws it
    /// beside the samples as the proposal drew them).
    pub plan: Vec<f64>,
}

impl StepRecord {
    /// Rolls sample `sample` of iteration `iteration` out again from `env` (the state this step
    /// was planned from) with its recorded controls and splits its cost into the environment's
    /// terms; None when there is no such sample.
    pub fn sample_terms<E: Environment>(&self, env: &E, iteration: usize, sample: usize) -> Option<SampleTerms> {
        let it = self.iterations.get(iteration)?;
        let n = self.horizon * env.action_dim();
        let controls = it.controls.get(sample * n..(sample + 1) * n)?;
        let cost = *it.costs.get(sample)?;
        let mut terms = vec![0.0; env.cost_terms().len()];
        let rollout_cost = rollout_terms(env, controls, self.horizon, &mut terms);
        Some(SampleTerms { cost, rollout_cost, terms, control_cost: cost - rollout_cost })
    }

    /// The planned sequence's rollout cost from `env` (the state it was planned from) and its
    /// terms; the control cost is not part of it (0 when α = 1).
    pub fn plan_terms<E: Environment>(&self, env: &E) -> SampleTerms {
        let mut terms = vec![0.0; env.cost_terms().len()];
        let cost = rollout_terms(env, &self.plan_controls, self.horizon, &mut terms);
        SampleTerms { cost, rollout_cost: cost, terms, control_cost: 0.0 }
    }
}

/// The rollouts of a piece of a batch: each sample's rollout cost (−Σ r, without the control
/// cost), whether it met a penalty, and its trace (T × trace_len values per sample, in order).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Rollouts {
    /// −Σ_t r_t of each sample's rollout.
    pub costs: Vec<f64>,
    /// Whether each sample's rollout met a penalty term.
    pub penalised: Vec<bool>,
    /// The samples' traces, one after the other (empty when not recorded).
    pub traces: Vec<f32>,
}

/// An MPPI/MPOPI planner with its nominal sequence U, its RNG and preallocated buffers.
pub struct Planner {
    settings: PlannerSettings,
    seed: u64,
    m: usize,
    bounds: Vec<(f64, f64)>,
    nominal: Vec<f64>,
    variances: Vec<f64>,
    inv_variances: Vec<f64>,
    gamma: f64,
    strategy: Option<Box<dyn Ais>>,
    noise_streams: Streams,
    ais_streams: Streams,
    step: u64,
    reference_rollouts: bool,
    proposal: Proposal,
    noise: Vec<f64>,
    controls: Vec<f64>,
    costs: Vec<f64>,
    penalised: Vec<bool>,
    weights: Vec<f64>,
    selected: Vec<u32>,
    chunk_traces: Vec<Vec<f32>>,
    action: Vec<f64>,
    status: StepStatus,
    recording: bool,
    record: StepRecord,
    /// Batches drawn in the control step under way.
    drawn: usize,
    /// The control step under way is planned ([`Planner::ask`] answers [`Ask::Done`]).
    planned: bool,
}

/// What a control step asks its caller for next ([`Planner::ask`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ask {
    /// Roll out batch ℓ = `iteration`: its `samples` sequences drawn from the proposal.
    Batch {
        /// ℓ, from 0.
        iteration: usize,
        /// K.
        samples: usize,
    },
    /// The step is planned: [`Planner::action`] is its action.
    Done,
}

impl Planner {
    /// Validates `settings` for `env` and builds a planner whose randomness comes from `seed`.
    pub fn new<E: Environment>(env: &E, settings: PlannerSettings, seed: u64) -> Result<Planner, SettingsError> {
        let m = env.action_dim();
        settings.validate(m)?;
        let n = m * settings.horizon;
        let variances: Vec<f64> = (0..n).map(|i| settings.action_std[i % m] * settings.action_std[i % m]).collect();
        let inv_variances = variances.iter().map(|v| 1.0 / v).collect();
        let k = settings.samples;
        Ok(Planner {
            m,
            bounds: (0..m).map(|c| env.action_bounds(c)).collect(),
            nominal: vec![0.0; n],
            inv_variances,
            gamma: settings.lambda * (1.0 - settings.alpha),
            strategy: ais::strategy(&settings, &variances),
            noise_streams: Streams::new(seed, Domain::Noise),
            ais_streams: Streams::new(seed, Domain::Ais),
            step: 0,
            reference_rollouts: false,
            proposal: Proposal::diagonal(vec![0.0; n], &variances),
            variances,
            noise: vec![0.0; k * n],
            controls: vec![0.0; k * n],
            costs: vec![0.0; k],
            penalised: vec![false; k],
            weights: vec![0.0; k],
            selected: vec![0; k],
            chunk_traces: vec![Vec::new(); k.div_ceil(CHUNK)],
            action: vec![0.0; m],
            status: StepStatus::default(),
            recording: false,
            record: StepRecord::default(),
            drawn: 0,
            planned: false,
            seed,
            settings,
        })
    }

    /// A planner with `settings` that continues from this one's state: the same seed and control
    /// step (so the same noise streams), and this nominal sequence U (cut, or padded with U₀ = 0,
    /// to the new horizon); recording and the rollout path carry over. A change of settings
    /// between two control steps (see [`crate::disturb`]).
    pub fn continued<E: Environment>(&self, env: &E, settings: PlannerSettings) -> Result<Planner, SettingsError> {
        self.successor(env, settings, &self.nominal, self.step)
    }

    /// The last control step planned again, on a new planner, with `settings` (e.g. another
    /// method) from `env`, the state it was planned from, and `nominal`, the U it started from:
    /// the same seed and step, so the same noise streams. Returns that planner after the step
    /// (recording on: its record holds the batches); this planner is not touched.
    pub fn replan_last<E: Environment>(
        &self,
        env: &E,
        nominal: &[f64],
        settings: PlannerSettings,
    ) -> Result<Planner, SettingsError> {
        let mut other = self.successor(env, settings, nominal, self.step.saturating_sub(1))?;
        other.recording = true;
        other.plan(env);
        Ok(other)
    }

    fn successor<E: Environment>(
        &self,
        env: &E,
        settings: PlannerSettings,
        nominal: &[f64],
        step: u64,
    ) -> Result<Planner, SettingsError> {
        let mut next = Planner::new(env, settings, self.seed)?;
        let n = next.nominal.len().min(nominal.len());
        next.nominal[..n].copy_from_slice(&nominal[..n]);
        next.step = step;
        next.recording = self.recording;
        next.reference_rollouts = self.reference_rollouts;
        Ok(next)
    }

    /// Sets U, the nominal sequence the next step starts from (m·T values interleaved by time
    /// step); Err when the length is not m·T or a value is not finite.
    pub fn set_nominal(&mut self, values: &[f64]) -> Result<(), SettingsError> {
        if values.len() != self.nominal.len() || values.iter().any(|v| !v.is_finite()) {
            return Err(SettingsError {
                parameter: "disturb",
                value: format!("a nominal plan of {} values", values.len()),
                allowed: format!("{} finite values (m·T)", self.nominal.len()),
            });
        }
        self.nominal.copy_from_slice(values);
        Ok(())
    }

    /// The validated settings.
    pub fn settings(&self) -> &PlannerSettings {
        &self.settings
    }

    /// U: the nominal control sequence (interleaved by time step) the next step starts from.
    pub fn nominal(&self) -> &[f64] {
        &self.nominal
    }

    /// How the last control step's planning ended.
    pub fn status(&self) -> StepStatus {
        self.status
    }

    /// Turns recording of every AIS iteration on or off (off costs nothing in the hot loop).
    pub fn set_recording(&mut self, on: bool) {
        self.recording = on;
    }

    /// Rolls samples out through [`rollout_by_steps`] (clone and step each) instead of the
    /// environment's batched [`Environment::rollout`]: the reference path, for benchmarks and
    /// tests. Both give the same bits.
    pub fn set_reference_rollouts(&mut self, on: bool) {
        self.reference_rollouts = on;
    }

    /// The action the last control step planned (its plan's first control, clamped to the box).
    pub fn action(&self) -> &[f64] {
        &self.action
    }

    /// The last control step's iterations, if recording was on.
    pub fn record(&self) -> Option<&StepRecord> {
        self.recording.then_some(&self.record)
    }

    /// Plans one control step from the state of `env` and returns the action to apply.
    pub fn plan<E: Environment>(&mut self, env: &E) -> &[f64] {
        self.plan_with(env, &mut |_| false)
    }

    /// Like [`Planner::plan`], but before each further AIS iteration asks `stop` (e.g. a clock
    /// the caller reads) whether to end early; the batch at hand then becomes the final one.
    /// The loop over [`Planner::ask`] and [`Planner::tell`] with each batch rolled out in place.
    pub fn plan_with<E: Environment>(&mut self, env: &E, stop: &mut dyn FnMut(&Progress) -> bool) -> &[f64] {
        self.begin_step(env);
        while let Ask::Batch { iteration, samples } = self.ask() {
            self.roll_out(env, iteration, 0..samples);
            let progress = Progress { iterations: iteration + 1, rollouts: (iteration + 1) * samples };
            let stop = stop(&progress);
            self.tell(env, stop);
        }
        &self.action
    }

    /// Starts a control step from the nominal U: the proposal N(U, Σ), the AIS strategy reset,
    /// nothing drawn yet. [`Planner::ask`] then names the first batch.
    pub fn begin_step<E: Environment>(&mut self, env: &E) {
        self.proposal.mean.copy_from_slice(&self.nominal);
        self.proposal.set_diagonal(&self.variances);
        if let Some(s) = self.strategy.as_mut() {
            s.begin(&mut self.proposal, self.settings.ais_iterations);
        }
        if self.recording {
            self.begin_record(env);
        }
        self.drawn = 0;
        self.planned = false;
    }

    /// What the control step needs next: a batch to roll out (its index ℓ and its K samples,
    /// drawn from [`Planner::proposal`]), or nothing once the step is planned.
    pub fn ask(&self) -> Ask {
        if self.planned {
            Ask::Done
        } else {
            Ask::Batch { iteration: self.drawn, samples: self.settings.samples }
        }
    }

    /// Draws the samples `samples` (a range of the asked batch, whole chunks of [`CHUNK`] but
    /// the last) of batch `iteration` from the proposal and rolls them out from `env`: their
    /// costs, and when recording their traces. Sample j is the same draw whoever rolls it out.
    pub fn roll_out<E: Environment>(&mut self, env: &E, iteration: usize, samples: Range<usize>) {
        self.roll_out_chunks(env, iteration, samples.start / CHUNK..samples.end.div_ceil(CHUNK));
    }

    /// The asked batch is rolled out: records it, then either updates the proposal from it (the
    /// next [`Planner::ask`] names another batch) or, after the last batch, when the rollout budget
    /// is spent, when `stop` or when the strategy stops early, plans the step from it (the
    /// weighted average with the main λ) and shifts U; [`Planner::action`] is then the action.
    pub fn tell<E: Environment>(&mut self, env: &E, stop: bool) {
        let k = self.settings.samples;
        let n = self.nominal.len();
        if self.recording {
            self.record_batch(env, k);
        }
        self.drawn += 1;
        let drawn = self.drawn;
        let budget_left = self.settings.max_rollouts.is_none_or(|b| drawn * k + k <= b);
        let mut last = drawn == self.settings.ais_iterations || !budget_left || stop;
        if !last {
            match self.strategy.as_mut() {
                None => last = true,
                Some(strategy) => {
                    self.selected.iter_mut().for_each(|s| *s = 0);
                    let batch = Batch { noise: &self.noise, costs: &self.costs, dim: n };
                    let mut rng = self.ais_streams.at(self.step, drawn - 1, 0);
                    let flow = strategy.update(&mut self.proposal, &batch, drawn - 1, &mut self.selected, &mut rng);
                    if let Some(rec) = self.record.iterations.last_mut().filter(|_| self.recording) {
                        rec.selected.copy_from_slice(&self.selected);
                    }
                    last = flow == Flow::Stop;
                }
            }
        }
        if last {
            self.plan_from_batch(env, drawn, k);
        }
    }

    /// The proposal the asked batch is drawn from.
    pub fn proposal(&self) -> &Proposal {
        &self.proposal
    }

    /// Draws every sample of batch `iteration` (the same draws [`Planner::roll_out`] makes) and
    /// returns their clamped control sequences, K × (T·m), for rollouts made elsewhere (the
    /// page's rollout workers, [`crate::pool`]); [`Planner::take_rollouts`] then takes them back.
    pub fn draw_batch(&mut self, iteration: usize) -> &[f64] {
        let n = self.nominal.len();
        let k = self.settings.samples;
        let draw = Draw {
            streams: &self.noise_streams,
            step: self.step,
            iteration,
            proposal: &self.proposal,
            bounds: &self.bounds,
        };
        draw.draw(0, &mut self.noise[..k * n], &mut self.controls[..k * n]);
        &self.controls[..k * n]
    }

    /// The rollouts of `samples` (a range of [`crate::pool::pieces`]) of the batch
    /// [`Planner::draw_batch`] drew, made elsewhere: their rollout costs, penalty marks and, when
    /// recording, traces (the pieces of a batch are then taken in sample order); adds the control
    /// cost, as [`Planner::roll_out`] would have, to the bit.
    pub fn take_rollouts(&mut self, samples: Range<usize>, rollouts: &Rollouts) -> Result<(), String> {
        let (k, n) = (self.settings.samples, self.nominal.len());
        let count = samples.len();
        if samples.is_empty() || samples.end > k {
            return Err(format!("rollouts of samples {samples:?}: not a piece of the batch of {k}"));
        }
        let per = if self.recording { rollouts.traces.len() / count } else { 0 };
        if rollouts.costs.len() != count || rollouts.penalised.len() != count || per * count != rollouts.traces.len() {
            return Err(format!(
                "rollouts of samples {samples:?}: {} costs, {} marks and {} trace values for {count} samples",
                rollouts.costs.len(),
                rollouts.penalised.len(),
                rollouts.traces.len()
            ));
        }
        // Traces are kept per chunk: a piece that starts inside a chunk continues the one before it.
        let first = samples.start / CHUNK;
        if self.recording
            && !samples.start.is_multiple_of(CHUNK)
            && self.chunk_traces[first].len() != (samples.start % CHUNK) * per
        {
            return Err(format!("rollouts of samples {samples:?}: the piece before them was not taken first"));
        }
        let costs = &mut self.costs[samples.clone()];
        costs.copy_from_slice(&rollouts.costs);
        self.penalised[samples.clone()].copy_from_slice(&rollouts.penalised);
        let noise = &self.noise[samples.start * n..samples.end * n];
        add_control_cost(costs, noise, &self.proposal.mean, &self.inv_variances, &self.nominal, self.gamma);
        if self.recording {
            for c in first..samples.end.div_ceil(CHUNK) {
                let (lo, hi) = ((c * CHUNK).max(samples.start), ((c + 1) * CHUNK).min(samples.end));
                if lo == c * CHUNK {
                    self.chunk_traces[c].clear();
                }
                let from = (lo - samples.start) * per;
                self.chunk_traces[c].extend_from_slice(&rollouts.traces[from..from + (hi - lo) * per]);
            }
        }
        Ok(())
    }

    /// Ends the control step from the last batch's first `drawn` samples (`iterations` batches
    /// drawn in all): the final weights with the main λ, the status, U ← U′ + Σ w ε, the action.
    fn plan_from_batch<E: Environment>(&mut self, env: &E, iterations: usize, drawn: usize) {
        let n = self.nominal.len();
        let finite = softmax_weights(&self.costs[..drawn], self.settings.lambda, &mut self.weights[..drawn]);
        self.status = StepStatus {
            iterations,
            rollouts: (iterations - 1) * self.settings.samples + drawn,
            ess: effective_sample_size(&self.weights[..drawn]),
            min_cost: self.costs[..drawn].iter().copied().filter(|c| c.is_finite()).fold(f64::INFINITY, f64::min),
            degenerate: !finite,
        };
        if finite {
            self.nominal.copy_from_slice(&self.proposal.mean);
            let batch = Batch { noise: &self.noise[..drawn * n], costs: &self.costs[..drawn], dim: n };
            ais::add_weighted_mean(&batch, &self.weights[..drawn], &mut self.nominal);
        }
        self.finish_step(env);
        self.planned = true;
    }

    /// The anytime path of a time budget. MPOPI (L > 1) is [`Planner::plan_with`]: `stop` is
    /// asked before each further AIS iteration. MPPI draws its one batch in chunks of [`CHUNK`]
    /// samples (sample j is the same draw as in [`Planner::plan`]) and asks `stop` after each
    /// chunk; the weights then cover every sample drawn (at most K, at least one chunk).
    pub fn plan_anytime<E: Environment>(&mut self, env: &E, stop: &mut dyn FnMut(&Progress) -> bool) -> &[f64] {
        if self.strategy.is_some() && self.settings.ais_iterations > 1 {
            return self.plan_with(env, stop);
        }
        let k = self.settings.samples;
        self.begin_step(env);
        let chunks = k.div_ceil(CHUNK);
        let mut done = 0;
        while done < chunks {
            self.roll_out_chunks(env, 0, done..done + 1);
            done += 1;
            let progress = Progress { iterations: 1, rollouts: (done * CHUNK).min(k) };
            if stop(&progress) {
                break;
            }
        }
        let drawn = (done * CHUNK).min(k);
        if self.recording {
            self.record_batch(env, drawn);
        }
        self.plan_from_batch(env, 1, drawn);
        &self.action
    }

    /// Clears the record for a new control step.
    fn begin_record<E: Environment>(&mut self, env: &E) {
        self.record.iterations.clear();
        self.record.trace_len = env.trace_len();
        self.record.horizon = self.settings.horizon;
    }

    /// Recording of the planned trajectory, the clamped first control and the shift by one.
    fn finish_step<E: Environment>(&mut self, env: &E) {
        let n = self.nominal.len();
        if self.recording {
            self.record.planned.clear();
            let nominal = std::mem::take(&mut self.nominal);
            self.trace_sequence(env, &nominal, None);
            self.record.plan.clone_from(&nominal);
            self.record.plan_controls.clear();
            for u in nominal.chunks_exact(self.m) {
                let at = self.record.plan_controls.len();
                self.record.plan_controls.resize(at + self.m, 0.0);
                clamp_to_box(&self.bounds, &mut self.record.plan_controls[at..], |c| u[c]);
            }
            self.nominal = nominal;
        }
        let nominal = &self.nominal;
        clamp_to_box(&self.bounds, &mut self.action, |c| nominal[c]);
        // Shift by one control; the freed last slot gets U₀ = 0.
        self.nominal.copy_within(self.m.., 0);
        let tail = n - self.m;
        self.nominal[tail..].iter_mut().for_each(|u| *u = 0.0);
        self.step += 1;
    }

    /// Records the batch just rolled out, its first `drawn` samples (whole chunks but the last):
    /// their traces, the clamped controls the rollouts used, the noise the proposal drew, which
    /// met a penalty, their costs and weights with the main λ, the proposal and its mean's trace.
    fn record_batch<E: Environment>(&mut self, env: &E, drawn: usize) {
        let n = self.nominal.len();
        let costs = self.costs[..drawn].to_vec();
        let mut weights = vec![0.0; drawn];
        softmax_weights(&costs, self.settings.lambda, &mut weights);
        let mean = self.proposal.mean.clone();
        let mut mean_trace = Vec::new();
        self.trace_sequence(env, &mean, Some(&mut mean_trace));
        self.record.iterations.push(IterationRecord {
            traces: self.chunk_traces[..drawn.div_ceil(CHUNK)].concat(),
            controls: self.controls[..drawn * n].to_vec(),
            noise: self.noise[..drawn * n].to_vec(),
            penalised: self.penalised[..drawn].to_vec(),
            ess: effective_sample_size(&weights),
            costs,
            weights,
            selected: vec![0; drawn],
            mean,
            mean_trace,
            proposal: Some(self.proposal.clone()),
        });
    }

    /// Draws and rolls out the chunks `chunks` of AIS iteration `iteration` (in parallel natively
    /// when there is more than one; the anytime MPPI path takes one at a time).
    fn roll_out_chunks<E: Environment>(&mut self, env: &E, iteration: usize, chunks: Range<usize>) {
        let n = self.nominal.len();
        let k = self.settings.samples;
        let (lo, hi) = (chunks.start * CHUNK, (chunks.end * CHUNK).min(k));
        let job = ChunkJob {
            env,
            draw: Draw {
                streams: &self.noise_streams,
                step: self.step,
                iteration,
                proposal: &self.proposal,
                bounds: &self.bounds,
            },
            nominal: &self.nominal,
            inv_variances: &self.inv_variances,
            gamma: self.gamma,
            horizon: self.settings.horizon,
            reference: self.reference_rollouts,
            record_traces: self.recording,
        };
        let (noise, controls) = (&mut self.noise[lo * n..hi * n], &mut self.controls[lo * n..hi * n]);
        let (costs, penalised) = (&mut self.costs[lo..hi], &mut self.penalised[lo..hi]);
        // wasm32 has no threads; natively one chunk is not worth a task.
        let parallel = cfg!(not(target_arch = "wasm32")) && hi - lo > CHUNK;
        // A recorded batch keeps each chunk's traces; otherwise natively the samples are split
        // evenly over the threads.
        #[cfg(not(target_arch = "wasm32"))]
        let size = if parallel && !self.recording { piece_len(hi - lo, rayon::current_num_threads()) } else { CHUNK };
        #[cfg(target_arch = "wasm32")]
        let size = CHUNK;
        let mut unrecorded: Vec<Vec<f32>> = Vec::new();
        let traces = if self.recording {
            &mut self.chunk_traces[chunks]
        } else {
            unrecorded.resize_with((hi - lo).div_ceil(size), Vec::new);
            &mut unrecorded[..]
        };
        let run = |(p, ((((noise, controls), costs), penalised), traces))| {
            job.run(lo + p * size, noise, controls, costs, penalised, traces)
        };
        if parallel {
            #[cfg(not(target_arch = "wasm32"))]
            {
                use rayon::prelude::*;
                noise
                    .par_chunks_mut(size * n)
                    .zip(controls.par_chunks_mut(size * n))
                    .zip(costs.par_chunks_mut(size))
                    .zip(penalised.par_chunks_mut(size))
                    .zip(traces.par_iter_mut())
                    .enumerate()
                    .for_each(run);
            }
        } else {
            noise
                .chunks_mut(size * n)
                .zip(controls.chunks_mut(size * n))
                .zip(costs.chunks_mut(size))
                .zip(penalised.chunks_mut(size))
                .zip(traces.iter_mut())
                .enumerate()
                .for_each(run);
        }
    }

    /// Rolls `sequence` (clamped) out from `env` and appends its trace to `out`, or to
    /// `record.planned` when `out` is None.
    fn trace_sequence<E: Environment>(&mut self, env: &E, sequence: &[f64], out: Option<&mut Vec<f32>>) {
        let out = match out {
            Some(o) => o,
            None => &mut self.record.planned,
        };
        let mut sim = env.clone();
        let mut controls = vec![0.0; self.m];
        for t in 0..self.settings.horizon {
            let at = t * self.m;
            clamp_to_box(&self.bounds, &mut controls, |c| sequence[at + c]);
            sim.step(&controls);
            sim.trace(out);
        }
    }
}

/// Writes control(c) clamped to channel c's bounds for every channel: the map g.
#[inline]
fn clamp_to_box(bounds: &[(f64, f64)], out: &mut [f64], control: impl Fn(usize) -> f64) {
    for (c, (o, &(lo, hi))) in out.iter_mut().zip(bounds).enumerate() {
        *o = control(c).clamp(lo, hi);
    }
}

/// Where the samples of one batch come from: their streams and the proposal.
struct Draw<'a> {
    streams: &'a Streams,
    step: u64,
    iteration: usize,
    proposal: &'a Proposal,
    bounds: &'a [(f64, f64)],
}

impl Draw<'_> {
    /// The samples from sample `first` on (as many as `noise` holds): draws their ε from their
    /// own streams and clamps U′ + ε into the action box. Each sample's bits depend on neither
    /// `first` nor the group it is in.
    fn draw(&self, first: usize, noise: &mut [f64], controls: &mut [f64]) {
        let n = self.proposal.mean.len();
        let m = self.bounds.len();
        let r = self.proposal.extra_normals();
        let mut extra = vec![0.0; r * noise.len() / n];
        for (i, z) in noise.chunks_exact_mut(n).enumerate() {
            let mut rng = self.streams.noise_at(self.step, self.iteration, first + i);
            z.iter_mut().for_each(|z| *z = rng.sample(StandardNormal));
            extra[i * r..(i + 1) * r].iter_mut().for_each(|z| *z = rng.sample(StandardNormal));
        }
        self.proposal.correlate_in_place(noise, &extra);
        let mean = &self.proposal.mean;
        for (eps, u) in noise.chunks_exact(n).zip(controls.chunks_exact_mut(n)) {
            for (at, u_t) in (0..n).step_by(m).zip(u.chunks_exact_mut(m)) {
                clamp_to_box(self.bounds, u_t, |ch| mean[at + ch] + eps[at + ch]);
            }
        }
    }
}

/// Adds the control cost γ U′ᵀΣ⁻¹(ε + U′ − U) to each sample's rollout cost (nothing when γ = 0).
fn add_control_cost(
    costs: &mut [f64],
    noise: &[f64],
    mean: &[f64],
    inv_variances: &[f64],
    nominal: &[f64],
    gamma: f64,
) {
    if gamma == 0.0 {
        return;
    }
    let n = mean.len();
    for (cost, eps) in costs.iter_mut().zip(noise.chunks_exact(n)) {
        let mut ctrl = 0.0;
        for i in 0..n {
            ctrl += mean[i] * inv_variances[i] * (eps[i] + mean[i] - nominal[i]);
        }
        *cost += gamma * ctrl;
    }
}

/// What every chunk of one batch shares: where its noise comes from and how it is costed.
struct ChunkJob<'a, E> {
    env: &'a E,
    draw: Draw<'a>,
    nominal: &'a [f64],
    inv_variances: &'a [f64],
    gamma: f64,
    horizon: usize,
    reference: bool,
    record_traces: bool,
}

impl<E: Environment> ChunkJob<'_, E> {
    /// The samples from sample `first` on (as many as `costs` holds): draws them, rolls them out
    /// and adds the control cost. When recording, also marks the samples whose rollout met a
    /// penalty.
    fn run(
        &self,
        first: usize,
        noise: &mut [f64],
        controls: &mut [f64],
        costs: &mut [f64],
        penalised: &mut [bool],
        traces: &mut Vec<f32>,
    ) {
        self.draw.draw(first, noise, controls);
        traces.clear();
        match (self.record_traces, self.reference) {
            (true, true) => {
                rollout_penalised_by_steps(self.env, controls, self.horizon, costs, Some(traces), penalised)
            }
            (true, false) => self.env.rollout_penalised(controls, self.horizon, costs, Some(traces), penalised),
            (false, true) => rollout_by_steps(self.env, controls, self.horizon, costs, None),
            (false, false) => self.env.rollout(controls, self.horizon, costs, None),
        }
        let mean = &self.draw.proposal.mean;
        add_control_cost(costs, noise, mean, self.inv_variances, self.nominal, self.gamma);
    }
}

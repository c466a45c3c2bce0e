//! Rollouts made away from the planner: the page's rollout workers each hold a [`Replica`] of a
//! side's world, kept in step by replaying what the episode did to its world ([`EnvOp`]s), and
//! roll out one contiguous piece of a batch ([`pieces`], in units of [`PIECE`] samples); the planner draws the batch
//! ([`crate::Planner::draw_batch`]) and takes the pieces back in sample order
//! ([`crate::Planner::take_rollouts`]), so a run gives the same bits for any number of workers.

use crate::env::Environment;
use crate::planner::Rollouts;
use std::ops::Range;

/// One thing an episode did to its world: a push before a step, or a step with an action.
#[derive(Clone, Debug, PartialEq)]
pub enum EnvOp {
    /// [`Environment::kick`] with this value.
    Kick(f64),
    /// [`Environment::step`] with this (clamped) action.
    Step(Vec<f64>),
}

/// `ops` as numbers, for a message to a rollout worker: a push as [0, value], a step as
/// [1, a_0, …, a_{m−1}].
pub fn encode(ops: &[EnvOp]) -> Vec<f64> {
    let mut out = Vec::new();
    for op in ops {
        match op {
            EnvOp::Kick(v) => out.extend([0.0, *v]),
            EnvOp::Step(a) => {
                out.push(1.0);
                out.extend_from_slice(a);
            }
        }
    }
    out
}

/// The operations [`encode`] wrote, for a world of `m` action channels.
pub fn decode(values: &[f64], m: usize) -> Result<Vec<EnvOp>, String> {
    let mut ops = Vec::new();
    let mut at = 0;
    while at < values.len() {
        let (tag, rest) = (values[at], &values[at + 1..]);
        let len = if tag == 0.0 { 1 } else { m };
        if (tag != 0.0 && tag != 1.0) || rest.len() < len {
            return Err(format!("a world log that is not pushes and steps of {m} values, at value {at}"));
        }
        ops.push(if tag == 0.0 { EnvOp::Kick(rest[0]) } else { EnvOp::Step(rest[..m].to_vec()) });
        at += 1 + len;
    }
    Ok(ops)
}

/// A copy of a side's world that follows its episode by replaying the episode's [`EnvOp`]s.
#[derive(Clone, Debug)]
pub struct Replica<E> {
    env: E,
    applied: usize,
}

impl<E: Environment> Replica<E> {
    /// The world `env` reset from `seed`, as [`crate::episode::Episode::new`] resets its own.
    pub fn new(env: &E, seed: u64) -> Replica<E> {
        let mut env = env.clone();
        env.reset(seed);
        Replica { env, applied: 0 }
    }

    /// Operations replayed so far: the episode's log from here on is what [`Replica::apply`] needs next.
    pub fn applied(&self) -> usize {
        self.applied
    }

    /// Replays `ops`, the episode's log from entry [`Replica::applied`] on.
    pub fn apply(&mut self, ops: &[EnvOp]) {
        for op in ops {
            match op {
                EnvOp::Kick(v) => self.env.kick(*v),
                EnvOp::Step(a) => {
                    self.env.step(a);
                }
            }
        }
        self.applied += ops.len();
    }

    /// Rolls the control sequences `controls` (samples × T·m) out `horizon` steps from the
    /// replica's state, with traces and penalty marks when `record`.
    pub fn roll_out(&self, controls: &[f64], horizon: usize, record: bool) -> Rollouts {
        let m = self.env.action_dim();
        let count = controls.len() / (m * horizon).max(1);
        let mut out = Rollouts { costs: vec![0.0; count], penalised: vec![false; count], traces: Vec::new() };
        if record {
            self.env.rollout_penalised(controls, horizon, &mut out.costs, Some(&mut out.traces), &mut out.penalised);
        } else {
            self.env.rollout(controls, horizon, &mut out.costs, None);
        }
        out
    }

    /// The world as replayed.
    pub fn env(&self) -> &E {
        &self.env
    }
}

/// Samples a piece of a batch holds, but the last piece: a multiple of the widest lane group
/// of the car's SIMD rollouts (AVX-512's 8), so no piece splits a group the others would pad.
pub const PIECE: usize = 8;

/// The pieces a batch of `samples` is split into for `workers` rollout workers: contiguous
/// ranges of whole units of [`PIECE`] samples, as even as the units allow, at most one per
/// worker and none empty.
pub fn pieces(samples: usize, workers: usize) -> Vec<Range<usize>> {
    let units = samples.div_ceil(PIECE);
    let n = workers.clamp(1, units.max(1));
    (0..n)
        .map(|i| {
            let (lo, hi) = (units * i / n, units * (i + 1) / n);
            (lo * PIECE).min(samples)..(hi * PIECE).min(samples)
        })
        .filter(|r| !r.is_empty())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A log reads back as it was written; a garbled one is refused.
    #[test]
    fn logs_round_trip() {
        let ops = vec![EnvOp::Kick(2.5), EnvOp::Step(vec![0.1, -1.0]), EnvOp::Step(vec![0.0, 0.5]), EnvOp::Kick(-1.0)];
        assert_eq!(decode(&encode(&ops), 2).unwrap(), ops);
        assert!(decode(&[1.0, 0.5], 2).is_err());
        assert!(decode(&[2.0, 0.5], 1).is_err());
    }

    /// Pieces cover the batch in order, start on whole units and number at most the workers.
    #[test]
    fn pieces_cover_the_batch() {
        assert_eq!(pieces(150, 1), vec![0..150]);
        assert_eq!(pieces(150, 2), vec![0..72, 72..150]);
        assert_eq!(pieces(150, 3), vec![0..48, 48..96, 96..150]);
        assert_eq!(pieces(50, 2), vec![0..24, 24..50]);
        assert_eq!(pieces(20, 3), vec![0..8, 8..16, 16..20]);
        assert_eq!(pieces(5, 3), vec![0..5]);
        for (k, w) in [(750, 3), (250, 2), (1, 4), (64, 2), (129, 2), (50, 7)] {
            let p = pieces(k, w);
            assert!(p.len() <= w && !p.is_empty());
            assert_eq!(p[0].start, 0);
            assert_eq!(p.last().unwrap().end, k);
            assert!(p.windows(2).all(|x| x[0].end == x[1].start && x[1].start % PIECE == 0), "{k} {w}: {p:?}");
        }
    }
}

//! Disturbance schedules: the same push, at the same control step, for every side of a race.
//!
//! A schedule is part of a run (URL, CSV, CLI `--disturb STEP:KIND:VALUE[,...]`): before the
//! planner plans control step `STEP` (0-based: the number of steps already taken), the world gets
//! the disturbance through [`Environment::kick`](crate::env::Environment::kick), so a disturbed
//! run replays to the bit. The one kind is `kick`: car racing adds VALUE m/s of lateral velocity
//! and 0.3·VALUE rad/s of yaw rate to every car; MountainCar adds 0.01·VALUE to the velocity.

use crate::env::Environment;
use std::fmt;

/// Most disturbances one schedule may hold.
pub const MAX_DISTURBANCES: usize = 100;

/// Largest |VALUE| of a kick.
pub const MAX_KICK: f64 = 20.0;

/// One scheduled push.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disturbance {
    /// The control step it hits: applied when this many steps have been taken, before planning.
    pub step: usize,
    /// Its size (see the module documentation for what a kick does to each world).
    pub value: f64,
}

/// Every push of a run, sorted by step (several may share a step: they add up).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Schedule(Vec<Disturbance>);

impl Schedule {
    /// The empty schedule: an undisturbed run.
    pub fn none() -> Schedule {
        Schedule(Vec::new())
    }

    /// Parses `STEP:KIND:VALUE[,...]` (e.g. `120:kick:3.0`); empty text is the empty schedule.
    /// The error names the `disturb` parameter, the bad entry and what is allowed.
    pub fn parse(text: &str) -> Result<Schedule, String> {
        let mut out = Vec::new();
        for entry in text.split(',').map(str::trim).filter(|e| !e.is_empty()) {
            let bad = |why: &str| format!("invalid disturb: got \"{entry}\", expected STEP:kick:VALUE ({why})");
            let parts: Vec<&str> = entry.split(':').map(str::trim).collect();
            let [step, kind, value] = parts[..] else { return Err(bad("three parts separated by ':'")) };
            let step: usize = step.parse().map_err(|_| bad("STEP a whole number ≥ 0"))?;
            if kind != "kick" {
                return Err(bad("the only KIND is kick"));
            }
            let value: f64 = value.parse().map_err(|_| bad("VALUE a number"))?;
            if !value.is_finite() || value.abs() > MAX_KICK {
                return Err(bad(&format!("VALUE a finite number in [−{MAX_KICK}, {MAX_KICK}]")));
            }
            out.push(Disturbance { step, value });
        }
        if out.len() > MAX_DISTURBANCES {
            return Err(format!("invalid disturb: got {} pushes, expected at most {MAX_DISTURBANCES}", out.len()));
        }
        out.sort_by_key(|d| d.step);
        Ok(Schedule(out))
    }

    /// Adds a push (kept sorted by step; a push at an existing step goes after it).
    pub fn push(&mut self, d: Disturbance) {
        let at = self.0.partition_point(|x| x.step <= d.step);
        self.0.insert(at, d);
    }

    /// Whether there is no push at all.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The pushes, sorted by step.
    pub fn entries(&self) -> &[Disturbance] {
        &self.0
    }

    /// Sum of the kicks that hit control step `step` (0.0 when none).
    pub fn kick_at(&self, step: usize) -> f64 {
        self.0.iter().filter(|d| d.step == step).map(|d| d.value).sum()
    }

    /// Applies every push scheduled for control step `step` to `env`; returns how many did.
    pub fn apply<E: Environment>(&self, env: &mut E, step: usize) -> usize {
        let mut n = 0;
        for d in self.0.iter().filter(|d| d.step == step) {
            env.kick(d.value);
            n += 1;
        }
        n
    }
}

impl fmt::Display for Schedule {
    /// The `STEP:kick:VALUE,...` text that [`Schedule::parse`] reads back.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, d) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str(",")?;
            }
            write!(f, "{}:kick:{}", d.step, d.value)?;
        }
        Ok(())
    }
}

//! One episode of a planner in a world: the control-step loop that the CLI's trials
//! ([`crate::experiment::run_trial_disturbed`]) and the page's controllers (`wasm::Controller`)
//! both run, so a run seen in the page and its CLI replay take the same steps by construction.
//!
//! A control step is two calls: [`Episode::prepare`] applies what the schedule holds for the
//! step (a push, a settings change, a nominal plan), then [`Episode::act`] plans with the caller's
//! planning call (the plain one, or an anytime one under a clock), applies the action and mixes
//! the action and the reward into the digest. A caller that rolls batches out elsewhere (the
//! page's rollout pool, [`crate::pool`]) drives the planner's ask/tell itself between
//! [`Episode::prepare`] and [`Episode::apply_action`], and replays [`Episode::log`] on its
//! replicas of the world.

use crate::disturb::Schedule;
use crate::env::Environment;
use crate::planner::Planner;
use crate::pool::EnvOp;
use crate::settings::{PlannerSettings, SettingsError};

/// A run in progress: the world, its planner and schedule, and what the steps so far gave.
pub struct Episode<E> {
    /// The world as the planner plans from it.
    pub env: E,
    /// The planner, seeded with the run's seed.
    pub planner: Planner,
    /// Pushes, settings changes and nominal plans by control step.
    pub schedule: Schedule,
    /// FNV-1a over every action value and reward so far (the CLI's and the page's `digest`).
    pub digest: Digest,
    /// Control steps taken.
    pub steps: usize,
    /// The last step's reward.
    pub reward: f64,
    /// The sum of the rewards so far.
    pub total_reward: f64,
    /// The last action applied (clamped to the action box).
    pub action: Vec<f64>,
    /// Everything done to the world since its reset, in order: pushes and steps (what a replica
    /// of the world replays to follow it).
    pub log: Vec<EnvOp>,
}

impl<E: Environment> Episode<E> {
    /// The start of a run: `env` reset from `seed`, a planner with `settings` seeded with `seed`,
    /// and `schedule` checked against the settings.
    pub fn new(env: &E, settings: PlannerSettings, seed: u64, schedule: Schedule) -> Result<Episode<E>, SettingsError> {
        let mut env = env.clone();
        env.reset(seed);
        schedule.check(&settings, env.action_dim())?;
        let planner = Planner::new(&env, settings, seed)?;
        Ok(Episode {
            env,
            planner,
            schedule,
            digest: Digest::new(),
            steps: 0,
            reward: 0.0,
            total_reward: 0.0,
            action: Vec::new(),
            log: Vec::new(),
        })
    }

    /// Applies what the schedule holds before the next control step: its push, its settings
    /// change and its nominal plan. Returns whether the settings changed.
    pub fn prepare(&mut self) -> Result<bool, SettingsError> {
        self.log.extend(self.schedule.kicks_at(self.steps).map(EnvOp::Kick));
        self.schedule.apply(&mut self.env, self.steps);
        let next = self.schedule.settings_at(self.steps, self.planner.settings(), self.env.action_dim())?;
        let changed = next.is_some();
        if let Some(next) = next {
            self.planner = self.planner.continued(&self.env, next)?;
        }
        if let Some(u) = self.schedule.nominal_at(self.steps) {
            self.planner.set_nominal(u)?;
        }
        Ok(changed)
    }

    /// Plans the step with `plan` (e.g. `|p, e| { p.plan(e); }`), applies the planner's action
    /// and returns its reward.
    pub fn act(&mut self, plan: impl FnOnce(&mut Planner, &E)) -> f64 {
        plan(&mut self.planner, &self.env);
        self.apply_action()
    }

    /// Applies the action of the step the planner has just planned and returns its reward.
    pub fn apply_action(&mut self) -> f64 {
        self.action.clear();
        self.action.extend_from_slice(self.planner.action());
        for &a in &self.action {
            self.digest.push(a);
        }
        let r = self.env.step(&self.action);
        self.log.push(EnvOp::Step(self.action.clone()));
        self.digest.push(r);
        self.steps += 1;
        self.reward = r;
        self.total_reward += r;
        r
    }

    /// Schedules a push of `value` before control step `step` (0-based: when `step` steps have
    /// been taken). Fails, leaving the schedule as it was, for a step already past or a value
    /// the schedule's limits refuse.
    pub fn schedule_kick(&mut self, step: usize, value: f64) -> Result<(), String> {
        self.schedule = self.scheduled_with(step, "disturb", &format!("{step}:kick:{value}"))?;
        Ok(())
    }

    /// Schedules planner parameter changes `FIELD=VALUE[,...]` from control step `step` on.
    /// Fails, leaving the schedule as it was, for a step already past or a value the planner
    /// would refuse there (checked from the settings in force now: earlier changes are applied).
    pub fn schedule_changes(&mut self, step: usize, assignment: &str) -> Result<(), String> {
        let entries: Vec<String> = assignment.split(',').map(|a| format!("{step}:set:{}", a.trim())).collect();
        let all = self.scheduled_with(step, "change", &entries.join(","))?;
        all.check_from(self.steps, self.planner.settings(), self.env.action_dim()).map_err(|e| e.to_string())?;
        self.schedule = all;
        Ok(())
    }

    /// The schedule with `entries` (for step `step`, not yet taken) added: read as one text, so
    /// it meets the limits a parsed schedule does; an error in `entries` names only them.
    fn scheduled_with(&self, step: usize, what: &str, entries: &str) -> Result<Schedule, String> {
        if step < self.steps {
            return Err(format!("invalid {what}: step {step} is already past ({} steps taken)", self.steps));
        }
        Schedule::parse(entries)?;
        Schedule::parse(&format!("{},{entries}", self.schedule))
    }

    /// One whole control step with the plain planning call: [`Episode::prepare`], then
    /// [`Episode::act`] with [`Planner::plan`].
    pub fn step(&mut self) -> Result<f64, SettingsError> {
        self.prepare()?;
        Ok(self.act(|p, e| {
            p.plan(e);
        }))
    }
}

/// FNV-1a over the bit patterns of f64 values: a cheap fingerprint of a run, equal across targets.
#[derive(Clone, Copy, Debug)]
pub struct Digest(u64);

impl Default for Digest {
    fn default() -> Self {
        Digest::new()
    }
}

impl Digest {
    /// The empty digest.
    pub fn new() -> Digest {
        Digest(0xcbf2_9ce4_8422_2325)
    }

    /// Mixes one value's bits in.
    pub fn push(&mut self, x: f64) {
        for b in x.to_bits().to_le_bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }

    /// The digest so far.
    pub fn value(&self) -> u64 {
        self.0
    }
}

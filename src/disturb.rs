//! Disturbance schedules: the same push, at the same control step, for every side of a race.
//!
//! A schedule is part of a run (URL, CSV, CLI `--disturb STEP:KIND:VALUE[,...]`): before the
//! planner plans control step `STEP` (0-based: the number of steps already taken), the world gets
//! the disturbance through [`Environment::kick`], so a disturbed
//! run replays to the bit. The first kind is `kick`: car racing adds VALUE m/s of lateral velocity
//! and 0.3·VALUE rad/s of yaw rate to every car; MountainCar adds 0.01·VALUE to the velocity;
//! CartPole taps the pole, 0.1·VALUE rad/s of angular speed;
//! HalfCheetah is shoved back by VALUE m/s with 0.3·VALUE rad/s of pitch, Ant sideways with yaw
//! (see [`crate::env::mujoco::Robot::kick`]); the 2-D lesson's point is shoved 0.1·VALUE m up.
//!
//! A schedule may also change a planner parameter mid-run: `STEP:set:FIELD=VALUE` (e.g.
//! `120:set:lambda=50`) gives the planner that setting from control step STEP on, continuing
//! from its state ([`crate::Planner::continued`]), so such a run replays to the bit too. FIELD
//! is a [`PlannerSettings`] field whose [`PARAMS`] row is live (`action_std` takes its values
//! separated by `/`).
//!
//! And it may set the nominal plan U a control step starts from: `STEP:nominal:V/V/…` (m·T values,
//! interleaved by time step as the planner holds U): the page's 2-D lesson places U by a click,
//! and the link, the CSV and the CLI replay that run to the bit.

use crate::env::Environment;
use crate::settings::{param, ParamKind, PlannerSettings, SettingsError, PARAMS};
use serde_json::Value;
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

/// A planner parameter that changes from a control step on (`STEP:set:FIELD=VALUE`).
#[derive(Clone, Debug, PartialEq)]
pub struct Change {
    /// The first control step planned with the new value.
    pub step: usize,
    /// The [`PlannerSettings`] field, e.g. `lambda`.
    pub field: String,
    /// Its new value as written (checked by [`Change::apply`]).
    pub value: String,
}

/// The planner fields a [`Change`] may set: the core's parameters that may change mid-race.
pub fn settable() -> impl Iterator<Item = &'static str> {
    PARAMS.iter().filter(|p| p.live).map(|p| p.name)
}

impl Change {
    /// Writes this change into `s`; the error says what the field takes. The field's [`PARAMS`]
    /// row says whether it may change mid-run and how its value reads; the value is then set by
    /// name through the settings' serde form, whose keys are the rows' names (tests/params.rs).
    pub fn apply(&self, s: &mut PlannerSettings) -> Result<(), String> {
        let field = self.field.as_str();
        let Some(p) = param(field).filter(|p| p.live) else {
            return Err(format!("FIELD one of: {}", settable().collect::<Vec<_>>().join(", ")));
        };
        let v = self.value.trim();
        let bad = |what: &str| format!("{field} {what}");
        let mut form = serde_json::to_value(&*s).expect("settings serialise");
        let value = match p.kind {
            ParamKind::Whole => Value::from(v.parse::<usize>().map_err(|_| bad("a whole number"))?),
            ParamKind::Number => {
                Value::from(v.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| bad("a finite number"))?)
            }
            ParamKind::Choice if p.choices.contains(&v) => Value::from(v),
            ParamKind::Choice => return Err(bad(&format!("one of: {}", p.choices.join(", ")))),
            ParamKind::Numbers => {
                let parts: Result<Vec<f64>, _> = v.split('/').map(|x| x.trim().parse::<f64>()).collect();
                let parts = parts.map_err(|_| bad("numbers separated by '/'"))?;
                let m = form[field].as_array().map_or(0, Vec::len);
                if parts.is_empty() || !m.is_multiple_of(parts.len()) {
                    return Err(bad(&format!("1 or {m} numbers (or a divisor of {m}) separated by '/'")));
                }
                if parts.iter().any(|x| !x.is_finite()) {
                    return Err(bad("finite numbers separated by '/'"));
                }
                Value::from((0..m).map(|i| parts[i % parts.len()]).collect::<Vec<f64>>())
            }
        };
        form[field] = value;
        *s = serde_json::from_value(form).map_err(|e| bad(&e.to_string()))?;
        Ok(())
    }
}

/// A nominal plan U that a control step starts from (`STEP:nominal:V/V/…`).
#[derive(Clone, Debug, PartialEq)]
pub struct Nominal {
    /// The control step planned from it.
    pub step: usize,
    /// U: m·T values, interleaved by time step.
    pub values: Vec<f64>,
}

/// Most values a `nominal` entry may hold.
pub const MAX_NOMINAL_VALUES: usize = 10_000;

/// Largest |value| of a `nominal` entry.
pub const MAX_NOMINAL: f64 = 1e6;

/// Every push, parameter change and nominal plan of a run, sorted by step (pushes at one step
/// add up; changes at one step apply in order; a later nominal at the same step replaces one).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Schedule {
    kicks: Vec<Disturbance>,
    changes: Vec<Change>,
    nominals: Vec<Nominal>,
}

impl Schedule {
    /// The empty schedule: an undisturbed run.
    pub fn none() -> Schedule {
        Schedule::default()
    }

    /// Parses `STEP:kick:VALUE`, `STEP:set:FIELD=VALUE` and `STEP:nominal:V/V/…` entries
    /// separated by commas (e.g. `120:kick:3.0,200:set:lambda=50`); empty text is the empty
    /// schedule. The error names the `disturb` parameter and every bad entry (the first five, each
    /// cut at 60 characters) with what is allowed.
    pub fn parse(text: &str) -> Result<Schedule, String> {
        let mut out = Schedule::default();
        let mut bad_entries = Vec::new();
        let mut count = 0;
        for entry in text.split(',').map(str::trim).filter(|e| !e.is_empty()) {
            count += 1;
            if let Err(why) = out.parse_entry(entry) {
                bad_entries.push(format!("\"{}\" ({why})", crate::message::shown(entry)));
            }
        }
        const EXPECTED: &str = "expected STEP:kick:VALUE, STEP:set:FIELD=VALUE or STEP:nominal:V/V/…";
        match bad_entries.len() {
            0 => {}
            1 => return Err(format!("invalid disturb: got {}, {EXPECTED}", bad_entries[0])),
            n => {
                let more = if n > 5 { format!("; and {} more", n - 5) } else { String::new() };
                let shown: Vec<&str> = bad_entries.iter().take(5).map(String::as_str).collect();
                return Err(format!("invalid disturb: {n} bad entries: {}{more}; {EXPECTED}", shown.join("; ")));
            }
        }
        if count > MAX_DISTURBANCES {
            return Err(format!("invalid disturb: got {count} entries, expected at most {MAX_DISTURBANCES}"));
        }
        out.kicks.sort_by_key(|d| d.step);
        out.changes.sort_by_key(|c| c.step);
        Ok(out)
    }

    /// Parses one entry into this schedule; Err says what is wrong with it.
    fn parse_entry(&mut self, entry: &str) -> Result<(), String> {
        let parts: Vec<&str> = entry.split(':').map(str::trim).collect();
        let [step, kind, value] = parts[..] else { return Err("three parts separated by ':'".into()) };
        let step: usize = step.parse().map_err(|_| "STEP a whole number ≥ 0".to_string())?;
        match kind {
            "set" => {
                let Some((field, v)) = value.split_once('=') else { return Err("set takes FIELD=VALUE".into()) };
                let change = Change { step, field: field.trim().to_string(), value: v.trim().to_string() };
                change.apply(&mut PlannerSettings::default())?;
                self.changes.push(change);
            }
            "kick" => {
                let value: f64 = value.parse().map_err(|_| "VALUE a number".to_string())?;
                if !value.is_finite() || value.abs() > MAX_KICK {
                    return Err(format!("VALUE a finite number in [−{MAX_KICK}, {MAX_KICK}]"));
                }
                self.kicks.push(Disturbance { step, value });
            }
            "nominal" => {
                let values: Result<Vec<f64>, _> = value.split('/').map(|x| x.trim().parse::<f64>()).collect();
                let values = values.map_err(|_| "nominal takes numbers separated by '/'".to_string())?;
                if values.len() > MAX_NOMINAL_VALUES || values.iter().any(|v| !v.is_finite() || v.abs() > MAX_NOMINAL) {
                    return Err(format!(
                        "nominal takes at most {MAX_NOMINAL_VALUES} finite numbers in [−{MAX_NOMINAL}, {MAX_NOMINAL}]"
                    ));
                }
                self.set_nominal(Nominal { step, values });
            }
            _ => return Err("the KINDs are kick, set and nominal".into()),
        }
        Ok(())
    }

    /// Sets the nominal plan of its step (replacing one already there).
    pub fn set_nominal(&mut self, n: Nominal) {
        self.nominals.retain(|x| x.step != n.step);
        let at = self.nominals.partition_point(|x| x.step < n.step);
        self.nominals.insert(at, n);
    }

    /// The nominal plan control step `step` starts from, if the schedule sets one.
    pub fn nominal_at(&self, step: usize) -> Option<&[f64]> {
        self.nominals.iter().find(|n| n.step == step).map(|n| &n.values[..])
    }

    /// The nominal plans, sorted by step.
    pub fn nominals(&self) -> &[Nominal] {
        &self.nominals
    }

    /// Adds a push (kept sorted by step; a push at an existing step goes after it).
    pub fn push(&mut self, d: Disturbance) {
        let at = self.kicks.partition_point(|x| x.step <= d.step);
        self.kicks.insert(at, d);
    }

    /// Adds a parameter change (kept sorted by step; after the changes already at its step).
    pub fn push_change(&mut self, c: Change) {
        let at = self.changes.partition_point(|x| x.step <= c.step);
        self.changes.insert(at, c);
    }

    /// Whether there is no push, no change and no nominal plan at all.
    pub fn is_empty(&self) -> bool {
        self.kicks.is_empty() && self.changes.is_empty() && self.nominals.is_empty()
    }

    /// The pushes, sorted by step.
    pub fn entries(&self) -> &[Disturbance] {
        &self.kicks
    }

    /// The parameter changes, sorted by step.
    pub fn changes(&self) -> &[Change] {
        &self.changes
    }

    /// Sum of the kicks that hit control step `step` (0.0 when none).
    pub fn kick_at(&self, step: usize) -> f64 {
        self.kicks.iter().filter(|d| d.step == step).map(|d| d.value).sum()
    }

    /// The values of the kicks that hit control step `step`, in the order they are applied.
    pub fn kicks_at(&self, step: usize) -> impl Iterator<Item = f64> + '_ {
        self.kicks.iter().filter(move |d| d.step == step).map(|d| d.value)
    }

    /// Applies every push scheduled for control step `step` to `env`; returns how many did.
    pub fn apply<E: Environment>(&self, env: &mut E, step: usize) -> usize {
        let mut n = 0;
        for value in self.kicks_at(step) {
            env.kick(value);
            n += 1;
        }
        n
    }

    /// The settings from control step `step` on, if a change hits that step: `current` with
    /// every change of that step written in, validated for `action_dim` channels.
    pub fn settings_at(
        &self,
        step: usize,
        current: &PlannerSettings,
        action_dim: usize,
    ) -> Result<Option<PlannerSettings>, SettingsError> {
        let mut hits = self.changes.iter().filter(|c| c.step == step).peekable();
        if hits.peek().is_none() {
            return Ok(None);
        }
        let mut s = current.clone();
        let mut text = Vec::new();
        let refuse = |text: &[String], allowed: String| SettingsError {
            parameter: "disturb",
            value: format!("\"{}\"", text.join(",")),
            allowed,
        };
        for c in hits {
            text.push(format!("{}:set:{}={}", c.step, c.field, c.value));
            c.apply(&mut s).map_err(|why| refuse(&text, why))?;
        }
        s.validate(action_dim).map_err(|e| refuse(&text, format!("settings that are valid together ({e})")))?;
        Ok(Some(s))
    }

    /// Checks every change against the settings it would meet (each step's changes on top of the
    /// previous ones), so a bad change is refused before the run starts.
    pub fn check(&self, settings: &PlannerSettings, action_dim: usize) -> Result<(), SettingsError> {
        self.check_from(0, settings, action_dim)
    }

    /// [`Schedule::check`] of the changes from control step `from` on, starting from `settings`
    /// (those in force at `from`).
    pub fn check_from(&self, from: usize, settings: &PlannerSettings, action_dim: usize) -> Result<(), SettingsError> {
        let mut s = settings.clone();
        let mut steps: Vec<usize> = self.changes.iter().map(|c| c.step).filter(|&st| st >= from).collect();
        steps.extend(self.nominals.iter().map(|n| n.step).filter(|&st| st >= from));
        steps.sort();
        steps.dedup();
        for step in steps {
            if let Some(next) = self.settings_at(step, &s, action_dim)? {
                s = next;
            }
            if let Some(values) = self.nominal_at(step) {
                let n = action_dim * s.horizon;
                if values.len() != n {
                    return Err(SettingsError {
                        parameter: "disturb",
                        value: format!("{step}:nominal with {} values", values.len()),
                        allowed: format!(
                            "m·T = {action_dim} × {} = {n} values, one per channel and time step",
                            s.horizon
                        ),
                    });
                }
            }
        }
        Ok(())
    }
}

impl fmt::Display for Schedule {
    /// The `STEP:kick:VALUE,…,STEP:set:FIELD=VALUE,…,STEP:nominal:V/…` text that
    /// [`Schedule::parse`] reads back (every value exactly: Rust prints the shortest round trip).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let kicks = self.kicks.iter().map(|d| format!("{}:kick:{}", d.step, d.value));
        let changes = self.changes.iter().map(|c| format!("{}:set:{}={}", c.step, c.field, c.value));
        let nominals = self.nominals.iter().map(|n| {
            let values: Vec<String> = n.values.iter().map(|v| v.to_string()).collect();
            format!("{}:nominal:{}", n.step, values.join("/"))
        });
        f.write_str(&kicks.chain(changes).chain(nominals).collect::<Vec<_>>().join(","))
    }
}

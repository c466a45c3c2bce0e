//! The registry of worlds: one entry per environment ([`WORLDS`]) and [`World`], the one type that
//! runs any of them (it implements [`Environment`] by delegation).
//!
//! The CLI, sweeps, the committed-results replay and the page's controllers all build their
//! worlds here ([`World::build`]) and read what they show of them from the entries. A world is
//! its own file (or folder) under `src/env/`: its [`Environment`] and [`Registered`] impls and
//! its entry, a [`WorldInfo`] const, built from the types of [`crate::env::registry`] (which
//! this module re-exports); here it takes a [`Kind`], a line of [`WORLDS`], a [`World`]
//! variant with its arm in `each_world!`, and its arms in [`WorldSpec::defaults`] and
//! [`WorldSpec::build`] (the compiler names any that are missing).
//!
//! The Table II robots run on two MuJoCo builds: natively the C library (the `mujoco` feature),
//! in the page MuJoCo's wasm build driven from JS. [`World`] takes that simulator as its type
//! parameter `R` ([`RobotSim`]); without one, [`NoRobot`] says how to get one.

use crate::budget::{self, Limits, Shape};
use crate::disturb::Schedule;
use crate::env::car::{self, CarRacing, DistanceMode};
use crate::env::cart_pole::{self, CartPole};
use crate::env::mountain_car::{self, MountainCar};
use crate::env::mujoco::{self, Robot};
use crate::env::valley::{self, Valley};
use crate::env::{Environment, Metric, TermHelp};
use crate::settings::{Method, PlannerSettings};
use serde_json::Value;
use std::fmt;

pub use crate::env::mujoco::entry::robot_info;
pub use crate::env::registry::{GuardWork, Kind, Layout, Registered, RobotSim, Stat, View, WorldInfo, CAR_WORK};
pub use crate::message::shown;

/// The entry of world `kind` in [`WORLDS`].
pub fn entry(kind: Kind) -> &'static WorldInfo {
    WORLDS.iter().find(|w| w.kind == kind).expect("every kind has its entry (tested)")
}

/// Every world, in the order the CLI and the page list them; each entry lives in its world's
/// own file.
pub const WORLDS: [WorldInfo; 6] = [
    car::entry::INFO,
    mountain_car::INFO,
    cart_pole::INFO,
    mujoco::entry::HALF_CHEETAH,
    mujoco::entry::ANT,
    valley::INFO,
];

/// Where a run plans: natively (the CLI, sweeps) or in a browser worker (the page).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// The CLI and sweeps: [`Limits::NATIVE`].
    Native,
    /// A page's worker: [`Limits::BROWSER`], traces recorded.
    Browser,
}

impl Target {
    /// The resource guard's limits here.
    pub fn limits(self) -> Limits {
        match self {
            Target::Native => Limits::NATIVE,
            Target::Browser => Limits::BROWSER,
        }
    }
}

/// Every world's name, for messages ("car-racing, mountain-car, …").
pub fn names() -> String {
    WORLDS.iter().map(|w| w.name).collect::<Vec<_>>().join(", ")
}

/// The entry named `name`; the error lists the names.
pub fn info(name: &str) -> Result<&'static WorldInfo, ConfigError> {
    WORLDS.iter().find(|w| w.name == name).ok_or_else(|| {
        ConfigError::world("env", format!("invalid env: got \"{}\", expected one of: {}", shown(name), names()))
    })
}

/// A rejected part of a run's configuration: which parameter, whether it belongs to the world
/// or to the planner, and the message a learner reads (the CLI prints it, the page shows it
/// beside the field).
#[derive(Clone, Debug, PartialEq)]
pub struct ConfigError {
    /// True for a planner setting, false for the world's options (env, cars, max_steps, …).
    pub planner: bool,
    /// The parameter: a [`PlannerSettings`] field name or `env`, `cars`, `max_steps`, `distance`,
    /// `seed`, `disturb`, `time_budget_ms`.
    pub parameter: String,
    /// The message.
    pub message: String,
}

impl ConfigError {
    /// An error in the world's options.
    pub fn world(parameter: &str, message: String) -> ConfigError {
        ConfigError { planner: false, parameter: parameter.into(), message }
    }

    /// An error in the planner's settings.
    pub fn planner(parameter: &str, message: String) -> ConfigError {
        ConfigError { planner: true, parameter: parameter.into(), message }
    }
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl From<ConfigError> for String {
    fn from(e: ConfigError) -> String {
        e.message
    }
}

/// A world's options as a run gives them (unset: the world's default).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WorldOptions {
    /// Cars raced together (car racing only).
    pub cars: Option<usize>,
    /// The episode cap in control steps (worlds whose cap is settable).
    pub max_steps: Option<usize>,
    /// The track distance mode, `exact` or `coarse` (car racing only).
    pub distance: Option<String>,
    /// Where the rocks are (the 2-D lesson only): one centre per bend, dragged on the page.
    pub rocks: Option<[[f64; 2]; valley::BENDS]>,
}

/// Reads a rock layout written as `x,y/x,y/x,y` (m, one pair per bend; the page's link and the
/// CLI's `--rocks`), each centre on the lesson's map.
pub fn parse_rocks(text: &str) -> Result<[[f64; 2]; valley::BENDS], ConfigError> {
    let bad = |why: String| {
        ConfigError::world(
            "rocks",
            format!("invalid rocks: {why}; expected {} centres x,y (m) separated by /", valley::BENDS),
        )
    };
    let pairs: Vec<&str> = text.split('/').map(str::trim).collect();
    if pairs.len() != valley::BENDS {
        return Err(bad(format!("got {} centres in \"{}\"", pairs.len(), shown(text))));
    }
    let mut rocks = valley::ROCKS;
    for (rock, pair) in rocks.iter_mut().zip(&pairs) {
        let xy: Vec<f64> = pair
            .split(',')
            .map(|v| v.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| bad(format!("\"{}\" is not two numbers", shown(pair))))?;
        let [x, y] = xy[..] else { return Err(bad(format!("\"{}\" is not two numbers", shown(pair)))) };
        let [w, h] = valley::MAP;
        if !(x.is_finite() && y.is_finite() && (0.0..=w).contains(&x) && (0.0..=h).contains(&y)) {
            return Err(bad(format!("({x}, {y}) is off the map (x from 0 to {w}, y from 0 to {h})")));
        }
        *rock = [x, y];
    }
    Ok(rocks)
}

/// A rock layout as [`parse_rocks`] reads it, each number in its shortest exact form.
pub fn rocks_text(rocks: &[[f64; 2]; valley::BENDS]) -> String {
    rocks.iter().map(|[x, y]| format!("{x},{y}")).collect::<Vec<_>>().join("/")
}

/// A world's entry with a run's options, checked: all a run's settings are validated against,
/// without building the world (the page checks a MuJoCo configuration before it loads MuJoCo).
#[derive(Clone, Debug, PartialEq)]
pub struct WorldSpec {
    /// The entry.
    pub info: &'static WorldInfo,
    /// The options, checked against the entry.
    pub options: WorldOptions,
}

impl WorldSpec {
    /// The world `name` with `options`; refuses every option the world does not take, naming it.
    pub fn new(name: &str, options: &WorldOptions) -> Result<WorldSpec, ConfigError> {
        let info = info(name)?;
        if let Some(n) = options.cars {
            let (lo, hi) = info.cars.ok_or_else(|| {
                ConfigError::world("cars", format!("invalid cars: {} has no cars option (car-racing has)", info.name))
            })?;
            if !(lo..=hi).contains(&n) {
                return Err(ConfigError::world(
                    "cars",
                    format!("invalid cars: cars must be between {lo} and {hi}, got {n}"),
                ));
            }
        }
        match options.distance.as_deref() {
            None => {}
            Some(_) if info.kind != Kind::CarRacing => {
                return Err(ConfigError::world(
                    "distance",
                    format!("invalid distance: it applies to car-racing only, not {}", info.name),
                ))
            }
            Some("exact" | "coarse") => {}
            Some(other) => {
                return Err(ConfigError::world(
                    "distance",
                    format!("invalid distance: got \"{}\", expected exact or coarse", shown(other)),
                ))
            }
        }
        if options.rocks.is_some() && info.kind != Kind::Valley {
            return Err(ConfigError::world(
                "rocks",
                format!("invalid rocks: they apply to the 2-D lesson (valley) only, not {}", info.name),
            ));
        }
        match options.max_steps {
            Some(_) if !info.max_steps_settable => {
                return Err(ConfigError::world(
                    "max_steps",
                    format!("invalid max_steps: {} always stops after {} steps", info.label, info.max_steps),
                ))
            }
            Some(0) => {
                return Err(ConfigError::world(
                    "max_steps",
                    "invalid max_steps: got 0, expected a whole number ≥ 1 (the episode cap in control steps)".into(),
                ))
            }
            _ => {}
        }
        Ok(WorldSpec { info, options: options.clone() })
    }

    /// Cars in the world (1 in a world of one body).
    pub fn cars(&self) -> usize {
        self.options.cars.unwrap_or(1)
    }

    /// m: action channels per control step.
    pub fn action_dim(&self) -> usize {
        self.info.channels.len() * self.cars()
    }

    /// The episode cap in control steps.
    pub fn max_steps(&self) -> usize {
        self.options.max_steps.unwrap_or(self.info.max_steps)
    }

    /// The reference settings of `method` in this world.
    pub fn defaults(&self, method: Method) -> PlannerSettings {
        match self.info.kind {
            Kind::CarRacing => PlannerSettings::car_racing(method, self.cars()),
            Kind::MountainCar => PlannerSettings::mountain_car(method),
            Kind::Valley => PlannerSettings::valley(method),
            Kind::CartPole => cart_pole::defaults(method),
            Kind::Robot(_) => PlannerSettings::mujoco(method, self.action_dim()),
        }
    }

    /// The shape the resource guard needs on `target`, with traces recorded or not.
    pub fn shape(&self, target: Target, recording: bool) -> Shape {
        let work = self.info.work;
        let per_step = match target {
            Target::Native => work.native,
            Target::Browser => work.browser,
        };
        Shape {
            action_dim: self.action_dim(),
            bodies: per_step * self.cars(),
            bodies_are: work.unit,
            trace_len: if recording { self.info.trace_len * self.cars() } else { 0 },
        }
    }

    /// The sweep cell name's tag: the entry's, with the count of cars where there are several.
    pub fn tag(&self) -> String {
        match self.info.cars {
            Some(_) => format!("{}{}", self.info.tag, self.cars()),
            None => self.info.tag.to_string(),
        }
    }

    /// The one check of a run's planner settings and pushes, for the CLI, sweeps and the page:
    /// the settings' ranges for this world, the resource guard of `target` (the page records
    /// traces) and the schedule `disturb` parsed and checked against them.
    pub fn check_run(
        &self,
        settings: &PlannerSettings,
        disturb: &str,
        target: Target,
    ) -> Result<Schedule, ConfigError> {
        let m = self.action_dim();
        settings.validate(m).map_err(|e| ConfigError::planner(e.parameter, e.to_string()))?;
        let shape = self.shape(target, target == Target::Browser);
        budget::check(settings, &shape, &target.limits())
            .map_err(|e| ConfigError::planner(e.parameter, e.to_string()))?;
        let schedule = Schedule::parse(disturb).map_err(|m| ConfigError::world("disturb", m))?;
        schedule.check(settings, m).map_err(|e| ConfigError::world("disturb", e.to_string()))?;
        Ok(schedule)
    }

    /// Action standard deviations from `values`: one for every channel, one per channel, or in
    /// car racing one per car's (steering, pedal) pair, repeated for every car.
    pub fn action_std(&self, values: &[f64]) -> Result<Vec<f64>, ConfigError> {
        let m = self.action_dim();
        let per_body = self.info.channels.len();
        let channels = self.info.channels.join(", ");
        match values.len() {
            1 => Ok(vec![values[0]; m]),
            k if k == m => Ok(values.to_vec()),
            k if k == per_body && self.info.cars.is_some() => Ok(values.iter().cycle().take(m).copied().collect()),
            k => {
                let layout = if self.info.cars.is_some() && m > per_body {
                    format!("1 value, {per_body} (one per car's {channels}, for every car) or {m} (one per channel)")
                } else if m == 1 {
                    format!("1 value (the one channel: {channels})")
                } else {
                    format!("1 value or {m} (one per channel: {channels})")
                };
                Err(ConfigError::planner("action_std", format!("got {k} values, expected {layout}")))
            }
        }
    }

    /// Builds the world at its reset state of seed 0, with the robots on simulator `R`.
    pub fn build<R: RobotSim>(&self) -> Result<World<R>, ConfigError> {
        let world = match self.info.kind {
            Kind::CarRacing => {
                let mut env = CarRacing::new(self.cars())
                    .map_err(|m| ConfigError::world("cars", format!("invalid cars: {m}")))?;
                env = env.with_max_steps(self.max_steps());
                if self.options.distance.as_deref() == Some("coarse") {
                    env = env.with_distance_mode(DistanceMode::Coarse);
                }
                World::CarRacing(Box::new(env))
            }
            Kind::MountainCar => World::MountainCar(MountainCar::new()),
            Kind::CartPole => World::CartPole(CartPole::new()),
            Kind::Valley => {
                World::Valley(Valley::with_rocks(self.max_steps(), self.options.rocks.unwrap_or(valley::ROCKS)))
            }
            Kind::Robot(robot) => World::Robot(Box::new(
                R::new_robot(robot, self.options.max_steps).map_err(|m| ConfigError::world("env", m))?,
            )),
        };
        Ok(world)
    }
}

/// No robot simulator in this build: every robot world says how to get one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NoRobot {}

/// What a binary built without the `mujoco` feature says for half-cheetah and ant.
pub const MUJOCO_MISSING: &str = "this mpopi was built without MuJoCo; build it with \
`bash scripts/mujoco.sh cargo build --release --features mujoco` (fetches MuJoCo 3.3.7 into .mujoco/)";

impl Environment for NoRobot {
    fn action_dim(&self) -> usize {
        match *self {}
    }
    fn action_bounds(&self, _: usize) -> (f64, f64) {
        match *self {}
    }
    fn reset(&mut self, _: u64) {
        match *self {}
    }
    fn step(&mut self, _: &[f64]) -> f64 {
        match *self {}
    }
    fn done(&self) -> bool {
        match *self {}
    }
    fn success(&self) -> bool {
        match *self {}
    }
    fn trace_len(&self) -> usize {
        match *self {}
    }
    fn trace(&self, _: &mut Vec<f32>) {
        match *self {}
    }
    fn metrics(&self) -> Vec<Metric> {
        match *self {}
    }
}

impl Registered for NoRobot {
    fn info(&self) -> &'static WorldInfo {
        match *self {}
    }
    fn max_steps(&self) -> usize {
        match *self {}
    }
    fn stats(&self, _: &mut Vec<f64>) {
        match *self {}
    }
    fn state_fields(&self) -> Vec<(&'static str, Value)> {
        match *self {}
    }
    fn snapshot(&self, _: &mut Vec<f32>) {
        match *self {}
    }
}

impl RobotSim for NoRobot {
    fn new_robot(robot: Robot, _: Option<usize>) -> Result<NoRobot, String> {
        Err(format!("{} needs MuJoCo: {MUJOCO_MISSING}", robot.name()))
    }
}

/// The robot simulator of native builds: MuJoCo's C library with the `mujoco` feature, else none.
#[cfg(all(feature = "mujoco", not(target_arch = "wasm32")))]
pub type NativeRobot = crate::env::mujoco::native::MujocoEnv;
/// The robot simulator of native builds: MuJoCo's C library with the `mujoco` feature, else none.
#[cfg(not(all(feature = "mujoco", not(target_arch = "wasm32"))))]
pub type NativeRobot = NoRobot;

/// Any registered world, with the robots on simulator `R`.
#[derive(Clone, Debug)]
pub enum World<R = NativeRobot> {
    /// Continuous MountainCar.
    MountainCar(MountainCar),
    /// One to six cars on the track.
    CarRacing(Box<CarRacing>),
    /// HalfCheetah-v4 or Ant-v4.
    Robot(Box<R>),
    /// The 2-D lesson.
    Valley(Valley),
    /// Continuous CartPole.
    CartPole(CartPole),
}

/// `$body` for whichever world `$world` holds, bound to `$w` (the one place that lists them).
macro_rules! each_world {
    ($world:expr, $w:ident => $body:expr) => {
        match $world {
            World::MountainCar($w) => $body,
            World::CarRacing($w) => $body,
            World::Robot($w) => $body,
            World::Valley($w) => $body,
            World::CartPole($w) => $body,
        }
    };
}

impl<R: RobotSim> World<R> {
    /// Builds the world named `name` with `options` (see [`WorldSpec::new`]).
    pub fn build(name: &str, options: &WorldOptions) -> Result<World<R>, ConfigError> {
        WorldSpec::new(name, options)?.build()
    }

    /// The entry with this world's options: what its settings are checked against.
    pub fn spec(&self) -> WorldSpec {
        let info = self.info();
        let options = WorldOptions {
            cars: info.cars.map(|_| self.cars()),
            max_steps: info.max_steps_settable.then(|| self.max_steps()),
            distance: match self.variant() {
                "" => None,
                v => Some(v.to_string()),
            },
            rocks: match self {
                World::Valley(v) if v.rocks != valley::ROCKS => Some(v.rocks),
                _ => None,
            },
        };
        WorldSpec { info, options }
    }

    /// This world's entry.
    pub fn info(&self) -> &'static WorldInfo {
        each_world!(self, w => w.info())
    }

    /// The world's name as the CLI spells it.
    pub fn name(&self) -> &'static str {
        self.info().name
    }

    /// Cars in the world (1 in a world of one body).
    pub fn cars(&self) -> usize {
        each_world!(self, w => w.car_count())
    }

    /// The episode cap in control steps.
    pub fn max_steps(&self) -> usize {
        each_world!(self, w => w.max_steps())
    }

    /// What sets this instance apart beyond name and cap ("" or e.g. `coarse`).
    pub fn variant(&self) -> &'static str {
        each_world!(self, w => w.variant())
    }

    /// Appends the values of the entry's stats, in order.
    pub fn stats(&self, out: &mut Vec<f64>) {
        each_world!(self, w => w.stats(out))
    }

    /// The full state as named JSON fields (`mpopi rollout`).
    pub fn state_fields(&self) -> Vec<(&'static str, Value)> {
        each_world!(self, w => w.state_fields())
    }

    /// Appends the state the page draws.
    pub fn snapshot(&self, out: &mut Vec<f32>) {
        each_world!(self, w => w.snapshot(out))
    }

    /// Simulated seconds per control step.
    pub fn control_period_s(&self) -> f64 {
        each_world!(self, w => w.control_period_s())
    }

    /// The robot simulator, if this is a robot world.
    pub fn robot(&self) -> Option<&R> {
        match self {
            World::Robot(r) => Some(r),
            _ => None,
        }
    }
}

impl<R: RobotSim> Environment for World<R> {
    fn action_dim(&self) -> usize {
        each_world!(self, w => w.action_dim())
    }
    fn action_bounds(&self, channel: usize) -> (f64, f64) {
        each_world!(self, w => w.action_bounds(channel))
    }
    fn reset(&mut self, seed: u64) {
        each_world!(self, w => w.reset(seed))
    }
    fn step(&mut self, action: &[f64]) -> f64 {
        each_world!(self, w => w.step(action))
    }
    fn done(&self) -> bool {
        each_world!(self, w => w.done())
    }
    fn success(&self) -> bool {
        each_world!(self, w => w.success())
    }
    fn trace_len(&self) -> usize {
        each_world!(self, w => w.trace_len())
    }
    fn trace(&self, out: &mut Vec<f32>) {
        each_world!(self, w => w.trace(out))
    }
    fn metrics(&self) -> Vec<Metric> {
        each_world!(self, w => w.metrics())
    }
    fn kick(&mut self, value: f64) {
        each_world!(self, w => w.kick(value))
    }
    fn cost_terms(&self) -> &'static [&'static str] {
        each_world!(self, w => w.cost_terms())
    }
    fn term_help(&self) -> Vec<TermHelp> {
        each_world!(self, w => w.term_help())
    }
    fn step_terms(&mut self, action: &[f64], terms: &mut [f64]) -> f64 {
        each_world!(self, w => w.step_terms(action, terms))
    }
    fn rollout(&self, controls: &[f64], horizon: usize, costs: &mut [f64], traces: Option<&mut Vec<f32>>) {
        each_world!(self, w => w.rollout(controls, horizon, costs, traces))
    }
    fn penalty_terms(&self) -> &'static [&'static str] {
        each_world!(self, w => w.penalty_terms())
    }
    fn rollout_penalised(
        &self,
        controls: &[f64],
        horizon: usize,
        costs: &mut [f64],
        traces: Option<&mut Vec<f32>>,
        penalised: &mut [bool],
    ) {
        each_world!(self, w => w.rollout_penalised(controls, horizon, costs, traces, penalised))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each entry's name is unique and builds a world that reports that same entry.
    #[test]
    fn every_entry_builds_itself() {
        for (i, w) in WORLDS.iter().enumerate() {
            assert!(WORLDS[..i].iter().all(|o| o.name != w.name), "{} twice", w.name);
            match World::<NoRobot>::build(w.name, &WorldOptions::default()) {
                Ok(world) => {
                    assert_eq!(world.info(), w);
                    assert_eq!(world.max_steps(), w.max_steps);
                    let mut stats = Vec::new();
                    world.stats(&mut stats);
                    assert_eq!(stats.len(), w.stats.len(), "{}", w.name);
                    assert_eq!(world.action_dim(), world.spec().action_dim(), "{}", w.name);
                    assert_eq!(world.trace_len(), world.spec().shape(Target::Browser, true).trace_len, "{}", w.name);
                }
                Err(e) => assert!(w.needs_mujoco && e.message.contains(MUJOCO_MISSING), "{}: {e}", w.name),
            }
        }
    }

    /// --sigma takes 1 value, one per channel, or (car racing only) one per car's pair.
    #[test]
    fn action_std_layouts() {
        let cars = WorldOptions { cars: Some(3), ..WorldOptions::default() };
        let race = WorldSpec::new("car-racing", &cars).unwrap();
        assert_eq!(race.action_std(&[0.2, 0.3]).unwrap(), [0.2, 0.3, 0.2, 0.3, 0.2, 0.3]);
        assert_eq!(race.action_std(&[0.5]).unwrap(), [0.5; 6]);
        let e = race.action_std(&[0.1, 0.2, 0.3]).unwrap_err();
        assert!(e.message.contains("expected 1 value, 2 (one per car's steering, pedal, for every car) or 6"), "{e}");
        let mc = WorldSpec::new("mountain-car", &WorldOptions::default()).unwrap();
        let e = mc.action_std(&[0.1, 0.2]).unwrap_err();
        assert_eq!(e.message, "got 2 values, expected 1 value (the one channel: force)");
        let valley = WorldSpec::new("valley", &WorldOptions::default()).unwrap();
        assert_eq!(valley.action_std(&[0.3, 0.4]).unwrap(), [0.3, 0.4]);
        let e = valley.action_std(&[0.1, 0.2, 0.3, 0.4]).unwrap_err();
        assert!(e.message.ends_with("expected 1 value or 2 (one per channel: hop x, hop y)"), "{e}");
    }

    /// Channels are named by car where there are cars.
    #[test]
    fn channel_names() {
        assert_eq!(entry(Kind::CarRacing).channel_name(3), "car 2 pedal");
        assert_eq!(entry(Kind::CarRacing).channel_name(0), "car 1 steering");
        assert_eq!(entry(Kind::Valley).channel_name(1), "hop y");
        assert_eq!(entry(Kind::MountainCar).channel_name(0), "force");
    }

    /// Every kind has exactly one entry, and the entry's world says it is that kind.
    #[test]
    fn every_kind_has_one_entry() {
        let plain = [Kind::CarRacing, Kind::MountainCar, Kind::Valley, Kind::CartPole];
        for kind in plain.into_iter().chain(Robot::ALL.map(Kind::Robot)) {
            assert_eq!(WORLDS.iter().filter(|w| w.kind == kind).count(), 1, "{kind:?}");
            assert_eq!(entry(kind).kind, kind);
        }
        for robot in Robot::ALL {
            assert_eq!(robot_info(robot), entry(Kind::Robot(robot)), "{robot:?}");
        }
        assert_eq!(WORLDS.len(), plain.len() + Robot::ALL.len(), "an entry of a kind not listed here");
    }

    /// Options a world does not take are refused with its name.
    #[test]
    fn foreign_options_are_named() {
        let cars = WorldOptions { cars: Some(2), ..WorldOptions::default() };
        let e = World::<NoRobot>::build("mountain-car", &cars).unwrap_err();
        assert_eq!(e.parameter, "cars");
        assert!(e.message.contains("mountain-car"), "{e}");
        let e = World::<NoRobot>::build("pong", &WorldOptions::default()).unwrap_err();
        assert!(e.message.contains("\"pong\"") && e.message.contains("valley"), "{e}");
        let rocks = WorldOptions { rocks: Some(valley::ROCKS), ..WorldOptions::default() };
        let e = World::<NoRobot>::build("car-racing", &rocks).unwrap_err();
        assert_eq!(e.parameter, "rocks");
    }

    /// A rock layout reads back from the text it writes; bad layouts are refused, named.
    #[test]
    fn rock_layouts() {
        let moved = [[4.0, 3.5], [6.25, 1.0], [0.5, 5.75]];
        assert_eq!(parse_rocks(&rocks_text(&moved)).unwrap(), moved);
        assert_eq!(parse_rocks(" 4 , 3.5 / 6.25,1/0.5,5.75").unwrap(), moved);
        assert_eq!(parse_rocks(&rocks_text(&valley::ROCKS)).unwrap(), valley::ROCKS);
        for (bad, says) in [
            ("4,3.5/6.25,1", "got 2 centres"),
            ("4,3.5/6.25,1/1", "\"1\" is not two numbers"),
            ("4,3.5/6.25,x/1,1", "\"6.25,x\" is not two numbers"),
            ("4,3.5/6.25,1/11,1", "(11, 1) is off the map"),
            ("4,3.5/6.25,1/NaN,1", "off the map"),
        ] {
            let e = parse_rocks(bad).unwrap_err();
            assert!(e.parameter == "rocks" && e.message.contains(says), "{bad}: {e}");
        }
        // The built world keeps them, and its spec gives them back (the default gives none).
        let spec = WorldSpec::new("valley", &WorldOptions { rocks: Some(moved), ..WorldOptions::default() }).unwrap();
        let world: World<NoRobot> = spec.build().unwrap();
        assert_eq!(world.spec().options.rocks, Some(moved));
        let plain: World<NoRobot> = World::build("valley", &WorldOptions::default()).unwrap();
        assert_eq!(plain.spec().options.rocks, None);
    }
}

//! What a world implements and fills in to join the registry of worlds: its entry
//! ([`WorldInfo`], with its [`Kind`], [`View`], [`Layout`], [`Stat`]s and [`GuardWork`]) and the
//! [`Registered`] trait (with [`RobotSim`] for the robots' simulators).
//!
//! The worlds under `src/env/` import these from here; the table of entries and the dispatch
//! over them ([`crate::world`]) sit above the worlds, so no world imports the table.

use super::mujoco::Robot;
use super::Environment;
use serde::Serialize;
use serde_json::Value;

/// How the page draws a world.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum View {
    /// A car on a hill, seen from the side (MountainCar).
    Hill,
    /// Cars on the track, from above.
    Track,
    /// A MuJoCo robot drawn from its geoms.
    Robot,
    /// The plane of a two-number plan: its cost landscape, the samples as dots (the 2-D lesson).
    Plane,
    /// A cart on a rail with its pole, the sampled futures as the pole's tips (CartPole).
    CartPole,
}

/// How a sweep report tables and plots a world's cells (apart from how the page draws it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Layout {
    /// Laps, lap times and violations (car racing; Table I's tables at 4 cars).
    Race,
    /// Steps to a goal and how often it was reached (MountainCar, Fig. 2).
    StepsToGoal,
    /// Total reward beside the paper's Table II.
    Table2,
    /// The episode's cost (−total reward), its hops and the flag (the 2-D lesson, with its λ test).
    Lesson,
    /// Total reward (steps balanced) and how often the whole episode was balanced (CartPole).
    Balance,
}

/// A named per-step statistic of a world, as the page's tables, charts and CSV show it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Stat {
    /// snake_case name (the CSV column and the page's key).
    pub name: &'static str,
    /// What it is, in a few words.
    pub label: &'static str,
    /// Its unit ("" when it has none).
    pub unit: &'static str,
}

/// Car-steps of work one control step of a world costs, for the resource guard on each target.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct GuardWork {
    /// Natively (the CLI and sweeps).
    pub native: usize,
    /// In a browser worker.
    pub browser: usize,
    /// What the count is, in the plural, for the guard's message.
    pub unit: &'static str,
}

/// Which world an entry is, for the dispatch that gives its defaults and builds it: matched
/// without a fallback arm, so a world added to the table without its arms does not compile.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// [`CarRacing`](super::car::CarRacing).
    CarRacing,
    /// [`MountainCar`](super::mountain_car::MountainCar).
    MountainCar,
    /// The 2-D lesson, [`Valley`](super::valley::Valley).
    Valley,
    /// [`CartPole`](super::cart_pole::CartPole).
    CartPole,
    /// A MuJoCo robot of Table II.
    Robot(Robot),
}

/// One world of the registry: what the CLI, sweeps, reports and the page know of it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct WorldInfo {
    /// Which world this is (the dispatch's key).
    #[serde(skip)]
    pub kind: Kind,
    /// The name on the command line, in URLs and in result lines (`car-racing`, …).
    pub name: &'static str,
    /// The world's version: raised whenever its dynamics, reward or episode rules change, so
    /// result lines written by an older one are known to be stale (every trial line carries it
    /// as `world_version`; a line without one was written by version 1).
    pub version: u32,
    /// Its name for people.
    pub label: &'static str,
    /// What it is, in one sentence.
    pub about: &'static str,
    /// The short tag of sweep cell names (`mc`, `cars` + the count, `half-cheetah`, …).
    pub tag: &'static str,
    /// How the page draws it.
    pub view: View,
    /// How a sweep report tables and plots it.
    pub layout: Layout,
    /// Cars raced together (min, max) when the world has several; None otherwise.
    pub cars: Option<(usize, usize)>,
    /// The episode cap in control steps.
    pub max_steps: usize,
    /// Whether a run may set its own cap.
    pub max_steps_settable: bool,
    /// Simulated seconds per control step (MountainCar counts steps: 1).
    pub control_period_s: f64,
    /// Whether the simulator takes actions outside the box (MuJoCo clamps them itself); elsewhere
    /// the planner's clamp is the action box and a replayed action must lie inside it.
    pub clamps_itself: bool,
    /// The action channels' names (per car for car racing, repeated for every car).
    pub channels: &'static [&'static str],
    /// The world's own per-step statistics (beyond the planner's, which every world has).
    pub stats: &'static [Stat],
    /// What one point of a rollout's trace holds (what the page draws of a sampled future).
    pub trace: &'static str,
    /// Values per trace point, per car where there are several.
    pub trace_len: usize,
    /// What one control step costs the resource guard.
    pub work: GuardWork,
    /// Whether it needs MuJoCo (natively: a build with the `mujoco` feature).
    pub needs_mujoco: bool,
}

impl WorldInfo {
    /// The name of action channel `channel` of the whole action: "car 2 pedal" where there are
    /// cars, else the channel's own ("hop x").
    pub fn channel_name(&self, channel: usize) -> String {
        let per_body = self.channels.len();
        let what = self.channels[channel % per_body];
        match self.cars {
            Some(_) => format!("car {} {what}", channel / per_body + 1),
            None => what.to_string(),
        }
    }
}

/// What one control step of a car world costs the resource guard: one car-step per car.
pub const CAR_WORK: GuardWork = GuardWork { native: 1, browser: 1, unit: "cars" };

/// What the registry needs of a world beyond [`Environment`]: how to build it and what to show.
pub trait Registered: Environment + Sized {
    /// This world's entry in [`WORLDS`](crate::world::WORLDS).
    fn info(&self) -> &'static WorldInfo;
    /// Cars raced together (1 in a world of one body).
    fn car_count(&self) -> usize {
        1
    }
    /// The episode cap in control steps.
    fn max_steps(&self) -> usize;
    /// Appends the values of `info().stats`, in that order.
    fn stats(&self, out: &mut Vec<f64>);
    /// The full state as named JSON values (`mpopi rollout` prints them after every step).
    fn state_fields(&self) -> Vec<(&'static str, Value)>;
    /// Appends the state the page draws (each world documents its layout).
    fn snapshot(&self, out: &mut Vec<f32>);
    /// Simulated seconds per control step.
    fn control_period_s(&self) -> f64 {
        self.info().control_period_s
    }
    /// What sets this instance apart beyond its name and cap, for a sweep's cell key ("" for none;
    /// car racing: `coarse` for the reference's track distance).
    fn variant(&self) -> &'static str {
        ""
    }
}

/// A simulator of the Table II robots: natively MuJoCo's C library, in the page its wasm build.
pub trait RobotSim: Registered {
    /// The robot's world at its reset state with a cap of `max_steps`, or why there is none.
    fn new_robot(robot: Robot, max_steps: Option<usize>) -> Result<Self, String>;
}

//! The Table II robots' entries in the registry of worlds: what the CLI, sweeps, reports and
//! the page know of HalfCheetah and Ant.

use super::{Robot, EPISODE_STEPS};
use crate::env::registry::{GuardWork, Kind, Layout, Stat, View, WorldInfo};

/// What one point of a robot's trace holds.
const ROBOT_TRACE: &str = "the torso's position x, y, z (m)";

/// Both robots' own per-step statistics.
const ROBOT_STATS: &[Stat] = &[
    Stat { name: "speed", label: "forward speed of the last step", unit: "m/s" },
    Stat { name: "position", label: "forward position x", unit: "m" },
];

/// HalfCheetah's row of [`crate::world::WORLDS`].
pub const HALF_CHEETAH: WorldInfo = WorldInfo {
    kind: Kind::Robot(Robot::HalfCheetah),
    name: "half-cheetah",
    version: 1,
    label: "HalfCheetah",
    about: "gymnasium's HalfCheetah-v4 on MuJoCo: a planar runner with 6 motors, rewarded for forward speed",
    tag: "half-cheetah",
    view: View::Robot,
    layout: Layout::Table2,
    cars: None,
    max_steps: EPISODE_STEPS,
    max_steps_settable: true,
    control_period_s: 0.05,
    clamps_itself: true,
    channels: &["back thigh", "back shin", "back foot", "front thigh", "front shin", "front foot"],
    stats: ROBOT_STATS,
    trace: ROBOT_TRACE,
    trace_len: 3,
    // A MuJoCo control step (5 substeps of about 20 µs in wasm) costs about 400 car-steps of
    // the guard's model; natively the guard does not model it (Table II's largest cells plan
    // a step in tens of seconds, which sweeps run).
    work: GuardWork {
        native: 1,
        browser: 400,
        unit: "car-steps' worth of work (one MuJoCo control step costs that many)",
    },
    needs_mujoco: true,
};

/// Ant's row of [`crate::world::WORLDS`]: HalfCheetah's but for its name, motors and cost.
pub const ANT: WorldInfo = WorldInfo {
    kind: Kind::Robot(Robot::Ant),
    name: "ant",
    label: "Ant",
    about:
        "gymnasium's Ant-v4 on MuJoCo: a quadruped with 8 motors, rewarded for forward speed and for staying healthy",
    tag: "ant",
    channels: &["hip 1", "ankle 1", "hip 2", "ankle 2", "hip 3", "ankle 3", "hip 4", "ankle 4"],
    // The guard's model of its MuJoCo control step (in car-steps, as HalfCheetah's).
    work: GuardWork { browser: 1400, ..HALF_CHEETAH.work },
    ..HALF_CHEETAH
};

/// The entry of a robot (its row of [`crate::world::WORLDS`]).
pub fn robot_info(robot: Robot) -> &'static WorldInfo {
    match robot {
        Robot::HalfCheetah => &HALF_CHEETAH,
        Robot::Ant => &ANT,
    }
}

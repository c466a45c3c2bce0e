//! The Table II robots in the page: an [`Environment`] whose physics is the official MuJoCo
//! WebAssembly build (npm `mujoco-js`, MuJoCo 3.3.8), driven from JS.
//!
//! The worker loads MuJoCo and installs `globalThis.mpopiMujoco` (`www/mujoco-sim.js`) before it
//! builds a controller; this module imports its functions. The state of the world lives here, in
//! Rust: [`MujocoWeb`] holds MuJoCo's full integration state (`mj_getState` with
//! `mjSTATE_INTEGRATION`: time, qpos, qvel, act, qacc_warmstart, ctrl, applied forces, …) and the
//! reading of its last step. A step or a batch of rollouts hands that state to JS, which loads it
//! into a scratch `MjData` (`mj_setState`), steps it [`FRAME_SKIP`] times per control and returns
//! what the reward needs; so a clone is a true copy, and a rollout of the actions then applied
//! predicts the real run to the bit. Rewards come from [`Robot::reward`], the one definition the
//! native build shares. A batch is one call into JS (no JS value is kept between calls).

use crate::env::mujoco::{Episode, Reading, Robot, FRAME_SKIP};
use crate::env::{Environment, Metric, TermHelp};
use crate::world::{robot_info, Registered, RobotSim, WorldInfo};
use std::cell::RefCell;
use wasm_bindgen::prelude::*;

/// Values JS writes per control step: qpos\[0\], finite (1/0), qpos\[2\], torso x, y, z (`xpos`).
pub const READING_LEN: usize = 6;

#[wasm_bindgen]
extern "C" {
    /// `[nstate, nq, nv, timestep]` of robot `robot` into `out`; throws if it is not loaded.
    #[wasm_bindgen(js_namespace = mpopiMujoco, js_name = dims, catch)]
    fn sim_dims(robot: u32, out: &mut [f64]) -> Result<(), JsValue>;
    /// `mj_resetData` + `mj_forward`, then the state into `state` and its reading into `reading`.
    #[wasm_bindgen(js_namespace = mpopiMujoco, js_name = reset)]
    fn sim_reset(robot: u32, state: &mut [f64], reading: &mut [f64]);
    /// Loads `state`, applies `ctrl` for FRAME_SKIP substeps, writes the new state and reading.
    #[wasm_bindgen(js_namespace = mpopiMujoco, js_name = step)]
    fn sim_step(robot: u32, state: &mut [f64], ctrl: &[f64], reading: &mut [f64]);
    /// Rolls out every control sequence of `controls` (each `horizon` × nu) from `state` and
    /// writes READING_LEN values per sample and control step into `out`, sample-major.
    #[wasm_bindgen(js_namespace = mpopiMujoco, js_name = rollout)]
    fn sim_rollout(robot: u32, state: &[f64], controls: &[f64], horizon: u32, out: &mut [f64]);
}

thread_local! {
    /// The readings of the last batch (reused: one allocation while K·T stays the same).
    static READINGS: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
}

/// What the reward and the trace need from one step's [`READING_LEN`] values.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Sensed {
    reading: Reading,
    torso: [f64; 3],
}

impl Sensed {
    fn from(robot: Robot, v: &[f64]) -> Sensed {
        let x = match robot {
            Robot::HalfCheetah => v[0],
            Robot::Ant => v[3],
        };
        Sensed { reading: Reading { x, healthy: robot.healthy_given(v[1] != 0.0, v[2]) }, torso: [v[3], v[4], v[5]] }
    }
}

/// HalfCheetah-v4 or Ant-v4 as an [`Environment`], simulated by MuJoCo's wasm build in JS.
#[derive(Clone, Debug)]
pub struct MujocoWeb {
    robot: Robot,
    state: Vec<f64>,
    nq: usize,
    dt: f64,
    last: Sensed,
    before: Reading,
    episode: Episode,
}

impl MujocoWeb {
    /// The robot's world at its reset state (a 250-step episode). Fails with a readable message
    /// when the worker has not loaded MuJoCo (`www/mujoco-sim.js`) for this robot.
    pub fn new(robot: Robot) -> Result<MujocoWeb, String> {
        let mut dims = [0.0; 4];
        sim_dims(robot_id(robot), &mut dims).map_err(|e| {
            let why = js_sys::Error::from(e).message();
            format!("MuJoCo is not loaded for {} in this worker ({why})", robot.name())
        })?;
        let zero = Sensed { reading: Reading { x: 0.0, healthy: true }, torso: [0.0; 3] };
        let mut env = MujocoWeb {
            robot,
            state: vec![0.0; dims[0] as usize],
            nq: dims[1] as usize,
            dt: dims[3] * FRAME_SKIP as f64,
            last: zero,
            before: zero.reading,
            episode: Episode::new(0.0),
        };
        env.reset(0);
        Ok(env)
    }

    /// The same world with another episode cap (control steps).
    pub fn with_max_steps(mut self, max_steps: usize) -> MujocoWeb {
        self.episode.max_steps = max_steps;
        self
    }

    /// Generalised positions qpos (they follow the time in MuJoCo's integration state).
    pub fn qpos(&self) -> &[f64] {
        &self.state[1..1 + self.nq]
    }

    /// Forward speed of the last control step, m/s ((x after − x before) / dt; 0 before a step).
    pub fn forward_speed(&self) -> f64 {
        (self.last.reading.x - self.before.x) / self.dt
    }

    /// The reward's forward position x now (HalfCheetah qpos\[0\], Ant the torso's x).
    pub fn x(&self) -> f64 {
        self.last.reading.x
    }
}

impl Registered for MujocoWeb {
    fn info(&self) -> &'static WorldInfo {
        robot_info(self.robot)
    }
    fn max_steps(&self) -> usize {
        self.episode.max_steps
    }
    fn stats(&self, out: &mut Vec<f64>) {
        out.extend([self.forward_speed(), self.x()]);
    }
    fn state_fields(&self) -> Vec<(&'static str, serde_json::Value)> {
        vec![("qpos", self.qpos().into())]
    }
    /// qpos (the worker draws the bodies from it with `mj_kinematics`).
    fn snapshot(&self, out: &mut Vec<f32>) {
        out.extend(self.qpos().iter().map(|&v| v as f32));
    }
    fn control_period_s(&self) -> f64 {
        self.dt
    }
}

impl RobotSim for MujocoWeb {
    fn new_robot(robot: Robot, max_steps: Option<usize>) -> Result<MujocoWeb, String> {
        let env = MujocoWeb::new(robot)?;
        Ok(match max_steps {
            Some(s) => env.with_max_steps(s),
            None => env,
        })
    }
}

/// The robot's index for JS: its place in [`Robot::ALL`] (0 HalfCheetah, 1 Ant).
pub fn robot_id(robot: Robot) -> u32 {
    Robot::ALL.iter().position(|&r| r == robot).unwrap_or(0) as u32
}

/// The MJCF model of `robot` ("half-cheetah" or "ant"), for the worker to load into MuJoCo.
#[wasm_bindgen]
pub fn mujoco_model_xml(robot: &str) -> Result<String, JsError> {
    Robot::parse(robot)
        .map(|r| r.model_xml().to_string())
        .ok_or_else(|| JsError::new(&format!("unknown robot '{robot}' (expected half-cheetah or ant)")))
}

impl Environment for MujocoWeb {
    fn action_dim(&self) -> usize {
        self.robot.action_dim()
    }

    fn action_bounds(&self, _channel: usize) -> (f64, f64) {
        (-1.0, 1.0)
    }

    /// gymnasium's reset with reset noise 0: `mj_resetData`, then `mj_forward`. The seed is unused.
    fn reset(&mut self, _seed: u64) {
        let mut v = [0.0; READING_LEN];
        sim_reset(robot_id(self.robot), &mut self.state, &mut v);
        self.last = Sensed::from(self.robot, &v);
        self.before = self.last.reading;
        self.episode.restart(self.last.reading.x);
    }

    fn step(&mut self, action: &[f64]) -> f64 {
        let mut v = [0.0; READING_LEN];
        sim_step(robot_id(self.robot), &mut self.state, action, &mut v);
        self.before = self.last.reading;
        self.last = Sensed::from(self.robot, &v);
        self.episode.count(self.last.reading.healthy);
        self.robot.reward(self.before, self.last.reading, self.dt, action)
    }

    /// qvel follows time and qpos in MuJoCo's integration state.
    fn kick(&mut self, value: f64) {
        for (i, dv) in self.robot.kick(value) {
            self.state[1 + self.nq + i] += dv;
        }
    }

    fn cost_terms(&self) -> &'static [&'static str] {
        self.robot.cost_terms()
    }

    fn term_help(&self) -> Vec<TermHelp> {
        self.robot.term_help()
    }

    fn step_terms(&mut self, action: &[f64], terms: &mut [f64]) -> f64 {
        let r = self.step(action);
        self.robot.add_cost_terms(self.before, self.last.reading, self.dt, action, terms);
        r
    }

    fn done(&self) -> bool {
        self.episode.done()
    }

    fn success(&self) -> bool {
        self.episode.success()
    }

    fn trace_len(&self) -> usize {
        3
    }

    fn trace(&self, out: &mut Vec<f32>) {
        out.extend(self.last.torso.iter().map(|&v| v as f32));
    }

    fn metrics(&self) -> Vec<Metric> {
        self.episode.metrics(self.last.reading.x, self.dt)
    }

    fn rollout(&self, controls: &[f64], horizon: usize, costs: &mut [f64], mut traces: Option<&mut Vec<f32>>) {
        let m = self.robot.action_dim();
        READINGS.with(|cell| {
            let mut out = cell.borrow_mut();
            out.resize(costs.len() * horizon * READING_LEN, 0.0);
            sim_rollout(robot_id(self.robot), &self.state, controls, horizon as u32, &mut out);
            for (k, cost) in costs.iter_mut().enumerate() {
                let mut before = self.last.reading;
                let mut total = 0.0;
                for t in 0..horizon {
                    let at = (k * horizon + t) * READING_LEN;
                    let now = Sensed::from(self.robot, &out[at..at + READING_LEN]);
                    let u = &controls[(k * horizon + t) * m..(k * horizon + t + 1) * m];
                    total -= self.robot.reward(before, now.reading, self.dt, u);
                    before = now.reading;
                    if let Some(tr) = traces.as_mut() {
                        tr.extend(now.torso.iter().map(|&v| v as f32));
                    }
                }
                *cost = total;
            }
        });
    }
}

/// Test hook (`tests/mujoco-node.test.mjs`): from a state reached by `seed`-drawn actions, rolls
/// a seeded batch of `samples` sequences of `horizon` steps out as the planner does (one batch)
/// and by stepping a clone of the world with each, and returns how many costs or trace values
/// differ in any bit (0: the batch predicts the real simulator exactly).
#[wasm_bindgen]
pub fn mujoco_rollout_check(robot: &str, samples: usize, horizon: usize, seed: u32) -> Result<usize, JsError> {
    use rand::{RngExt, SeedableRng};
    let robot = Robot::parse(robot)
        .ok_or_else(|| JsError::new(&format!("unknown robot '{robot}' (expected half-cheetah or ant)")))?;
    let mut env = MujocoWeb::new(robot).map_err(|m| JsError::new(&m))?;
    let m = robot.action_dim();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(u64::from(seed));
    for _ in 0..10 {
        let a: Vec<f64> = (0..m).map(|_| rng.random_range(-1.0..=1.0)).collect();
        env.step(&a);
    }
    let controls: Vec<f64> = (0..samples * horizon * m).map(|_| rng.random_range(-1.0..=1.0)).collect();
    let (mut batched, mut stepped) = (vec![0.0; samples], vec![0.0; samples]);
    let (mut batched_traces, mut stepped_traces) = (Vec::new(), Vec::new());
    env.rollout(&controls, horizon, &mut batched, Some(&mut batched_traces));
    crate::env::rollout_by_steps(&env, &controls, horizon, &mut stepped, Some(&mut stepped_traces));
    let costs = batched.iter().zip(&stepped).filter(|(a, b)| a.to_bits() != b.to_bits()).count();
    let traces = batched_traces.iter().zip(&stepped_traces).filter(|(a, b)| a.to_bits() != b.to_bits()).count();
    Ok(costs + traces + batched_traces.len().abs_diff(stepped_traces.len()))
}

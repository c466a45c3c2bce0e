//! The Table II robots simulated by MuJoCo's C library (3.3.7, through `mujoco-rs`).
//!
//! [`MujocoEnv`] owns one `MjData`, the real simulator. A batch of rollouts copies that data
//! whole (`mj_copyData`: positions, velocities, warm start, everything) into a scratch `MjData`
//! per worker and steps it, so a rollout of the actions that are then applied predicts the real
//! run to the bit. Samples roll out in parallel, one task per sample on the caller's rayon pool;
//! each sample depends only on the start state and its controls, so results do not depend on
//! the thread count.

use super::entry::robot_info;
use super::{Episode, Reading, Robot, FRAME_SKIP};
use crate::env::registry::{Registered, RobotSim, WorldInfo};
use crate::env::{Environment, Metric, TermHelp};
use mujoco_rs::prelude::{MjData, MjModel, MjtObj};
use rayon::prelude::*;
use std::sync::{Arc, Mutex};

/// Simulator data over a shared model.
type Data = MjData<Arc<MjModel>>;

/// HalfCheetah-v4 or Ant-v4 as an [`Environment`], on native MuJoCo.
pub struct MujocoEnv {
    robot: Robot,
    model: Arc<MjModel>,
    data: Data,
    torso: usize,
    dt: f64,
    episode: Episode,
    /// Forward speed of the last control step (m/s; 0 before the first).
    last_speed: f64,
    /// Scratch simulators for rollouts, shared by every clone (taken and given back per sample).
    scratch: Arc<Mutex<Vec<Data>>>,
}

impl Clone for MujocoEnv {
    fn clone(&self) -> Self {
        MujocoEnv {
            robot: self.robot,
            model: self.model.clone(),
            data: self.data.clone(),
            torso: self.torso,
            dt: self.dt,
            episode: self.episode,
            last_speed: self.last_speed,
            scratch: self.scratch.clone(),
        }
    }
}

impl std::fmt::Debug for MujocoEnv {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "MujocoEnv({}, step {} of {})", self.robot.name(), self.episode.steps, self.episode.max_steps)
    }
}

impl MujocoEnv {
    /// Loads the robot's model and resets it (a 250-step episode).
    pub fn new(robot: Robot) -> Result<MujocoEnv, String> {
        let model = MjModel::from_xml_string(robot.model_xml())
            .map_err(|e| format!("MuJoCo could not load the {} model: {e}", robot.name()))?;
        let model = Arc::new(model);
        let torso = model.name_to_id(MjtObj::mjOBJ_BODY, "torso");
        if torso < 0 || model.ffi().nu as usize != robot.action_dim() {
            return Err(format!("the {} model lacks its torso or has the wrong number of motors", robot.name()));
        }
        let dt = model.opt().timestep * FRAME_SKIP as f64;
        let data = MjData::new(model.clone());
        let mut env = MujocoEnv {
            robot,
            model,
            data,
            torso: torso as usize,
            dt,
            episode: Episode::new(0.0),
            last_speed: 0.0,
            scratch: Arc::new(Mutex::new(Vec::new())),
        };
        env.reset(0);
        Ok(env)
    }

    /// The same world with another episode cap (control steps).
    pub fn with_max_steps(mut self, max_steps: usize) -> MujocoEnv {
        self.episode.max_steps = max_steps;
        self
    }

    /// Which robot this is.
    pub fn robot(&self) -> Robot {
        self.robot
    }

    /// The episode cap in control steps.
    pub fn max_steps(&self) -> usize {
        self.episode.max_steps
    }

    /// Generalised positions qpos of the real simulator.
    pub fn qpos(&self) -> &[f64] {
        self.data.qpos()
    }

    /// Generalised velocities qvel of the real simulator.
    pub fn qvel(&self) -> &[f64] {
        self.data.qvel()
    }

    /// Whether the current state is healthy (always, for HalfCheetah, while finite).
    pub fn healthy(&self) -> bool {
        self.robot.healthy(self.data.qpos(), self.data.qvel())
    }

    /// The compiled model, shared by every clone and scratch simulator.
    pub fn model(&self) -> &Arc<MjModel> {
        &self.model
    }

    /// The real simulator's data (for benchmarks that step MuJoCo directly from this state).
    pub fn data(&self) -> &MjData<Arc<MjModel>> {
        &self.data
    }

    /// Seconds per control step (the model's timestep × frame_skip = 0.05).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Applies `action` for one control step on `data` and returns the reward with the
    /// readings before and after it.
    fn advance(robot: Robot, torso: usize, dt: f64, data: &mut Data, action: &[f64]) -> (f64, Reading, Reading) {
        let before = reading(robot, torso, data);
        data.ctrl_mut().copy_from_slice(action);
        for _ in 0..FRAME_SKIP {
            data.step();
        }
        let after = reading(robot, torso, data);
        (robot.reward(before, after, dt, action), before, after)
    }

    /// A scratch simulator holding an exact copy of the real one.
    fn scratch_copy(&self) -> Data {
        let taken = self.scratch.lock().expect("no rollout panics holding the pool").pop();
        let mut sim = taken.unwrap_or_else(|| MjData::new(self.model.clone()));
        self.data.copy_to(&mut sim);
        sim
    }
}

/// The reward's reading of `data`: forward position and health.
fn reading(robot: Robot, torso: usize, data: &Data) -> Reading {
    let x = match robot {
        Robot::HalfCheetah => data.qpos()[0],
        Robot::Ant => data.xpos()[torso][0],
    };
    Reading { x, healthy: robot.healthy(data.qpos(), data.qvel()) }
}

/// Appends the torso's position (x, y, z) to `out`.
fn torso_trace(torso: usize, data: &Data, out: &mut Vec<f32>) {
    out.extend(data.xpos()[torso].iter().map(|&v| v as f32));
}

impl Environment for MujocoEnv {
    fn action_dim(&self) -> usize {
        self.robot.action_dim()
    }

    fn action_bounds(&self, _channel: usize) -> (f64, f64) {
        (-1.0, 1.0)
    }

    /// gymnasium's reset with reset noise 0: `mj_resetData`, then `mj_forward`. The seed is unused.
    fn reset(&mut self, _seed: u64) {
        self.data.reset();
        self.data.forward();
        self.episode.restart(reading(self.robot, self.torso, &self.data).x);
        self.last_speed = 0.0;
    }

    fn step(&mut self, action: &[f64]) -> f64 {
        let (r, before, after) = Self::advance(self.robot, self.torso, self.dt, &mut self.data, action);
        self.episode.count(self.healthy());
        self.last_speed = (after.x - before.x) / self.dt;
        r
    }

    fn kick(&mut self, value: f64) {
        for (i, dv) in self.robot.kick(value) {
            self.data.qvel_mut()[i] += dv;
        }
    }

    fn cost_terms(&self) -> &'static [&'static str] {
        self.robot.cost_terms()
    }

    fn term_help(&self) -> Vec<TermHelp> {
        self.robot.term_help()
    }

    fn step_terms(&mut self, action: &[f64], terms: &mut [f64]) -> f64 {
        let before = reading(self.robot, self.torso, &self.data);
        let r = self.step(action);
        let after = reading(self.robot, self.torso, &self.data);
        self.robot.add_cost_terms(before, after, self.dt, action, terms);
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
        torso_trace(self.torso, &self.data, out);
    }

    fn metrics(&self) -> Vec<Metric> {
        self.episode.metrics(reading(self.robot, self.torso, &self.data).x, self.dt)
    }

    fn rollout(&self, controls: &[f64], horizon: usize, costs: &mut [f64], traces: Option<&mut Vec<f32>>) {
        let m = self.robot.action_dim();
        let per_sample = horizon * m;
        let trace_len = if traces.is_some() { horizon * 3 } else { 0 };
        let mut sample_traces = vec![0.0f32; costs.len() * trace_len];
        let (robot, torso, dt) = (self.robot, self.torso, self.dt);
        let roll = |((cost, u), out): ((&mut f64, &[f64]), &mut [f32])| {
            let mut sim = self.scratch_copy();
            let mut total = 0.0;
            let mut trace = Vec::with_capacity(out.len());
            for t in 0..horizon {
                total -= Self::advance(robot, torso, dt, &mut sim, &u[t * m..(t + 1) * m]).0;
                if !out.is_empty() {
                    torso_trace(torso, &sim, &mut trace);
                }
            }
            out.copy_from_slice(&trace);
            *cost = total;
            self.scratch.lock().expect("no rollout panics holding the pool").push(sim);
        };
        let chunk_traces: Vec<&mut [f32]> = if trace_len == 0 {
            costs.iter().map(|_| &mut [][..]).collect()
        } else {
            sample_traces.chunks_mut(trace_len).collect()
        };
        costs.par_iter_mut().zip(controls.par_chunks(per_sample)).zip(chunk_traces).for_each(roll);
        if let Some(out) = traces {
            out.extend_from_slice(&sample_traces);
        }
    }
}

impl Registered for MujocoEnv {
    fn info(&self) -> &'static WorldInfo {
        robot_info(self.robot)
    }
    fn max_steps(&self) -> usize {
        self.episode.max_steps
    }
    fn stats(&self, out: &mut Vec<f64>) {
        out.extend([self.last_speed, reading(self.robot, self.torso, &self.data).x]);
    }
    fn state_fields(&self) -> Vec<(&'static str, serde_json::Value)> {
        let mut v = vec![("qpos", self.qpos().into()), ("qvel", self.qvel().into())];
        if self.robot == Robot::Ant {
            v.push(("healthy", self.healthy().into()));
        }
        v
    }
    /// qpos.
    fn snapshot(&self, out: &mut Vec<f32>) {
        out.extend(self.qpos().iter().map(|&v| v as f32));
    }
    fn control_period_s(&self) -> f64 {
        self.dt
    }
}

impl RobotSim for MujocoEnv {
    fn new_robot(robot: Robot, max_steps: Option<usize>) -> Result<MujocoEnv, String> {
        let env = MujocoEnv::new(robot)?;
        Ok(match max_steps {
            Some(s) => env.with_max_steps(s),
            None => env,
        })
    }
}

//! One seeded Table II trial on native MuJoCo 3.3.7, written per control step for the page's
//! replay (`www/data/`) and for the drift check against the page's MuJoCo 3.3.8 wasm
//! (`docs/mujoco-drift.md`). It runs exactly `mpopi run --env ROBOT --planner METHOD --trials 1
//! --seed SEED` (the Table II settings of `PlannerSettings::mujoco`) and prints one JSON object:
//! `{ env, planner, seed, samples, ais_iterations, steps, digest, total_reward, dt, nq,
//!    reward: [per step], qpos: [nq values per state, from the reset state on] }`; with a fifth
//! argument `actions`, also `actions: [m values per step]` (every bit, for the open-loop drift).
//!
//! ```sh
//! bash scripts/mujoco.sh cargo run --release --features mujoco --example mujoco-replay -- half-cheetah mppi 1 250
//! ```

use mpopi::env::mujoco::native::MujocoEnv;
use mpopi::env::mujoco::Robot;
use mpopi::experiment::Digest;
use mpopi::{Environment, Method, Planner, PlannerSettings};

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: mujoco-replay ROBOT(half-cheetah|ant) METHOD(mppi|ce|...) [SEED=1] [STEPS=250] [actions]";
    let robot = args.first().and_then(|r| Robot::parse(r)).ok_or(usage)?;
    let method = Method::parse(args.get(1).ok_or(usage)?)?;
    let seed: u64 = args.get(2).map_or(Ok(1), |s| s.parse()).map_err(|_| usage)?;
    let steps: usize = args.get(3).map_or(Ok(250), |s| s.parse()).map_err(|_| usage)?;
    let with_actions = match args.get(4).map(String::as_str) {
        None => false,
        Some("actions") => true,
        Some(_) => return Err(usage.into()),
    };
    let settings = PlannerSettings::mujoco(method, robot.action_dim());
    let mut env = MujocoEnv::new(robot)?.with_max_steps(steps);
    env.reset(seed);
    let mut planner = Planner::new(&env, settings.clone(), seed).map_err(|e| e.to_string())?;
    let mut digest = Digest::new();
    let (mut rewards, mut qpos, mut actions) = (Vec::new(), env.qpos().to_vec(), Vec::new());
    while !env.done() {
        let action = planner.plan(&env).to_vec();
        action.iter().for_each(|a| digest.push(*a));
        actions.extend_from_slice(&action);
        let r = env.step(&action);
        digest.push(r);
        rewards.push(r);
        qpos.extend_from_slice(env.qpos());
    }
    let qpos: Vec<f64> = qpos.iter().map(|q| (q * 1e6).round() / 1e6).collect();
    let mut out = serde_json::json!({
        "env": robot.name(),
        "planner": method.name(),
        "seed": seed,
        "samples": settings.samples,
        "ais_iterations": settings.ais_iterations,
        "mujoco": "3.3.7 native",
        "steps": rewards.len(),
        "digest": format!("{:016x}", digest.value()),
        "total_reward": rewards.iter().sum::<f64>(),
        "dt": env.dt(),
        "nq": env.qpos().len(),
        "reward": rewards,
        "qpos": qpos,
    });
    if with_actions {
        out["actions"] = serde_json::json!(actions);
    }
    println!("{out}");
    Ok(())
}

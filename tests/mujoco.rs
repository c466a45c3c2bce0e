//! The Table II robots on native MuJoCo (feature `mujoco`): the model files, rewards against
//! gymnasium's, the exact state copy behind every rollout, and independence of the thread count.
#![cfg(feature = "mujoco")]

use mpopi::disturb::Schedule;
use mpopi::env::mujoco::native::MujocoEnv;
use mpopi::env::mujoco::Robot;
use mpopi::env::Environment;
use mpopi::episode::Episode;
use mpopi::experiment::{run_trial, run_trial_disturbed, with_threads};
use mpopi::{Method, Planner, PlannerSettings};
use serde_json::Value;
use sha2::{Digest, Sha256};

const FIXTURE: &str = include_str!("data/mujoco-gymnasium.json");

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(|x| x.as_f64().expect("number")).collect()
}

#[test]
fn model_files_are_gymnasiums_byte_for_byte() {
    for (robot, sha) in [
        (Robot::HalfCheetah, "11797a5d69e8ac955e89ca6fdd3a0087f1c990094fda401ac51420de1b6c5494"),
        (Robot::Ant, "cd5f83ef0ea35b0969e65d360c5bacd5b74ccaef6b27e4433b5168c605e3e2be"),
    ] {
        let digest = Sha256::digest(robot.model_xml().as_bytes());
        let hex: String = digest.iter().map(|b| format!("{b:02x}")).collect();
        assert_eq!(hex, sha, "{} model file changed", robot.name());
    }
}

/// Replays the fixture's actions and returns the largest |reward − gymnasium's| and
/// |qpos − gymnasium's| over all steps, and the health flags.
fn replay(robot: Robot) -> (f64, f64, Vec<bool>, Vec<bool>) {
    let fixture: Value = serde_json::from_str(FIXTURE).expect("fixture JSON");
    let rec = &fixture[robot.name()];
    let mut env = MujocoEnv::new(robot).expect("model loads");
    let (mut reward_err, mut qpos_err) = (0.0f64, 0.0f64);
    let (mut ours, mut theirs) = (Vec::new(), Vec::new());
    let steps = rec["actions"].as_array().expect("actions");
    assert_eq!(steps.len(), 60);
    for (t, action) in steps.iter().enumerate() {
        let r = env.step(&floats(action));
        reward_err = reward_err.max((r - rec["rewards"][t].as_f64().unwrap()).abs());
        for (a, b) in env.qpos().iter().zip(floats(&rec["qpos"][t])) {
            qpos_err = qpos_err.max((a - b).abs());
        }
        ours.push(env.healthy());
        theirs.push(rec["healthy"][t].as_bool().unwrap());
    }
    (reward_err, qpos_err, ours, theirs)
}

#[test]
fn half_cheetah_rewards_and_qpos_match_gymnasium() {
    let (reward_err, qpos_err, _, _) = replay(Robot::HalfCheetah);
    assert!(reward_err <= 1e-9 && qpos_err <= 1e-9, "reward error {reward_err:e}, qpos error {qpos_err:e}");
}

#[test]
fn ant_rewards_qpos_and_health_match_gymnasium() {
    let (reward_err, qpos_err, ours, theirs) = replay(Robot::Ant);
    assert!(reward_err <= 1e-9 && qpos_err <= 1e-9, "reward error {reward_err:e}, qpos error {qpos_err:e}");
    assert_eq!(ours, theirs);
    assert!(theirs.contains(&false), "the fixture covers unhealthy steps");
}

/// A rollout of a control sequence predicts the real steps of the same controls to the bit: it
/// starts from an exact copy of the simulator (warm start included), mid-episode.
#[test]
fn a_rollout_predicts_the_real_run_to_the_bit() {
    for robot in Robot::ALL {
        let m = robot.action_dim();
        let mut env = MujocoEnv::new(robot).unwrap();
        for t in 0..7 {
            let a: Vec<f64> = (0..m).map(|j| (0.7 * t as f64 + j as f64).sin()).collect();
            env.step(&a);
        }
        let horizon = 12;
        let controls: Vec<f64> = (0..2 * horizon * m).map(|i| (0.37 * i as f64).cos()).collect();
        let mut costs = [0.0; 2];
        let mut traces = Vec::new();
        env.rollout(&controls, horizon, &mut costs, Some(&mut traces));
        for (k, &cost) in costs.iter().enumerate() {
            let mut real = env.clone();
            let (mut total, mut trace) = (0.0, Vec::new());
            for t in 0..horizon {
                total -= real.step(&controls[(k * horizon + t) * m..(k * horizon + t + 1) * m]);
                real.trace(&mut trace);
            }
            assert_eq!(cost.to_bits(), total.to_bits(), "{} sample {k}", robot.name());
            assert_eq!(&traces[k * horizon * 3..(k + 1) * horizon * 3], &trace[..]);
        }
        assert_eq!(costs, {
            let mut again = [0.0; 2];
            env.rollout(&controls, horizon, &mut again, None);
            again
        });
    }
}

/// The sample card's split: each recorded sample's terms (forward speed, Ant's healthy bonus,
/// control) add up to the cost the planner weighted, and a step with terms is the step's bits.
#[test]
fn every_sample_cost_is_the_sum_of_its_terms() {
    for robot in Robot::ALL {
        let env = MujocoEnv::new(robot).unwrap();
        assert_eq!(env.cost_terms().len(), if robot == Robot::Ant { 3 } else { 2 });
        let mut settings = PlannerSettings::mujoco(Method::Ce, robot.action_dim());
        (settings.samples, settings.ais_iterations, settings.horizon) = (12, 2, 8);
        let mut planner = Planner::new(&env, settings, 3).unwrap();
        planner.set_recording(true);
        let action = planner.plan(&env).to_vec();
        let rec = planner.record().unwrap();
        for (i, it) in rec.iterations.iter().enumerate() {
            for (k, &cost) in it.costs.iter().enumerate() {
                let t = rec.sample_terms(&env, i, k).unwrap();
                assert_eq!(t.rollout_cost.to_bits(), cost.to_bits(), "{} ℓ {i} sample {k}", robot.name());
                let sum: f64 = t.terms.iter().sum();
                assert!((sum - cost).abs() <= 1e-9 * cost.abs().max(1.0), "{sum} vs {cost}");
            }
        }
        let (mut a, mut b) = (env.clone(), env.clone());
        let mut terms = vec![0.0; env.cost_terms().len()];
        assert_eq!(a.step(&action).to_bits(), b.step_terms(&action, &mut terms).to_bits());
        assert_eq!(a.qpos(), b.qpos());
    }
}

/// A push (`STEP:kick:VALUE`) changes the robot's velocities as documented, and a pushed run
/// replays to the bit and differs from the unpushed one.
#[test]
fn a_push_shoves_the_robot_and_a_pushed_run_replays() {
    for robot in Robot::ALL {
        let mut env = MujocoEnv::new(robot).unwrap();
        let before = env.qvel().to_vec();
        env.kick(3.0);
        let moved: Vec<(usize, f64)> = env
            .qvel()
            .iter()
            .zip(&before)
            .enumerate()
            .filter(|(_, (a, b))| a != b)
            .map(|(i, (a, b))| (i, a - b))
            .collect();
        assert_eq!(moved, robot.kick(3.0).to_vec(), "{}", robot.name());
        let env = MujocoEnv::new(robot).unwrap().with_max_steps(4);
        let mut settings = PlannerSettings::mujoco(Method::Mppi, robot.action_dim());
        (settings.samples, settings.horizon) = (16, 6);
        let push = Schedule::parse("2:kick:3").unwrap();
        let pushed = run_trial_disturbed(&env, &settings, 5, 0, &push).unwrap();
        let again = run_trial_disturbed(&env, &settings, 5, 0, &push).unwrap();
        let calm = run_trial(&env, &settings, 5, 0).unwrap();
        assert_eq!(pushed.digest, again.digest);
        assert_ne!(pushed.digest, calm.digest, "{}: the push changed the run", robot.name());
    }
}

/// The planner's steps and a whole short trial give the same bits on 1 and 2 threads.
#[test]
fn results_do_not_depend_on_the_thread_count() {
    for (robot, method, k, l) in [(Robot::HalfCheetah, Method::Ce, 50, 3), (Robot::Ant, Method::Mppi, 70, 1)] {
        let env = MujocoEnv::new(robot).unwrap().with_max_steps(3);
        let mut settings = PlannerSettings::mujoco(method, robot.action_dim());
        settings.samples = k;
        settings.ais_iterations = l;
        settings.horizon = 10;
        let one = with_threads(1, || run_trial(&env, &settings, 7, 0).unwrap());
        let two = with_threads(2, || run_trial(&env, &settings, 7, 0).unwrap());
        assert_eq!(one.digest, two.digest, "{}", robot.name());
        assert_eq!(one.total_reward.to_bits(), two.total_reward.to_bits());
        let mut p = Planner::new(&env, settings.clone(), 3).unwrap();
        let a1 = with_threads(1, || p.plan(&env).to_vec());
        let mut q = Planner::new(&env, settings, 3).unwrap();
        let a2 = with_threads(2, || q.plan(&env).to_vec());
        assert_eq!(a1, a2);
    }
}

/// The episode cap is the only difference between Table II's 250- and 251-step sweeps, and the
/// planner never reads it: a run capped at n + 1 steps takes, in its first n, the very actions and
/// rewards (digest and total to the bit) of the same seed's run capped at n, so a 251-step total
/// is the 250-step total plus one step's reward.
#[test]
fn a_longer_cap_changes_nothing_before_the_shorter_one_ends() {
    for (robot, method, k, l) in [(Robot::HalfCheetah, Method::Ce, 20, 3), (Robot::Ant, Method::Mppi, 30, 1)] {
        let mut settings = PlannerSettings::mujoco(method, robot.action_dim());
        (settings.samples, settings.ais_iterations, settings.horizon) = (k, l, 8);
        let short = run_trial(&MujocoEnv::new(robot).unwrap().with_max_steps(4), &settings, 3, 0).unwrap();
        let longer = MujocoEnv::new(robot).unwrap().with_max_steps(5);
        let mut run = Episode::new(&longer, settings, short.seed, Schedule::none()).unwrap();
        for _ in 0..4 {
            run.step().unwrap();
        }
        assert_eq!(run.digest.value(), short.digest, "{}: the first 4 steps", robot.name());
        assert_eq!(run.total_reward.to_bits(), short.total_reward.to_bits());
        assert!(!run.env.done(), "{}: a fifth step to take", robot.name());
        let last = run.step().unwrap();
        assert!(run.env.done() && last.is_finite() && last != 0.0);
        assert_eq!(run.total_reward, short.total_reward + last);
    }
}

#[test]
fn an_episode_is_250_steps_and_reports_its_distance() {
    let mut env = MujocoEnv::new(Robot::HalfCheetah).unwrap();
    let mut steps = 0;
    while !env.done() {
        env.step(&[0.3, -0.2, 0.1, 0.0, 0.5, -0.4]);
        steps += 1;
    }
    assert_eq!(steps, 250);
    let metrics = env.metrics();
    let distance = metrics.iter().find(|m| m.name == "forward_distance").unwrap().value.unwrap();
    assert!(distance.is_finite() && distance != 0.0);
    env.reset(5);
    assert!(!env.done());
    assert_eq!(env.qpos()[0], 0.0);
}

/// `mpopi rollout` replays gymnasium's action sequence and prints its rewards, qpos, qvel and
/// (Ant) health step by step.
#[test]
fn the_rollout_command_replays_gymnasiums_actions() {
    let fixture: Value = serde_json::from_str(FIXTURE).expect("fixture JSON");
    for robot in Robot::ALL {
        let rec = &fixture[robot.name()];
        let path = std::env::temp_dir().join(format!("mpopi-mujoco-{}-{}.json", std::process::id(), robot.name()));
        std::fs::write(&path, rec["actions"].to_string()).unwrap();
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_mpopi"))
            .args(["rollout", "--env", robot.name(), "--json", "--actions"])
            .arg(&path)
            .output()
            .expect("mpopi runs");
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let lines: Vec<Value> =
            String::from_utf8(out.stdout).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
        assert_eq!(lines.len(), 60);
        for (t, line) in lines.iter().enumerate() {
            assert_eq!(line["step"], t + 1);
            assert!((line["reward"].as_f64().unwrap() - rec["rewards"][t].as_f64().unwrap()).abs() <= 1e-9);
            for key in ["qpos", "qvel"] {
                for (a, b) in floats(&line[key]).iter().zip(floats(&rec[key][t])) {
                    assert!((a - b).abs() <= 1e-9, "{} step {} {key}: {a} vs {b}", robot.name(), t + 1);
                }
            }
            match robot {
                Robot::Ant => assert_eq!(line["healthy"], rec["healthy"][t]),
                Robot::HalfCheetah => assert!(line.get("healthy").is_none()),
            }
        }
    }
}

#[test]
fn the_rollout_command_refuses_a_wrong_length_and_a_missing_file() {
    let path = std::env::temp_dir().join(format!("mpopi-mujoco-{}-short.json", std::process::id()));
    std::fs::write(&path, "[[0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7]]").unwrap();
    for (args, expected) in [
        (vec!["--env", "half-cheetah", "--actions", path.to_str().unwrap()], "got 7 action values, expected 6"),
        (vec!["--env", "ant", "--actions", "/no/such/actions.json"], "cannot read actions file"),
    ] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_mpopi")).arg("rollout").args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&out.stderr).contains(expected));
    }
}

/// The Table II presets hold the paper's cells: MPPI K = 250…3000 and CE's (K, L) at each.
#[test]
fn table_ii_presets_hold_the_papers_cells() {
    use mpopi::sweep::{preset, Selection};
    for (name, env) in [("table2-half-cheetah", "half-cheetah"), ("table2-ant", "ant")] {
        let cells = preset(name).unwrap().cells(&Selection::default()).unwrap();
        let of = |planner: &str| {
            cells
                .iter()
                .filter(|c| c.settings.method.name() == planner)
                .map(|c| (c.settings.samples, c.settings.ais_iterations))
                .collect::<Vec<_>>()
        };
        assert_eq!(of("mppi"), [(250, 1), (500, 1), (1000, 1), (1500, 1), (3000, 1)]);
        assert_eq!(of("ce"), [(50, 5), (100, 5), (125, 8), (150, 10), (200, 15)]);
        for c in &cells {
            let s = &c.settings;
            assert_eq!((c.world.name(), c.world.max_steps(), c.trials), (env, 250, 10));
            assert_eq!((s.horizon, s.lambda, s.alpha, s.elite_fraction), (50, 1.0, 1.0, 0.2));
            assert!(
                s.action_std.iter().all(|&v| v == 0.5) && s.action_std.len() == Robot::parse(env).unwrap().action_dim()
            );
            assert_eq!(s.cov_estimator, mpopi::covariance::CovEstimator::Ss);
        }
    }
}

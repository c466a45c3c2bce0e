//! The committed results replay: trial lines under `results/` rerun to the digest they record,
//! so the tables and plots built from them describe what this code does. A sample keeps the test
//! short: a spread of the lines of every sweep of a cheap world (MountainCar, CartPole, the 2-D
//! lesson), and each car sweep's cheapest trial.
#![cfg(not(target_arch = "wasm32"))]

use mpopi::disturb::Schedule;
use mpopi::experiment::{run_trial_disturbed, TrialResult};
use mpopi::world::{World, WorldOptions};
use mpopi::PlannerSettings;
use serde_json::Value;
use std::path::Path;

/// Lines of a cheap world replayed per sweep (spread evenly over the file), and car lines per sweep
/// (the cheapest by recorded wall time, if under `CAR_SECONDS` each; a car trial replays in
/// 4–10 s, so one per folder: every method's car digests are checked by `tests/digest.rs`).
const CHEAP_LINES: usize = 150;
const CAR_LINES: usize = 1;
const CAR_SECONDS: f64 = 15.0;

/// The trial lines of every sweep folder's `.jsonl` files (lines that record their settings).
fn sweeps() -> Vec<(String, Vec<Value>)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("results");
    let mut out = Vec::new();
    for dir in std::fs::read_dir(&root).expect("results/ exists") {
        let dir = dir.unwrap().path();
        let mut files: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|f| f.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "jsonl"))
            .collect();
        files.sort();
        let mut lines = Vec::new();
        for f in files {
            for line in std::fs::read_to_string(&f).unwrap().lines() {
                let v: Value = serde_json::from_str(line).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
                if v["type"] == "trial" && v.get("settings").is_some() {
                    lines.push(v);
                }
            }
        }
        if !lines.is_empty() {
            out.push((dir.file_name().unwrap().to_string_lossy().into_owned(), lines));
        }
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

/// Reruns one trial line: its world, cap, distance mode, pushes, settings and seed, built by the
/// registry as `mpopi sweep` builds it. A line of an older version of its world fails with that
/// cause named, before any digest is compared.
fn replay(line: &Value) -> TrialResult {
    let env = line["env"].as_str().unwrap();
    let written = line["world_version"].as_u64().unwrap_or(1);
    let now = mpopi::world::info(env).unwrap().version;
    assert_eq!(
        written,
        u64::from(now),
        "{} trial {}: written by {env} version {written}, and the code is at version {now}: the world's \
         dynamics, reward or episode rules changed since, so this line and its sweep are stale (rerun the sweep)",
        line["cell"],
        line["trial"]
    );
    let settings: PlannerSettings = serde_json::from_value(line["settings"].clone()).expect("settings parse");
    let seed = line["seed"].as_u64().unwrap();
    let schedule = Schedule::parse(line["disturb"].as_str().unwrap_or("")).unwrap();
    let env = line["env"].as_str().unwrap();
    let info = mpopi::world::info(env).unwrap();
    let options = WorldOptions {
        cars: info.cars.and(line["cars"].as_u64().map(|c| c as usize)),
        max_steps: info.max_steps_settable.then(|| line["max_steps"].as_u64().unwrap() as usize),
        distance: line["distance"].as_str().map(String::from),
        rocks: line["rocks"].as_str().map(|t| mpopi::world::parse_rocks(t).unwrap()),
    };
    let world: World = World::build(env, &options).unwrap_or_else(|e| panic!("{env}: {e}"));
    mpopi::experiment::with_threads(2, || run_trial_disturbed(&world, &settings, seed, 0, &schedule).unwrap())
}

/// Whether a line is of a MuJoCo world (replayed only with the `mujoco` feature, one line per
/// sweep: a trial takes about a minute).
fn is_mujoco(line: &Value) -> bool {
    mpopi::world::info(line["env"].as_str().unwrap()).unwrap().needs_mujoco
}

#[cfg(feature = "mujoco")]
/// The cheapest committed MuJoCo line of all replays to its digest (by recorded wall time: a
/// HalfCheetah trial at 250 samples, about a minute and a half here); an Ant trial costs 7× as
/// much, so Ant's physics is checked by the gymnasium fixture in `tests/mujoco.rs`, not by
/// replaying a whole committed trial.
#[test]
fn committed_mujoco_lines_replay_to_their_digests() {
    let lines: Vec<(String, Value)> = sweeps()
        .into_iter()
        .filter(|(_, lines)| is_mujoco(&lines[0]))
        .flat_map(|(sweep, lines)| lines.into_iter().map(move |l| (sweep.clone(), l)))
        .collect();
    let (sweep, line) = lines
        .iter()
        .min_by(|a, b| a.1["wall_seconds"].as_f64().unwrap().total_cmp(&b.1["wall_seconds"].as_f64().unwrap()))
        .expect("no MuJoCo sweep under results/");
    let got = format!("{:016x}", replay(line).digest);
    assert_eq!(got, line["digest"].as_str().unwrap(), "{sweep}: {} trial {}", line["cell"], line["trial"]);
}

#[test]
fn committed_trial_lines_replay_to_their_digests() {
    let mut checked = 0;
    let mut wrong = Vec::new();
    for (sweep, lines) in sweeps() {
        // A folder may hold several worlds (results/scenarios/): each line is sampled by its own.
        let on_track =
            |l: &Value| mpopi::world::info(l["env"].as_str().unwrap()).unwrap().view == mpopi::world::View::Track;
        let cheap_world: Vec<&Value> = lines.iter().filter(|l| !on_track(l) && !is_mujoco(l)).collect();
        let mut sample: Vec<&Value> =
            cheap_world.iter().step_by(cheap_world.len().div_ceil(CHEAP_LINES).max(1)).copied().collect();
        // Car lines: the cheapest by recorded wall time, or, for lines that record none (`mpopi run
        // --json`, the scenarios), the fewest steps.
        let mut cars: Vec<&Value> = lines
            .iter()
            .filter(|l| on_track(l) && l["wall_seconds"].as_f64().is_none_or(|s| s < CAR_SECONDS))
            .collect();
        let cost =
            |l: &Value| l["wall_seconds"].as_f64().unwrap_or(l["steps"].as_f64().unwrap_or(f64::INFINITY) * 1e-3);
        cars.sort_by(|a, b| cost(a).total_cmp(&cost(b)));
        cars.truncate(CAR_LINES);
        sample.extend(cars);
        for line in sample {
            let r = replay(line);
            checked += 1;
            let got = format!("{:016x}", r.digest);
            if got != line["digest"].as_str().unwrap() {
                wrong.push(format!(
                    "{sweep}: {} trial {} recorded {} but replays to {got}",
                    line["cell"], line["trial"], line["digest"]
                ));
            }
        }
    }
    assert!(checked >= CHEAP_LINES, "only {checked} lines found under results/");
    assert!(wrong.is_empty(), "{} of {checked} committed lines do not replay:\n{}", wrong.len(), wrong.join("\n"));
}

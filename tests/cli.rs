//! The command line: clear errors with a non-zero exit, JSON lines with the documented fields,
//! and results independent of the thread count. Native only (it runs the `mpopi` binary).
#![cfg(not(target_arch = "wasm32"))]

use std::process::Command;

fn mpopi(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_mpopi")).args(args).output().expect("mpopi runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

#[test]
fn bad_input_gets_a_clear_error_and_a_non_zero_exit() {
    let cases: [(&[&str], &str); 11] = [
        (&["run", "--env", "mountain-car", "--planner", "ce", "--samples", "0"], "invalid samples: got 0"),
        (&["run", "--env", "mountain-car", "--planner", "ce", "--lambda", "-1"], "invalid lambda: got -1"),
        (
            &["run", "--env", "mountain-car", "--planner", "ce", "--samples", "ten"],
            "invalid value 'ten' for '--samples <K>': 'ten' is not a valid number",
        ),
        (&["run", "--env", "mountain-car", "--planner", "nope"], "unknown planner 'nope'"),
        (
            &["run", "--env", "moon", "--planner", "ce"],
            "invalid env: got \"moon\", expected one of: car-racing, mountain-car, cart-pole, half-cheetah, ant, valley",
        ),
        (&["run", "--env", "car-racing", "--cars", "7", "--planner", "ce"], "between 1 and 6"),
        (
            &["run", "--env", "mountain-car", "--planner", "ce", "--frobnicate", "1"],
            "unexpected argument '--frobnicate' found",
        ),
        (&["run", "--env", "car-racing", "--planner", "ce", "--max-steps", "0"], "invalid max_steps: got 0"),
        (
            &["run", "--env", "car-racing", "--planner", "ce", "--distance", "fuzzy"],
            "invalid distance: got \"fuzzy\", expected exact or coarse",
        ),
        (
            &["run", "--env", "mountain-car", "--planner", "ce", "--distance", "coarse"],
            "invalid distance: it applies to car-racing only, not mountain-car",
        ),
        (&["sweep", "--preset", "fig9"], "unknown preset 'fig9' (expected one of: smoke, fig2-mountain-car"),
    ];
    for (args, expected) in cases {
        let (code, out, err) = mpopi(args);
        assert!(out.is_empty(), "{args:?} printed {out:?} before failing");
        assert_eq!(code, 2, "{args:?} exited {code}");
        assert!(err.contains(expected), "{args:?}: stderr {err:?} lacks {expected:?}");
    }
}

#[test]
fn json_lines_carry_trials_and_a_summary() {
    let args = [
        "run",
        "--env",
        "mountain-car",
        "--planner",
        "ce",
        "--samples",
        "20",
        "--iterations",
        "2",
        "--trials",
        "4",
        "--seed",
        "3",
        "--json",
    ];
    let (code, out, err) = mpopi(&args);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<serde_json::Value> =
        out.lines().map(|l| serde_json::from_str(l).expect("each line is JSON")).collect();
    assert_eq!(lines.len(), 5);
    for (i, t) in lines[..4].iter().enumerate() {
        assert_eq!(t["type"], "trial");
        assert_eq!(t["trial"], i);
        assert_eq!(t["seed"], 3 + i as u64);
        assert_eq!(t["planner"], "ce");
        for f in ["total_reward", "steps", "reward_per_step", "success", "digest", "steps_to_goal", "reached_goal"] {
            assert!(!t[f].is_null(), "trial field {f} missing: {t}");
        }
        // The line names its world and full settings, so it replays on its own.
        assert_eq!(t["env"], "mountain-car");
        let settings: mpopi::PlannerSettings = serde_json::from_value(t["settings"].clone()).expect("settings parse");
        assert_eq!((settings.method, settings.samples, settings.ais_iterations), (mpopi::Method::Ce, 20, 2));
    }
    let s = &lines[4];
    assert_eq!(s["type"], "summary");
    assert_eq!(s["trials"], 4);
    assert_eq!(s["effective_samples"], 40);
    let steps = &s["steps"];
    assert!(steps["ci95_low"].as_f64().unwrap() <= steps["mean"].as_f64().unwrap());
    assert!(steps["median_ci95_low"].as_f64().unwrap() <= steps["median"].as_f64().unwrap());
    // One thread or two: the same runs, digest for digest.
    let (_, one, _) = mpopi(&[&args[..], &["--threads", "1"]].concat());
    let digests = |o: &str| {
        o.lines()
            .filter(|l| l.contains("\"trial\""))
            .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap()["digest"].clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(digests(&out), digests(&one));
}

#[test]
fn human_output_is_a_table_with_a_summary() {
    let (code, out, err) =
        mpopi(&["run", "--env", "mountain-car", "--planner", "mppi", "--samples", "40", "--trials", "3"]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert!(lines[0].starts_with("MPPI  K = 40  L = 1"), "{}", lines[0]);
    assert!(lines[1].contains("total_reward") && lines[1].contains("steps_to_goal"));
    for label in ["mean", "std", "ci95", "median", "med95"] {
        assert!(lines.iter().any(|l| l.trim_start().starts_with(label)), "no {label} row");
    }
    let widths: Vec<usize> = lines[1..5].iter().map(|l| l.chars().count()).collect();
    assert!(widths.windows(2).all(|w| w[0] == w[1]), "rows are aligned: {widths:?}");
}

#[test]
fn settings_beyond_the_native_limits_are_refused_before_anything_runs() {
    let (code, _, err) = mpopi(&[
        "run",
        "--env",
        "car-racing",
        "--cars",
        "6",
        "--planner",
        "ce",
        "--samples",
        "100000",
        "--horizon",
        "1000",
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("invalid samples: got 100000 (the planner would hold ≈") && err.contains("fit in 8.0 GiB"),
        "{err}"
    );
    let (code, _, err) = mpopi(&[
        "run",
        "--env",
        "car-racing",
        "--cars",
        "6",
        "--planner",
        "cma",
        "--horizon",
        "1000",
        "--iterations",
        "3",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("invalid horizon: got 1000 (one control step would take ≈"), "{err}");
}

#[test]
fn a_disturbance_schedule_changes_the_run_and_replays() {
    let base = [
        "run",
        "--env",
        "car-racing",
        "--cars",
        "1",
        "--planner",
        "mppi",
        "--samples",
        "64",
        "--trials",
        "1",
        "--seed",
        "2",
        "--max-steps",
        "10",
        "--json",
    ];
    let digest = |extra: &[&str]| {
        let args: Vec<&str> = base.iter().copied().chain(extra.iter().copied()).collect();
        let (code, out, err) = mpopi(&args);
        assert_eq!(code, 0, "{err}");
        let t: serde_json::Value = serde_json::from_str(out.lines().next().unwrap()).unwrap();
        let s: serde_json::Value = serde_json::from_str(out.lines().nth(1).unwrap()).unwrap();
        (t["digest"].as_str().unwrap().to_string(), s["disturb"].clone())
    };
    let (plain, none) = digest(&[]);
    assert!(none.is_null());
    let (pushed, schedule) = digest(&["--disturb", "4:kick:3.0"]);
    assert_eq!(schedule, "4:kick:3");
    assert_ne!(pushed, plain);
    assert_eq!(digest(&["--disturb", "4:kick:3"]).0, pushed);
    let (code, _, err) = mpopi(&["run", "--env", "mountain-car", "--planner", "ce", "--disturb", "4:shove:1"]);
    assert_eq!(code, 2);
    assert!(err.contains("invalid disturb: got \"4:shove:1\""), "{err}");
    // A parameter changed mid-run is part of the schedule: it changes the run and replays, and a
    // change the planner would refuse there is refused before anything runs.
    let (changed, schedule) = digest(&["--disturb", "5:set:lambda=500,5:set:samples=32"]);
    assert_eq!(schedule, "5:set:lambda=500,5:set:samples=32");
    assert_ne!(changed, plain);
    assert_eq!(digest(&["--disturb", "5:set:lambda=500,5:set:samples=32"]).0, changed);
    let (code, _, err) =
        mpopi(&["run", "--env", "mountain-car", "--planner", "mppi", "--disturb", "3:set:ais_iterations=4"]);
    assert_eq!(code, 2);
    assert!(err.contains("invalid disturb: got \"3:set:ais_iterations=4\""), "{err}");
}

#[test]
fn every_command_has_help_with_its_flags_and_defaults() {
    let (code, out, _) = mpopi(&["run", "--help"]);
    assert_eq!(code, 0);
    for needle in [
        "--samples <K>",
        "[default: car-racing 150, mountain-car 20, cart-pole 20, half-cheetah 50 (MPPI 250), ant 50 (MPPI 250), valley 40 (MPPI 200)]",
        "--trials <N>",
        "[default: 10]",
        "--cov-estimator <NAME>",
        "valley",
    ] {
        assert!(out.contains(needle), "run --help lacks {needle:?}:\n{out}");
    }
    // Every planner parameter of the core's table is a flag, with the table's words.
    for p in mpopi::settings::PARAMS {
        assert!(out.contains(p.flag), "run --help lacks {}", p.flag);
        assert!(out.contains(p.help), "run --help lacks the help of {}: {}", p.flag, p.help);
        // The symbol leads its line as the paper writes it (λ, not Λ).
        if !p.symbol.is_empty() {
            let lead = format!("{}, {}", p.symbol, p.label);
            assert!(out.contains(&lead), "run --help lacks {lead:?}");
        }
    }
    let (code, out, _) = mpopi(&["sweep", "--help"]);
    assert_eq!(code, 0);
    for needle in ["--preset <NAME>", "--shard <I/N>", "--print-spec", "trial-major"] {
        assert!(out.contains(needle), "sweep --help lacks {needle:?}:\n{out}");
    }
    let (code, out, _) = mpopi(&["completions", "bash"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("complete") && out.contains("--shard") && out.contains("--max-steps"),
        "bash completions name the flags"
    );
}

#[test]
fn sigma_takes_one_value_one_per_channel_or_a_pair_per_car() {
    let digest = |sigma: &str| {
        let (code, out, err) = mpopi(&[
            "run",
            "--env",
            "car-racing",
            "--cars",
            "2",
            "--planner",
            "mppi",
            "--samples",
            "32",
            "--trials",
            "1",
            "--max-steps",
            "5",
            "--sigma",
            sigma,
            "--json",
        ]);
        assert_eq!(code, 0, "--sigma {sigma}: {err}");
        serde_json::from_str::<serde_json::Value>(out.lines().next().unwrap()).unwrap()["digest"].clone()
    };
    assert_eq!(digest("0.25,0.31622776601683794"), digest("0.25,0.31622776601683794,0.25,0.31622776601683794"));
    assert_ne!(digest("0.3"), digest("0.25,0.31622776601683794"));
    let (code, _, err) = mpopi(&["run", "--env", "car-racing", "--planner", "mppi", "--sigma", "0.1,x"]);
    assert_eq!(code, 2);
    assert!(err.contains("invalid value '0.1,x' for '--sigma <S[,S...]>': 'x' is not a valid number"), "{err}");
    let (code, _, err) =
        mpopi(&["run", "--env", "car-racing", "--cars", "2", "--planner", "mppi", "--sigma", "0.1,0.2,0.3"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--sigma: got 3 values, expected 1 value, 2 (one per car's steering, pedal, for every car) or 4"),
        "{err}"
    );
}

/// Writes `text` to a fresh file in the system's temporary folder and returns its path.
fn temp_file(name: &str, text: &str) -> String {
    let path = std::env::temp_dir().join(format!("mpopi-cli-{}-{name}", std::process::id()));
    std::fs::write(&path, text).expect("temp file");
    path.to_string_lossy().into()
}

#[test]
fn rollout_prints_the_state_after_every_step() {
    let file = temp_file("mc.json", "[[1.0], [-0.5], [0.25]]");
    let (code, out, err) = mpopi(&["rollout", "--env", "mountain-car", "--seed", "3", "--actions", &file, "--json"]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<serde_json::Value> = out.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 3);
    // The same actions stepped through the library give the same bits.
    use mpopi::env::mountain_car::MountainCar;
    use mpopi::env::Environment;
    let mut env = MountainCar::new();
    env.reset(3);
    for (line, a) in lines.iter().zip([1.0, -0.5, 0.25]) {
        let r = env.step(&[a]);
        assert_eq!(line["reward"].as_f64().unwrap().to_bits(), r.to_bits());
        assert_eq!(line["position"].as_f64().unwrap().to_bits(), env.position.to_bits());
        assert_eq!(line["velocity"].as_f64().unwrap().to_bits(), env.velocity.to_bits());
    }
    let file = temp_file("car.json", "[[0.5, 0.1], [0.5, -0.1]]");
    let (code, _, err) = mpopi(&["rollout", "--env", "car-racing", "--cars", "2", "--actions", &file]);
    assert_eq!(code, 2);
    assert!(err.contains("got 2 action values, expected 4 for car-racing"), "two cars take four values: {err}");
    let file = temp_file("car2.json", "[[0.5, 0.1, 0.2, 0.0]]");
    let (code, out, _) = mpopi(&["rollout", "--env", "car-racing", "--cars", "2", "--actions", &file, "--json"]);
    assert_eq!(code, 0);
    let line: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert_eq!(line["cars"].as_array().unwrap().len(), 2);
}

#[test]
fn rollout_refuses_bad_action_files_with_a_clear_message() {
    let cases = [
        ("[[0.1, 0.2]]", "step 1: got 2 action values, expected 1 for mountain-car"),
        ("[[0.1], [\"x\"]]", "step 2, channel 0: \"x\" is not a finite number"),
        ("[[NaN]]", "expected a JSON array of per-step action arrays"),
        ("[[1e999]]", "expected a JSON array of per-step action arrays"),
        ("[[0.1], [1.5]]", "step 2, channel 0: 1.5 is outside the action box [-1, 1]"),
        ("{\"a\": 1}", "expected a JSON array of per-step action arrays"),
        ("[]", "the list is empty, nothing to replay"),
    ];
    for (i, (text, expected)) in cases.into_iter().enumerate() {
        let file = temp_file(&format!("bad{i}.json"), text);
        let (code, out, err) = mpopi(&["rollout", "--env", "mountain-car", "--actions", &file]);
        assert_eq!((code, out.as_str()), (2, ""), "{text}");
        assert!(err.contains(expected), "{text}: stderr {err:?} lacks {expected:?}");
    }
    let (code, _, err) = mpopi(&["rollout", "--env", "mountain-car", "--actions", "/no/such/file.json"]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot read actions file /no/such/file.json"), "{err}");
}

/// Built without the `mujoco` feature, the MuJoCo worlds say how to get them and exit 2.
#[cfg(not(feature = "mujoco"))]
#[test]
fn mujoco_worlds_without_the_feature_say_how_to_build_them() {
    for args in [
        &["run", "--env", "half-cheetah", "--planner", "ce"][..],
        &["rollout", "--env", "ant", "--actions", "-"][..],
        &["sweep", "--preset", "table2-ant", "--out", "/tmp/mpopi-no-mujoco"][..],
    ] {
        let (code, out, err) = mpopi(args);
        assert_eq!((code, out.as_str()), (2, ""), "{args:?}");
        assert!(err.contains("built without MuJoCo") && err.contains("--features mujoco"), "{args:?}: {err}");
    }
}

/// HalfCheetah takes one σ or six; a pair or a triple is refused with its channels named.
#[cfg(feature = "mujoco")]
#[test]
fn robot_sigma_names_the_layout() {
    for sigma in ["0.5,0.5", "0.3,0.1,0.2"] {
        let (code, _, err) = mpopi(&["run", "--env", "half-cheetah", "--planner", "mppi", "--sigma", sigma]);
        assert_eq!(code, 2, "--sigma {sigma}");
        assert!(err.contains("expected 1 value or 6 (one per channel: back thigh, back shin"), "{sigma}: {err}");
    }
}

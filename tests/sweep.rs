//! Sweeps: presets build the paper's grids, jobs run trial-major and shards partition them, the
//! lines carry the full settings, reruns resume, and a sweep's trials are `mpopi run`'s trials.
//! Native only (files, threads and the `mpopi` binary).
#![cfg(not(target_arch = "wasm32"))]

use mpopi::sweep::{self, jobs, preset, CellSpec, Job, Selection, Shard, Spec};
use serde_json::Value;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

fn mpopi(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_mpopi")).args(args).output().expect("mpopi runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mpopi-sweep-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn lines(dir: &Path) -> Vec<Value> {
    sweep::jsonl_files(dir)
        .unwrap()
        .iter()
        .flat_map(|f| {
            std::fs::read_to_string(f)
                .unwrap()
                .lines()
                .map(|l| serde_json::from_str::<Value>(l).unwrap())
                .collect::<Vec<_>>()
        })
        .collect()
}

/// (cell, seed, digest) of every line: equal sets mean the same trials with the same runs.
fn trial_set(dir: &Path) -> BTreeSet<(String, u64, String)> {
    lines(dir)
        .iter()
        .map(|l| {
            (l["cell"].as_str().unwrap().into(), l["seed"].as_u64().unwrap(), l["digest"].as_str().unwrap().into())
        })
        .collect()
}

#[test]
fn presets_build_the_papers_grids() {
    for (name, _) in sweep::PRESETS {
        let spec = preset(name).unwrap();
        let cells = spec.cells(&Selection::default());
        if name.starts_with("table2-") && cfg!(not(feature = "mujoco")) {
            let err = cells.expect_err("MuJoCo cells need the feature");
            assert!(err.contains(sweep::MUJOCO_MISSING), "{name}: {err}");
        } else {
            assert!(cells.is_ok(), "{name} builds");
        }
    }
    let fig2 = preset("fig2-mountain-car").unwrap().cells(&Selection::default()).unwrap();
    assert_eq!(fig2.len(), 54);
    assert!(fig2.iter().all(|c| c.trials == 1000));
    for c in &fig2 {
        let s = &c.settings;
        if s.method.name() == "mppi" {
            assert_eq!(s.ais_iterations, 1);
        } else {
            assert_eq!(s.samples, 20, "MPOPI uses K = 20 in Fig. 2");
        }
        assert!((1..=9).contains(&(s.effective_samples() / 20)) && s.effective_samples() % 20 == 0);
    }
    let table = preset("table1-cars-4").unwrap().cells(&Selection::default()).unwrap();
    let of = |planner: &str| {
        table
            .iter()
            .filter(|c| c.settings.method.name() == planner)
            .map(|c| (c.settings.samples, c.settings.ais_iterations))
            .collect::<Vec<_>>()
    };
    assert_eq!(of("mppi"), [(750, 1), (1125, 1), (1500, 1), (1875, 1), (2250, 1)]);
    assert_eq!(of("ce"), [(375, 2), (375, 3), (375, 4), (375, 5), (375, 6), (150, 5), (150, 10), (150, 15)]);
    assert!(table.iter().all(|c| c.world.cars() == 4 && c.world.max_steps() == 2500 && c.trials == 25));
    let coarse = preset("table1-cars-4-coarse").unwrap().cells(&Selection::default()).unwrap();
    assert_eq!(coarse.len(), table.len());
    for (c, e) in coarse.iter().zip(&table) {
        assert_eq!((c.id.clone(), &c.settings), (format!("{}-coarse", e.id), &e.settings));
        assert_eq!(c.identity()["distance"], "coarse");
        assert!(
            e.identity().get("distance").is_none(),
            "the default (exact) is not named, so older lines keep their identity"
        );
    }
    let cars1 = preset("fig3-cars-1").unwrap().cells(&Selection::default()).unwrap();
    assert!(cars1.iter().all(|c| c.world.cars() == 1));
    assert_eq!(
        cars1.iter().filter(|c| c.settings.method.name() == "cma").count(),
        8,
        "K = 375 × L = 2…6 and K = 150 × 5, 10, 15"
    );
}

#[test]
fn jobs_run_trial_major_and_shards_partition_them() {
    let spec = preset("smoke").unwrap();
    let cells = spec.cells(&Selection::default()).unwrap();
    let all = jobs(&cells, Shard::ALL);
    assert_eq!(all.len(), cells.iter().map(|c| c.trials).sum::<usize>());
    // Trial 0 of every cell comes before any trial 1.
    assert!(all[..cells.len()].iter().enumerate().all(|(i, j)| *j == Job { cell: i, trial: 0 }));
    assert!(all.windows(2).all(|w| w[0].trial <= w[1].trial));
    let mut merged: Vec<Job> = (1..=3).flat_map(|i| jobs(&cells, Shard { index: i, count: 3 })).collect();
    merged.sort_by_key(|j| (j.trial, j.cell));
    assert_eq!(merged, all, "three shards hold every job exactly once");
    assert!(Shard::parse("0/3").is_err() && Shard::parse("4/3").is_err() && Shard::parse("x").is_err());
    assert_eq!(Shard::parse("2/3").unwrap().file_name(), "shard-2-of-3.jsonl");
}

#[test]
fn selection_and_bad_specs() {
    let spec = preset("table1-cars-4").unwrap();
    let sel = Selection { planners: vec!["mppi".into(), "ce".into()], effective: vec![750, 1500], max_trials: Some(3) };
    let ids: Vec<String> = spec.cells(&sel).unwrap().iter().map(|c| format!("{}:{}", c.id, c.trials)).collect();
    assert_eq!(
        ids,
        [
            "cars4-mppi-750x1:3",
            "cars4-mppi-1500x1:3",
            "cars4-ce-375x2:3",
            "cars4-ce-375x4:3",
            "cars4-ce-150x5:3",
            "cars4-ce-150x10:3"
        ]
    );
    let bad = |cells: Vec<CellSpec>| {
        Spec { name: "bad".into(), description: String::new(), seed: 1, trials: 1, cells }
            .cells(&Selection::default())
            .unwrap_err()
    };
    let mc = CellSpec { env: "mountain-car".into(), planner: "ce".into(), ..CellSpec::default() };
    assert!(bad(vec![mc.clone(), mc.clone()]).contains("the name 'mc-ce-20x5' is used twice"));
    assert!(bad(vec![CellSpec { samples: Some(0), ..mc.clone() }]).contains("cell 1 (ce): invalid samples: got 0"));
    assert!(bad(vec![CellSpec { planner: "nope".into(), ..mc.clone() }]).contains("unknown planner 'nope'"));
    assert!(bad(vec![CellSpec { cars: Some(2), ..mc }]).contains("invalid cars: mountain-car has no cars option"));
    assert!(serde_json::from_str::<Spec>(
        r#"{"name":"x","trials":1,"cells":[{"env":"mountain-car","planner":"ce","samplez":3}]}"#
    )
    .unwrap_err()
    .to_string()
    .contains("unknown field `samplez`"));
}

#[test]
fn a_sweep_writes_full_lines_resumes_and_shards_to_the_same_trials() {
    let whole = temp_dir("whole");
    let w = whole.to_str().unwrap();
    let (code, _, err) = mpopi(&["sweep", "--preset", "smoke", "--out", w, "--threads", "2"]);
    assert_eq!(code, 0, "{err}");
    let first = lines(&whole);
    assert_eq!(first.len(), 22);
    for l in &first {
        assert_eq!(l["type"], "trial");
        assert_eq!(l["sweep"], "smoke");
        assert_eq!(l["version"], env!("CARGO_PKG_VERSION"));
        for f in [
            "cell",
            "env",
            "cars",
            "max_steps",
            "settings",
            "disturb",
            "planner",
            "samples",
            "ais_iterations",
            "effective_samples",
            "seed",
            "digest",
            "steps",
            "success",
            "wall_seconds",
        ] {
            assert!(!l[f].is_null(), "line lacks {f}: {l}");
        }
        assert_eq!(l["settings"]["samples"], l["samples"]);
    }
    // A rerun finds every trial done.
    let (code, _, err) = mpopi(&["sweep", "--preset", "smoke", "--out", w]);
    assert_eq!(code, 0);
    assert!(err.contains("0 trials to run, 22 already in"), "{err}");
    assert_eq!(lines(&whole).len(), 22);
    // A killed run: the last line is cut in half. The rerun drops the half line and redoes that trial.
    let file = whole.join("trials.jsonl");
    let text = std::fs::read_to_string(&file).unwrap();
    let cut = text.trim_end().rfind('\n').unwrap() + 40;
    std::fs::write(&file, &text[..cut]).unwrap();
    let (code, _, err) = mpopi(&["sweep", "--preset", "smoke", "--out", w]);
    assert_eq!(code, 0);
    assert!(err.contains("1 trials to run, 21 already in") && err.contains("(1 unreadable lines ignored)"), "{err}");
    assert_eq!(
        trial_set(&whole),
        first
            .iter()
            .map(|l| (
                l["cell"].as_str().unwrap().into(),
                l["seed"].as_u64().unwrap(),
                l["digest"].as_str().unwrap().into()
            ))
            .collect()
    );
    assert_eq!(std::fs::read_to_string(&file).unwrap().lines().count(), 22);
    // Three shards, one thread each, hold the same trials with the same digests.
    let sharded = temp_dir("sharded");
    for i in 1..=3 {
        let (code, _, err) = mpopi(&[
            "sweep",
            "--preset",
            "smoke",
            "--out",
            sharded.to_str().unwrap(),
            "--shard",
            &format!("{i}/3"),
            "--threads",
            "1",
            "--quiet",
        ]);
        assert_eq!(code, 0, "{err}");
    }
    assert_eq!(sweep::jsonl_files(&sharded).unwrap().len(), 3);
    assert_eq!(trial_set(&sharded), trial_set(&whole));
    // `mpopi report` of the three shards is the report of the whole run, byte for byte.
    for dir in [&whole, &sharded] {
        let (code, out, err) = mpopi(&["report", dir.to_str().unwrap()]);
        assert_eq!(code, 0, "{err}");
        assert!(out.contains("22 trials") && out.contains("report.md"), "{out}");
    }
    for f in ["report.md", "cells.csv", "mountain-car.svg"] {
        let read = |d: &Path| std::fs::read(d.join("report").join(f)).unwrap();
        assert_eq!(read(&whole), read(&sharded), "{f} differs between 1 and 3 shards");
    }
    // A sweep's trial is `mpopi run`'s trial: same seed, same digest.
    let (code, out, err) = mpopi(&[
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
        "6",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let run: BTreeSet<(String, u64, String)> = out
        .lines()
        .map(|l| serde_json::from_str::<Value>(l).unwrap())
        .filter(|l| l["type"] == "trial")
        .map(|l| ("mc-ce-20x2".to_string(), l["seed"].as_u64().unwrap(), l["digest"].as_str().unwrap().to_string()))
        .collect();
    assert_eq!(run, trial_set(&whole).into_iter().filter(|t| t.0 == "mc-ce-20x2").collect());
    let _ = std::fs::remove_dir_all(&whole);
    let _ = std::fs::remove_dir_all(&sharded);
}

#[test]
fn a_printed_spec_runs_as_the_preset_and_a_changed_setting_is_a_new_trial() {
    let dir = temp_dir("spec");
    let (code, spec, _) = mpopi(&["sweep", "--preset", "smoke", "--print-spec"]);
    assert_eq!(code, 0);
    let parsed: Spec = serde_json::from_str(&spec).unwrap();
    assert_eq!(parsed, preset("smoke").unwrap());
    let path = dir.join("spec.json");
    std::fs::write(&path, &spec).unwrap();
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    let (code, _, err) =
        mpopi(&["sweep", "--spec", path.to_str().unwrap(), "--out", o, "--planners", "mppi", "--trials", "2"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("3 cells") && err.contains("6 trials to run"), "{err}");
    // The same cells under the preset's name: already done. A new λ is a different trial.
    let (_, _, err) = mpopi(&["sweep", "--preset", "smoke", "--out", o, "--planners", "mppi", "--trials", "2"]);
    assert!(err.contains("0 trials to run, 6 already in"), "{err}");
    let mut changed = parsed.clone();
    changed.cells[0].lambda = Some(0.2);
    std::fs::write(&path, serde_json::to_string(&changed).unwrap()).unwrap();
    let (_, _, err) =
        mpopi(&["sweep", "--spec", path.to_str().unwrap(), "--out", o, "--planners", "mppi", "--trials", "2"]);
    assert!(err.contains("2 trials to run, 4 already in"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_coarse_distance_is_the_references_and_changes_the_run() {
    let run = |distance: &str| {
        let (code, out, err) = mpopi(&[
            "run",
            "--env",
            "car-racing",
            "--planner",
            "mppi",
            "--samples",
            "64",
            "--trials",
            "1",
            "--max-steps",
            "30",
            "--distance",
            distance,
            "--json",
        ]);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str::<Value>(out.lines().next().unwrap()).unwrap()["digest"].as_str().unwrap().to_string()
    };
    let (exact, coarse) = (run("exact"), run("coarse"));
    assert_ne!(exact, coarse, "the reward sees a different distance, so the plans differ");
    assert_eq!(coarse, run("coarse"));
    let (_, plain, _) = mpopi(&[
        "run",
        "--env",
        "car-racing",
        "--planner",
        "mppi",
        "--samples",
        "64",
        "--trials",
        "1",
        "--max-steps",
        "30",
        "--json",
    ]);
    assert!(plain.contains(&exact), "exact is the default");
}

/// Every line carries its world's version; a line of an older version is reported and its trial
/// runs again (it is not skipped as done), and `mpopi report` warns that it describes the old world.
#[test]
fn a_line_of_an_older_world_is_stale_not_done() {
    let dir = temp_dir("stale");
    let d = dir.to_str().unwrap();
    let (code, _, err) =
        mpopi(&["sweep", "--preset", "smoke", "--out", d, "--planners", "ce", "--trials", "2", "--quiet"]);
    assert_eq!(code, 0, "{err}");
    let written = lines(&dir);
    assert!(written.iter().all(|l| l["world_version"] == 1), "every line carries world_version");
    // Make one line an older world's, as a line written before a change of the world would be.
    let file = dir.join("trials.jsonl");
    let text = std::fs::read_to_string(&file).unwrap();
    let mut out: Vec<String> = text.lines().map(String::from).collect();
    out[0] = out[0].replace("\"world_version\":1", "\"world_version\":0");
    std::fs::write(&file, out.join("\n") + "\n").unwrap();
    let (code, _, err) =
        mpopi(&["sweep", "--preset", "smoke", "--out", d, "--planners", "ce", "--trials", "2", "--quiet"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("1 lines in") && err.contains("older version of their world"), "{err}");
    assert!(err.contains("1 trials to run"), "the stale trial runs again: {err}");
    assert_eq!(lines(&dir).len(), written.len() + 1);
    let (code, out, err) = mpopi(&["report", d]);
    assert_eq!(code, 0, "{err}");
    assert!(
        format!("{out}{err}").contains("were written by its version 0, and the code is at version 1"),
        "{out}{err}"
    );
}

/// A trials file replaced while a sweep runs (as `git stash` or `git checkout` replace it) still
/// gets the next line: the writer does not keep appending to the unlinked copy.
#[test]
fn a_replaced_trials_file_still_gets_the_next_line() {
    let dir = temp_dir("replaced");
    let path = dir.join("trials.jsonl");
    let writer = sweep::LineWriter::open(&path).unwrap();
    writer.write(&serde_json::json!({ "trial": 0 })).unwrap();
    std::fs::remove_file(&path).unwrap();
    std::fs::write(&path, "{\"trial\":-1}\n").unwrap();
    writer.write(&serde_json::json!({ "trial": 1 })).unwrap();
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "{\"trial\":-1}\n{\"trial\":1}\n");
    std::fs::remove_dir_all(&dir).unwrap();
}

//! `mpopi report`: Wilson intervals, repeated and conflicting trials, damaged lines, results
//! independent of how trials are split into files, the 4-car Table I layout and the SVG plots.
//! Fixtures are trial lines made here in the sweep format. Native only (the module is).
#![cfg(not(target_arch = "wasm32"))]

use mpopi::report::{wilson, write_report, ReportSummary};
use serde_json::{json, Value};
use std::fs;
use std::path::{Path, PathBuf};

/// One cell of a fixture: `successes` of `trials` seeds (1..=trials) succeed.
struct Spec {
    env: &'static str,
    cars: Option<u64>,
    planner: &'static str,
    k: u64,
    l: u64,
    trials: u64,
    successes: u64,
}

fn car(cars: u64, planner: &'static str, k: u64, l: u64, trials: u64, successes: u64) -> Spec {
    Spec { env: "car-racing", cars: Some(cars), planner, k, l, trials, successes }
}

fn mountain(planner: &'static str, k: u64, l: u64, trials: u64, successes: u64) -> Spec {
    Spec { env: "mountain-car", cars: None, planner, k, l, trials, successes }
}

/// The trial lines of a cell. Car racing: a failing trial with an even seed has 2 β
/// violations (fails reading B too), one with an odd seed finished only 1 lap cleanly.
fn lines(spec: &Spec) -> Vec<Value> {
    let (cap, sweep) = match spec.cars {
        Some(cars) => (2500, format!("cars-{cars}")),
        None => (200, "mc".to_string()),
    };
    let cell = format!("{}{}-{}-{}x{}", spec.env, spec.cars.unwrap_or(0), spec.planner, spec.k, spec.l);
    (1..=spec.trials)
        .map(|seed| {
            let success = seed <= spec.successes;
            let s = seed as f64;
            let mut line = json!({
                "type": "trial", "sweep": sweep, "version": "0.1.0", "cell": cell, "env": spec.env,
                "cars": spec.cars, "max_steps": cap, "planner": spec.planner, "samples": spec.k,
                "ais_iterations": spec.l, "effective_samples": spec.k * spec.l,
                "settings": {"method": spec.planner, "samples": spec.k, "ais_iterations": spec.l, "horizon": 50, "lambda": 10.0},
                "disturb": "", "trial": seed - 1, "seed": seed, "success": success,
                "digest": format!("{:016x}", (spec.k * 100 + spec.l) * 1_000_000 + seed),
                "wall_seconds": 1.5 * s,
            });
            let fields = line.as_object_mut().unwrap();
            if spec.env == "car-racing" {
                let laps = if success { 2.0 } else { 1.0 };
                let beta = if !success && seed % 2 == 0 { 2.0 } else { 0.0 };
                let reward = 30.0 + (spec.k * spec.l) as f64 / 100.0 + (seed % 5) as f64 * 0.3;
                for (name, value) in [
                    ("total_reward", json!(reward * 1500.0)),
                    ("steps", json!(1500)),
                    ("reward_per_step", json!(reward)),
                    ("laps", json!(laps)),
                    ("lap_1_time", json!(48.0)),
                    ("lap_2_time", if laps == 2.0 { json!(95.0 + (seed % 3) as f64 * 0.1) } else { Value::Null }),
                    ("mean_speed", json!(24.0 + (seed % 4) as f64 * 0.1)),
                    ("beta_violations", json!(beta)),
                    ("track_violations", json!(0.0)),
                    ("collision_violations", json!(0.0)),
                    ("completed", json!(if success { 1.0 } else { 0.0 })),
                ] {
                    fields.insert(name.into(), value);
                }
            } else {
                let steps = if success { 80 + (seed % 7) * spec.l } else { 200 };
                fields.insert("steps".into(), json!(steps));
                fields.insert("steps_to_goal".into(), json!(steps as f64 - 1.0));
                fields.insert("reached_goal".into(), json!(if success { 1.0 } else { 0.0 }));
                fields.insert("reward_per_step".into(), json!(1000.0 / steps as f64));
            }
            line
        })
        .collect()
}

/// A sweep with a 4-car group (MPPI and CE in two splits, plus one μ-AIS cell), a 1-car group
/// with a single effective count (no plot) and a MountainCar group.
fn fixture() -> Vec<Value> {
    let specs = [
        car(4, "mppi", 750, 1, 25, 17),
        car(4, "mppi", 1500, 1, 25, 22),
        car(4, "ce", 150, 5, 25, 25),
        car(4, "ce", 375, 2, 25, 24),
        car(4, "ce", 150, 10, 25, 25),
        car(4, "ce", 375, 4, 25, 25),
        car(4, "mu", 375, 3, 25, 23),
        car(1, "mppi", 1125, 1, 10, 10),
        car(1, "ce", 375, 3, 10, 10),
        mountain("mppi", 20, 1, 30, 27),
        mountain("mppi", 40, 1, 30, 30),
        mountain("cma", 20, 2, 30, 30),
        mountain("cma", 20, 3, 30, 30),
    ];
    specs.iter().flat_map(lines).collect()
}

/// A fresh empty folder for one test.
fn folder(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("report-{name}"));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

fn write_lines(path: &Path, lines: &[Value]) {
    let text: String = lines.iter().map(|l| format!("{l}\n")).collect();
    fs::write(path, text).unwrap();
}

/// A fixed permutation (Fisher–Yates on a 64-bit LCG).
fn shuffled(mut items: Vec<Value>, seed: u64) -> Vec<Value> {
    let mut state = seed;
    for i in (1..items.len()).rev() {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        items.swap(i, (state >> 33) as usize % (i + 1));
    }
    items
}

fn report(input: &Path, name: &str) -> (PathBuf, ReportSummary) {
    let out = input.parent().unwrap().join(format!("{}-{name}-out", input.file_name().unwrap().to_string_lossy()));
    let _ = fs::remove_dir_all(&out);
    let summary = write_report(input, &out).unwrap_or_else(|e| panic!("report failed: {e}"));
    (out, summary)
}

fn read(dir: &Path, name: &str) -> String {
    fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn wilson_interval_matches_known_values() {
    let close = |(lo, hi): (f64, f64), (elo, ehi): (f64, f64)| (lo - elo).abs() < 1e-4 && (hi - ehi).abs() < 1e-4;
    assert!(close(wilson(0, 10), (0.0, 0.2775)), "{:?}", wilson(0, 10));
    assert!(close(wilson(25, 25), (0.8668, 1.0)), "{:?}", wilson(25, 25));
    assert!(close(wilson(5, 10), (0.2366, 0.7634)), "{:?}", wilson(5, 10));
    assert!(close(wilson(17, 25), (0.4841, 0.8280)), "{:?}", wilson(17, 25));
    assert_eq!(wilson(0, 0), (0.0, 1.0));
    assert_eq!(wilson(0, 10).0, 0.0);
    assert_eq!(wilson(25, 25).1, 1.0);
}

#[test]
fn the_split_into_files_and_their_order_do_not_change_the_report() {
    let all = fixture();
    let one = folder("one-shard");
    write_lines(&one.join("trials.jsonl"), &all);
    let (out_one, summary_one) = report(&one, "a");

    // Three shards in shuffled order, overlapping (as resumed shards do): the first 40 lines of
    // the shuffle are in two files.
    let three = folder("three-shards");
    let mixed = shuffled(all.clone(), 7);
    let third = mixed.len() / 3;
    write_lines(&three.join("shard-1-of-3.jsonl"), &mixed[..third + 40]);
    write_lines(&three.join("shard-2-of-3.jsonl"), &mixed[third..2 * third]);
    let mut last: Vec<Value> = mixed[2 * third..].to_vec();
    last.extend(mixed[..40].iter().cloned());
    write_lines(&three.join("shard-3-of-3.jsonl"), &shuffled(last, 3));
    let (out_three, summary_three) = report(&three, "b");

    assert_eq!(summary_one.trials, all.len());
    assert_eq!(summary_three.trials, all.len());
    assert_eq!(summary_three.lines, all.len() + 80);
    assert_eq!(summary_three.duplicates, 80);
    assert_eq!(summary_three.digest_conflicts, 0);
    assert!(summary_three.warnings.is_empty(), "{:?}", summary_three.warnings);
    assert_eq!(summary_three.files_read, ["shard-1-of-3.jsonl", "shard-2-of-3.jsonl", "shard-3-of-3.jsonl"]);
    assert_eq!(summary_one.files_written, summary_three.files_written);
    assert_eq!(summary_one.cells, 13);
    assert_eq!(summary_one.groups, 3);
    for name in &summary_one.files_written {
        if name != "timing.md" {
            assert_eq!(read(&out_one, name), read(&out_three, name), "{name} differs between 1 and 3 shards");
        }
    }
    assert!(
        read(&out_three, "timing.md").contains("3 files (shard-1-of-3.jsonl, shard-2-of-3.jsonl, shard-3-of-3.jsonl)")
    );
}

#[test]
fn repeated_trials_count_once_and_a_differing_digest_warns() {
    let cell = lines(&car(4, "ce", 150, 5, 25, 25));
    let mut conflicting = cell[3].clone();
    conflicting["digest"] = json!("ffffffffffffffff");
    conflicting["success"] = json!(false);

    let mut reports = Vec::new();
    // The repeats are read before the cell's file (a < z), then after it.
    for (name, repeats, rest) in [("repeats-first", "a.jsonl", "z.jsonl"), ("repeats-last", "z.jsonl", "a.jsonl")] {
        let dir = folder(name);
        write_lines(&dir.join(rest), &cell);
        write_lines(&dir.join(repeats), &[cell[0].clone(), conflicting.clone()]);
        let (out, summary) = report(&dir, "r");
        assert_eq!(summary.trials, 25, "{name}");
        assert_eq!(summary.lines, 27, "{name}");
        assert_eq!(summary.duplicates, 2, "{name}");
        assert_eq!(summary.digest_conflicts, 1, "{name}");
        assert_eq!(summary.warnings.len(), 1, "{name}: {:?}", summary.warnings);
        let warning = &summary.warnings[0];
        assert!(warning.contains("car-racing4-ce-150x5") && warning.contains("seed 4"), "{warning}");
        assert!(warning.contains("ffffffffffffffff"), "{warning}");
        reports.push(read(&out, "report.md"));
    }
    // Whichever file came first, the same line is kept: the smaller digest, the true one.
    assert_eq!(reports[0], reports[1]);
    assert!(reports[0].contains("| CE | 150×5 | 750 | 25 | 25/25 (1.00 [0.87, 1.00]) |"), "{}", reports[0]);
}

#[test]
fn truncated_and_foreign_lines_are_skipped_or_ignored() {
    let cell = lines(&mountain("ce", 20, 2, 12, 9));
    let mut text: String = cell[..11].iter().map(|l| format!("{l}\n")).collect();
    text += "{\"type\":\"summary\",\"trials\":12}\n";
    text += "\n";
    text += "not json at all\n";
    text += "{\"type\":\"trial\",\"cell\":\"lacks everything\"}\n";
    let last = cell[11].to_string();
    text += &last[..last.len() / 2]; // a killed run's half-written last line
    let dir = folder("damaged");
    fs::write(dir.join("trials.jsonl"), text).unwrap();
    fs::create_dir_all(dir.join("old")).unwrap();
    write_lines(&dir.join("old").join("ignored.jsonl"), &cell);
    fs::write(dir.join("notes.txt"), "not a shard").unwrap();
    let (out, summary) = report(&dir, "r");
    assert_eq!(summary.trials, 11);
    assert_eq!(summary.skipped_lines, 3);
    assert_eq!(summary.files_read, ["trials.jsonl"]);
    assert_eq!(summary.warnings.len(), 3, "{:?}", summary.warnings);
    assert!(summary.warnings[0].starts_with("trials.jsonl:14: skipped (not JSON"), "{:?}", summary.warnings);
    assert!(summary.warnings[1].starts_with("trials.jsonl:15: skipped (field"), "{:?}", summary.warnings);
    assert!(summary.warnings[2].starts_with("trials.jsonl:16: skipped (not JSON"), "{:?}", summary.warnings);
    // 9 of the 11 kept reached the goal; steps are 80 + 2·(seed mod 7) or the cap of 200.
    let md = read(&out, "report.md");
    assert!(md.contains("## mountain-car · cap 200 steps · sweep mc"), "{md}");
    assert!(md.contains("| CE | 20×2 | 40 | 11 |"), "{md}");
    assert!(md.contains("| 9/11 (0.82 [0.52, 0.95]) |"), "{md}");
    assert!(!out.join("mountain-car.svg").exists(), "one effective count: no plot");

    let empty = folder("empty");
    fs::write(empty.join("trials.jsonl"), "garbage\n").unwrap();
    let err = write_report(&empty, &empty.join("out")).unwrap_err();
    assert!(err.contains("no trial lines"), "{err}");
}

#[test]
fn four_car_tables_show_measured_counts_beside_the_paper() {
    let dir = folder("table1");
    write_lines(&dir.join("trials.jsonl"), &fixture());
    let (out, _) = report(&dir, "r");
    let md = read(&out, "report.md");
    assert!(md.contains("## car-racing · 4 cars · cap 2500 steps · sweep cars-4"), "{md}");
    assert!(md.contains("## car-racing · 1 car · cap 2500 steps · sweep cars-1"), "{md}");
    let section = |title: &str| -> String {
        let start = md.find(title).unwrap_or_else(|| panic!("no {title}"));
        md[start..].split("\n### ").next().unwrap().to_string()
    };
    let a = section("### Table I layout, reading A");
    let b = section("### Table I layout, reading B");
    assert!(a.contains("| effective | MPPI | μ-AIS | μΣ-AIS | PMC | CE | CMA-ES |"), "{a}");
    let row = |table: &str, effective: &str| -> String {
        table
            .lines()
            .find(|l| l.starts_with(&format!("| {effective} |")))
            .unwrap_or_else(|| panic!("no row {effective}"))
            .to_string()
    };
    // Reading A at 750: MPPI 17/25, CE 25/25 with K=150 and 24/25 with K=375; nothing else measured.
    assert_eq!(
        row(&a, "750"),
        "| 750 | 750×1: 17/25 (0.68 [0.48, 0.83]); paper 0.67 | —; paper 0.96 | —; paper 0.88 | —; paper 0.80 \
         | 150×5: 25/25 (1.00 [0.87, 1.00]) · 375×2: 24/25 (0.96 [0.80, 0.99]); paper 1.00 | —; paper 0.96 |"
    );
    assert!(row(&a, "1125").contains("| 375×3: 23/25 (0.92 [0.75, 0.98]); paper 1.00 |"), "{a}");
    assert!(row(&a, "1125").starts_with("| 1125 | —; paper 0.84 |"), "{a}");
    for (effective, paper) in [("1500", "0.88"), ("1875", "0.88"), ("2250", "0.96")] {
        assert!(row(&a, effective).contains(&format!("; paper {paper} |")), "{a}");
    }
    // Reading B: the failing trials with odd seeds had no violation (4 of MPPI 750's 8).
    assert!(row(&b, "750").starts_with("| 750 | 750×1: 21/25 (0.84 [0.65, 0.94]); paper 0.67 |"), "{b}");
    // The 1-car group has no Table I layout.
    assert_eq!(md.matches("### Table I layout").count(), 2);
    // The main table's car-racing columns.
    assert!(md.contains(
        "| MPPI | 750×1 | 750 | 25 | 17/25 (0.68 [0.48, 0.83]) | 21/25 (0.84 [0.65, 0.94]) | 38.10 ± 0.17 | 95.1 [95.0, 95.2] (17) | 24.15 ± 0.04 | car-racing4-mppi-750x1 |"
    ), "{md}");

    let csv = read(&out, "cells.csv");
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no column {name}"));
    let row = csv.lines().find(|l| l.contains(",car-racing4-mppi-750x1,")).unwrap();
    let fields: Vec<&str> = row.split(',').collect();
    assert_eq!(fields[col("success_k")], "17");
    assert_eq!(fields[col("success_n")], "25");
    assert_eq!(fields[col("success_wilson_low")], "0.484099");
    assert_eq!(fields[col("zero_violations_k")], "21");
    assert_eq!(fields[col("lap_2_time_n")], "17");
    assert_eq!(csv.lines().count(), 1 + 13);
}

#[test]
fn plots_are_svg_with_one_band_and_line_per_series() {
    let dir = folder("plots");
    write_lines(&dir.join("trials.jsonl"), &fixture());
    let (out, summary) = report(&dir, "r");
    assert_eq!(
        summary.files_written,
        [
            "car-racing-4-cars-completion.svg",
            "car-racing-4-cars.svg",
            "cells.csv",
            "mountain-car.svg",
            "report.md",
            "timing.md"
        ]
    );
    let md = read(&out, "report.md");
    assert!(md.contains("![car-racing-4-cars.svg](car-racing-4-cars.svg)"));
    // 4 cars: MPPI, CE K=150, CE K=375 (bands) and μ-AIS K=375 (one point: an error bar);
    // MountainCar: MPPI and CMA-ES K=20.
    let cars = ["MPPI", "μ-AIS K=375", "CE K=150", "CE K=375"];
    for (file, labels, bands) in [
        ("car-racing-4-cars.svg", &cars[..], 3),
        ("car-racing-4-cars-completion.svg", &cars[..], 3),
        ("mountain-car.svg", &["MPPI", "CMA-ES K=20"][..], 2),
    ] {
        let svg = read(&out, file);
        assert!(svg.starts_with("<svg"), "{file}");
        assert!(svg.trim_end().ends_with("</svg>"), "{file}");
        assert_eq!(svg.matches("<svg").count(), 1, "{file}");
        assert_eq!(svg.matches("<polygon opacity=\"0.1\"").count(), bands, "{file}: one band per series of 2+ points");
        assert!(svg.matches("<polyline").count() >= 2 * labels.len(), "{file}: a line and a legend sample per series");
        for label in labels {
            assert!(svg.contains(&format!("\n{label}\n</text>")), "{file} lacks legend {label}");
        }
        assert!(svg.contains("effective samples K·L per control step"), "{file}");
        assert_eq!(svg.matches("<text").count(), svg.matches("</text>").count(), "{file}");
    }
    assert!(read(&out, "car-racing-4-cars-completion.svg").contains("Wilson 95 %"));
    assert!(read(&out, "mountain-car.svg").contains("steps to goal"));
}

#[test]
fn groups_that_would_share_a_plot_name_get_sweep_and_cap_in_it() {
    let mut all: Vec<Value> =
        [car(4, "mppi", 750, 1, 5, 5), car(4, "mppi", 1500, 1, 5, 5)].iter().flat_map(lines).collect();
    let mut other: Vec<Value> =
        [car(4, "ce", 150, 5, 5, 5), car(4, "ce", 150, 10, 5, 5)].iter().flat_map(lines).collect();
    for line in &mut other {
        line["sweep"] = json!("table 1/long");
        line["max_steps"] = json!(3000);
    }
    all.extend(other);
    let dir = folder("names");
    write_lines(&dir.join("trials.jsonl"), &all);
    let (_, summary) = report(&dir, "r");
    assert_eq!(
        summary.files_written,
        [
            "car-racing-4-cars-cars-4-2500-steps-completion.svg",
            "car-racing-4-cars-cars-4-2500-steps.svg",
            "car-racing-4-cars-table-1-long-3000-steps-completion.svg",
            "car-racing-4-cars-table-1-long-3000-steps.svg",
            "cells.csv",
            "report.md",
            "timing.md",
        ]
    );
}

#[test]
fn a_cell_is_its_settings_not_its_name_and_coarse_distance_is_another_cell() {
    let cell = lines(&car(4, "cma", 150, 5, 6, 6));
    // Seeds 1–3 under the first name, 3–6 under a new one: seed 3 is read twice.
    let mut renamed: Vec<Value> = cell[2..].to_vec();
    for line in &mut renamed {
        line["cell"] = json!("cma-renamed");
    }
    let mut coarse = cell.clone();
    for line in &mut coarse {
        line["distance"] = json!("coarse");
        line["digest"] = json!("0123456789abcdef");
    }
    let dir = folder("identity");
    write_lines(&dir.join("a.jsonl"), &cell[..3]);
    write_lines(&dir.join("b.jsonl"), &renamed);
    write_lines(&dir.join("c.jsonl"), &coarse);
    let (out, summary) = report(&dir, "r");
    assert_eq!(summary.trials, 12, "6 exact-distance trials under two names and 6 coarse ones");
    assert_eq!(summary.duplicates, 1);
    assert_eq!(summary.digest_conflicts, 0);
    assert_eq!(summary.cells, 2);
    assert_eq!(summary.warnings.len(), 1, "{:?}", summary.warnings);
    assert!(summary.warnings[0].contains("named car-racing4-cma-150x5, cma-renamed"), "{:?}", summary.warnings);
    let md = read(&out, "report.md");
    assert!(md.contains("| CMA-ES | 150×5 | 750 | 6 | 6/6 (1.00 [0.61, 1.00]) |"), "{md}");
    assert!(md.contains("| car-racing4-cma-150x5 |\n"), "{md}");
    assert!(md.contains("| car-racing4-cma-150x5 (coarse distance) |\n"), "{md}");
    assert!(read(&out, "cells.csv").contains(",car-racing4-cma-150x5,,coarse,cma,"));
}

/// A Table II line: `env` with one planner's (K, L) and a given total reward.
fn mujoco_line(env: &str, planner: &str, k: u64, l: u64, seed: u64, total: f64) -> Value {
    json!({
        "type": "trial", "sweep": format!("table2-{env}"), "version": "0.1.0",
        "cell": format!("{env}-{planner}-{k}x{l}"), "env": env, "cars": 1, "max_steps": 250,
        "planner": planner, "samples": k, "ais_iterations": l, "effective_samples": k * l,
        "settings": {"method": planner, "samples": k, "ais_iterations": l, "horizon": 50, "lambda": 1.0},
        "disturb": "", "trial": seed - 1, "seed": seed, "success": true,
        "digest": format!("{:016x}", k * 1000 + l * 100 + seed), "wall_seconds": 90.0,
        "total_reward": total, "steps": 250, "reward_per_step": total / 250.0,
        "forward_distance": total / 20.0, "mean_forward_speed": total / 250.0, "healthy_steps": 250.0,
    })
}

#[test]
fn mujoco_groups_get_the_table_ii_layout_with_the_paper_and_a_verdict() {
    let dir = folder("table2");
    let mut lines = Vec::new();
    for seed in 1..=4u64 {
        let s = seed as f64;
        // 250: CE far above MPPI (apart); 500: the two overlap; 1000: only MPPI, far below the paper.
        lines.push(mujoco_line("half-cheetah", "mppi", 250, 1, seed, 1500.0 + 10.0 * s));
        lines.push(mujoco_line("half-cheetah", "ce", 50, 5, seed, 2200.0 + 10.0 * s));
        lines.push(mujoco_line("half-cheetah", "mppi", 500, 1, seed, 2000.0 + 100.0 * s));
        lines.push(mujoco_line("half-cheetah", "ce", 100, 5, seed, 2050.0 + 100.0 * s));
        lines.push(mujoco_line("half-cheetah", "mppi", 1000, 1, seed, 900.0 + 2.0 * s));
    }
    // The reference's episode length, not the paper's: the note names the lines' own.
    for line in &mut lines {
        line["max_steps"] = json!(251);
    }
    write_lines(&dir.join("trials.jsonl"), &lines);
    let (out, summary) = report(&dir, "table2");
    assert_eq!(summary.cells, 5);
    let md = read(&out, "report.md");
    assert!(md.contains("Total reward of a 251-step episode, mean ± 1.96·s/√n"), "{md}");
    let row = |effective: &str| md.lines().find(|l| l.starts_with(&format!("| {effective} |"))).unwrap().to_string();
    let r250 = row("250");
    assert!(r250.contains("250×1: 1525 ± 13 (n = 4), overlaps") && r250.contains("| 1554 ± 224 |"), "{r250}");
    assert!(r250.contains("50×5: 2225 ± 13 (n = 4), overlaps") && r250.contains("| 2154 ± 223 |"), "{r250}");
    assert!(r250.ends_with("| +700 (CE better, intervals apart) |"), "{r250}");
    assert!(row("500").ends_with("| +50 (intervals overlap) |"), "{}", row("500"));
    let r1000 = row("1000");
    assert!(r1000.contains("1000×1: 905 ± 3 (n = 4), below") && r1000.contains("| — | 3358 ± 328 | — |"), "{r1000}");
    assert!(row("3000").starts_with("| 3000 | — | 2440 ± 108 | — | 4737 ± 315 | — |"));
    assert!(md.contains("| MPOPI-CE | 50×5 | 250 | 4 |"));
    let svg = read(&out, "half-cheetah.svg");
    assert!(svg.contains("Total reward"), "the plot shows Table II's measure");
}

/// A 2-D lesson line: one planner's (K, L) at λ (and λ_ais) with a given episode cost.
fn valley_line(planner: &str, k: u64, l: u64, lambda: f64, lambda_ais: f64, seed: u64, cost: f64) -> Value {
    json!({
        "type": "trial", "sweep": "lesson-lambda", "version": "0.1.0",
        "cell": format!("valley-{planner}-{k}x{l}-l{lambda}-lais{lambda_ais}"), "env": "valley", "cars": 1, "max_steps": 30,
        "planner": planner, "samples": k, "ais_iterations": l, "effective_samples": k * l,
        "settings": {"method": planner, "samples": k, "ais_iterations": l, "horizon": 1, "lambda": lambda, "lambda_ais": lambda_ais},
        "disturb": "", "trial": seed - 1, "seed": seed, "success": true,
        "digest": format!("{:016x}", (lambda * 1e4) as u64 + (lambda_ais * 10.0) as u64 + k * 1000 + seed), "wall_seconds": 0.001,
        "total_reward": -cost, "steps": 6, "reward_per_step": -cost / 6.0,
    })
}

#[test]
fn lesson_lambda_tables_give_every_lambda_and_each_methods_own_best() {
    let dir = folder("lesson-lambda");
    let mut lines = Vec::new();
    for seed in 1..=4u64 {
        let s = seed as f64;
        // MPPI is cheapest at λ = 0.1 and bad at 10; CE is flat and dearer than MPPI's best; μ-AIS
        // with λ_ais = 1 is cheapest of all at λ = 1, and λ_ais (which MPPI and CE do not read) splits its rows.
        for (lambda, cost) in [(0.1, 350.0), (1.0, 370.0), (10.0, 1000.0)] {
            lines.push(valley_line("mppi", 200, 1, lambda, 1.0, seed, cost + s));
            lines.push(valley_line("ce", 40, 5, lambda, 1.0, seed, 400.0 + s));
        }
        for (lambda, lais, cost) in [(0.1, 1.0, 300.0), (1.0, 1.0, 290.0), (0.1, 10.0, 310.0), (1.0, 10.0, 320.0)] {
            lines.push(valley_line("mu", 40, 5, lambda, lais, seed, cost + s));
        }
    }
    write_lines(&dir.join("trials.jsonl"), &lines);
    let (out, _) = report(&dir, "lesson-lambda");
    let md = read(&out, "report.md");
    let row = |label: &str| {
        md.lines()
            .find(|l| l.starts_with(&format!("| {label} |")))
            .unwrap_or_else(|| panic!("{label}: {md}"))
            .to_string()
    };
    assert!(md.contains("| method | effective | λ = 0.1 | λ = 1 | λ = 10 |"), "{md}");
    assert_eq!(row("MPPI 200×1"), "| MPPI 200×1 | 200 | **352.5 ± 1.3** | 372.5 ± 1.3 | 1002.5 ± 1.3 |");
    assert!(row("μ-AIS 40×5, λ_ais 1").contains("| **292.5 ± 1.3** | — |"), "{}", row("μ-AIS 40×5, λ_ais 1"));
    assert!(row("μ-AIS 40×5, λ_ais 10").contains("| **312.5 ± 1.3** | 322.5 ± 1.3 | — |"));
    // Own best: MPPI at 0.1, μ-AIS at (1, 1), CE anywhere (ties go to the smallest λ); verdicts against MPPI's best.
    assert!(md.contains("| MPPI 200×1 | 200 | 0.1 | — | 352.5 ± 1.3 | — |"), "{md}");
    assert!(md.contains("| μ-AIS 40×5 | 200 | 1 | 1 | 292.5 ± 1.3 | -60.0 (cheaper, apart) |"), "{md}");
    assert!(md.contains("| CE 40×5 | 200 | 0.1 | — | 402.5 ± 1.3 | +50.0 (dearer, apart) |"), "{md}");
}

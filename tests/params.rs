//! [`PARAMS`] is the one table of planner parameters: every other list of them is checked
//! against it here (the settings' fields, what a schedule's `STEP:set:` sets, what a sweep spec's
//! cell reads), and the CLI's `mpopi run` flags in src/bin/mpopi/cli.rs's tests.

use mpopi::disturb::Schedule;
use mpopi::settings::{ParamInfo, ParamKind, PARAMS};
use mpopi::{Method, PlannerSettings};
use serde_json::{json, Value};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

/// The settings the probes start from: MountainCar's CE defaults.
fn base() -> PlannerSettings {
    PlannerSettings::mountain_car(Method::Ce)
}

/// A valid value of parameter `p` that differs from [`base`]'s, as the settings' JSON holds it.
fn probe(p: &ParamInfo) -> Value {
    let default = serde_json::to_value(base()).unwrap()[p.name].clone();
    let value = match p.kind {
        ParamKind::Whole => json!(default.as_u64().map_or(1000, |n| n + 1)),
        ParamKind::Number => json!(default.as_f64().unwrap() / 2.0),
        ParamKind::Numbers => {
            json!(default.as_array().unwrap().iter().map(|x| x.as_f64().unwrap() / 2.0).collect::<Vec<_>>())
        }
        ParamKind::Choice => json!(p.choices.iter().rev().find(|c| default != json!(c)).unwrap()),
    };
    assert_ne!(value, default, "{}: the probe must differ from the default", p.name);
    value
}

/// The probe as `STEP:set:` and the CLI write it (a list's values split by `/`).
fn probe_text(p: &ParamInfo, sep: &str) -> String {
    match probe(p) {
        Value::String(s) => s,
        Value::Array(a) => a.iter().map(Value::to_string).collect::<Vec<_>>().join(sep),
        v => v.to_string(),
    }
}

/// Every field of the settings is a row of the table, and every row a field.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn the_settings_fields_are_the_table() {
    let form = serde_json::to_value(base()).unwrap();
    let mut fields: Vec<&str> = form.as_object().unwrap().keys().map(String::as_str).collect();
    let mut names: Vec<&str> = PARAMS.iter().map(|p| p.name).collect();
    fields.sort_unstable();
    names.sort_unstable();
    assert_eq!(fields, names, "PlannerSettings' fields against PARAMS' names");
}

/// `STEP:set:NAME=VALUE` of every live row sets that field, and only it, to that value (the
/// same value the probe writes); a row that is not live is refused.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn a_schedule_sets_every_live_parameter() {
    for p in &PARAMS {
        let entry = format!("1:set:{}={}", p.name, probe_text(p, "/"));
        let schedule = match Schedule::parse(&entry) {
            Ok(s) => s,
            Err(e) => {
                assert!(!p.live, "{entry}: {e}");
                assert!(e.contains("FIELD one of"), "{entry}: {e}");
                continue;
            }
        };
        assert!(p.live, "{entry} was accepted, but {} may not change mid-run", p.name);
        let mut s = base();
        schedule.changes()[0].apply(&mut s).unwrap();
        let mut want = serde_json::to_value(base()).unwrap();
        want[p.name] = probe(p);
        assert_eq!(serde_json::to_value(&s).unwrap(), want, "{entry}");
    }
}

/// A spec file's cell reads every row under its `mpopi run` flag's name and builds settings
/// that hold the value (the CLI's `run` builds its cell from the same struct).
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn a_sweep_cell_reads_every_parameter() {
    use mpopi::sweep::CellSpec;
    for p in &PARAMS {
        let key = p.flag.strip_prefix("--").expect("a long flag");
        let mut cell = json!({ "env": "mountain-car", "planner": "ce" });
        cell[key] = probe(p);
        let spec: CellSpec = serde_json::from_value(cell.clone()).unwrap_or_else(|e| panic!("{cell}: {e}"));
        let built = spec.build(1).unwrap_or_else(|e| panic!("{cell}: {e}"));
        let got = serde_json::to_value(&built.settings).unwrap();
        assert_eq!(got[p.name], probe(p), "{cell}: {} was not read", p.name);
    }
}

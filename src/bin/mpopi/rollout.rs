//! `mpopi rollout`: replays a given action sequence from the reset state and prints the state
//! after every step, so the simulators can be compared with other implementations.

use mpopi::sweep::{CellSpec, World};
use mpopi::Environment;
use serde_json::{json, Value};
use std::path::Path;

/// Reads a JSON array of per-step action arrays from `path` (`-` for standard input), checked
/// against the world: `action_dim` finite numbers per step, inside the box where it matters.
fn read_actions(path: &Path, world: &World) -> Result<Vec<Vec<f64>>, String> {
    let text = if path == Path::new("-") {
        std::io::read_to_string(std::io::stdin()).map_err(|e| format!("cannot read actions from stdin: {e}"))?
    } else {
        std::fs::read_to_string(path).map_err(|e| format!("cannot read actions file {}: {e}", path.display()))?
    };
    let what = "expected a JSON array of per-step action arrays, e.g. [[0.1, -0.2], [0.0, 0.3]]";
    let steps: Vec<Vec<Value>> =
        serde_json::from_str(&text).map_err(|e| format!("actions file {}: {e}; {what}", path.display()))?;
    if steps.is_empty() {
        return Err(format!("actions file {}: the list is empty, nothing to replay; {what}", path.display()));
    }
    let m = world.action_dim();
    let boxed = !world.info().clamps_itself;
    steps
        .iter()
        .enumerate()
        .map(|(t, step)| {
            if step.len() != m {
                return Err(format!(
                    "step {}: got {} action values, expected {m} for {}",
                    t + 1,
                    step.len(),
                    world.name()
                ));
            }
            step.iter()
                .enumerate()
                .map(|(c, v)| {
                    let a = v
                        .as_f64()
                        .filter(|a| a.is_finite())
                        .ok_or_else(|| format!("step {}, channel {c}: {v} is not a finite number", t + 1))?;
                    let (lo, hi) = world.action_bounds(c);
                    if boxed && !(lo..=hi).contains(&a) {
                        return Err(format!("step {}, channel {c}: {a} is outside the action box [{lo}, {hi}]", t + 1));
                    }
                    Ok(a)
                })
                .collect()
        })
        .collect()
}

/// Replays the actions of `actions_file` in `env` (cars for car racing) from the reset state of
/// `seed` and prints one line per step: JSON with every bit, or a readable line.
pub fn rollout(env: &str, cars: Option<usize>, seed: u64, actions_file: &Path, as_json: bool) -> Result<(), String> {
    let spec = CellSpec { env: env.into(), cars, planner: "mppi".into(), ..CellSpec::default() };
    let mut world = spec.build(1)?.world;
    let actions = read_actions(actions_file, &world)?;
    world.reset(seed);
    for (t, a) in actions.iter().enumerate() {
        let reward = world.step(a);
        let mut line = json!({ "step": t + 1, "reward": reward });
        for (k, v) in world.state_fields() {
            line[k] = v;
        }
        if as_json {
            println!("{line}");
        } else {
            let fields: Vec<String> = world.state_fields().into_iter().map(|(k, v)| format!("{k} {v}")).collect();
            println!("step {:>4}  reward {:>+.9}  {}", t + 1, reward, fields.join("  "));
        }
    }
    Ok(())
}

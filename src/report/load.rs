//! Reading a sweep folder: every `*.jsonl` file in it (not in subfolders), one finished trial per
//! line, kept once per (cell identity, seed) whichever file or order it came in.

use crate::sweep::{canonical, text, whole, CellKey};
use serde_json::{Map, Value};
use std::collections::btree_map::Entry;
use std::collections::BTreeMap;
use std::fs;
use std::path::Path;

/// One finished trial line.
pub(crate) struct Trial {
    /// The cell's name (a label; not part of its identity).
    pub cell: String,
    pub sweep: String,
    pub planner: String,
    pub samples: u64,
    pub ais_iterations: u64,
    pub effective_samples: u64,
    pub success: bool,
    pub digest: String,
    /// Every field of the line, for the metrics.
    fields: Map<String, Value>,
    /// The whole line as canonical JSON: among duplicates the smallest (digest, canonical) is
    /// kept, so the choice does not depend on which file was read first.
    canonical: String,
    /// `file:line` where it was read (for warnings only).
    origin: String,
}

impl Trial {
    /// A numeric field; None when absent, null or not a number.
    pub fn number(&self, name: &str) -> Option<f64> {
        self.fields.get(name).and_then(Value::as_f64)
    }
}

/// The trials of a folder and what happened while reading it.
pub(crate) struct Loaded {
    /// Distinct trials by (cell identity, seed).
    pub trials: BTreeMap<(CellKey, u64), Trial>,
    /// Names of the `*.jsonl` files read, sorted.
    pub files: Vec<String>,
    /// Trial lines accepted, duplicates included.
    pub lines: usize,
    /// Trial lines that repeated a trial already read.
    pub duplicates: usize,
    /// Duplicates whose digest differed from the first one's.
    pub digest_conflicts: usize,
    /// Lines that were not JSON objects or lacked a contract field.
    pub skipped: usize,
    /// Every warning, in the order it arose (also printed to stderr then).
    pub warnings: Vec<String>,
}

impl Loaded {
    fn warn(&mut self, message: String) {
        super::warn(&mut self.warnings, message);
    }

    fn add(&mut self, key: CellKey, seed: u64, trial: Trial) {
        self.lines += 1;
        match self.trials.entry((key, seed)) {
            Entry::Vacant(slot) => {
                slot.insert(trial);
            }
            Entry::Occupied(mut slot) => {
                self.duplicates += 1;
                let old = slot.get();
                let conflict = (old.digest != trial.digest).then(|| {
                    format!(
                        "{}: cell {} seed {seed} has digest {} but {} had {}; keeping digest {}",
                        trial.origin,
                        trial.cell,
                        trial.digest,
                        old.origin,
                        old.digest,
                        old.digest.as_str().min(trial.digest.as_str())
                    )
                });
                if (&trial.digest, &trial.canonical) < (&old.digest, &old.canonical) {
                    slot.insert(trial);
                }
                if let Some(message) = conflict {
                    self.digest_conflicts += 1;
                    self.warn(message);
                }
            }
        }
    }
}

/// Unusable lines of one file warned about one by one; the rest get one warning.
const WARNINGS_PER_FILE: usize = 5;

/// Reads every `*.jsonl` file directly in `dir` (sorted by name).
pub(crate) fn load(dir: &Path) -> Result<Loaded, String> {
    let entries = fs::read_dir(dir).map_err(|e| format!("cannot read {}: {e}", dir.display()))?;
    let mut files: Vec<String> = Vec::new();
    for entry in entries {
        let entry = entry.map_err(|e| format!("cannot read {}: {e}", dir.display()))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.ends_with(".jsonl") && entry.path().is_file() {
            files.push(name);
        }
    }
    files.sort();
    let mut loaded = Loaded {
        trials: BTreeMap::new(),
        files: Vec::new(),
        lines: 0,
        duplicates: 0,
        digest_conflicts: 0,
        skipped: 0,
        warnings: Vec::new(),
    };
    for name in &files {
        let bytes = fs::read(dir.join(name)).map_err(|e| format!("cannot read {name}: {e}"))?;
        let mut skipped_here = 0;
        for (index, line) in String::from_utf8_lossy(&bytes).lines().enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let origin = format!("{name}:{}", index + 1);
            match parse(line, &origin) {
                Ok(Some((key, seed, trial))) => loaded.add(key, seed, trial),
                Ok(None) => {}
                Err(why) => {
                    loaded.skipped += 1;
                    skipped_here += 1;
                    if skipped_here <= WARNINGS_PER_FILE {
                        loaded.warn(format!("{origin}: skipped ({why})"));
                    }
                }
            }
        }
        if skipped_here > WARNINGS_PER_FILE {
            loaded.warn(format!("{name}: {} more unusable lines skipped", skipped_here - WARNINGS_PER_FILE));
        }
    }
    let stale: BTreeMap<(String, u64), usize> =
        loaded.trials.keys().filter(|(k, _)| k.is_stale()).fold(BTreeMap::new(), |mut m, (k, _)| {
            *m.entry((k.env.clone(), k.world_version)).or_default() += 1;
            m
        });
    for ((env, version), n) in stale {
        let now = crate::world::info(&env).map_or(0, |w| w.version);
        loaded.warn(format!(
            "{n} trials of {env} were written by its version {version}, and the code is at version {now} (its \
             dynamics, reward or episode rules changed): they describe the old world; rerun the sweep"
        ));
    }
    loaded.files = files;
    Ok(loaded)
}

/// One line: Ok(None) for a JSON object that is not a trial, Err for anything unusable.
fn parse(line: &str, origin: &str) -> Result<Option<(CellKey, u64, Trial)>, String> {
    let value: Value = serde_json::from_str(line).map_err(|e| format!("not JSON: {e}"))?;
    let Value::Object(fields) = value else { return Err("not a JSON object".into()) };
    if fields.get("type").and_then(Value::as_str) != Some("trial") {
        return Ok(None);
    }
    let key = CellKey::read(&fields)?;
    let seed = whole(&fields, "seed")?;
    let trial = Trial {
        cell: text(&fields, "cell", None)?,
        sweep: text(&fields, "sweep", Some(""))?,
        planner: text(&fields, "planner", None)?,
        samples: whole(&fields, "samples")?,
        ais_iterations: whole(&fields, "ais_iterations")?,
        effective_samples: whole(&fields, "effective_samples")?,
        success: fields.get("success").and_then(Value::as_bool).ok_or("field success: missing or not true/false")?,
        digest: text(&fields, "digest", None)?,
        canonical: canonical(&Value::Object(fields.clone())),
        origin: origin.to_string(),
        fields,
    };
    Ok(Some((key, seed, trial)))
}

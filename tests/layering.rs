//! The registry of worlds (`src/world.rs`) sits above the worlds and the planner's settings: it
//! imports them, so none of them may import it back (src/lib.rs's crate map). This reads the
//! sources and fails when a world under `src/env/`, or settings.rs, covariance.rs or disturb.rs,
//! names `crate::world` in its code.
#![cfg(not(target_arch = "wasm32"))]

use std::fs;
use std::path::{Path, PathBuf};

/// The files that must not reach the registry: every file under src/env/ and three of the
/// modules below it.
fn below_the_registry() -> Vec<PathBuf> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = vec![src.join("settings.rs"), src.join("covariance.rs"), src.join("disturb.rs")];
    let mut dirs = vec![src.join("env")];
    while let Some(dir) = dirs.pop() {
        for entry in fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                files.push(path);
            }
        }
    }
    files
}

/// The code of a Rust file without its comments (line and doc comments: a doc link to the
/// registry is no import) and without whitespace, so a `use` split over lines reads as one.
fn code(text: &str) -> String {
    text.lines().map(|line| line.split("//").next().unwrap()).collect::<String>().split_whitespace().collect()
}

/// Whether `code` (from [`code`]) names the registry: `crate::world` as a path, or `world` as
/// an item of a grouped `crate::{…}` import.
fn names_world(code: &str) -> bool {
    if code.contains("crate::world") {
        return true;
    }
    code.match_indices("crate::{").any(|(at, open)| {
        let group = &code[at + open.len()..];
        let mut depth = 0;
        let end = group
            .char_indices()
            .find(|&(_, c)| {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => return true,
                    '}' => depth -= 1,
                    _ => {}
                }
                false
            })
            .map_or(group.len(), |(i, _)| i);
        let group = &group[..end];
        group.match_indices("world").any(|(i, _)| {
            let before = group[..i].chars().next_back();
            let after = group[i + "world".len()..].chars().next();
            matches!(before, None | Some(',' | '{')) && matches!(after, None | Some(':' | ',' | '}'))
        })
    })
}

/// The check sees the forms an import takes (so a pass means something).
#[test]
fn the_check_sees_imports() {
    assert!(names_world(&code("use crate::world::{Kind, WorldInfo};")));
    assert!(names_world(&code("use crate::{\n    settings::Method,\n    world::Kind,\n};")));
    assert!(names_world(&code("let s = crate::world::shown(name);")));
    assert!(!names_world(&code("use crate::env::registry::WorldInfo; // not crate::world")));
    assert!(!names_world(&code("/// The row of [`crate::world::WORLDS`].\nuse crate::{settings, worlds};")));
    let sweep = fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("src/sweep.rs")).unwrap();
    assert!(names_world(&code(&sweep)), "src/sweep.rs imports the registry, and the check sees it");
}

/// No world and none of settings.rs, covariance.rs, disturb.rs imports the registry.
#[test]
fn nothing_below_the_registry_imports_it() {
    let files = below_the_registry();
    assert!(files.len() > 10, "found only {files:?}");
    let upward: Vec<String> = files
        .iter()
        .filter(|path| names_world(&code(&fs::read_to_string(path).unwrap())))
        .map(|path| path.display().to_string())
        .collect();
    assert!(
        upward.is_empty(),
        "these files import crate::world (move what they need to src/env/registry.rs or src/message.rs): {upward:?}"
    );
}

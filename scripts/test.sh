#!/usr/bin/env bash
# Runs the style checks first (scripts/check.sh: rustfmt, rustdoc's links, then clippy -D
# warnings natively, with the `mujoco` feature and for wasm32), then every test: the MuJoCo worlds
# (scripts/mujoco.sh fetches MuJoCo 3.3.7 into .mujoco/ and builds with the feature), native
# (release, so the closed-loop car test runs in full), the smoke sweep as a Slurm job array
# merged by mpopi report (scripts/test-slurm.sh), the same core tests as wasm in headless node
# (wasm-bindgen-test), the page's pure JS in node (tests/js: its URL table, per-world tables and
# texts against the wasm module's), then the page and the static site of scripts/build-site.sh
# in headless Chromium.
# Installs what it needs: the wasm32 target, wasm-bindgen-cli pinned to Cargo.lock's
# wasm-bindgen, npm packages, Debian's chromium, MuJoCo into .mujoco/ (see scripts/build-web.sh,
# test-browser.sh, mujoco.sh).
set -euo pipefail
cd "$(dirname "$0")/.."

# Each stage's header and the end say the seconds since the start (where a slow suite spends them).
stage() { echo "== [${SECONDS} s] $1"; }

stage "style: rustfmt and clippy (scripts/check.sh)"
bash scripts/check.sh

# The MuJoCo build first: switching the crate's features rebuilds it, and the native tests leave
# target/release/mpopi as the default build that the Slurm and browser stages run.
stage "the MuJoCo worlds (feature mujoco, MuJoCo 3.3.7 from PyPI's wheel; digests unchanged by it)"
bash scripts/mujoco.sh cargo test --release --features mujoco --test mujoco --test cli --test digest
bash scripts/mujoco.sh cargo test --release --features mujoco --test results committed_mujoco_lines

stage "native tests (release)"
cargo test --release --tests

stage "a sweep as a Slurm job array (single-node Slurm; falls back to SLURM_ARRAY_TASK_ID)"
MPOPI_BIN=target/release/mpopi bash scripts/test-slurm.sh

stage "wasm tests in node"
bash scripts/build-web.sh  # also installs the wasm32 target and the pinned wasm-bindgen-cli
export PATH="$HOME/.cargo/bin:$PATH"
# shellcheck disable=SC2046  # one word per flag
CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner \
  cargo test --release --target wasm32-unknown-unknown $(bash scripts/wasm-test-targets.sh)

stage "the page's MuJoCo path in node (the core's planner over mujoco-js)"
node --test tests/mujoco-node.test.mjs

stage "the page's pure JS in node (tests/js, seconds)"
node --test tests/js/

stage "browser tests"
bash scripts/test-browser.sh

echo "== [${SECONDS} s] every check and test passed"

#!/usr/bin/env bash
# Runs every test: native (release, so the closed-loop car test runs in full), the smoke sweep
# as a Slurm job array merged by mpopi report (scripts/test-slurm.sh), the same core
# tests as wasm in headless node (wasm-bindgen-test), then the page in headless Chromium.
# Installs what it needs: the wasm32 target, wasm-bindgen-cli pinned to Cargo.lock's
# wasm-bindgen, npm packages, Debian's chromium (see scripts/build-web.sh, test-browser.sh).
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== native tests (release)"
cargo test --release --tests

echo "== a sweep as a Slurm job array (single-node Slurm; falls back to SLURM_ARRAY_TASK_ID)"
MPOPI_BIN=target/release/mpopi bash scripts/test-slurm.sh

echo "== wasm tests in node"
bash scripts/build-web.sh  # also installs the wasm32 target and the pinned wasm-bindgen-cli
export PATH="$HOME/.cargo/bin:$PATH"
CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner \
  cargo test --release --target wasm32-unknown-unknown --tests

echo "== the page's MuJoCo path in node (the core's planner over mujoco-js)"
node --test tests/mujoco-node.test.mjs

echo "== browser tests"
bash scripts/test-browser.sh

#!/usr/bin/env bash
# Measures the page's scenario presets with the CLI and keeps the raw JSON lines (one per trial,
# then a summary) in results/scenarios/, so the claims the page makes can be checked and
# regenerated. Resumable, and it reruns what is stale: a file that ends in a summary line is kept
# only if its trial lines carry their settings and world version and its first trial, rerun,
# gives the digest it records (a changed world or planner makes it stale).
#   scripts/measure-scenarios.sh [NAME ...]    # every preset's files, or only these
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --bin mpopi
BIN=target/release/mpopi
OUT=results/scenarios
mkdir -p "$OUT"
ONLY=" $* "
# Whether $1 (a file of `mpopi run --json` lines) is current for the flags after it.
current() {
  local file=$1; shift
  [ -s "$file" ] && tail -n 1 "$file" | grep -q '"type":"summary"' || return 1
  local first
  first=$(head -n 1 "$file")
  python3 -c 'import json,sys; l=json.loads(sys.argv[1]); sys.exit(0 if "settings" in l and "world_version" in l else 1)' "$first" || return 1
  local args=() again
  while [ $# -gt 0 ]; do
    if [ "$1" = --trials ]; then shift 2; else args+=("$1"); shift; fi
  done
  again=$("$BIN" run "${args[@]}" --trials 1 --json | head -n 1)
  python3 -c 'import json,sys; a,b=(json.loads(x) for x in sys.argv[1:3]); sys.exit(0 if (a["digest"],a["world_version"])==(b["digest"],b["world_version"]) else 1)' "$first" "$again"
}
run() { # name, then the mpopi run flags
  local name=$1; shift
  if [ "$ONLY" != "  " ] && [[ "$ONLY" != *" $name "* ]]; then return; fi
  if current "$OUT/$name.jsonl" "$@"; then
    echo "measure-scenarios: $name is current"; return
  fi
  echo "measure-scenarios: $name: mpopi run $*"
  local t0=$SECONDS
  "$BIN" run "$@" --json > "$OUT/$name.jsonl.tmp"
  mv "$OUT/$name.jsonl.tmp" "$OUT/$name.jsonl"
  echo "measure-scenarios: $name took $((SECONDS - t0)) s"
}
run mountain-car-40-mppi      --env mountain-car --planner mppi --samples 40 --trials 300 --seed 1
run mountain-car-40-ce-20x2   --env mountain-car --planner ce --samples 20 --iterations 2 --trials 300 --seed 1
run car1-starved-mppi-150     --env car-racing --cars 1 --planner mppi --samples 150 --trials 10 --seed 1
run car1-starved-cma-50x3     --env car-racing --cars 1 --planner cma --samples 50 --iterations 3 --trials 10 --seed 1
run car1-1125-mppi-1125       --env car-racing --cars 1 --planner mppi --samples 1125 --trials 10 --seed 1
run car1-1125-ce-375x3        --env car-racing --cars 1 --planner ce --samples 375 --iterations 3 --trials 10 --seed 1
run lesson-2d-mppi-200        --env valley --planner mppi --samples 200 --trials 1000 --seed 1
run lesson-2d-mu-40x5         --env valley --planner mu --samples 40 --iterations 5 --trials 1000 --seed 1
run lesson-2d-ce-40x5         --env valley --planner ce --samples 40 --iterations 5 --trials 1000 --seed 1
run cars4-750-mppi-750        --env car-racing --cars 4 --planner mppi --samples 750 --trials 10 --seed 1
run cars4-750-ce-150x5        --env car-racing --cars 4 --planner ce --samples 150 --iterations 5 --trials 10 --seed 1
run cars4-750-ce-375x2        --env car-racing --cars 4 --planner ce --samples 375 --iterations 2 --trials 10 --seed 1
run cart-pole-taps-mppi-100   --env cart-pole --planner mppi --samples 100 --trials 100 --seed 1 --disturb 50:kick:10,100:kick:-10,150:kick:10
run cart-pole-taps-ce-20x5    --env cart-pole --planner ce --samples 20 --iterations 5 --trials 100 --seed 1 --disturb 50:kick:10,100:kick:-10,150:kick:10

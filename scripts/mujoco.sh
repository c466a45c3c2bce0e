#!/usr/bin/env bash
# Fetches MuJoCo 3.3.7 (the C library inside PyPI's mujoco==3.3.7 wheel) into .mujoco/lib, the
# folder .cargo/config.toml points mujoco-rs at, so `cargo build --features mujoco` links it and
# the binaries find it at run time (build.rs bakes the folder in as an rpath). Idempotent.
#   bash scripts/mujoco.sh                    # fetch only
#   bash scripts/mujoco.sh cargo build --release --features mujoco   # fetch, then run a command
set -euo pipefail
cd "$(dirname "$0")/.."
version=3.3.7
lib=.mujoco/lib
if [ ! -f "$lib/libmujoco.so.$version" ]; then
  echo "fetching MuJoCo $version (PyPI wheel) into $lib"
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  pip download --quiet --no-deps --only-binary=:all: --python-version 3.11 \
    --platform manylinux_2_28_x86_64 -d "$tmp" "mujoco==$version"
  mkdir -p "$lib"
  python3 - "$tmp" "$lib" "$version" <<'PY'
import glob, sys, zipfile
tmp, lib, version = sys.argv[1:]
wheel = glob.glob(f"{tmp}/mujoco-{version}-*.whl")[0]
name = f"mujoco/libmujoco.so.{version}"
with zipfile.ZipFile(wheel) as z, open(f"{lib}/libmujoco.so.{version}", "wb") as out:
    out.write(z.read(name))
PY
fi
ln -sf "libmujoco.so.$version" "$lib/libmujoco.so"
if [ $# -gt 0 ]; then
  exec "$@"
fi

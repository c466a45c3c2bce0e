#!/usr/bin/env bash
# Writes the page as a self-contained static site into OUT, for any static host (GitHub Pages:
# .github/workflows/pages.yml): builds the wasm module with scripts/build-web.sh, the same build
# as scripts/serve.sh, then copies www/ (page, workers and www/pkg) into OUT. Every URL in the
# page is relative, so the site also works from a subfolder (https://HOST/REPO/).
#   scripts/build-site.sh OUT     # OUT must be missing or empty
set -euo pipefail
if [ $# -ne 1 ]; then
  echo "usage: scripts/build-site.sh OUT" >&2
  exit 2
fi
out=$(realpath -m "$1")
if [ -e "$out" ] && [ -n "$(ls -A "$out")" ]; then
  echo "build-site: $out is not empty; remove it or give a new folder" >&2
  exit 2
fi
cd "$(dirname "$0")/.."
bash scripts/build-web.sh
mkdir -p "$out"
cp -R www/. "$out/"
# wasm-bindgen writes a .gitignore into pkg/; a site has no use for it.
find "$out" -name .gitignore -delete
echo "build-site: $out ($(du -sk "$out" | cut -f1) KiB; serve it with any static server)"

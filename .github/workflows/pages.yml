# Publishes the page as a static site on GitHub Pages, so it opens without Rust or the wasm
# toolchain. The site is what `scripts/build-site.sh OUT` writes (scripts/build-web.sh, the build
# scripts/serve.sh uses, then www/ copied); tests/browser/site.test.mjs checks that folder.
# Enable it once under Settings → Pages → Source: GitHub Actions.
name: pages

on:
  push:
    branches: [main]
  workflow_dispatch:

permissions:
  contents: read
  pages: write
  id-token: write

concurrency:
  group: pages
  cancel-in-progress: false

jobs:
  build:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      # wasm-bindgen-cli at Cargo.lock's wasm-bindgen takes minutes to build: keep it.
      - uses: actions/cache@v4
        with:
          path: |
            ~/.cargo/bin/wasm-bindgen
            ~/.cargo/bin/wasm-bindgen-test-runner
          key: wasm-bindgen-${{ hashFiles('Cargo.lock') }}
      - name: Build the site
        run: bash scripts/build-site.sh _site
      - uses: actions/configure-pages@v5
      - uses: actions/upload-pages-artifact@v3
        with:
          path: _site

  deploy:
    needs: build
    runs-on: ubuntu-latest
    environment:
      name: github-pages
      url: ${{ steps.deployment.outputs.page_url }}
    steps:
      - id: deployment
        uses: actions/deploy-pages@v4

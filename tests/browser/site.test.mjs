// The static site of scripts/build-site.sh OUT, as GitHub Pages serves it (from a subfolder,
// https://HOST/REPO/): OUT alone, served by a plain static server, loads the page, both
// controllers plan and step, and no console error (a missing file is one) shows up.
// OUT is MPOPI_SITE (scripts/test-browser.sh builds it); without it the test builds one.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import { ROOT, openBrowser } from './helpers.mjs';

const freePort = () => new Promise((resolve, reject) => {
  const s = net.createServer();
  s.once('error', reject);
  s.listen(0, '127.0.0.1', () => { const { port } = s.address(); s.close(() => resolve(port)); });
});

test('scripts/build-site.sh OUT: the site loads from a subfolder with no console error', async (t) => {
  const root = fs.mkdtempSync(path.join(os.tmpdir(), 'mpopi-site-'));
  t.after(() => fs.rmSync(root, { recursive: true, force: true }));
  const site = path.join(root, 'mpopi');
  if (process.env.MPOPI_SITE) {
    fs.cpSync(process.env.MPOPI_SITE, site, { recursive: true });
  } else {
    const r = spawnSync('bash', [path.join(ROOT, 'scripts', 'build-site.sh'), site], { stdio: 'inherit' });
    assert.equal(r.status, 0, 'scripts/build-site.sh succeeds');
  }
  for (const file of ['index.html', 'main.js', 'worker.js', 'pkg/mpopi.js', 'pkg/mpopi_bg.wasm']) {
    assert.ok(fs.statSync(path.join(site, file)).isFile(), `the site has ${file}`);
  }

  const port = await freePort();
  const server = spawn('python3', ['-m', 'http.server', String(port), '--bind', '127.0.0.1', '-d', root], { stdio: 'ignore' });
  t.after(() => server.kill());
  const url = `http://127.0.0.1:${port}/mpopi/`;
  for (let i = 0; i < 50; i++) {
    try { if ((await fetch(url)).ok) break; } catch { /* not up yet */ }
    await new Promise((r) => setTimeout(r, 100));
  }

  const { context, close } = await openBrowser();
  t.after(close);
  const page = await context.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  page.on('worker', (w) => w.on('console', (m) => { if (m.type() === 'error') errors.push(`worker: ${m.text()}`); }));
  page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()}`));
  page.on('response', (r) => { if (r.status() >= 400) errors.push(`HTTP ${r.status()}: ${r.url()}`); });
  await page.goto(url);
  try {
    await page.waitForFunction(() => window.mpopi && window.mpopi.status().a.steps >= 3 && window.mpopi.status().b.steps >= 3,
      null, { timeout: 30000, polling: 100 });
  } catch (e) {
    assert.fail(`the page did not step: ${e.message}; errors: ${JSON.stringify(errors)}`);
  }
  assert.deepEqual(errors, []);
});

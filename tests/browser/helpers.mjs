// @ts-check
// Shared set-up for the browser tests: the system Chromium through playwright-core, the page's
// base URL (MPOPI_BASE_URL from scripts/test-browser.sh, or a static server started here), and
// small wrappers around the page's read-only `window.mpopi` status hook.
import { chromium } from 'playwright-core';
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

/** @typedef {import('playwright-core').BrowserContext} BrowserContext */
/** @typedef {import('playwright-core').Page} Page */
/** The page's status (window.mpopi.status()). @typedef {ReturnType<import('../../www/test-hook.js').Hook['status']>} Status */

export const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
export const ARTIFACTS = path.join(ROOT, 'test-artifacts');
fs.mkdirSync(ARTIFACTS, { recursive: true });

const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
const FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];

/** @returns {Promise<number>} */
function freePort() {
  return new Promise((resolve, reject) => {
    const s = net.createServer();
    s.once('error', reject);
    s.listen(0, '127.0.0.1', () => { const { port } = /** @type {net.AddressInfo} */ (s.address()); s.close(() => resolve(port)); });
  });
}

/** @type {{ proc: import('node:child_process').ChildProcess, url: string } | null} */
let server = null;
/** The page's base URL; starts `python3 -m http.server` on a free port when none is given. */
export async function baseUrl() {
  if (process.env.MPOPI_BASE_URL) return process.env.MPOPI_BASE_URL.replace(/\/$/, '');
  if (!server) {
    if (!fs.existsSync(path.join(ROOT, 'www', 'pkg', 'mpopi_bg.wasm'))) throw new Error('www/pkg is missing: run scripts/build-web.sh first');
    const port = await freePort();
    const proc = spawn('python3', ['-m', 'http.server', String(port), '--bind', '127.0.0.1', '-d', path.join(ROOT, 'www')], { stdio: 'ignore' });
    proc.unref(); // do not keep the test process alive
    process.on('exit', () => proc.kill());
    const url = `http://127.0.0.1:${port}`;
    for (let i = 0; i < 50; i++) {
      try { const r = await fetch(url + '/'); if (r.ok) break; } catch { /* not up yet */ }
      await new Promise((r) => setTimeout(r, 100));
    }
    server = { proc, url };
  }
  return server.url;
}

/** A fresh Chromium profile (a new user-data-dir) at 1280×800. */
export async function openBrowser() {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'mpopi-chromium-'));
  const context = await chromium.launchPersistentContext(dir, {
    executablePath: CHROMIUM, headless: true, args: FLAGS, viewport: { width: 1280, height: 800 }, acceptDownloads: true,
  });
  const close = async () => { await context.close(); fs.rmSync(dir, { recursive: true, force: true }); };
  return { context, close };
}

/** Opens the page with `query` (at `viewport` { width, height } when given); collects console
 *  errors and page errors (page and workers).
 *  @param {BrowserContext} context @param {{ viewport?: { width: number, height: number } }} [options] */
export async function openPage(context, query = '', options = {}) {
  const { viewport } = options;
  const page = await context.newPage();
  if (viewport) await page.setViewportSize(viewport);
  /** @type {string[]} */
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  page.on('worker', (w) => w.on('console', (m) => { if (m.type() === 'error') errors.push(`worker: ${m.text()}`); }));
  await page.goto(`${await baseUrl()}/${query ? `?${query}` : ''}`);
  await page.waitForFunction(() => window.mpopi && window.mpopi.status().a.method && window.mpopi.status().b.method, null, { timeout: 20000 });
  return { page, errors };
}

/** @param {Page} page @returns {Promise<Status>} */
export const status = (page) => page.evaluate(() => window.mpopi.status());

/** Waits until `predicate(status)` holds (the predicate runs in the page).
 *  @template A @param {Page} page @param {(s: Status, arg: A) => unknown} predicate @param {A} [arg] */
export async function waitStatus(page, predicate, arg, timeout = 30000) {
  await page.waitForFunction(`(${predicate.toString()})(window.mpopi.status(), ${JSON.stringify(arg ?? null)})`, null, { timeout, polling: 100 });
  return status(page);
}

/** Pixel statistics of the scene canvas: counts of pixels near each given colour, and a hash.
 *  @param {Page} page @param {Record<string, string>} colours */
export function canvasStats(page, colours = {}) {
  return page.evaluate((colours) => {
    const c = /** @type {HTMLCanvasElement} */ (document.querySelector('#scene'));
    const ctx = /** @type {CanvasRenderingContext2D} */ (c.getContext('2d'));
    const { data } = ctx.getImageData(0, 0, c.width, c.height);
    const targets = Object.entries(colours).map(([k, hex]) => /** @type {[string, number, number, number]} */ ([k, parseInt(hex.slice(1, 3), 16), parseInt(hex.slice(3, 5), 16), parseInt(hex.slice(5, 7), 16)]));
    const counts = Object.fromEntries(targets.map(([k]) => [k, 0]));
    let hash = 2166136261, colourful = 0;
    for (let i = 0; i < data.length; i += 4) {
      const r = data[i], g = data[i + 1], b = data[i + 2];
      hash = Math.imul(hash ^ (r * 65536 + g * 256 + b), 16777619) >>> 0;
      if (Math.max(r, g, b) - Math.min(r, g, b) > 60) colourful++;
      for (const [k, tr, tg, tb] of targets) if (Math.abs(r - tr) + Math.abs(g - tg) + Math.abs(b - tb) < 40) counts[k]++;
    }
    return { counts, hash, colourful, pixels: data.length / 4 };
  }, colours);
}

/** Waits for a couple of animation frames (so the canvas shows the latest state). @param {Page} page */
export const frames = (page, n = 3) => page.evaluate((n) => new Promise((/** @type {(v?: unknown) => void} */ r) => { let k = 0; const f = () => (++k >= n ? r() : requestAnimationFrame(f)); requestAnimationFrame(f); }), n);

/** The sample card once the page has drawn the pick (`window.mpopi.card()` no longer null). @param {Page} page */
export async function pickedCard(page, timeout = 10000) {
  await page.waitForFunction(() => window.mpopi.card() !== null, null, { timeout });
  return page.evaluate(() => window.mpopi.card());
}

// The default race (the scenario DEFAULT_SCENARIO of www/scenarios.js): it loads cleanly, both
// controllers advance, the curves and the sampled trajectories are drawn, and the AIS-iteration
// scrubber changes what is drawn.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { ARTIFACTS, openBrowser, openPage, status, waitStatus, canvasStats, frames } from './helpers.mjs';
import { SCENARIOS, DEFAULT_SCENARIO } from '../../www/scenarios.js';

const SC = SCENARIOS.find((s) => s.id === DEFAULT_SCENARIO);

const ORANGE = '#ff9f43';
const BLUE = '#4ea8ff';

test(`default race: the scenario ${SC.title}`, async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context);

  await t.test('both controllers advance and the reward curves gain points', async () => {
    const st = await waitStatus(page, (s) => s.a.steps >= 6 && s.b.steps >= 6, null, 25000);
    assert.equal(st.a.method, SC.a.method);
    assert.equal(st.a.samples, SC.a.samples);
    assert.equal(st.a.iterations, SC.a.ais_iterations);
    assert.equal(st.b.method, SC.b.method);
    assert.equal(st.b.samples, SC.b.samples);
    assert.equal(st.b.iterations, SC.b.ais_iterations);
    assert.equal(await page.evaluate(() => window.mpopi.scenario()), SC.id);
    assert.equal(await page.inputValue('#sel-scenario'), SC.id);
    assert.equal(new URL(page.url()).searchParams.get('seed'), String(SC.seed), 'the scenario\u2019s typical seed');
    assert.match(await page.textContent('#scenario-sentence'), /n = \d+|\d+ seeds/);
    assert.ok(st.a.historyLength >= 6 && st.b.historyLength >= 6, 'per-step metrics are kept');
    assert.match(st.a.digest, /^[0-9a-f]{16}$/);
    assert.ok(st.a.totalReward > 0 && st.b.totalReward > 0, 'the cars drive forward');
    assert.ok(st.a.msPerStep > 0 && st.b.msPerStep > 0);
    await frames(page, 10);
    // Both series are drawn on the reward chart.
    const chart = await page.evaluate(([o, b]) => {
      const c = document.querySelector('[data-chart="reward"] canvas');
      const { data } = c.getContext('2d').getImageData(0, 0, c.width, c.height);
      const near = (i, hex) => Math.abs(data[i] - parseInt(hex.slice(1, 3), 16)) + Math.abs(data[i + 1] - parseInt(hex.slice(3, 5), 16)) + Math.abs(data[i + 2] - parseInt(hex.slice(5, 7), 16)) < 60;
      let a = 0, bb = 0;
      for (let i = 0; i < data.length; i += 4) { if (near(i, o)) a++; if (near(i, b)) bb++; }
      return { a, b: bb };
    }, [ORANGE, BLUE]);
    assert.ok(chart.a > 10 && chart.b > 10, `reward curves drawn (${JSON.stringify(chart)})`);
    await page.screenshot({ path: path.join(ARTIFACTS, 'default-view.png') });
  });

  await t.test('the trajectory layer is drawn in the controllers\u2019 colours', async () => {
    await page.click('#btn-play'); // pause
    await waitStatus(page, (s) => s.inspecting && s.a.inspectedIterations > 0 && s.b.inspectedIterations > 0, null, 15000);
    // Close-ups: at the start of a 4-car race the clouds are short, too small to count on the whole track.
    await page.selectOption('#sel-view', 'closeup');
    await page.waitForTimeout(400);
    await frames(page, 5);
    const withSamples = await canvasStats(page, { orange: ORANGE, blue: BLUE });
    assert.ok(withSamples.counts.orange > 30, `orange plan/car pixels: ${withSamples.counts.orange}`);
    assert.ok(withSamples.counts.blue > 30, `blue plan/car pixels: ${withSamples.counts.blue}`);
    await page.click('#tab-settings');
    await page.uncheck('#show-a');
    await page.uncheck('#show-b');
    await frames(page, 5);
    const without = await canvasStats(page);
    assert.ok(withSamples.colourful > without.colourful + 1500,
      `sampled trajectories add coloured pixels (${withSamples.colourful} with, ${without.colourful} without)`);
    await page.check('#show-a');
    await page.check('#show-b');
    await page.click('#tab-explain');
    await page.selectOption('#sel-view', 'auto');
  });

  await t.test('the AIS-iteration scrubber changes what is drawn', async () => {
    await page.waitForTimeout(400); // let the close-up cameras settle
    await frames(page, 5);
    const max = Number(await page.getAttribute('#scrub', 'max'));
    const L = SC.b.ais_iterations;
    assert.equal(max, L - 1, `B with L = ${L} has iterations 0..${L - 1}`);
    assert.equal(await page.isDisabled('#scrub'), false);
    const last = await canvasStats(page);
    await page.fill('#scrub', '0');
    await page.dispatchEvent('#scrub', 'input');
    await frames(page, 5);
    const first = await canvasStats(page);
    assert.notEqual(first.hash, last.hash, 'iteration 0 looks different from the final iteration');
    const label = await page.textContent('#scrub-label');
    assert.match(label, /ℓ = 0/);
    const text = await page.textContent('.insp[data-side="b"] .insp-text');
    assert.match(text, new RegExp(`ℓ = 0 of ${L} batches`));
    const elites = Math.round(0.2 * SC.b.samples);
    assert.match(text, new RegExp(`${elites} elites`), `B keeps round(0.2 · ${SC.b.samples}) = ${elites} elites`);
    await page.screenshot({ path: path.join(ARTIFACTS, 'paused-iteration-view.png') });
  });

  await t.test('PNG and CSV export', async () => {
    const [png] = await Promise.all([page.waitForEvent('download'), page.click('#btn-png')]);
    assert.match(png.suggestedFilename(), /\.png$/);
    // A projector's size whatever the canvas's here (issue 29 §5): the PNG header's width and height.
    const bytes = fs.readFileSync(await png.path());
    assert.deepEqual([bytes.readUInt32BE(16), bytes.readUInt32BE(20)], [1920, 1080]);
    const [csv] = await Promise.all([page.waitForEvent('download'), page.click('#btn-csv')]);
    assert.match(csv.suggestedFilename(), /\.csv$/);
    const text = await page.evaluate(() => window.mpopi.csv());
    const lines = text.trim().split('\n');
    assert.match(lines[0], /^controller,planner,steps,time_s,reward,total_reward/);
    const st = await status(page);
    assert.equal(lines.length, 1 + st.a.historyLength + st.b.historyLength);
  });

  await t.test('no console errors', () => {
    assert.deepEqual(errors, []);
  });
});

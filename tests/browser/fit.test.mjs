// Text that must not be cut (issue 23 §6.3), at a small laptop (1024×640), a laptop (1280×720)
// and a phone (390×844), read from the DOM (an element's content wider or taller than its box)
// and from the renderer's report of the canvas labels: the scenario's verdict tag (the 4-car race
// and the 1-car race at 1125, the tour's "Not always" stop), the AIS slider's hint for every
// batch, every cell of the race's table, the one-state comparison's captions, the header's claim
// on the phone; beside the race (1280×720) the table and the five live charts fit the column.
// The MuJoCo scenarios' claims fit the laptop's header. On the phone the tour's card leaves the
// outlined Side by side menu clear (§6.6).
// Screenshots: test-artifacts/fit-*.png.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { ARTIFACTS, openBrowser, openPage, waitStatus, frames } from './helpers.mjs';
import { STOPS } from '../../www/tour.js';

const SIZES = [[1280, 720], [1024, 640], [390, 844]];

/** The elements among `selectors` whose text is cut: content wider or taller than the box that
 *  clips it, or reaching past its parent's right edge. */
function cutTexts(page, selectors) {
  return page.evaluate((selectors) => {
    const out = [];
    for (const sel of selectors) {
      for (const e of document.querySelectorAll(sel)) {
        if (!e.getClientRects().length || !e.textContent.trim()) continue;
        let parent = e.parentElement;
        while (parent && getComputedStyle(parent).display === 'contents') parent = parent.parentElement; // no box of its own
        const r = e.getBoundingClientRect(), p = parent.getBoundingClientRect();
        const wide = e.scrollWidth > e.clientWidth + 1, tall = e.scrollHeight > e.clientHeight + 1;
        if (wide || tall || r.right > p.right + 1) out.push(`${sel}: "${e.textContent.trim()}" (${e.scrollWidth}×${e.scrollHeight} in ${e.clientWidth}×${e.clientHeight})`);
      }
    }
    return out;
  }, selectors);
}

/** Whether the Scenario menu shows its selected title whole (a select draws it clipped). */
function menuFits(page) {
  return page.evaluate(() => {
    const sel = document.querySelector('#sel-scenario'), cs = getComputedStyle(sel);
    const ctx = document.createElement('canvas').getContext('2d');
    ctx.font = `${cs.fontWeight} ${cs.fontSize} ${cs.fontFamily}`;
    const text = sel.options[sel.selectedIndex].text;
    const room = sel.clientWidth - parseFloat(cs.paddingLeft) - parseFloat(cs.paddingRight) - 16; // the arrow
    return { fits: ctx.measureText(text).width <= room, text, width: Math.round(ctx.measureText(text).width), room: Math.round(room) };
  });
}

const paused = (n) => `(s) => s.a.steps === ${n} && s.b.steps === ${n} && !s.playing && s.a.inspectedIterations > 0 && s.b.inspectedIterations > 0`;

test('no text is cut at three sizes', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  for (const [width, height] of SIZES) {
    await t.test(`${width}×${height}`, async () => {
      const size = { viewport: { width, height } };
      const { page, errors } = await openPage(context, 'scenario=cars4-750&steps=30', size);
      await page.waitForFunction(`(${paused(30)})(window.mpopi.status())`, null, { timeout: 90000, polling: 200 });
      await frames(page, 5);
      await page.screenshot({ path: path.join(ARTIFACTS, `fit-${width}x${height}.png`) });
      assert.deepEqual(await cutTexts(page, ['#scenario-verdict', '#claim', '#legend', '.insp h4', '#scrub-label']), []);
      const menu = await menuFits(page);
      assert.ok(menu.fits, `the Scenario menu shows its title whole: ${JSON.stringify(menu)}`);
      if (width > 760 && width < 1200) await page.click('#tab-numbers');
      assert.deepEqual(await cutTexts(page, ['#summary td', '#summary th']), []);
      // The slider's hint for every batch (ℓ = 0, a middle one, the last).
      for (const l of [0, 2, 4]) {
        await page.fill('#scrub', String(l));
        await page.dispatchEvent('#scrub', 'input');
        await frames(page);
        assert.match(await page.textContent('#scrub-hint'), new RegExp(`^ℓ = ${l}:`));
        assert.deepEqual(await cutTexts(page, ['#scrub-hint']), [], `ℓ = ${l}`);
      }
      // Every canvas label of the race's panels, unshortened.
      for (const [id, h] of Object.entries(await page.evaluate(() => window.mpopi.hud()))) assert.ok(h.full && h.labels, `${id}: ${JSON.stringify(h)}`);
      if (width >= 1200) {
        // Beside the race the table and the five live charts fit the column's height (the
        // cost-per-batch figure above the table is counted apart: issue 23's, not the race's).
        const fit = await page.evaluate(() => {
          const m = document.querySelector('.metrics'), cs = getComputedStyle(m);
          const table = document.querySelector('#summary').getBoundingClientRect();
          const charts = [...document.querySelectorAll('#charts .chart')].map((c) => c.getBoundingClientRect());
          return { need: charts[charts.length - 1].bottom - table.top, room: m.clientHeight - parseFloat(cs.paddingTop) - parseFloat(cs.paddingBottom), charts: charts.length, least: Math.min(...charts.map((c) => c.height)) };
        });
        assert.equal(fit.charts, 5);
        assert.ok(fit.need <= fit.room, `the table and the charts need ${fit.need} px of the column's ${fit.room}`);
        assert.ok(fit.least >= 60, `every chart keeps a readable plot: ${fit.least} px`);
      }
      if (width < 760) {
        const claim = await page.evaluate(() => { const c = document.querySelector('#claim'); return { text: c.textContent, h: c.scrollHeight, box: c.clientHeight }; });
        assert.ok(claim.h <= claim.box + 1, `the whole claim shows on the phone: ${JSON.stringify(claim)}`);
      }
      // The one-state comparison: both panels' captions and HUD lines whole.
      await page.click('.btn-compare[data-side="a"]');
      await waitStatus(page, () => window.mpopi.compare() !== null, null, 30000);
      await frames(page, 3);
      const hud = await page.evaluate(() => window.mpopi.hud());
      assert.deepEqual(Object.keys(hud).sort(), ['a', 'a2']);
      for (const [id, h] of Object.entries(hud)) assert.ok(h.full && h.labels, `comparison, ${id}: ${JSON.stringify(h)}`);
      await page.screenshot({ path: path.join(ARTIFACTS, `fit-compare-${width}x${height}.png`) });
      assert.deepEqual(errors, []);
      await page.close();
      // The 1-car race at 1125, the tour's "Not always" stop: its longer tag whole.
      const one = await openPage(context, 'scenario=car1-1125&paused=1', size);
      await frames(one.page, 3);
      assert.match(await one.page.textContent('#scenario-verdict'), /near tie: CE 375×3 slightly ahead on reward\/step only, n = 10/);
      assert.deepEqual(await cutTexts(one.page, ['#scenario-verdict', '#claim']), []);
      await one.page.close();
    });
  }
});

test('the MuJoCo scenarios’ claims fit the laptop’s two header lines', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  for (const sc of ['half-cheetah-live', 'half-cheetah-replay', 'ant-replay']) {
    const { page, errors } = await openPage(context, `scenario=${sc}&paused=1`, { viewport: { width: 1024, height: 640 } });
    assert.deepEqual(await cutTexts(page, ['#claim', '#scenario-verdict']), [], sc);
    const menu = await menuFits(page);
    assert.ok(menu.fits, `${sc}: the Scenario menu shows its title whole: ${JSON.stringify(menu)}`);
    // The live one states the speed measured in the page (scenarios-mujoco.js), not "about one".
    if (sc === 'half-cheetah-live') assert.match(await page.textContent('#claim'), /planned live: about \d+(\.\d)? steps\/s per side/);
    assert.deepEqual(errors, []);
    await page.close();
  }
});

test('on a phone the tour’s card leaves the outlined Side by side menu clear', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, 'paused=1', { viewport: { width: 390, height: 844 } });
  const at = STOPS.findIndex((s) => s.targets.includes('#sel-multiples'));
  assert.ok(at >= 0, 'a stop outlines the Side by side menu');
  await page.click('#btn-tour');
  for (let i = 0; i <= at; i++) {
    await page.waitForFunction((i) => { const t = window.mpopi.tour(); return t.index === i && t.arrived; }, i, { timeout: 120000, polling: 100 });
    if (i < at) await page.click('#tour-next');
  }
  await frames(page, 5);
  const rects = await page.evaluate(() => {
    const box = (sel) => { const r = document.querySelector(sel).getBoundingClientRect(); return { x: r.x, y: r.y, w: r.width, h: r.height }; };
    return { card: box('#tour-card'), menu: box('#sel-multiples') };
  });
  await page.screenshot({ path: path.join(ARTIFACTS, 'fit-tour-side-by-side-390x844.png') });
  const { card, menu } = rects;
  const overlaps = card.x < menu.x + menu.w && card.x + card.w > menu.x && card.y < menu.y + menu.h && card.y + card.h > menu.y;
  assert.equal(overlaps, false, `the card ${JSON.stringify(card)} leaves the menu ${JSON.stringify(menu)} clear`);
  assert.ok(menu.y >= 0 && menu.y + menu.h <= 844, 'the menu is on the screen');
  assert.deepEqual(errors, []);
});

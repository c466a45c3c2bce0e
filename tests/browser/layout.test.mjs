// The default page at a small laptop (1024×640), a laptop (1280×720), a phone (390×844) and a
// desktop (1440×900): the race canvas, the transport controls and both sides' HUDs (drawn in
// the canvas; the renderer reports where) are inside the first viewport, without scrolling. On
// the phone the header does not overflow sideways and the race comes before the panels.
// Screenshots: test-artifacts/layout-WxH.png.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { ARTIFACTS, openBrowser, openPage, waitStatus, frames } from './helpers.mjs';

const SIZES = [[1024, 640], [1280, 720], [390, 844], [1440, 900]];
const TRANSPORT = ['#btn-play', '#btn-step', '#btn-reset', '#sel-speed', '#sel-view'];

/** Bounding boxes (viewport px) of the canvas, the transport controls, each HUD, the panels. */
function boxes(page) {
  return page.evaluate((transport) => {
    const box = (el) => { const r = el.getBoundingClientRect(); return { x: r.x, y: r.y, w: r.width, h: r.height }; };
    const canvas = box(document.querySelector('#scene'));
    const hud = {};
    for (const [id, r] of Object.entries(window.mpopi.hud())) hud[id] = { x: canvas.x + r.x, y: canvas.y + r.y, w: r.w, h: r.h, full: r.full, room: r.room };
    const top = document.querySelector('.top');
    const overflow = [...top.querySelectorAll('*')].filter((e) => e.getClientRects().length)
      .map((e) => ({ el: e.id || e.className || e.tagName, right: e.getBoundingClientRect().right }))
      .filter((e) => e.right > innerWidth + 0.5);
    return {
      vw: innerWidth, vh: innerHeight, scrollY, pageWidth: document.documentElement.scrollWidth,
      canvas, hud, transport: Object.fromEntries(transport.map((s) => [s, box(document.querySelector(s))])),
      header: { ...box(top), scrollWidth: top.scrollWidth, clientWidth: top.clientWidth, overflow },
      title: box(document.querySelector('.brand h1')),
      sidebar: box(document.querySelector('.sidebar')), metrics: box(document.querySelector('.metrics')),
    };
  }, TRANSPORT);
}

function assertInside(b, r, what) {
  const ok = r.w > 0 && r.h > 0 && r.x >= -0.5 && r.y >= -0.5 && r.x + r.w <= b.vw + 0.5 && r.y + r.h <= b.vh + 0.5;
  assert.ok(ok, `${what} lies within the first ${b.vw}×${b.vh} viewport: ${JSON.stringify(r)}`);
}

test('layouts: the race fits the first screen', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  for (const [width, height] of SIZES) {
    await t.test(`${width}×${height}`, async () => {
      const { page, errors } = await openPage(context, '', { viewport: { width, height } });
      await waitStatus(page, (s) => s.a.steps >= 3 && s.b.steps >= 3, null, 30000);
      await frames(page, 5);
      const b = await boxes(page);
      await page.screenshot({ path: path.join(ARTIFACTS, `layout-${width}x${height}.png`) });
      assert.equal(b.scrollY, 0);
      assert.ok(b.pageWidth <= width, `no horizontal scrolling (page is ${b.pageWidth} px wide)`);
      assertInside(b, b.canvas, 'the race canvas');
      assert.ok(b.canvas.w >= 0.45 * width && b.canvas.h >= 0.5 * height, `the canvas is large: ${b.canvas.w}×${b.canvas.h}`);
      for (const [sel, r] of Object.entries(b.transport)) assertInside(b, r, `transport control ${sel}`);
      for (const id of ['a', 'b']) {
        const r = b.hud[id];
        assert.ok(r, `HUD of ${id} is drawn`);
        assertInside(b, r, `HUD of ${id}`);
        assert.ok(r.x >= b.canvas.x - 0.5 && r.y >= b.canvas.y - 0.5 && r.x + r.w <= b.canvas.x + b.canvas.w + 0.5 && r.y + r.h <= b.canvas.y + b.canvas.h + 0.5, `HUD of ${id} lies on the canvas`);
        assert.equal(r.full, true, `HUD of ${id} shows its lines unshortened`);
        // Whatever the numbers (a slow machine's 1000 ms/step, an ESS of 12.5), not only this run's.
        assert.equal(r.room, true, `HUD of ${id} has room for its widest live line`);
      }
      assertInside(b, b.title, 'the title');
      if (width < 760) {
        assert.ok(b.header.scrollWidth <= b.header.clientWidth, `header does not overflow (${b.header.scrollWidth} > ${b.header.clientWidth})`);
        assert.deepEqual(b.header.overflow, [], 'nothing in the header reaches past the right edge');
        const bottom = b.canvas.y + b.canvas.h;
        assert.ok(bottom <= b.metrics.y && bottom <= b.sidebar.y, 'the race comes before the panels');
      }
      if (width > 760 && width < 1200) {
        // A laptop: the side column's tabs are on the first screen, Numbers shown; "How it works"
        // opens the explanation there (its first lines in view), and Numbers brings the metrics back.
        assertInside(b, b.sidebar, 'the tabbed side column');
        assertInside(b, { ...b.metrics, h: Math.min(b.metrics.h, 200) }, 'the numbers');
        for (const tab of ['#tab-numbers', '#tab-explain', '#tab-settings', '#tab-experiment']) {
          const r = await page.evaluate((sel) => { const e = document.querySelector(sel).getBoundingClientRect(); return { x: e.x, y: e.y, w: e.width, h: e.height }; }, tab);
          assertInside(b, r, `the ${tab} tab`);
        }
        await page.click('#tab-explain');
        const shown = await page.evaluate(() => {
          const watch = document.querySelector('#scenario-watch').getBoundingClientRect();
          return { metrics: document.querySelector('.metrics').getClientRects().length, watch: { x: watch.x, y: watch.y, w: watch.width, h: Math.min(watch.height, 60) } };
        });
        assert.equal(shown.metrics, 0, 'the explanation takes the numbers’ place');
        assertInside(b, shown.watch, 'the explanation’s first lines');
        await page.screenshot({ path: path.join(ARTIFACTS, `layout-${width}x${height}-explain.png`) });
        await page.click('#tab-numbers');
        assert.ok(await page.evaluate(() => document.querySelector('.metrics').getClientRects().length > 0), 'Numbers shows the metrics again');
      }
      assert.deepEqual(errors, []);
      await page.close();
    });
  }
});

// The guided tour ("Show me"): every stop opens its scenario, runs to its control step and
// pauses there with its targets outlined; "Explore from here" leaves the race exactly as it is
// and "Resume tour" comes back. The stops' measured claims are verbatim parts of the scenario
// texts (www/scenarios.js), so the tour says nothing the measurements do not.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { ARTIFACTS, openBrowser, openPage, status, frames } from './helpers.mjs';
import { STOPS } from '../../www/tour.js';
import { SCENARIOS } from '../../www/scenarios.js';

const tour = (page) => page.evaluate(() => window.mpopi.tour());

test('the guided tour', async (t) => {
  await t.test('every stop names a scenario and quotes only its measured texts', () => {
    assert.ok(STOPS.length >= 5 && STOPS.length <= 9);
    for (const stop of STOPS) {
      const sc = SCENARIOS.find((x) => x.id === stop.scenario);
      assert.ok(sc, stop.scenario);
      const measured = `${sc.title} ${sc.watch} ${sc.sentence}`;
      for (const c of stop.claims) {
        assert.ok(stop.text.includes(c), `${stop.title}: the text states "${c}"`);
        assert.ok(measured.includes(c), `${stop.title}: "${c}" is in ${sc.id}'s texts`);
      }
      // Every number with a decimal point in the text is one of its claims.
      for (const num of stop.text.match(/\d+\.\d+/g) || []) assert.ok(stop.claims.some((c) => c.includes(num)), `${stop.title}: ${num} is claimed`);
      // Where a panel sits depends on the window (the cost-per-batch chart moves to the sidebar at
      // 1200 px and wider): a stop points at its outlined target, never at a corner of the page.
      assert.doesNotMatch(stop.text, /\b(top|bottom) (right|left)\b/i, `${stop.title}: no fixed place on the page`);
    }
  });

  const { context, close } = await openBrowser();
  t.after(close);

  await t.test('walks all stops; Explore from here keeps the state', async () => {
    const { page, errors } = await openPage(context, 'paused=1');
    assert.equal(await page.textContent('#btn-tour'), 'Show me');
    await page.click('#btn-tour');
    for (let i = 0; i < STOPS.length; i++) {
      const stop = STOPS[i];
      await page.waitForFunction((i) => { const t = window.mpopi.tour(); return t.index === i && t.arrived; }, i, { timeout: 120000, polling: 100 });
      const st = await status(page);
      assert.equal(st.a.steps, stop.step, `stop ${i + 1}: A at step ${stop.step}`);
      assert.equal(st.b.steps, stop.step, `stop ${i + 1}: B at step ${stop.step}`);
      assert.equal(st.playing, false);
      assert.ok(!st.a.running && !st.b.running, 'both paused');
      assert.equal(await page.evaluate(() => window.mpopi.scenario()), stop.scenario);
      assert.equal(st.multiples, stop.view.multiples);
      const tr = await tour(page);
      assert.deepEqual(tr.targets, stop.targets);
      // Each target is outlined by a visible ring around it (the rings follow their targets
      // frame by frame, so give a panel's late text a few frames to settle).
      await page.waitForFunction(() => [...document.querySelectorAll('.tour-ring')].every((r) => { const b = r.getBoundingClientRect(); const e = document.querySelector(r.dataset.target).getBoundingClientRect(); return b.left <= e.left && b.right >= e.right && b.top <= e.top && b.bottom >= e.bottom; }), null, { timeout: 3000, polling: 'raf' }).catch(() => {});
      const rings = await page.$$eval('.tour-ring', (rs) => rs.map((r) => { const b = r.getBoundingClientRect(); const el = document.querySelector(r.dataset.target).getBoundingClientRect(); return { w: b.width, h: b.height, inside: b.left <= el.left && b.right >= el.right && b.top <= el.top && b.bottom >= el.bottom, hidden: r.hidden }; }));
      assert.equal(rings.length, stop.targets.length);
      for (const r of rings) assert.ok(r.w > 10 && r.h > 10 && r.inside && !r.hidden, JSON.stringify(r));
      assert.equal(await page.textContent('#tour-text'), stop.text);
      assert.match(await page.textContent('#tour-status'), new RegExp(`Paused at control step ${stop.step}\\.`));
      // The card covers none of the targets.
      const overlap = await page.evaluate(() => {
        const c = document.querySelector('#tour-card').getBoundingClientRect();
        return [...document.querySelectorAll('.tour-ring')].some((r) => { const b = r.getBoundingClientRect(); return c.left < b.right - 4 && c.right > b.left + 4 && c.top < b.bottom - 4 && c.bottom > b.top + 4; });
      });
      assert.equal(overlap, false, `stop ${i + 1}: the card does not cover the outline`);
      await frames(page);
      await page.screenshot({ path: path.join(ARTIFACTS, `tour-stop-${i + 1}.png`) });

      if (i === 2) {
        // Leave the tour here: nothing about the race changes.
        const before = { st: await status(page), url: page.url() };
        await page.click('#tour-explore');
        await page.waitForTimeout(1500);
        const after = { st: await status(page), url: page.url() };
        assert.equal(await page.isHidden('#tour-card'), true);
        assert.equal(await page.locator('.tour-ring').count(), 0);
        assert.equal(after.url, before.url);
        for (const id of ['a', 'b']) {
          assert.equal(after.st[id].steps, before.st[id].steps);
          assert.equal(after.st[id].digest, before.st[id].digest);
          assert.equal(after.st[id].running, false);
        }
        assert.equal(after.st.playing, false);
        assert.equal(after.st.multiples, before.st.multiples, 'the small multiples stay');
        assert.equal(await page.textContent('#btn-tour'), `Resume tour (3/${STOPS.length})`);
        // Resume: back at the same stop, without re-running.
        await page.click('#btn-tour');
        await page.waitForFunction(() => { const t = window.mpopi.tour(); return t.active && t.index === 2 && t.arrived; }, null, { timeout: 30000 });
        assert.equal((await status(page)).b.digest, before.st.b.digest);
      }
      if (i === 1) {
        // Back and forth between two stops of the same run.
        await page.click('#tour-back');
        await page.waitForFunction(() => { const t = window.mpopi.tour(); return t.index === 0 && t.arrived; }, null, { timeout: 60000 });
        await page.click('#tour-next');
        await page.waitForFunction(() => { const t = window.mpopi.tour(); return t.index === 1 && t.arrived; }, null, { timeout: 60000 });
      }
      await page.click('#tour-next');
    }
    const tr = await tour(page);
    assert.equal(tr.active, false);
    assert.equal(tr.started, false);
    assert.equal(await page.textContent('#btn-tour'), 'Show me');
    assert.deepEqual(errors, []);
    await page.close();
  });

  await t.test('on a laptop (1024×640) every outlined target is shown, the Numbers tab’s chart included', async () => {
    const { page, errors } = await openPage(context, 'paused=1', { viewport: { width: 1024, height: 640 } });
    await page.click('#tab-explain');
    await page.click('#btn-tour');
    for (let i = 0; i < STOPS.length; i++) {
      await page.waitForFunction((i) => { const t = window.mpopi.tour(); return t.index === i && t.arrived; }, i, { timeout: 120000, polling: 100 });
      await frames(page, 3);
      const rings = await page.$$eval('.tour-ring', (rs) => rs.map((r) => { const b = r.getBoundingClientRect(); const el = document.querySelector(r.dataset.target); const e = el.getBoundingClientRect(); return { target: r.dataset.target, shown: el.getClientRects().length > 0, w: b.width, h: b.height, inside: b.left <= e.left && b.right >= e.right && b.top <= e.top && b.bottom >= e.bottom }; }));
      for (const r of rings) assert.ok(r.shown && r.w > 10 && r.h > 10 && r.inside, `stop ${i + 1}: ${JSON.stringify(r)}`);
      if (STOPS[i].targets.some((sel) => sel.includes('data-chart'))) {
        assert.equal(await page.getAttribute('#tab-numbers', 'aria-selected'), 'true', 'the chart’s stop shows the Numbers tab');
        await page.screenshot({ path: path.join(ARTIFACTS, `tour-stop-${i + 1}-1024x640.png`) });
      }
      await page.click('#tour-next');
    }
    assert.deepEqual(errors, []);
    await page.close();
  });
});

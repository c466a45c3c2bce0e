// Links that leave fields out: without `env` (and without `scenario`) the fields still apply, to
// car racing's defaults (the 1-car race at 1125), and fields the page cannot apply are named in
// a visible notice instead of vanishing. A link with `scenario=ID` applies its fields on top of
// that preset.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openBrowser, openPage, waitStatus } from './helpers.mjs';

const banner = (page) => page.evaluate(() => { const b = document.querySelector('#banner'); return b.hidden ? null : b.querySelector('.banner-text').textContent; });

test('links without env, and fields a link cannot apply', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);

  await t.test('?cars=4&b.samples=300 applies both, on car racing', async () => {
    const { page, errors } = await openPage(context, 'cars=4&b.samples=300&paused=1');
    const st = await waitStatus(page, (s) => s.a.steps === 0 && s.b.samples != null);
    assert.equal(st.env, 'car-racing');
    assert.equal(st.b.samples, 300);
    assert.equal(st.a.samples, 1125, 'the other side keeps car racing\u2019s defaults');
    const url = new URL(page.url()).searchParams;
    assert.equal(url.get('env'), 'car-racing');
    assert.equal(url.get('cars'), '4');
    assert.equal(url.get('b.samples'), '300');
    assert.equal(await page.inputValue('#f-cars'), '4');
    assert.equal(await banner(page), null, 'nothing was ignored, so no notice');
    await page.click('#btn-step');
    await waitStatus(page, (s) => s.a.steps === 1 && s.b.steps === 1, null, 30000);
    assert.deepEqual(errors, []);
    await page.close();
  });

  await t.test('?scenario=car1-starved&b.samples=60 applies the field on top of the preset', async () => {
    const { page, errors } = await openPage(context, 'scenario=car1-starved&b.samples=60&paused=1');
    const st = await waitStatus(page, (s) => s.b.samples != null);
    assert.equal(st.a.method, 'mppi');
    assert.equal(st.a.samples, 150);
    assert.equal(st.b.method, 'cma');
    assert.equal(st.b.samples, 60);
    assert.equal(await page.evaluate(() => window.mpopi.scenario()), null, 'edited: no longer the preset');
    assert.deepEqual(errors, []);
    await page.close();
  });

  await t.test('unknown fields are named in a notice; the rest applies', async () => {
    const { page, errors } = await openPage(context, 'b.samples=200&seed=9&bogus=1&a.nope=2&view=zoom&paused=1');
    const st = await waitStatus(page, (s) => s.b.samples != null);
    assert.equal(st.b.samples, 200);
    assert.equal(new URL(page.url()).searchParams.get('seed'), '9');
    assert.equal(await page.isVisible('#banner'), true);
    const text = await banner(page);
    assert.match(text, /Ignored/);
    for (const f of ['bogus=1', 'a.nope=2', 'view=zoom']) assert.ok(text.includes(f), `notice names ${f}: ${text}`);
    assert.ok(!text.includes('b.samples') && !text.includes('seed'), 'applied fields are not listed');
    await page.click('#banner .banner-close');
    assert.equal(await page.isVisible('#banner'), false, 'the notice can be dismissed');
    assert.deepEqual(errors, []);
    await page.close();
  });

  await t.test('an unknown env and MountainCar-less fields are named too', async () => {
    const { page } = await openPage(context, 'env=moon&b.samples=250&scenario=nope&paused=1');
    const st = await waitStatus(page, (s) => s.b.samples != null);
    assert.equal(st.env, 'car-racing');
    assert.equal(st.b.samples, 250);
    assert.match(await banner(page), /env=moon/);
    assert.match(await banner(page), /scenario=nope/);
    await page.close();
    const mc = await openPage(context, 'env=mountain-car&cars=3&max_steps=50&paused=1');
    const st2 = await waitStatus(mc.page, (s) => s.b.samples != null);
    assert.equal(st2.env, 'mountain-car');
    const text = await banner(mc.page);
    assert.match(text, /cars=3/);
    assert.match(text, /max_steps=50/);
    await mc.page.close();
  });
});

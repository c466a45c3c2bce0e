// The same push for both: the Push button schedules one kick for both sides at the same control
// step; the schedule is in the URL, the CSV and the CLI command, and the pushed run's digests
// equal the CLI's with the same --disturb.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { ARTIFACTS, openBrowser, openPage, status, waitStatus, frames } from './helpers.mjs';

const QUERY = 'env=car-racing&cars=1&seed=3&a.method=mppi&a.samples=300&b.method=ce&b.samples=100&b.ais_iterations=3&paused=1';
const PUSH_AT = 6;
const N = 14;

async function stepTo(page, n) {
  const from = (await status(page)).a.steps;
  for (let i = from + 1; i <= n; i++) {
    await page.click('#btn-step');
    await waitStatus(page, (s, i) => s.a.steps === i && s.b.steps === i && !s.a.running && !s.b.running, i);
  }
}

test('a push hits both sides at the same step and replays', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, QUERY);
  await stepTo(page, PUSH_AT);
  await page.click('#btn-push');
  await waitStatus(page, (s) => s.a.disturb !== null);
  assert.match(new URL(page.url()).searchParams.get('disturb'), new RegExp(`^${PUSH_AT}:kick:3$`));
  await stepTo(page, PUSH_AT + 1);
  const pushed = await status(page);
  assert.equal(pushed.a.kick, 3);
  assert.equal(pushed.b.kick, 3);
  await frames(page);
  await page.screenshot({ path: path.join(ARTIFACTS, 'pushed-race.png') });
  await stepTo(page, N);
  const st = await status(page);

  await t.test('the CSV records the push', async () => {
    const csv = await page.evaluate(() => window.mpopi.csv());
    const [head, ...rows] = csv.trim().split('\n').map((l) => l.split(','));
    const k = head.indexOf('kick'), s = head.indexOf('steps');
    assert.ok(k > 0);
    const kicked = rows.filter((r) => Number(r[k]) !== 0).map((r) => [r[0], Number(r[s])]);
    assert.deepEqual(kicked, [['a', PUSH_AT + 1], ['b', PUSH_AT + 1]]);
  });

  await t.test('the pushed run differs from the unpushed one and its URL replays it', async () => {
    const plain = await openPage(context, `${QUERY.replace('&paused=1', '')}&steps=${N}`);
    const p = await waitStatus(plain.page, (s, n) => !s.playing && s.a.steps === n && s.b.steps === n, N, 60000);
    assert.notEqual(p.a.digest, st.a.digest);
    assert.notEqual(p.b.digest, st.b.digest);
    await plain.page.close();
    const url = new URL(page.url()).search.slice(1).replace('&paused=1', '');
    const again = await openPage(context, `${url}&steps=${N}`);
    const r = await waitStatus(again.page, (s, n) => !s.playing && s.a.steps === n && s.b.steps === n, N, 60000);
    assert.equal(r.a.digest, st.a.digest);
    assert.equal(r.b.digest, st.b.digest);
    await again.page.close();
  });

  const cli = process.env.MPOPI_CLI;
  await t.test('the CLI with the same --disturb gives the same digests', { skip: !(cli && fs.existsSync(cli)) && 'MPOPI_CLI is unset' }, async () => {
    const commands = (await page.textContent('#cli')).split('\n').filter((l) => l.startsWith('mpopi run'));
    assert.equal(commands.length, 2);
    for (const [cmd, expected] of [[commands[0], st.a.digest], [commands[1], st.b.digest]]) {
      assert.match(cmd, new RegExp(`--max-steps ${N} .*--disturb ${PUSH_AT}:kick:3`));
      const out = execFileSync(cli, ['run', ...cmd.split(/\s+/).slice(2), '--threads', '1'], { encoding: 'utf8' });
      const trial = JSON.parse(out.split('\n').find((l) => l.includes('"type":"trial"')));
      assert.equal(trial.digest, expected, cmd);
    }
  });

  await t.test('the charts mark the push; Reset says the schedule stays in force', async () => {
    await page.waitForFunction((at) => window.mpopi.marks().some((m) => m.kind === 'push' && m.step === at), PUSH_AT, { timeout: 5000 });
    const key = page.locator('#charts .chart-key');
    assert.ok(await key.isVisible());
    assert.match(await key.textContent(), /solid yellow line: a push \(both sides\)/);
    await page.click('#btn-reset');
    assert.match(await page.textContent('#banner'), new RegExp(`Restarted with the run’s schedule ${PUSH_AT}:kick:3: pushes and mid-race changes are part of its settings .* apply again`));
    const again = await waitStatus(page, (s) => s.a.steps === 0 && s.a.disturb !== null);
    assert.equal(again.a.disturb, `${PUSH_AT}:kick:3`, 'the reset race keeps the push');
  });

  await t.test('no console errors', () => assert.deepEqual(errors, []));
});

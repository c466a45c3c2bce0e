// The URL holds the whole configuration: reopening it reproduces the same run step for step
// (same digest after the same number of steps), by URL (`steps=N`) and with the Step button,
// and the CLI command the page shows gives the same digest natively.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { ROOT, openBrowser, openPage, waitStatus } from './helpers.mjs';

const N = 12;
const START = 'env=car-racing&cars=1&seed=7&a.method=mppi&a.samples=300&b.method=cma&b.samples=100&b.ais_iterations=3';

async function runTo(context, query, n) {
  const { page, errors } = await openPage(context, `${query}&steps=${n}`);
  const st = await waitStatus(page, (s, n) => !s.playing && s.a.steps === n && s.b.steps === n, n, 60000);
  return { page, errors, st };
}

test('a configuration URL reproduces the same run', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  // Let the page expand the short query into its full configuration URL.
  const first = await openPage(context, `${START}&paused=1`);
  const full = new URL(first.page.url()).search.slice(1);
  assert.match(full, /b\.method=cma/);
  assert.match(full, /a\.action_std=/);
  await first.page.close();

  const one = await runTo(context, full, N);
  const two = await runTo(context, full, N);
  await t.test('two loads of the URL give the same digests', () => {
    assert.equal(two.st.a.digest, one.st.a.digest);
    assert.equal(two.st.b.digest, one.st.b.digest);
    assert.equal(two.st.a.totalReward, one.st.a.totalReward);
    assert.notEqual(one.st.a.digest, one.st.b.digest);
  });

  await t.test('stepping with the Step button gives the same digests', async () => {
    const { page } = await openPage(context, `${full}&paused=1`);
    for (let i = 1; i <= N; i++) {
      await page.click('#btn-step');
      await waitStatus(page, (s, i) => s.a.steps === i && s.b.steps === i, i);
    }
    const st = await waitStatus(page, (s) => s.a.digest && s.b.digest);
    assert.equal(st.a.digest, one.st.a.digest);
    assert.equal(st.b.digest, one.st.b.digest);
    await page.close();
  });

  const cli = process.env.MPOPI_CLI || path.join(ROOT, 'target', 'release', 'mpopi');
  await t.test('the CLI command shown on the page gives the same digest', { skip: !fs.existsSync(cli) && `no CLI at ${cli}` }, async () => {
    const text = await one.page.textContent('#cli');
    const commands = text.split('\n').filter((l) => l.startsWith('mpopi run'));
    assert.equal(commands.length, 2);
    for (const [cmd, expected] of [[commands[0], one.st.a.digest], [commands[1], one.st.b.digest]]) {
      assert.match(cmd, new RegExp(`--max-steps ${N} `));
      const args = cmd.split(/\s+/).slice(2).concat(['--threads', '1']);
      const out = execFileSync(cli, ['run', ...args], { encoding: 'utf8' });
      const trial = JSON.parse(out.split('\n').find((l) => l.includes('"type":"trial"')));
      assert.equal(trial.steps, N);
      assert.equal(trial.digest, expected, `native ${cmd}`);
    }
  });

  await t.test('no console errors', () => assert.deepEqual([...one.errors, ...two.errors], []));
});

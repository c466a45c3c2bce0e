// The Experiment tab: a small experiment (1 car, MPPI 150 against CMA-ES 50×3, 30-step episodes,
// 3 seeds) runs on the race's budget of workers; every seed's digest and outcome equal the CLI's
// `mpopi run ... --trials 3 --seed S --json` (MPOPI_CLI), the table's means equal the CLI's
// summary, the CSV has one row per trial, a row opens its seed in the race, and the permalink
// reruns the same experiment.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { ARTIFACTS, ROOT, openBrowser, openPage, waitStatus } from './helpers.mjs';

const QUERY = 'env=car-racing&cars=1&seed=1&max_steps=30&a.method=mppi&a.samples=150&b.method=cma&b.samples=50&b.ais_iterations=3&paused=1';
const N = 3, S = 4;

const experiment = (page) => page.evaluate(() => window.mpopi.experiment());
const finished = (page) => page.waitForFunction((n) => { const e = window.mpopi.experiment(); return e && e.n === n && !e.running && e.done === 2 * n; }, N, { timeout: 120000, polling: 200 });

test('experiment tab', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, QUERY);
  await page.click('#tab-experiment');
  await page.fill('#exp-n', String(N));
  await page.fill('#exp-seed', String(S));
  await page.click('#exp-run');
  await finished(page);
  const exp = await experiment(page);
  await page.screenshot({ path: path.join(ARTIFACTS, 'experiment-tab.png') });

  const perSide = (await page.evaluate(() => window.mpopi.pools())).a.size;
  await t.test('every seed of both sides ran, on the race’s budget of workers (both sides’ pools)', () => {
    assert.equal(exp.error, null);
    assert.equal(exp.workers, Math.min(2 * N, 2 * perSide), `${exp.workers} workers, ${perSide} a side`);
    for (const side of ['a', 'b']) {
      assert.equal(exp.results[side].length, N);
      exp.results[side].forEach((r, i) => {
        assert.equal(r.trial, i);
        assert.equal(r.seed, String(S + i));
        assert.equal(r.steps, 30);
        assert.match(r.digest, /^[0-9a-f]{16}$/);
      });
    }
    assert.equal(exp.results.a[0].planner, 'mppi');
    assert.equal(exp.results.b[0].planner, 'cma');
    const rows = exp.csv.trim().split('\n');
    assert.match(rows[0], /^side,planner,trial,seed,digest,success,steps,total_reward,reward_per_step/);
    assert.equal(rows.length, 1 + 2 * N);
  });

  const cli = process.env.MPOPI_CLI || path.join(ROOT, 'target', 'release', 'mpopi');
  await t.test('digests and numbers equal the CLI\u2019s', { skip: !fs.existsSync(cli) && `no CLI at ${cli} (set MPOPI_CLI)` }, async () => {
    const text = await page.textContent('#exp-cli');
    const commands = text.split('\n').filter((l) => l.startsWith('mpopi run'));
    assert.equal(commands.length, 2);
    for (const [cmd, side] of [[commands[0], 'a'], [commands[1], 'b']]) {
      assert.match(cmd, new RegExp(`--trials ${N} --seed ${S} --max-steps 30 --json`));
      const out = execFileSync(cli, ['run', ...cmd.split(/\s+/).slice(2), '--threads', '1'], { encoding: 'utf8' });
      const lines = out.trim().split('\n').map((l) => JSON.parse(l));
      const trials = lines.filter((l) => l.type === 'trial');
      const summary = lines.find((l) => l.type === 'summary');
      assert.equal(trials.length, N);
      trials.forEach((tr, i) => {
        const r = exp.results[side][i];
        assert.equal(r.digest, tr.digest, `${side} seed ${tr.seed}: digest`);
        assert.equal(String(tr.seed), r.seed);
        assert.equal(r.total_reward, tr.total_reward);
        assert.equal(r.success, tr.success);
      });
      const m = exp.summary[side].reward_per_step;
      assert.ok(Math.abs(m.mean - summary.reward_per_step.mean) < 1e-9 * Math.abs(m.mean), 'mean reward per step');
      assert.ok(Math.abs(m.lo - summary.reward_per_step.ci95_low) < 1e-9 * Math.abs(m.mean), 'its 95 % interval');
      assert.ok(Math.abs(exp.summary[side].k / N - summary.success_rate) < 1e-12, 'success rate');
    }
  });

  await t.test('the permalink reruns the same experiment', async () => {
    await page.click('#exp-link');
    const url = await page.getAttribute('#exp-link-out', 'href');
    assert.match(url, /exp=3/);
    assert.match(url, /exp_seed=4/);
    const two = await openPage(context, url.split('?')[1]);
    await finished(two.page);
    const again = await experiment(two.page);
    for (const side of ['a', 'b']) assert.deepEqual(again.results[side].map((r) => r.digest), exp.results[side].map((r) => r.digest));
    assert.equal(await two.page.isVisible('#pane-experiment'), true);
    assert.deepEqual(two.errors, []);
    await two.page.close();
  });

  await t.test('a seed row opens that seed in the race', async () => {
    await page.click(`#exp-rows tr[data-seed="${S + 1}"]`);
    const st = await waitStatus(page, (s) => s.a.steps >= 30 && s.b.steps >= 30, null, 60000);
    assert.equal(new URL(page.url()).searchParams.get('seed'), String(S + 1));
    // The race of seed S + 1 is trial 1 of the experiment, step for step.
    assert.equal(st.a.digest, exp.results.a[1].digest);
    assert.equal(st.b.digest, exp.results.b[1].digest);
  });

  await t.test('no console errors', () => assert.deepEqual(errors, []));
});

test('MountainCar’s experiment: one reward measure in the table, the rows and the CSV; "better" only with the intervals apart (issue 23 §6.2)', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, 'scenario=mountain-car-40&paused=1');
  await page.click('#tab-experiment');
  await page.fill('#exp-n', '6');
  await page.fill('#exp-seed', '1');
  await page.click('#exp-run');
  await page.waitForFunction(() => { const e = window.mpopi.experiment(); return e && e.n === 6 && !e.running && e.done === 12; }, null, { timeout: 120000, polling: 200 });
  const exp = await experiment(page);
  const [head, ...lines] = exp.csv.trim().split('\n').map((l) => l.split(','));
  // The CSV's reward columns leave out the goal bonus, as the table does; the CLI's with-bonus
  // columns (and the action count) are not beside them.
  for (const k of ['total_reward_no_goal_bonus', 'reward_per_step_no_goal_bonus', 'steps_to_goal']) assert.ok(head.includes(k), `${k} in ${head}`);
  for (const k of ['total_reward', 'reward_per_step', 'steps']) assert.ok(!head.includes(k), `no ${k} in ${head}`);
  const col = head.indexOf('reward_per_step_no_goal_bonus');
  const csv = { a: lines.filter((l) => l[0] === 'a').map((l) => Number(l[col])), b: lines.filter((l) => l[0] === 'b').map((l) => Number(l[col])) };
  for (const side of ['a', 'b']) {
    exp.results[side].forEach((r, i) => assert.ok(Math.abs(csv[side][i] - (r.total_reward - (r.success ? 100000 : 0)) / r.steps) < 1e-12, `${side} ${i}`));
    // The table's mean is the mean of the same per-seed values.
    const mean = csv[side].reduce((x, y) => x + y, 0) / csv[side].length;
    assert.ok(Math.abs(exp.summary[side].reward_per_step_no_goal_bonus.mean - mean) < 1e-12, `${side}: table and CSV agree`);
  }
  // The per-seed rows show the same measure (3 decimals), not the reward with the bonus.
  const small = await page.$$eval('#exp-rows tr', (trs) => trs.map((tr) => [...tr.querySelectorAll('.rps')].map((e) => e.textContent)));
  small.forEach((pair, i) => assert.deepEqual(pair, [csv.a[i].toFixed(3), csv.b[i].toFixed(3)], `seed row ${i}`));
  assert.match(await page.textContent('#exp-rows-note'), /small: reward per step without the 100 000 goal bonus, the measure of the table above and of the CSV/);
  // Verdicts: "better" only with the 95 % intervals apart, else "no clear difference".
  const rows = await page.$$eval('#exp-summary tbody tr', (trs) => trs.map((tr) => {
    const nums = [...tr.querySelectorAll('small')].map((s) => (s.textContent.match(/-?[\d.]+/g) || []).slice(0, 2).map(Number));
    return { label: tr.cells[0].firstChild.textContent, verdict: tr.querySelector('.verdict') ? tr.querySelector('.verdict').textContent : '', nums };
  }));
  assert.deepEqual(rows.map((r) => r.label), ['Goal reached', 'Steps to goal', 'Reward / step, no goal bonus']);
  for (const r of rows) {
    assert.match(r.verdict, /^(no clear difference, intervals overlap|[AB] better, 95 % intervals apart)$/, r.label);
    if (r.label !== 'Goal reached' && r.nums.length === 2 && r.nums.every((x) => x.length === 2)) {
      const [[alo, ahi], [blo, bhi]] = r.nums;
      assert.equal(/better/.test(r.verdict), ahi < blo || bhi < alo, `${r.label}: ${JSON.stringify(r)}`);
    }
  }
  await page.screenshot({ path: path.join(ARTIFACTS, 'experiment-mountain-car.png'), fullPage: true });
  assert.deepEqual(errors, []);
});

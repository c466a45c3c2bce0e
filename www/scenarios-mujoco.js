// @ts-check
// The MuJoCo scenarios (written by hand: scripts/scenario-texts.mjs makes the measured car and
// MountainCar ones in scenarios.js). Table II's smallest budget for HalfCheetah-v4 (and, as a
// replay only, Ant-v4): MPPI 250
// against MPOPI-CE 50×5 (T = 50, λ = 1, σ = 0.5, CE with the ss estimator and 0.2 elites), live
// in the tab or as the replay of a committed native run (www/data/, examples/mujoco-replay.rs).
// `claim` replaces the header's measured verdict: nothing here is a many-seed measurement.
import { PAGE_SPEED } from './scenarios.js';

const PAPER = 'The paper (Table II, 10 runs of 250 steps) reports a total reward of 1554 ± 224 for MPPI 250 and 2154 ± 223 for CE 50×5.';
const COMMANDS = [
  'mpopi run --env half-cheetah --planner mppi --samples 250 --trials 1 --seed 1 --json   # needs --features mujoco',
  'mpopi run --env half-cheetah --planner ce --samples 50 --iterations 5 --trials 1 --seed 1 --json',
  'bash scripts/mujoco.sh cargo run --release --features mujoco --example mujoco-replay -- half-cheetah ce 1 250',
];
const base = {
  env: 'half-cheetah',
  cars: 1,
  seed: 1,
  verdict: 'mixed',
  a: { method: 'mppi', samples: 250, ais_iterations: 1 },
  b: { method: 'ce', samples: 50, ais_iterations: 5 },
  numbers: { n: 1 },
  commands: COMMANDS,
  files: ['www/data/half-cheetah-mppi-seed1.json', 'www/data/half-cheetah-ce-seed1.json'],
};

// A live race's speed as measured in the page (PAGE_SPEED, generated from
// results/speed/SCENARIO.json by scripts/page-speed.mjs): the slower side's control steps per
// second, the minutes a 250-step episode takes at it, and where it was measured.
/** @param {'half-cheetah-live'|'ant-live'} id */
function liveSpeed(id) {
  const m = PAGE_SPEED[id];
  const rate = Math.min(m.steps_per_s.a, m.steps_per_s.b);
  const pool = m.pool.a > 1 ? `${m.pool.a} rollout workers a side` : 'one worker a side, no rollout pool';
  return { rate: rate.toFixed(rate < 1 ? 2 : 1), value: rate, minutes: Math.round(250 / rate / 60), where: `headless Chromium on ${m.cores} cores (${pool}; ${m.command})` };
}
const CHEETAH = liveSpeed('half-cheetah-live');
const ANT = liveSpeed('ant-live');

const ANT_PAPER = 'The paper (Table II, 10 runs of 250 steps) reports 1444 ± 92 for MPPI 250 and 1711 ± 161 for CE 50×5.';

export const MUJOCO_SCENARIOS = [
  {
    ...base,
    id: 'half-cheetah-replay',
    title: 'HalfCheetah, replay of native runs: MPPI 250 vs CE 50×5',
    replay: true,
    claim: 'HalfCheetah at 250 rollouts per step: one native run per planner, replayed.',
    watch: 'the torso’s x and the Speed curve: both sides replay, in real time (20 steps per second), the run the native CLI planned with seed 1 (MuJoCo 3.3.7). No planning happens in the tab, so there are no sample clouds; choose the live scenario to see them.',
    sentence: `Seed 1 only, natively: MPPI 250 total reward 1455.7, CE 50×5 2394.6 over 250 steps. ${PAPER}`,
    seedNote: 'Seed 1, the CLI’s trial 0: the same runs as the commands below.',
  },
  {
    ...base,
    id: 'half-cheetah-live',
    title: 'HalfCheetah, live (slow): MPPI 250 vs CE 50×5',
    claim: `HalfCheetah at 250 rollouts per step, planned live: about ${CHEETAH.rate} steps/s per side.`,
    watch: `each side’s cloud of predicted torso paths (red → green by weight), the bold plan, and with Pause the AIS iteration slider: CE’s five batches of 50 move their cloud forward, MPPI draws one batch of 250. Each control step rolls out 12 500 MuJoCo control steps per side; measured in ${CHEETAH.where}, the race reached about ${CHEETAH.rate} control steps per second per side, so a whole 250-step episode takes about ${CHEETAH.minutes} minutes there. A machine with more cores rolls each batch out on more workers (the Workers row). The HUD shows this tab’s own ms per step; the replay scenario shows whole runs.`,
    sentence: `The live run is seed 1 in MuJoCo 3.3.8 (wasm); natively (3.3.7) seed 1 gave MPPI 1455.7 and CE 2394.6 over 250 steps, but the CLI does not replay this live run: 3.3.8 and 3.3.7 differ in the last bits, and the planner’s 50-step rollouts amplify that within two steps (docs/mujoco-drift.md). ${PAPER}`,
    seedNote: 'Seed 1: the same settings as the CLI commands below (which run them on native MuJoCo 3.3.7).',
  },
  {
    ...base,
    env: 'ant',
    id: 'ant-replay',
    title: 'Ant, replay of native runs: MPPI 250 vs CE 50×5',
    replay: true,
    commands: COMMANDS.map((c) => c.replace('half-cheetah', 'ant')),
    files: ['www/data/ant-mppi-seed1.json', 'www/data/ant-ce-seed1.json'],
    claim: 'Ant at 250 rollouts per step: one native run per planner, replayed.',
    watch: `the torso’s x and the Speed curve, and, from above, its path on the floor and its four legs (the back ones darker), replayed in real time from the native CLI’s seed-1 runs (MuJoCo 3.3.7). Planned live (the next scenario), Ant reached about ${ANT.rate} control steps per second per side in ${ANT.where}.`,
    sentence: `Seed 1 only, natively: MPPI 250 total reward 1342.2, CE 50×5 1609.6 over 250 steps. ${ANT_PAPER}`,
    seedNote: 'Seed 1, the CLI’s trial 0: the same runs as the commands below.',
  },
  {
    ...base,
    env: 'ant',
    id: 'ant-live',
    title: 'Ant, live (very slow): MPPI 250 vs CE 50×5',
    commands: COMMANDS.map((c) => c.replace('half-cheetah', 'ant')),
    files: ['www/data/ant-mppi-seed1.json', 'www/data/ant-ce-seed1.json'],
    claim: `Ant at 250 rollouts per step, planned live: about ${ANT.rate} steps/s per side.`,
    watch: `each side’s cloud of predicted torso paths seen from above, and with Pause the AIS iteration slider and the sample card. Ant’s control steps take about ${Math.round(CHEETAH.value / ANT.value)} times as long as HalfCheetah’s live race: measured in ${ANT.where}, the race reached about ${ANT.rate} control steps per second per side, so a whole 250-step episode takes about ${ANT.minutes} minutes there. Pause and look inside a step; the replay scenario shows whole runs.`,
    sentence: `The live run is seed 1 in MuJoCo 3.3.8 (wasm); natively (3.3.7) seed 1 gave MPPI 1342.2 and CE 1609.6 over 250 steps, but the CLI does not replay this live run (docs/mujoco-drift.md). ${ANT_PAPER}`,
    seedNote: 'Seed 1: the same settings as the CLI commands below (which run them on native MuJoCo 3.3.7).',
  },
];

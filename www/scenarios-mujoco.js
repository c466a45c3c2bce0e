// @ts-check
// The MuJoCo scenarios (written by hand: scripts/scenario-texts.mjs makes the measured car and
// MountainCar ones in scenarios.js). Table II's smallest budget for HalfCheetah-v4 (and, as a
// replay only, Ant-v4): MPPI 250
// against MPOPI-CE 50×5 (T = 50, λ = 1, σ = 0.5, CE with the ss estimator and 0.2 elites), live
// in the tab or as the replay of a committed native run (www/data/, examples/mujoco-replay.rs).
// `claim` replaces the header's measured verdict: nothing here is a many-seed measurement.
import { MUJOCO_LIVE } from './scenarios.js';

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

// The live race's speed as measured in the page (MUJOCO_LIVE, generated from
// results/speed/half-cheetah-live.json): the slower side's control steps per second. A step of
// Ant in node: 4.3 s, against HalfCheetah's 0.7 s.
const LIVE_RATE = Math.min(MUJOCO_LIVE.steps_per_s.a, MUJOCO_LIVE.steps_per_s.b).toFixed(1);
const EPISODE_MIN = Math.round(250 / Number(LIVE_RATE) / 60);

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
    claim: `HalfCheetah at 250 rollouts per step, planned live: about ${LIVE_RATE} steps/s per side.`,
    watch: `each side’s cloud of predicted torso paths (red → green by weight), the bold plan, and with Pause the AIS iteration slider: CE’s five batches of 50 move their cloud forward, MPPI draws one batch of 250. Each control step rolls out 12 500 MuJoCo control steps per side; measured in headless Chromium on ${MUJOCO_LIVE.cores} cores, the race reached about ${LIVE_RATE} control steps per second per side (${MUJOCO_LIVE.command}), so a whole 250-step episode takes about ${EPISODE_MIN} minutes there. The HUD shows this tab’s own ms per step; the replay scenario shows whole runs.`,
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
    claim: 'Ant at 250 rollouts per step: one native run per planner, replayed (too slow live).',
    watch: 'the torso’s x and the Speed curve, and, from above, its path on the floor and its four legs (the back ones darker), replayed in real time from the native CLI’s seed-1 runs (MuJoCo 3.3.7). A control step of Ant took 4.3 s in MuJoCo’s wasm build with a core to itself, against HalfCheetah’s 0.7 s (its MuJoCo step costs about six of HalfCheetah’s), so the page only replays it.',
    sentence: `Seed 1 only, natively: MPPI 250 total reward 1342.2, CE 50×5 1609.6 over 250 steps. ${ANT_PAPER}`,
    seedNote: 'Seed 1, the CLI’s trial 0: the same runs as the commands below.',
  },
];

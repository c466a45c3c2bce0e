#!/usr/bin/env python3
"""A numpy MPPI over MuJoCo's own threaded rollout (`mujoco.rollout`), the baseline for
`mpopi bench --mujoco`: HalfCheetah-v4, K = 250, T = 50, lambda = 1, sigma = 0.5, frame_skip 5,
gymnasium's reward. Prints the median seconds per control step on 1 and 2 threads.

    pip install mujoco==3.3.7 numpy
    python3 scripts/bench-numpy-mujoco.py [STEPS]

Bare C++ stepping (mujoco.rollout, one MjData per thread) plus numpy for noise, rewards and
weights; the reward reads qpos[0] from the rollout's states (HalfCheetah only: Ant's reward needs
the torso's xpos, which the rollout does not return).
"""
import statistics
import sys
import time

import mujoco
import numpy as np
from mujoco import rollout

K, T, LAM, SIGMA, SKIP = 250, 50, 1.0, 0.5, 5


def main():
    steps = int(sys.argv[1]) if len(sys.argv) > 1 else 10
    model = mujoco.MjModel.from_xml_path("data/mujoco/half_cheetah.xml")
    nu = model.nu
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    for threads in (1, 2):
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        datas = [mujoco.MjData(model) for _ in range(threads)]
        rng = np.random.default_rng(1)
        nominal = np.zeros((T, nu))
        state = np.empty(mujoco.mj_stateSize(model, spec))
        times = []
        for _ in range(steps):
            t0 = time.perf_counter()
            mujoco.mj_getState(model, data, state, spec)
            eps = rng.normal(0.0, SIGMA, size=(K, T, nu))
            u = np.clip(nominal[None] + eps, -1.0, 1.0)
            control = np.repeat(u, SKIP, axis=1)
            states, _ = rollout.rollout(model, datas, np.tile(state, (K, 1)), control, persistent_pool=True)
            x = np.concatenate([np.full((K, 1), state[1]), states[:, SKIP - 1 :: SKIP, 1]], axis=1)
            reward = (x[:, 1:] - x[:, :-1]) / (model.opt.timestep * SKIP) - 0.1 * np.sum(u * u, axis=2)
            cost = -reward.sum(axis=1)
            w = np.exp(-(cost - cost.min()) / LAM)
            w /= w.sum()
            nominal = nominal + np.tensordot(w, eps, axes=1)
            data.ctrl[:] = np.clip(nominal[0], -1.0, 1.0)
            mujoco.mj_step(model, data, nstep=SKIP)
            nominal = np.roll(nominal, -1, axis=0)
            nominal[-1] = 0.0
            times.append(time.perf_counter() - t0)
        rollout.shutdown_persistent_pool()
        print(f"numpy MPPI {K}x1 over mujoco.rollout, {threads} thread(s): {statistics.median(times):.3f} s per control step "
              f"(median of {steps}; x after {steps} steps {data.qpos[0]:.2f})")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Makes tests/data/mujoco-gymnasium.json: per-step rewards, qpos, qvel and health of
gymnasium 1.4.0's HalfCheetah-v4 and Ant-v4 (MuJoCo 3.3.7) under seeded action sequences, the
values tests/mujoco.rs checks the native environments against.

    pip install mujoco==3.3.7 gymnasium==1.4.0 imageio packaging
    python3 scripts/mujoco-fixture.py [OUT]

Settings as Table II ran them: reset noise 0, frame_skip 5 (v4's default), Ant without
termination and without contact forces. Actions are uniform in [-1.5, 1.5] (beyond the box,
which MuJoCo clamps and the control cost does not) so the fixture also covers Ant's unhealthy
steps. Floats are written with repr, which round-trips every bit.
"""
import json
import sys

import gymnasium as gym
import mujoco
import numpy as np

STEPS = 60


def record(env_id, seed, **kwargs):
    env = gym.make(env_id, reset_noise_scale=0.0, **kwargs).unwrapped
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    m = env.action_space.shape[0]
    out = {"env": env_id, "seed": seed, "actions": [], "rewards": [], "qpos": [], "qvel": [], "healthy": []}
    for _ in range(STEPS):
        action = rng.uniform(-1.5, 1.5, size=m)
        _, reward, _, _, _ = env.step(action)
        out["actions"].append([float(a) for a in action])
        out["rewards"].append(float(reward))
        out["qpos"].append([float(v) for v in env.data.qpos])
        out["qvel"].append([float(v) for v in env.data.qvel])
        out["healthy"].append(bool(getattr(env, "is_healthy", True)))
    return out


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else "tests/data/mujoco-gymnasium.json"
    assert mujoco.__version__ == "3.3.7", f"need mujoco 3.3.7, have {mujoco.__version__}"
    fixture = {
        "made_by": f"scripts/mujoco-fixture.py with gymnasium {gym.__version__}, mujoco {mujoco.__version__}",
        "half-cheetah": record("HalfCheetah-v4", 0),
        "ant": record("Ant-v4", 0, terminate_when_unhealthy=False, use_contact_forces=False),
    }
    with open(path, "w") as f:
        json.dump(fixture, f)
        f.write("\n")
    for name in ("half-cheetah", "ant"):
        r = fixture[name]
        print(f"{name}: {STEPS} steps, reward sum {sum(r['rewards']):.4f}, unhealthy steps {r['healthy'].count(False)}")


if __name__ == "__main__":
    main()

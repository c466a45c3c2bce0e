#!/usr/bin/env python3
"""Two-thread scaling of whole `mpopi run`s (1 car, 300 steps): CE 150x5, CE 200x5, MPPI 1000.

Usage: python3 scripts/bench-whole-runs.py REPS BINARY [BINARY ...]
Each repetition runs every binary on 1 and 2 threads, alternated, so binaries built from two
commits are timed in the same minutes. Prints per binary the fastest 1-thread over the fastest
2-thread run and the spread of the per-repetition ratios, and checks that every run of a
configuration has the same digest. Stop background work first: the figures are wall times.
"""
import statistics
import subprocess
import sys
import time

CONFIGS = [("ce", 150, 5), ("ce", 200, 5), ("mppi", 1000, 1)]


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    reps, binaries = int(sys.argv[1]), sys.argv[2:]
    times, digests = {}, {}
    for _ in range(reps):
        for planner, k, l in CONFIGS:
            for b in binaries:
                for threads in (1, 2):
                    cmd = [b, "run", "--env", "car-racing", "--cars", "1", "--planner", planner,
                           "--samples", str(k), "--iterations", str(l), "--max-steps", "300",
                           "--trials", "1", "--seed", "1", "--threads", str(threads), "--json"]
                    t0 = time.perf_counter()
                    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
                    times.setdefault((planner, k, l, b, threads), []).append(time.perf_counter() - t0)
                    digests.setdefault((planner, k, l), set()).add(out.split('"digest":"')[1][:16])
    for planner, k, l in CONFIGS:
        for b in binaries:
            one, two = times[(planner, k, l, b, 1)], times[(planner, k, l, b, 2)]
            pairs = [x / y for x, y in zip(one, two)]
            print(f"{planner} {k}x{l} {b}: 1 thread {min(one):.2f}-{max(one):.2f} s, "
                  f"2 threads {min(two):.2f}-{max(two):.2f} s, fastest/fastest {min(one) / min(two):.2f}x, "
                  f"per repetition {min(pairs):.2f}-{max(pairs):.2f}x (median {statistics.median(pairs):.2f}x)")
        same = len(digests[(planner, k, l)]) == 1
        print(f"  digest {'equal' if same else 'DIFFERS'}: {sorted(digests[(planner, k, l)])}")
        if not same:
            sys.exit(1)


if __name__ == "__main__":
    main()

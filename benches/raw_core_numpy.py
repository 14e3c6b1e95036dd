#!/usr/bin/env python3
"""The raw core in numpy/scipy, for comparison with benches/raw_core.rs: the tridiagonal
solve of (3.23) (scipy.linalg.solve_banded), the sequencer (np.repeat) and three moving
averages (np.convolve) on the 7 channels of N seeded random via-points, N = 5 samples a
knot (100 Hz at 2 ms). Prints the median wall time in ms of five runs.

Usage: raw_core_numpy.py [N_VIA]   (default 100000)
"""
import sys
import time

import numpy as np
from scipy.linalg import solve_banded


def raw_core(q, n):
    l = len(q)
    m = l - 2
    d = q[1:-1].copy()
    d[0] -= q[0] / 6.0
    d[-1] -= q[-1] / 6.0
    ab = np.zeros((3, m))
    ab[0, 1:] = 1.0 / 6.0
    ab[1, :] = 4.0 / 6.0
    ab[2, :-1] = 1.0 / 6.0
    p = np.vstack([q[0], solve_banded((1, 1), ab, d), q[-1]])
    held = np.repeat(p, n, axis=0)
    # Steady state at both ends, as the Rust cascade starts and ends at rest.
    pad = 3 * (n - 1)
    x = np.vstack([np.repeat(held[:1], pad, axis=0), held, np.repeat(held[-1:], pad, axis=0)])
    box = np.ones(n) / n
    out = np.empty((x.shape[0] - 3 * (n - 1), 7))
    for c in range(7):
        y = x[:, c]
        for _ in range(3):
            y = np.convolve(y, box, mode="valid")
        out[:, c] = y[: out.shape[0]]
    return out


def main():
    n_via = int(sys.argv[1]) if len(sys.argv) > 1 else 100_000
    rng = np.random.default_rng(12345)
    q = np.hstack([1000.0 * rng.random((n_via, 3)), np.ones((n_via, 1)), 0.1 * rng.random((n_via, 3))])
    times = []
    for _ in range(5):
        t = time.perf_counter()
        raw_core(q, 5)
        times.append(1000.0 * (time.perf_counter() - t))
    print(f"{sorted(times)[2]:.2f}")


if __name__ == "__main__":
    main()

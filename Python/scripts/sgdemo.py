#!/usr/bin/env python3
"""The numeric core at work: a level-n sparse grid of a built-in function, its cost and its error.

Usage: sgdemo.py [--level N] [--points M] [--threads T]
"""

import argparse
import os
import sys
import time

import numpy as np

import sparsegrid


def field(p):
    """Smooth test function prod_k 4 x_k (1 - x_k) * exp(x1 x2 + x3), zero on the cube's faces."""
    return np.prod(4.0 * p * (1.0 - p), axis=1) * np.exp(p[:, 0] * p[:, 1] + p[:, 2])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--level", type=int, default=12, help="sparse grid level n (finest mesh 2^-n)")
    parser.add_argument("--points", type=int, default=1_000_000, help="random evaluation points")
    parser.add_argument("--threads", type=int, default=0, help="threads (0: all cores)")
    args = parser.parse_args(argv)
    if args.points < 1:
        parser.error("--points must be positive")

    grid = sparsegrid.SparseGrid(args.level)
    full = (2**args.level - 1) ** 3
    print(f"level {args.level} sparse grid (finest mesh 2^-{args.level}; the full grid would have {full:.3e} points)")
    print(f"  points        {grid.num_points}")
    print(
        f"  memory        {grid.num_points * 8 / 1e6:.2f} MB of float64 surpluses (full grid: {full * 8 / 1e9:.3g} GB)"
    )
    grid.surpluses[:] = field(grid.points())
    start = time.perf_counter()
    grid.hierarchize(args.threads)
    print(f"  hierarchize   {time.perf_counter() - start:.3f} s")

    rng = np.random.default_rng(1)
    x = rng.random((args.points, 3))
    for threads in sorted({1, args.threads or os.cpu_count() or 1}):
        start = time.perf_counter()
        values = grid.evaluate(x, threads=threads)
        rate = args.points / (time.perf_counter() - start)
        print(f"  evaluate      {rate:.3e} points/s with {threads} thread(s)")
    error = np.abs(values - field(x))
    print(f"  error         max {error.max():.3e}, rms {np.sqrt(np.mean(error**2)):.3e} at {args.points} random points")
    return 0


if __name__ == "__main__":
    sys.exit(main())

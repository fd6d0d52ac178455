#!/usr/bin/env python3
"""Per-call cost of lpvfe.Estimator.step from Python against the C++ step (docs/benchmarks.md).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_step_bench.py [--gains GAINS.toml] [--samples N]

Measures, on the same samples (a 6 Hz deflection, its chassis acceleration, duty 0.25, 1 kHz):
  - step():      one Python call per sample, in a plain Python for loop;
  - step_many(): the same steps in one call, i.e. the C++ step (the library's LpvObserver, alarm and
                 verdict) plus storing five outputs per sample;
  - the empty loop: the Python for loop alone, calling nothing.
The Python overhead per step() is step() minus step_many() per sample. Best of --repeats runs each.
"""
import argparse
import math
import time

import numpy as np

import lpvfe


def best_ns_per_sample(function, samples, repeats):
    best = math.inf
    for _ in range(repeats):
        start = time.perf_counter_ns()
        function()
        best = min(best, (time.perf_counter_ns() - start) / samples)
    return best


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--gains", help="gains file (default: designed now with the built-in defaults)")
    parser.add_argument("--samples", type=int, default=200000)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    gains = lpvfe.load_gains(args.gains) if args.gains else lpvfe.design()
    t = np.arange(args.samples) * gains.sample_time
    omega = 2 * math.pi * 6.0
    z_def = 0.005 * np.sin(omega * t)
    zs_ddot = -0.3 * omega ** 2 * 0.005 * np.sin(omega * t + 0.3)
    d_c = np.full_like(t, 0.25)
    z_list, a_list, d_list = z_def.tolist(), zs_ddot.tolist(), d_c.tolist()

    estimator = lpvfe.Estimator(gains)

    def python_loop():
        step = estimator.step
        for k in range(args.samples):
            step(z_list[k], a_list[k], d_list[k])

    def empty_loop():
        for k in range(args.samples):
            z_list[k], a_list[k], d_list[k]

    def cpp_loop():
        estimator.step_many(z_def, zs_ddot, d_c)

    per_step = best_ns_per_sample(lambda: (estimator.reset(), python_loop()), args.samples, args.repeats)
    per_sample_cpp = best_ns_per_sample(lambda: (estimator.reset(), cpp_loop()), args.samples, args.repeats)
    per_empty = best_ns_per_sample(empty_loop, args.samples, args.repeats)
    print("samples %d, best of %d" % (args.samples, args.repeats))
    print("Estimator.step() from a Python loop: %8.1f ns per call" % per_step)
    print("Estimator.step_many() (C++ step):    %8.1f ns per sample" % per_sample_cpp)
    print("the empty Python loop:               %8.1f ns per iteration" % per_empty)
    print("Python overhead per step():          %8.1f ns (%.2fx the C++ step; %.1f ns without the loop itself)"
          % (per_step - per_sample_cpp, per_step / per_sample_cpp, per_step - per_sample_cpp - per_empty))


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Design the LPV observer, simulate the paper's scenario, estimate alpha from the measured signals alone
and plot the result (docs/python.md).

    PYTHONPATH=build/python /usr/bin/python3 python/examples/design_simulate_estimate.py [-o alpha.png]
        [--gains GAINS.toml] [--scenario paper-sim]

Without --gains the observer is designed with the built-in defaults (a few seconds).
"""
import argparse

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt  # noqa: E402

import lpvfe  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("-o", "--output", default="alpha.png", help="the figure (PNG)")
    parser.add_argument("--gains", help="a gains file (default: design one now)")
    parser.add_argument("--scenario", default="paper-sim", help="scenario file or built-in name")
    args = parser.parse_args()

    gains = lpvfe.load_gains(args.gains) if args.gains else lpvfe.design()
    print(gains, "trace(N) bound", gains.trace_n, "gamma_inf bound", gains.gamma_inf, "1/m")

    run = lpvfe.simulate(args.scenario, gains=gains)
    print("simulated", run.summary["samples"], "samples; LPV rmse", run.summary["estimators"]["lpv"]["rmse"])

    # What a car would log: time, deflection, chassis acceleration, duty cycle (and here the truth).
    measured = {name: run[name] for name in ("t", "z_def", "zs_ddot", "d_c", "alpha")}
    estimated = lpvfe.estimate(gains, measured, estimators=["lpv"])
    lpv = estimated.summary["estimators"]["lpv"]
    print("estimated: rmse %.4f, detect delay %s s, alpha_hat at the end %.3f"
          % (lpv["rmse"], lpv["detect_delay"], lpv["alpha_hat_end"]))

    t = estimated["t"]
    figure, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(8, 5), height_ratios=[3, 1])
    top.plot(t, estimated["alpha"], "k--", label="alpha (true)")
    top.plot(t, estimated["alpha_hat_lpv"], label="alpha_hat (LPV observer)")
    top.set_ylabel("loss-of-effectiveness factor")
    top.legend(loc="lower left")
    bottom.plot(t, estimated["alarm_lpv"], "r")
    bottom.set_ylabel("alarm")
    bottom.set_xlabel("t (s)")
    figure.tight_layout()
    figure.savefig(args.output, dpi=120)
    print("wrote", args.output)


if __name__ == "__main__":
    main()

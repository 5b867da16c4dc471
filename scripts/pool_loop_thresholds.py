#!/usr/bin/env python3
"""Pools the PR curves of several `hgi_slam loops` runs (evaluation.json, travel rule) and
prints, per mode, the lowest threshold at which the pooled precision reaches a target (the way
docs/LOOPS.md chooses the defaults on the training renders), with the pooled TP/FP/recall.
With --every-run the precision of every run must reach the target (a run with no detection
counts as reaching it; the fifth round's rule), and each run's TP/FP is printed.

    python3 scripts/pool_loop_thresholds.py [--precision 0.95] [--every-run] RUN/evaluation.json ...
"""
import argparse
import json


def state_at(curve, threshold):
    """TP and FP of a curve when everything scoring at least `threshold` is accepted."""
    above = [p for p in curve if p["threshold"] >= threshold]
    if not above:
        return 0, 0
    p = min(above, key=lambda q: q["threshold"])
    return p["true_positives"], p["false_positives"]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--precision", type=float, default=0.95)
    parser.add_argument("--every-run", action="store_true")
    parser.add_argument("runs", nargs="+")
    args = parser.parse_args()
    runs = [json.load(open(r))["evaluation"] for r in args.runs]
    for mode in runs[0]:
        curves = [r[mode]["travel_rule"]["pr_curve"] for r in runs]
        positives = sum(r[mode]["travel_rule"]["at_threshold"]["positives"] for r in runs)
        thresholds = sorted({p["threshold"] for c in curves for p in c})
        best = None
        for t in thresholds:  # ascending: the first that reaches the target is the lowest
            tp = fp = 0
            per_run = [state_at(c, t) for c in curves]
            for a, b in per_run:
                tp, fp = tp + a, fp + b
            every = all(a + b == 0 or a / (a + b) >= args.precision for a, b in per_run)
            if tp + fp > 0 and tp / (tp + fp) >= args.precision and (every or not args.every_run):
                best = (t, tp, fp, per_run)
                break
        if best is None:
            print(f"{mode}: no threshold reaches {args.precision:.0%} pooled precision")
            continue
        t, tp, fp, per_run = best
        print(f"{mode}: threshold {t:.4f}: pooled TP {tp} FP {fp} of {positives} "
              f"(P {tp / (tp + fp):.3f}, R {tp / max(positives, 1):.3f})"
              + ("; per run TP/FP " + ", ".join(f"{a}/{b}" for a, b in per_run) if args.every_run else ""))


if __name__ == "__main__":
    main()

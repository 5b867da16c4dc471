#!/usr/bin/env python3
"""Pools the PR curves of several `hgi_slam loops` runs (evaluation.json, travel rule) and
prints, per mode, the lowest threshold at which the pooled precision reaches a target (the way
docs/LOOPS.md chooses the defaults on the training renders), with the pooled TP/FP/recall.

    python3 scripts/pool_loop_thresholds.py [--precision 0.95] RUN/evaluation.json ...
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
            for c in curves:
                a, b = state_at(c, t)
                tp, fp = tp + a, fp + b
            if tp + fp > 0 and tp / (tp + fp) >= args.precision:
                best = (t, tp, fp)
                break
        if best is None:
            print(f"{mode}: no threshold reaches {args.precision:.0%} pooled precision")
            continue
        t, tp, fp = best
        print(f"{mode}: threshold {t:.4f}: pooled TP {tp} FP {fp} of {positives} "
              f"(P {tp / (tp + fp):.3f}, R {tp / max(positives, 1):.3f})")


if __name__ == "__main__":
    main()

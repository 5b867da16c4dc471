#!/usr/bin/env python3
"""The defaults' rule over `hgi_slam loops` runs on training renders (docs/LOOPS.md, fifth and
sixth rounds): per run TP / FP at the default threshold, pooled, and the lowest precision of
a run; with --thresholds, the same at each threshold read from the runs' PR curves (exact
when the already-closed gating is off: then the threshold changes neither what is stored nor
what the consistency test sees). The rule: the highest pooled recall with every run at
precision >= 95%.

    python3 scripts/loop_threshold_rule.py [--mode hgi] [--thresholds 0.641,0.642,...] \\
        LABEL=RUN1/evaluation.json,RUN2/evaluation.json,... ...
"""
import argparse
import json


def at_default(run, mode):
    a = run[mode]["travel_rule"]["at_threshold"]
    return a["true_positives"], a["false_positives"], a["positives"]


def at(run, mode, threshold):
    e = run[mode]["travel_rule"]
    tp = fp = 0
    for point in sorted(e["pr_curve"], key=lambda x: -x["threshold"]):
        if point["threshold"] >= threshold - 1e-12:
            tp, fp = point["true_positives"], point["false_positives"]
    return tp, fp, e["at_threshold"]["positives"]


def line(label, per):
    tp, fp, pos = (sum(p[n] for p in per) for n in range(3))
    lowest = min((a / (a + b) if a + b else 1.0) for a, b, _ in per)
    return (f"| {label} | {tp} / {fp} | {100 * tp / max(tp + fp, 1):.1f} / {100 * tp / max(pos, 1):.1f} | "
            f"{100 * lowest:.1f} | " + ", ".join(f"{a}/{b}" for a, b, _ in per) + " |")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--mode", default="hgi")
    parser.add_argument("--thresholds", default="")
    parser.add_argument("settings", nargs="+", help="LABEL=evaluation.json,evaluation.json,...")
    args = parser.parse_args()
    print("| setting | pooled TP / FP | pooled P / R | lowest P of a run | TP/FP per run |")
    print("| --- | --- | --- | --- | --- |")
    for spec in args.settings:
        label, files = spec.split("=", 1)
        runs = [json.load(open(f))["evaluation"] for f in files.split(",")]
        if args.thresholds:
            for t in args.thresholds.split(","):
                print(line(f"{label} s_th {t}", [at(r, args.mode, float(t)) for r in runs]))
        else:
            print(line(label, [at_default(r, args.mode) for r in runs]))


if __name__ == "__main__":
    main()

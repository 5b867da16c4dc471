#!/usr/bin/env python3
"""Compares the HGI loop detection of two SuperPoint engines (float and int8) render by render.

    python3 scripts/engine_pr_table.py [--mode hgi] NAME=FLOAT_EVALUATION.json,INT8_EVALUATION.json ...

Each evaluation.json is the one `hgi_slam loops` writes. Prints a markdown table: at the default
threshold the true and false positives, precision and recall of each engine and whether int8 is
no worse (at least float's true positives and at most its false positives); over the whole PR
curve the average precision (area under the curve, steps at each detection), the best F1 and
the largest recall at 100% precision. The travel rule of the ground truth (6 m, more than 50
frames, at least 30 m travelled) is used, as in docs/LOOPS_TABLE.md.
"""
import argparse
import json
import sys


def curve_figures(rule):
    """Average precision (sum of precision times recall step) and best F1 of a PR curve."""
    ap, last_recall, best_f1 = 0.0, 0.0, 0.0
    for point in sorted(rule["pr_curve"], key=lambda p: (p["recall"], -p["precision"])):
        if point["recall"] > last_recall:
            ap += point["precision"] * (point["recall"] - last_recall)
            last_recall = point["recall"]
        best_f1 = max(best_f1, point["f1"])
    return ap, best_f1


def figures(path, mode):
    with open(path) as f:
        evaluation = json.load(f)["evaluation"]
    if mode not in evaluation:
        sys.exit(f"{path}: no {mode} evaluation (modes: {', '.join(evaluation)})")
    rule = evaluation[mode]["travel_rule"]
    at = rule["at_threshold"]
    ap, f1 = curve_figures(rule)
    return {"tp": at["true_positives"], "fp": at["false_positives"], "positives": at["positives"],
            "p": 100 * at["precision"], "r": 100 * at["recall"], "ap": 100 * ap, "f1": 100 * f1,
            "max_r": 100 * rule["max_recall_at_100_precision"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--mode", default="hgi")
    ap.add_argument("pairs", nargs="+", metavar="NAME=FLOAT.json,INT8.json")
    args = ap.parse_args()
    print("| render | loop queries | float TP / FP, P / R | int8 TP / FP, P / R | no worse at the "
          "threshold | AP float / int8 | best F1 float / int8 | max R at 100% P float / int8 |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for pair in args.pairs:
        name, _, paths = pair.partition("=")
        files = paths.split(",")
        if len(files) != 2:
            sys.exit(f"{pair}: expected NAME=FLOAT.json,INT8.json")
        fl, i8 = (figures(p, args.mode) for p in files)
        no_worse = "yes" if i8["tp"] >= fl["tp"] and i8["fp"] <= fl["fp"] else "no"
        print(f"| {name} | {fl['positives']} | {fl['tp']} / {fl['fp']}, {fl['p']:.1f} / {fl['r']:.1f} "
              f"| {i8['tp']} / {i8['fp']}, {i8['p']:.1f} / {i8['r']:.1f} | {no_worse} "
              f"| {fl['ap']:.1f} / {i8['ap']:.1f} | {fl['f1']:.1f} / {i8['f1']:.1f} "
              f"| {fl['max_r']:.1f} / {i8['max_r']:.1f} |")


if __name__ == "__main__":
    main()

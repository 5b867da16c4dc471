#!/usr/bin/env python3
"""Average rows for the loop-detection tables of scripts/reproduce_loops.sh: the mean over
sequences of each mode's precision, recall and (HGI) maximum recall at 100% precision, from
each run's evaluation.json (unrounded), once over the sequences with loops of the paper (every
run but the `--extra` ones, e.g. KITTI 08, an extra row) and once over all runs. A mode that
accepted no loop on a sequence has precision 100 there (evaluation.json's convention), as in
the per-sequence rows.

    python3 scripts/loop_table_averages.py [--rule travel_rule|frame_gap_only_rule] \\
        [--extra "KITTI 08"] NAME=RUN/evaluation.json ...

Prints markdown rows in the table layout of `hgi_slam loops` (table.md).
"""
import argparse
import json

MODES = ["orb", "geometric", "salient", "hgi"]


def row(label, runs, rule):
    loop_queries = sum(r["hgi"][rule]["at_threshold"]["positives"] for r in runs)
    cells = [label, str(loop_queries)]
    for m in MODES:
        for key in ("precision", "recall"):
            cells.append(f"{100 * sum(r[m][rule]['at_threshold'][key] for r in runs) / len(runs):.1f}")
    cells.append(f"{100 * sum(r['hgi'][rule]['max_recall_at_100_precision'] for r in runs) / len(runs):.1f}")
    same = [r["hgi"][rule].get("same_direction") for r in runs]
    if all(same):  # the columns of table.md when the ground truth knew viewing directions
        positives = sum(s["positives"] for s in same)
        cells.append(f"{positives} ({100 * positives / max(1, loop_queries):.1f}%)")
        cells.append(f"{100 * sum(s['recall'] for s in same) / len(same):.1f}")
    return "| " + " | ".join(cells) + " |"


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--rule", default="travel_rule")
    parser.add_argument("--extra", action="append", default=[],
                        help="a sequence name left out of the first average (repeatable)")
    parser.add_argument("runs", nargs="+", help="NAME=PATH/evaluation.json")
    args = parser.parse_args()
    named = []
    for spec in args.runs:
        name, path = spec.split("=", 1)
        named.append((name, json.load(open(path))["evaluation"]))
    main_runs = [e for n, e in named if n not in args.extra]
    if args.extra and main_runs:
        print(row(f"**average, {len(main_runs)} sequences with loops**", main_runs, args.rule))
    print(row(f"**average, all {len(named)}**", [e for _, e in named], args.rule))


if __name__ == "__main__":
    main()

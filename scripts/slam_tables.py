#!/usr/bin/env python3
"""Writes the SLAM tables of docs/SLAM_TABLES.md from `hgi_slam run` outputs (stdlib only).

    python3 scripts/slam_tables.py RUNS [--rows "render-00 render-05 ..."] \
        [--modes "none orb geometric salient hgi"] [--out docs/SLAM_TABLES.md]

RUNS holds one folder per row (a sequence) with one folder per mode inside, each the --out
folder of a run (summary.json, timing.json). A row folder may hold label.txt (the row's name).
A mode folder that failed holds failed.txt (why); a missing one counts as not run. Every
missing cell shows "–" and a note says why, so a partial reproduction still gives a table.

Tables, in the paper's layout:
  Tables III-IV  ATE RMSE in m and % of the path length per sequence (rows) and mode (columns),
                 Sim(3)-aligned; loops accepted / false (ground truth more than 10 m apart).
  Table V        mean per-thread time in ms: tracking (per frame), local mapping (per keyframe),
                 loop closing (per keyframe examined), HGI (per HGI frame), per mode, averaged
                 over the runs that have it.
Side tables: the runs (commit, start, wall, user CPU, peak memory, load; from the files
scripts/reproduce_slam.sh writes beside each run), tracking time hgi against orb per row (mean
and median, and whether the two ran at the same time), the HGI thread, and with --renders the
loop-closing table of issue 8 (ground-truth revisits, loops, ATE without and with loop closing,
loop-correction and global BA times) and the relocalisations more than 10 m from the true place.
"""
import argparse
import csv
import json
import os
import sys

from kitti_poses import positions
from slam_loop_compare import FALSE_LOOP_M, gt_revisits

DASH = "\u2013"
DEFAULT_MODES = "none orb geometric salient hgi"


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def read_text(path):
    try:
        with open(path) as f:
            return f.read().strip()
    except OSError:
        return None


def read_csv(path):
    try:
        with open(path) as f:
            return list(csv.DictReader(f))
    except OSError:
        return []


class Run:
    """One (row, mode) cell: the run's JSON files or the reason it has none."""

    def __init__(self, folder):
        self.folder = folder
        self.summary = load_json(os.path.join(folder, "summary.json"))
        self.timing = load_json(os.path.join(folder, "timing.json")) or {}
        self.why = None
        if self.summary is None:
            failed = os.path.join(folder, "failed.txt")
            if os.path.isfile(failed):
                with open(failed) as f:
                    lines = [l.strip() for l in f if l.strip()]
                self.why = "failed: " + (lines[-1] if lines else "no message")
            elif os.path.isdir(folder):
                self.why = "no summary.json (run interrupted?)"
            else:
                self.why = "not run"


def hgi_ms(timing):
    """The HGI thread's mean ms per HGI frame, wherever the run wrote it."""
    means = timing.get("per_thread_mean_ms", {})
    for key, value in means.items():
        if key.startswith("hgi") and isinstance(value, (int, float)):
            return float(value)
    # The HGI thread's CPU time per triple (one HGI frame each), as the HGI branch writes it.
    preferred = timed_mean(timing, "hgi_thread_cpu_per_triple")
    if preferred is not None:
        return float(preferred)
    for key, value in sorted(timing.items()):
        if key.startswith("hgi") and isinstance(value, dict) and "mean_ms" in value:
            return float(value["mean_ms"])
    return None


def timed_mean(timing, key):
    """mean_ms of a timed stage of timing.json, None when it timed nothing."""
    stage = timing.get(key, {})
    return stage.get("mean_ms") if stage.get("count", 0) > 0 else None


def thread_times(run):
    """Table V's four threads; runs written before per_thread_mean_ms existed fall back to
    the timed stages."""
    if "per_thread_mean_ms" in run.timing:
        means = run.timing["per_thread_mean_ms"]
        tracking = means.get("tracking_ms_per_frame")
        mapping = means.get("local_mapping_ms_per_keyframe")
        closing = means.get("loop_closing_ms_per_keyframe")
    else:
        tracking = timed_mean(run.timing, "tracking_thread_cpu_per_frame")
        mapping = timed_mean(run.timing, "local_mapping_thread_cpu_per_keyframe")
        closing = None
    return {"tracking": tracking, "local mapping": mapping, "loop closing": closing,
            "HGI": hgi_ms(run.timing)}


class Notes:
    """Footnotes for missing cells, numbered in order of first use."""

    def __init__(self):
        self.texts = []

    def mark(self, text):
        if text not in self.texts:
            self.texts.append(text)
        return "%s [%d]" % (DASH, self.texts.index(text) + 1)

    def lines(self):
        return ["[%d] %s" % (i + 1, t) for i, t in enumerate(self.texts)]


def row_label(folder, name):
    path = os.path.join(folder, "label.txt")
    if os.path.isfile(path):
        with open(path) as f:
            label = f.read().strip()
        if label:
            return label
    return name


def ate_cell(run, notes, where):
    if run.summary is None:
        return notes.mark("%s: %s" % (where, run.why))
    ate = run.summary.get("ate")
    if not ate:
        if run.summary.get("frames_tracked", 0) < 3:
            return notes.mark("%s: %d frames tracked, no ATE" %
                              (where, run.summary.get("frames_tracked", 0)))
        return notes.mark("%s: no ground truth, no ATE" % where)
    cell = "%.3f (%.2f%%)" % (ate["rmse_m"], ate["rmse_percent_of_length"])
    tracked, total = run.summary.get("frames_tracked"), run.summary.get("frames_in_sequence")
    if run.summary.get("interrupted"):
        cell += " [interrupted: %d of %d frames processed, %d tracked]" % (
            run.summary.get("frames_processed", 0), total or 0, tracked or 0)
    elif tracked is not None and total and tracked < 0.9 * total:
        cell += " [%d/%d tracked]" % (tracked, total)
    return cell


def loops_cell(run, notes, where, mode):
    if run.summary is None:
        return notes.mark("%s: %s" % (where, run.why))
    loops = run.summary.get("loops")
    if loops is None:
        return DASH if mode == "none" else notes.mark("%s: no loop closing in the run" % where)
    false = loops.get("false_by_ground_truth")
    return "%d / %s" % (loops.get("accepted", 0), DASH if false is None else str(false))


def times_cell(run):
    if run.summary is None:
        return DASH
    return " / ".join(DASH if v is None else "%.1f" % v for v in thread_times(run).values())


def hgi_lines(label, cells, modes):
    """One line per HGI-thread mode of a row."""
    orb = cells.get("orb")
    orb_ate = orb.summary.get("ate") if orb is not None and orb.summary else None
    out = []
    for m in modes:
        s = cells[m].summary
        if not s or "hgi" not in s:
            continue
        h, loops, ate = s["hgi"], s.get("loops", {}), s.get("ate")
        ratio = ("%.3f" % (ate["rmse_m"] / orb_ate["rmse_m"])) if ate and orb_ate else DASH
        out.append([label, m, "%d (%d)" % (h.get("triples_processed", 0), h.get("skipped_triples", 0)),
                    str(h.get("stored_frames", 0)),
                    "%.1f" % (h.get("database_bytes_per_stored_frame", 0) / 1024.0),
                    "%d / %d" % (loops.get("accepted_from_hgi", 0),
                                 loops.get("accepted_from_orb_fallback", 0)), ratio])
    return out


def markdown_table(header, rows):
    out = ["| " + " | ".join(header) + " |",
           "| --- |" + " ---: |" * (len(header) - 1)]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return out


def build(runs_dir, row_names, modes, renders=None):
    rows = []
    for name in row_names:
        folder = os.path.join(runs_dir, name)
        rows.append((row_label(folder, name),
                     {m: Run(os.path.join(folder, m)) for m in modes}))
    notes = Notes()
    lines = ["ATE RMSE in m (in parentheses: % of the ground-truth path), Sim(3)-aligned, over "
             "every tracked frame (the paper's Tables III-IV layout):", ""]
    lines += markdown_table(["sequence"] + modes,
                            [[label] + [ate_cell(cells[m], notes, "%s %s" % (label, m))
                                        for m in modes] for label, cells in rows])
    lines += ["", "Loops accepted / false (the two frames more than 10 m apart by ground truth):",
              ""]
    lines += markdown_table(["sequence"] + modes,
                            [[label] + [loops_cell(cells[m], notes, "%s %s" % (label, m), m)
                                        for m in modes] for label, cells in rows])
    lines += ["", "Mean per-thread time in ms (the paper's Table V): tracking per frame, local "
              "mapping per keyframe, loop closing per keyframe it examined, HGI per HGI frame; "
              "the mean over the finished runs of each mode (their count in the last column; "
              "interrupted runs left out):", ""]
    threads = ["tracking", "local mapping", "loop closing", "HGI"]
    table_v = []
    for m in modes:
        values = {t: [] for t in threads}
        count = 0
        for _, cells in rows:
            run = cells[m]
            if run.summary is None or run.summary.get("interrupted"):
                continue  # an interrupted run's means are of part of a sequence
            count += 1
            for t, v in thread_times(run).items():
                if v is not None:
                    values[t].append(float(v))
        row = [m]
        for t in threads:
            if values[t]:
                row.append("%.1f" % (sum(values[t]) / len(values[t])))
            elif count == 0:
                row.append(notes.mark("%s: no run finished" % m))
            elif t == "loop closing" and m == "none":
                row.append(DASH)
            elif t == "HGI" and m in ("none", "orb"):
                row.append(DASH)
            else:
                row.append(notes.mark("%s: the runs report no %s time" % (m, t)))
        row.append(str(count))
        table_v.append(row)
    lines += markdown_table(["mode"] + threads + ["runs"], table_v)
    lines += ["", "Per run, the same four thread times in ms (tracking / local mapping / loop "
              "closing / HGI; \"%s\": the thread does not run in that mode):" % DASH, ""]
    lines += markdown_table(["sequence"] + modes,
                            [[label] + [times_cell(cells[m]) for m in modes]
                             for label, cells in rows])
    hgi_rows = [(label, cells) for label, cells in rows
                if any(cells[m].summary and "hgi" in cells[m].summary for m in modes)]
    if hgi_rows:
        lines += ["", "HGI thread per run: triples processed (skipped), frames stored, KB per "
                  "stored frame, accepted loops from the HGI source / the ORB fallback, and the "
                  "ATE ratio to the orb run of the row:", ""]
        lines += markdown_table(["sequence", "mode", "triples (skipped)", "stored", "KB / frame",
                                 "loops hgi / fallback", "ATE / orb"],
                                [r for label, cells in hgi_rows for r in hgi_lines(label, cells, modes)])
    sbs = side_by_side_table(rows)
    if len(sbs) > 2:
        lines += ["", "Tracking thread CPU per frame, hgi against orb (issue 9: within 15%; "
                  "\"started together\": both runs began at the same second, so they shared "
                  "the load):", ""] + sbs
    lines += ["", "Runs (from /usr/bin/time; load: the 1-minute load average sampled at the "
              "start and each minute):", ""] + runs_table(rows, modes)
    if renders:
        lines += ["", "Loop closing (issue 8): ground-truth revisits (frames within %.0f m of a "
                  "frame more than 300 back; \"closed\": an orb loop's query within 15 frames "
                  "of it), ATE without (none) and with (orb) loop closing, and the longest "
                  "essential-graph optimisation and global BA of the orb run:" % FALSE_LOOP_M,
                  ""] + closing_table(rows, row_names, renders)
    relocs = relocalisation_lines(rows, modes)
    if relocs:
        lines += ["", "Relocalisations (relocalisations.csv; the distance is from the "
                  "relocalised frame to the keyframe it relocalised on, by ground truth):",
                  ""] + relocs
    if notes.texts:
        lines += ["", "Missing cells:", ""] + ["- " + n for n in notes.lines()]
    return lines


def run_facts(run):
    """commit, start (UTC), wall, user CPU, peak memory and load of a run, from commit.txt,
    start.txt, cpu_time.txt (/usr/bin/time) and load.txt (one 1-minute load sample a minute)."""
    commit = read_text(os.path.join(run.folder, "commit.txt")) or DASH
    start = read_text(os.path.join(run.folder, "start.txt"))
    start = start[11:16] if start and len(start) >= 16 else DASH
    wall = user = peak = DASH
    times = (read_text(os.path.join(run.folder, "cpu_time.txt")) or "").splitlines()
    fields = times[-1].split(", ") if times else []
    if len(fields) == 4 and fields[0].endswith(" s wall"):
        wall, user = fields[0][:-len(" s wall")], fields[1][:-len(" s user")]
        peak = "%d MB" % round(int(fields[3].split()[0]) / 1024.0)
    elif times:
        wall = times[-1]
    elif run.summary:  # a run made without /usr/bin/time: its own wall time and peak memory
        if "wall_seconds" in run.timing:
            wall = "%.2f" % run.timing["wall_seconds"]
        if "peak_memory_mb" in run.summary:
            peak = "%d MB" % round(run.summary["peak_memory_mb"])
    loads = []
    for line in (read_text(os.path.join(run.folder, "load.txt")) or "").splitlines():
        parts = line.split()
        if len(parts) >= 2:
            loads.append(float(parts[1]))
    load = ("%.1f-%.1f (mean %.1f)" % (min(loads), max(loads), sum(loads) / len(loads))
            if loads else DASH)
    return [commit, start, wall, user, load, peak]


def runs_table(rows, modes):
    out = []
    for label, cells in rows:
        for m in modes:
            if os.path.isdir(cells[m].folder):
                out.append([label, m] + run_facts(cells[m]))
    return markdown_table(["sequence", "mode", "commit", "start (UTC)", "wall s", "user CPU s",
                           "load (1 min, each minute)", "peak memory"], out)


def tracking_ms(run):
    t = run.timing.get("tracking_thread_cpu_per_frame", {})
    return (t.get("mean_ms"), t.get("median_ms")) if t.get("count", 0) else (None, None)


def side_by_side_table(rows):
    """Tracking CPU per frame, hgi against orb, where a row has both."""
    out = []
    for label, cells in rows:
        orb, hgi = cells.get("orb"), cells.get("hgi")
        if not orb or not hgi or not orb.summary or not hgi.summary:
            continue
        (om, od), (hm, hd) = tracking_ms(orb), tracking_ms(hgi)
        if None in (om, od, hm, hd):
            continue
        starts = [read_text(os.path.join(r.folder, "start.txt")) for r in (orb, hgi)]
        together = "yes" if starts[0] and starts[0] == starts[1] else "no"
        out.append([label, together, "%.2f / %.2f" % (hm, om), "%+.0f%%" % (100 * (hm / om - 1)),
                    "%.2f / %.2f" % (hd, od), "%+.0f%%" % (100 * (hd / od - 1))])
    return markdown_table(["sequence", "started together", "mean hgi / orb (ms)", "mean",
                           "median hgi / orb (ms)", "median"], out)


def row_poses(renders, name):
    """The ground truth of a render row (render-NN: RENDERS/kNN/poses/NN.txt), None if absent."""
    if not renders or not name.startswith("render-"):
        return None
    seq = name[len("render-"):]
    path = os.path.join(renders, "k" + seq, "poses", seq + ".txt")
    return positions(path) if os.path.isfile(path) else None


def ate_text(run):
    ate = run.summary.get("ate") if run and run.summary else None
    return ("%.3f m (%.2f%%)" % (ate["rmse_m"], ate["rmse_percent_of_length"]), ate) if ate else (
        DASH, None)


def closing_table(rows, names, renders):
    """Issue 8: per row, the ground-truth revisits (frames within 10 m of a frame more than 300
    back) and which the orb run closed, its loops, the ATE without (none) and with (orb) loop
    closing and their ratio, and the loop-correction (essential graph) and global BA times."""
    out = []
    for (label, cells), name in zip(rows, names):
        orb, none = cells.get("orb"), cells.get("none")
        if not orb or not orb.summary:
            continue
        gt = row_poses(renders, name)
        loops = read_csv(os.path.join(orb.folder, "loops.csv"))
        if gt is not None:
            revisits = gt_revisits(gt, 300)
            closed = [r for r in revisits if any(
                r[0] - 15 <= int(l["query_frame"]) <= r[1] + 15 for l in loops)]
            revisit_cell = "%d: %s" % (len(revisits), ", ".join(
                "%d-%d%s" % (r[0], r[1], " (closed)" if r in closed else "") for r in revisits))
            closed_cell = "%d of %d" % (len(closed), len(revisits))
        else:
            revisit_cell = closed_cell = DASH
        acc = orb.summary.get("loops", {})
        none_text, none_ate = ate_text(none)
        orb_text, orb_ate = ate_text(orb)
        ratio = "%.3f" % (orb_ate["rmse_m"] / none_ate["rmse_m"]) if orb_ate and none_ate else DASH
        graph = [float(l["essential_graph_ms"]) for l in loops if l.get("essential_graph_ms")]
        ba = orb.timing.get("loop_global_ba_wall", {})
        out.append([label, revisit_cell, closed_cell, "%d / %s" % (
            acc.get("accepted", 0), acc.get("false_by_ground_truth", DASH)), none_text, orb_text,
            ratio, "%.0f" % max(graph) if graph else DASH,
            "%.1f" % (ba["max_ms"] / 1000.0) if ba.get("count", 0) else DASH])
    return markdown_table(["sequence", "ground-truth revisits (frames)", "revisits closed (orb)",
                           "loops accepted / false", "ATE none", "ATE orb", "orb / none",
                           "essential graph, longest (ms)", "global BA, longest (s)"], out)


def relocalisation_lines(rows, modes):
    """Relocalisations more than FALSE_LOOP_M from the true place (relocalisations.csv): the
    attempts that relocalised (trusted after the trial, withdrawn in it, lost in the local map
    at once, or still in the trial at the end), not the rejected ones."""
    kept = ("accepted", "trusted", "withdrawn", "lost_in_local_map")
    out = []
    for label, cells in rows:
        for m in modes:
            found = [r for r in read_csv(os.path.join(cells[m].folder, "relocalisations.csv"))
                     if r.get("outcome") in kept]
            if not found:
                continue
            wrong = [r for r in found if r.get("ground_truth_distance_m") not in (None, "")
                     and float(r["ground_truth_distance_m"]) > FALSE_LOOP_M]
            outcomes = {}
            for r in found:
                outcomes[r["outcome"]] = outcomes.get(r["outcome"], 0) + 1
            text = "- %s %s: %d relocalisations (%s), %d more than %.0f m from the true place" % (
                label, m, len(found), ", ".join("%d %s" % (n, o) for o, n in sorted(
                    outcomes.items())), len(wrong), FALSE_LOOP_M)
            if wrong:
                text += ": " + ", ".join("frame %s onto keyframe frame %s (%.0f m, %s)" % (
                    r["frame"], r["keyframe_frame"], float(r["ground_truth_distance_m"]),
                    r["outcome"]) for r in wrong)
            out.append(text)
    return out


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", help="folder of row folders, each with one folder per mode")
    parser.add_argument("--rows", help="row folders in order (default: every folder, sorted)")
    parser.add_argument("--modes", default=DEFAULT_MODES)
    parser.add_argument("--out", help="markdown file (default: stdout)")
    parser.add_argument("--header", default="", help="a line put above the tables")
    parser.add_argument("--renders", help="folder of renders kNN/poses/NN.txt: the loop-closing "
                        "table of rows render-NN")
    args = parser.parse_args(argv)
    if not os.path.isdir(args.runs):
        print("error: %s: no such folder" % args.runs, file=sys.stderr)
        return 2
    rows = args.rows.split() if args.rows else sorted(
        d for d in os.listdir(args.runs) if os.path.isdir(os.path.join(args.runs, d)))
    lines = ([args.header, ""] if args.header else []) + build(args.runs, rows, args.modes.split(),
                                                                 args.renders)
    text = "\n".join(lines) + "\n"
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

#!/usr/bin/env python3
"""Builds a KITTI-layout sequence from pieces of another: the camera is kidnapped between them.

usage: kidnap_sequence.py SRC_ROOT SEQ OUT_ROOT SEGMENTS

SRC_ROOT/sequences/SEQ (image_0, calib.txt) and SRC_ROOT/poses/SEQ.txt are the source;
SEGMENTS is a comma-separated list of frame ranges FIRST-LAST (inclusive) and blackN (N black
frames, the camera covered; their ground truth repeats the previous pose), e.g.
"0-699,black5,300-449,black5,1700-1849". Writes OUT_ROOT/sequences/SEQ (image_0 as symbolic
links, times.txt at 10 Hz, calib.txt) and OUT_ROOT/poses/SEQ.txt, and prints the source frame
of every output frame to OUT_ROOT/source_frames.txt. A range that revisits an earlier range
tests true relocalisation; a range far from every earlier one (a never-mapped place) can only
relocalise falsely (scripts/reloc_check.py judges them).
"""
import os
import shutil
import struct
import sys
import zlib


def png_gray(width, height, value=0):
    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))
    raw = b"".join(b"\x00" + bytes([value]) * width for _ in range(height))
    header = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw))
            + chunk(b"IEND", b""))


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    return struct.unpack(">II", head[16:24])


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    src, seq, out, segments = sys.argv[1:]
    src_seq = os.path.join(src, "sequences", seq)
    poses = open(os.path.join(src, "poses", seq + ".txt")).read().splitlines()
    frames = []  # source frame per output frame, None for black
    for s in segments.split(","):
        if s.startswith("black"):
            frames += [None] * int(s[5:])
        else:
            first, last = (int(x) for x in s.split("-"))
            if not 0 <= first <= last < len(poses):
                sys.exit(f"segment {s}: frames 0-{len(poses) - 1} only")
            frames += list(range(first, last + 1))
    out_seq = os.path.join(out, "sequences", seq)
    os.makedirs(os.path.join(out_seq, "image_0"), exist_ok=True)
    os.makedirs(os.path.join(out, "poses"), exist_ok=True)
    shutil.copy(os.path.join(src_seq, "calib.txt"), out_seq)
    w, h = png_size(os.path.join(src_seq, "image_0", "000000.png"))
    black = os.path.join(out_seq, "black.png")
    with open(black, "wb") as f:
        f.write(png_gray(w, h))
    pose_lines, last_pose = [], poses[frames[0] if frames[0] is not None else 0]
    for i, f in enumerate(frames):
        target = black if f is None else os.path.abspath(
            os.path.join(src_seq, "image_0", f"{f:06d}.png"))
        link = os.path.join(out_seq, "image_0", f"{i:06d}.png")
        if os.path.lexists(link):
            os.remove(link)
        os.symlink(target, link)
        if f is not None:
            last_pose = poses[f]
        pose_lines.append(last_pose)
    with open(os.path.join(out_seq, "times.txt"), "w") as t:
        t.writelines(f"{0.1 * i:.6e}\n" for i in range(len(frames)))
    with open(os.path.join(out, "poses", seq + ".txt"), "w") as p:
        p.write("\n".join(pose_lines) + "\n")
    with open(os.path.join(out, "source_frames.txt"), "w") as s:
        s.writelines(f"{i} {'black' if f is None else f}\n" for i, f in enumerate(frames))
    print(f"{out_seq}: {len(frames)} frames")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Writes Kuemmerle et al. (2009) relation files from a SLAM-corrected CARMEN
log and the raw log it was made from.

A relation line is `t1 t2 x y z roll pitch yaw`: the displacement of the
corrected pose at t2 in the frame of the corrected pose at t1, the times
being the raw log's ipc_timestamps (what `smooth` writes to trajectory.csv).
The corrected logs (radish-corrected) count time from the log's start with
six significant digits (the raw log's logger_timestamp), and two raw scans
can be a millisecond apart, so every corrected scan is matched to the raw
scan with the nearest logger_timestamp AND identical ranges.

  scripts/make_relations.py RAW.clf.bz2 CORRECTED.log.gz OUT.relations \
      [--pairs sequential|all-within] [--max-gap N]

--pairs sequential: consecutive corrected scans (i, i+1), default.
--pairs all-within: every pair (i, j), i < j <= i + max-gap.
"""
import argparse
import bisect
import bz2
import gzip
import math
import sys


def open_text(path):
    with open(path, 'rb') as f:
        magic = f.read(3)
    if magic[:2] == b'\x1f\x8b':
        return gzip.open(path, 'rt')
    if magic == b'BZh':
        return bz2.open(path, 'rt')
    return open(path, 'rt')


def read_scans(path):
    """(logger_ts, ipc_ts text, ranges tuple, (x, y, theta)) per FLASER."""
    scans = []
    for line in open_text(path):
        tokens = line.split()
        if not tokens or tokens[0] != 'FLASER':
            continue
        n = int(tokens[1])
        ranges = tuple(float(v) for v in tokens[2:2 + n])
        rest = tokens[2 + n:]
        pose = (float(rest[0]), float(rest[1]), float(rest[2]))
        scans.append((float(rest[8]), rest[6], ranges, pose))
    return scans


def between(a, b):
    dx, dy = b[0] - a[0], b[1] - a[1]
    c, s = math.cos(a[2]), math.sin(a[2])
    dth = math.atan2(math.sin(b[2] - a[2]), math.cos(b[2] - a[2]))
    return (c * dx + s * dy, -s * dx + c * dy, dth)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('raw')
    parser.add_argument('corrected')
    parser.add_argument('out')
    parser.add_argument('--pairs', default='sequential',
                        choices=['sequential', 'all-within'])
    parser.add_argument('--max-gap', type=int, default=1)
    args = parser.parse_args()

    raw = read_scans(args.raw)
    corrected = read_scans(args.corrected)
    raw_sorted = sorted(range(len(raw)), key=lambda i: raw[i][0])
    raw_times = [raw[i][0] for i in raw_sorted]
    by_ranges = {}
    for index, scan in enumerate(raw):
        by_ranges.setdefault(scan[2], []).append(index)
    matched = []  # (ipc text, corrected pose)
    unmatched = 0
    last_index = -1
    for logger_ts, _, ranges, pose in corrected:
        # Some corrected logs (csail) keep only 6 digits of an absolute
        # time: match by identical ranges, first raw scan after the last.
        if logger_ts > 1e8:
            later = [i for i in by_ranges.get(ranges, []) if i > last_index]
            if not later:
                unmatched += 1
                continue
            last_index = later[0]
            matched.append((raw[last_index][1], pose))
            continue
        lo = bisect.bisect_left(raw_times, logger_ts - 0.02)
        hi = bisect.bisect_right(raw_times, logger_ts + 0.02)
        best, best_diff = None, float('inf')
        for k in range(lo, hi):
            candidate = raw[raw_sorted[k]]
            if len(candidate[2]) != len(ranges):
                continue
            diff = sum(abs(a - b) for a, b in zip(candidate[2], ranges))
            if diff < best_diff:
                best, best_diff = candidate, diff
        if best is None or best_diff > 1e-6 * len(ranges) + 0.05:
            unmatched += 1
            continue
        matched.append((best[1], pose))

    lines = []
    for i in range(len(matched)):
        gaps = [1] if args.pairs == 'sequential' else range(1, args.max_gap + 1)
        for g in gaps:
            j = i + g
            if j >= len(matched):
                break
            x, y, th = between(matched[i][1], matched[j][1])
            lines.append('%s %s %.6f %.6f 0 0 0 %.6f\n' %
                         (matched[i][0], matched[j][0], x, y, th))
    with open(args.out, 'w') as f:
        f.writelines(lines)
    print('%s: %d corrected scans, %d matched to the raw log, %d unmatched, '
          '%d relations' % (args.out, len(corrected), len(matched), unmatched,
                            len(lines)), file=sys.stderr)


if __name__ == '__main__':
    main()

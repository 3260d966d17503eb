#!/usr/bin/env python3
"""README's GNU parallel recipe (issue 14 item 5): 4 shards merged give the table of one run.

In a temporary folder (datasets/ linked from the source tree, jointdyn first on PATH):
  parallel --will-cite jointdyn bench datasets/ --shard {}/4 --jobs 1 --quiet --out part{}.csv ::: 1 2 3 4
  jointdyn bench --merge part*.csv --out merged.csv
  jointdyn bench datasets/ --out one.csv
then merged.csv and one.csv must have the same header and the same rows, cell for cell, in every
column except the timings (time_s, and the summary's time columns: any column named *time*).
The shards must be disjoint and cover the suite. GNU parallel is Debian's `parallel` (scripts/setup);
without it the test fails and says so (ctest SKIP_RETURN_CODE 77 is not used: CI installs it).
"""
import argparse
import csv
import os
import shutil
import subprocess
import sys
import tempfile
import time


def run(cmd, cwd, env):
    t0 = time.monotonic()
    p = subprocess.run(cmd, cwd=cwd, env=env, shell=isinstance(cmd, str), stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True)
    shown = cmd if isinstance(cmd, str) else " ".join(cmd)
    if p.returncode != 0:
        sys.exit(f"FAIL: `{shown}` exited {p.returncode}:\n{p.stderr[-4000:]}")
    print(f"ok ({time.monotonic() - t0:.1f} s): {shown}")


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True, help="the jointdyn binary")
    ap.add_argument("--source", required=True)
    ap.add_argument("--shards", type=int, default=4)
    a = ap.parse_args()
    parallel = shutil.which("parallel")
    if not parallel:
        sys.exit("FAIL: GNU parallel not found (Debian package `parallel`; scripts/setup installs it)")
    tmp = tempfile.mkdtemp(prefix="jointdyn-parallel-")
    try:
        os.mkdir(os.path.join(tmp, "bin"))
        os.symlink(os.path.abspath(a.bin), os.path.join(tmp, "bin", "jointdyn"))
        os.symlink(os.path.join(os.path.abspath(a.source), "datasets"), os.path.join(tmp, "datasets"))
        env = dict(os.environ, PATH=os.path.join(tmp, "bin") + os.pathsep + os.environ.get("PATH", ""))
        shards = " ".join(str(i) for i in range(1, a.shards + 1))
        run(f"parallel --will-cite jointdyn bench datasets/ --shard {{}}/{a.shards} --jobs 1 --quiet "
            f"--out part{{}}.csv ::: {shards}", tmp, env)
        run("jointdyn bench --merge part*.csv --out merged.csv", tmp, env)
        run("jointdyn bench datasets/ --quiet --out one.csv", tmp, env)

        header, one = read(os.path.join(tmp, "one.csv"))
        mheader, merged = read(os.path.join(tmp, "merged.csv"))
        if mheader != header:
            sys.exit(f"FAIL: headers differ:\n one:    {header}\n merged: {mheader}")
        ids = []
        for i in range(1, a.shards + 1):
            _, part = read(os.path.join(tmp, f"part{i}.csv"))
            ids += [r[0] for r in part if r and r[0] != "summary"]
        suite_ids = [r[0] for r in one if r and r[0] != "summary"]
        if sorted(ids) != sorted(suite_ids) or len(set(ids)) != len(ids):
            sys.exit(f"FAIL: the shards' datasets are not a partition of the suite:\n {sorted(ids)}\n {sorted(suite_ids)}")
        print(f"ok: {a.shards} shards hold the suite's {len(suite_ids)} datasets once each")
        compared = [i for i, h in enumerate(header) if "time" not in h]
        skipped = [h for h in header if "time" in h]
        if len(one) != len(merged):
            sys.exit(f"FAIL: one run has {len(one)} rows, the merged table {len(merged)}")
        bad = []
        for r1, r2 in zip(one, merged):
            for i in compared:
                if r1[i] != r2[i]:
                    bad.append(f"  row {r1[0]}, {header[i]}: one run {r1[i]!r}, merged {r2[i]!r}")
        if bad:
            sys.exit("FAIL: merged table differs from one run:\n" + "\n".join(bad[:40]))
        print(f"ok: {len(one)} rows x {len(compared)} columns equal (not compared: {', '.join(skipped)})")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("bench_parallel_shards: passed")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Issue 10 item 9: no source file under src/ over --max-file-lines lines and no function over
--max-function-lines lines, as `ctags -R --fields=+ne --c++-kinds=f --output-format=json` reports
each function's first and last line. Prints every offender and exits 1 if there is one."""
import argparse
import json
import os
import re
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("src")
    ap.add_argument("--ctags", default="ctags")
    ap.add_argument("--max-file-lines", type=int, default=600)
    ap.add_argument("--max-function-lines", type=int, default=150)
    a = ap.parse_args()
    src = os.path.abspath(a.src)
    root = os.path.dirname(src)

    offenders = []
    files = 0
    for d, _, names in os.walk(src):
        for n in sorted(names):
            if not n.endswith((".cpp", ".hpp", ".h", ".cc")):
                continue
            p = os.path.join(d, n)
            files += 1
            with open(p, "rb") as f:
                lines = f.read().count(b"\n")
            if lines > a.max_file_lines:
                offenders.append(f"{os.path.relpath(p, root)}: {lines} lines (limit {a.max_file_lines})")

    cmd = [a.ctags, "-R", "--fields=+ne", "--c++-kinds=f", "--output-format=json", "-f", "-", src]
    try:
        out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        print(f"check_sizes: cannot run {' '.join(cmd)}: {e}\n"
              "  (needs universal-ctags with JSON output: scripts/setup installs it)", file=sys.stderr)
        return 2
    functions = 0
    for line in out.splitlines():
        t = json.loads(line)
        if t.get("_type") != "tag" or t.get("kind") != "function" or "end" not in t:
            continue
        functions += 1
        length = int(t["end"]) - int(t["line"]) + 1
        if length > a.max_function_lines:
            scope = t.get("scope", "")
            name = re.sub(r"__anon[0-9a-f]+", "(anonymous)", (scope + "::" if scope else "") + t["name"])
            offenders.append(f"{os.path.relpath(t['path'], root)}:{t['line']}: {name} is {length} lines "
                             f"(lines {t['line']}-{t['end']}, limit {a.max_function_lines})")
    if functions == 0:
        print("check_sizes: ctags reported no functions with an end line (not universal-ctags?)", file=sys.stderr)
        return 2
    print(f"check_sizes: {files} files, {functions} functions under {os.path.relpath(src, root)}/")
    for o in offenders:
        print("  " + o)
    if offenders:
        print(f"check_sizes: {len(offenders)} over the limits")
        return 1
    print("check_sizes: all within the limits")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Self-test of run_examples.py on the fixtures in tests/examples/fixtures/.

  self_test.py broken  --bin B --source S : the runner must exit 1 and name broken.md:9, the
                                            command, its exit code and its stderr.
  self_test.py passing --bin B --source S : the runner must exit 0 with the counts passing.md holds.
"""
import argparse
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def run(args, fixture):
    cmd = [sys.executable, os.path.join(HERE, "run_examples.py"), "--bin", args.bin, "--source", args.source,
           "--no-help", "--markdown", f"tests/examples/fixtures/{fixture}"]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    return p.returncode, p.stdout + p.stderr


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case", choices=["broken", "passing"])
    ap.add_argument("--bin", required=True)
    ap.add_argument("--source", required=True)
    args = ap.parse_args()
    problems = []
    if args.case == "broken":
        rc, out = run(args, "broken.md")
        where = "tests/examples/fixtures/broken.md:9: jointdyn simulate configs/paper_joint1.yaml"
        expect = {
            "exit status 1": rc == 1,
            f"names '{where} ... --no-such-flag'": f"{where} --input step --duration 0.05 --no-such-flag 1e-4" in out,
            "states 'exit 2, expected 0'": "exit 2, expected 0" in out,
            "shows the command's stderr": "stderr (last lines):" in out and "no-such-flag" in out.split("== failures ==")[-1],
            "reports the dependent line 10 after the failure of line 9":
                "broken.md:10: jointdyn fit --data d.csv\n  exit 2, expected 0 (after the failure of "
                "tests/examples/fixtures/broken.md:9" in out,
            "the other block passed": "ok " in out and "broken.md:5:" in out,
        }
    else:
        rc, out = run(args, "passing.md")
        expect = {
            "exit status 0": rc == 0,
            "counts": "tests/examples/fixtures/passing.md: 8 run, 8 passed, 2 illustrative, 3 text blocks" in out,
            "expected exit 1 honoured": "[exit 1, expected 1]" in out,
            "illustrative block listed with its reason": "passing.md:49: block of 1 command: needs a Slurm cluster" in out,
            "illustrative line listed with its reason": "passing.md:55: needs a remote host" in out,
        }
    for what, ok in expect.items():
        print(f"{'ok  ' if ok else 'FAIL'} {what}")
        if not ok:
            problems.append(what)
    if problems:
        print("-- runner output --\n" + out.replace("\nexamples: ", "\n(fixture) examples: "))
        print(f"self-test '{args.case}' failed: {', '.join(problems)}")
        return 1
    print(f"self-test '{args.case}' passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())

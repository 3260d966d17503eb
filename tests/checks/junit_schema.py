#!/usr/bin/env python3
"""Check a JUnit XML file against the usual schema shape (the one Jenkins, GitLab and the
GitHub test reporters read) and, optionally, its counts. Used by tests/cli_bench_nightly_test.cpp.

  junit_schema.py FILE [--tests N] [--failures N] [--errors N] [--names a,b,c]

Shape: <testsuites> root (tests/failures/errors/skipped/time optional but consistent when given),
of <testsuite name tests failures errors skipped time> elements, of <testcase name classname
time> elements holding at most one of <failure message>, <error message>, <skipped>, then
optional <system-out>/<system-err>. Every count attribute must equal what the children hold.
Exit 0 when it conforms (and the counts match), 1 with the reasons otherwise.
"""
import argparse
import sys
import xml.etree.ElementTree as ET

COUNTS = ("tests", "failures", "errors", "skipped")


def check(path, args):
    problems = []
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        return [f"{path}: not well-formed XML: {e}"]
    if root.tag != "testsuites":
        return [f"{path}: root is <{root.tag}>, expected <testsuites>"]
    totals = dict.fromkeys(COUNTS, 0)
    names = []
    for suite in root:
        if suite.tag != "testsuite":
            problems.append(f"<testsuites> holds <{suite.tag}>, expected <testsuite>")
            continue
        for a in ("name",) + COUNTS + ("time",):
            if a not in suite.attrib:
                problems.append(f"<testsuite> lacks attribute {a}")
        got = dict.fromkeys(COUNTS, 0)
        for case in suite:
            if case.tag in ("properties", "system-out", "system-err"):
                continue
            if case.tag != "testcase":
                problems.append(f"<testsuite> holds <{case.tag}>, expected <testcase>")
                continue
            for a in ("name", "classname", "time"):
                if a not in case.attrib:
                    problems.append(f"<testcase {case.attrib.get('name')}> lacks attribute {a}")
            try:
                float(case.attrib.get("time", "0"))
            except ValueError:
                problems.append(f"<testcase {case.attrib.get('name')}> time is not a number")
            names.append(case.attrib.get("name"))
            got["tests"] += 1
            outcome = [c for c in case if c.tag in ("failure", "error", "skipped")]
            others = [c.tag for c in case if c.tag not in ("failure", "error", "skipped", "system-out", "system-err")]
            if others:
                problems.append(f"<testcase {case.attrib.get('name')}> holds {others}")
            if len(outcome) > 1:
                problems.append(f"<testcase {case.attrib.get('name')}> has {len(outcome)} outcomes, at most 1")
            for c in outcome:
                if c.tag != "skipped" and "message" not in c.attrib:
                    problems.append(f"<{c.tag}> of {case.attrib.get('name')} lacks a message")
                got[{"failure": "failures", "error": "errors", "skipped": "skipped"}[c.tag]] += 1
        for a in COUNTS:
            if a in suite.attrib and int(suite.attrib[a]) != got[a]:
                problems.append(f"<testsuite {suite.attrib.get('name')}> says {a}={suite.attrib[a]}, holds {got[a]}")
            totals[a] += got[a]
    for a in COUNTS:
        if a in root.attrib and int(root.attrib[a]) != totals[a]:
            problems.append(f"<testsuites> says {a}={root.attrib[a]}, holds {totals[a]}")
    for a in ("tests", "failures", "errors"):
        want = getattr(args, a)
        if want is not None and totals[a] != want:
            problems.append(f"{a}: {totals[a]}, expected {want}")
    if args.names is not None and sorted(names) != sorted(args.names.split(",")):
        problems.append(f"testcase names {sorted(names)}, expected {sorted(args.names.split(','))}")
    return problems


def main():
    p = argparse.ArgumentParser()
    p.add_argument("file")
    for a in ("tests", "failures", "errors"):
        p.add_argument("--" + a, type=int)
    p.add_argument("--names")
    args = p.parse_args()
    problems = check(args.file, args)
    for m in problems:
        print("junit_schema: " + m)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())

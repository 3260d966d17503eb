"""Shared fixtures of the Python module's tests (issue 14 item 2).

ctest runs `python3 -m pytest tests/python` with PYTHONPATH=build/python (the module), and
JOINTDYN_BIN (the CLI the results are compared with) and JOINTDYN_SOURCE_DIR (the repository)
in the environment; the tests run from the repository root."""
import json
import os
import subprocess

import pytest

SOURCE = os.environ.get("JOINTDYN_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(__file__))))
BIN = os.environ.get("JOINTDYN_BIN", os.path.join(SOURCE, "build", "src", "jointdyn"))


@pytest.fixture(autouse=True)
def _in_repository(monkeypatch):
    monkeypatch.chdir(SOURCE)


def run_cli(*args):
    """The CLI's JSON output of `jointdyn ARGS` as a dict (it must exit 0)."""
    p = subprocess.run([BIN, *args], capture_output=True, text=True, cwd=SOURCE)
    assert p.returncode == 0, f"jointdyn {' '.join(args)} exited {p.returncode}: {p.stderr}"
    return json.loads(p.stdout)


def without(d, *paths):
    """A copy of the dict d without the keys at paths ("solver.time_s"; a list on the way applies
    the rest of the path to each element): values that differ between two runs (wall time) or
    name the input (a file against arrays)."""
    d = json.loads(json.dumps(d))

    def drop(node, keys):
        if isinstance(node, list):
            for x in node:
                drop(x, keys)
        elif isinstance(node, dict) and keys[0] in node:
            if len(keys) == 1:
                del node[keys[0]]
            else:
                drop(node[keys[0]], keys[1:])

    for path in paths:
        drop(d, path.split("."))
    return d

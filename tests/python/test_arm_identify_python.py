"""The arm identification through Python as through the CLI (issue 23 item 7: Python has what the CLI
has): excite -> simulated log -> fit -> validate, the same numbers from jointdyn.excite, fit_arm and
validate_arm as from `jointdyn excite`, `fit ARM_CONFIG` and `validate`, and the same refusals."""
import json
import subprocess

import pytest

import jointdyn
from conftest import BIN

ARM = "configs/puma560_re40.yaml"
EXCITE = ["--duration", "4", "--harmonics", "3", "--base-frequency", "0.25", "--evals", "200"]


def cli(*args):
    p = subprocess.run([BIN, *args], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def timeless(j):
    """The JSON without its timing fields (they differ run to run)."""
    if isinstance(j, dict):
        return {k: timeless(v) for k, v in j.items() if not k.endswith("time_s")}
    if isinstance(j, list):
        return [timeless(v) for v in j]
    return j


@pytest.fixture(scope="module")
def log(tmp_path_factory):
    d = tmp_path_factory.mktemp("armid")
    traj, log = d / "excite.csv", d / "log.csv"
    rc, out, err = cli("excite", ARM, *EXCITE, "--out", str(traj), "--format", "json")
    assert rc == 0, err
    subprocess.run([BIN, "arm", ARM, "--simulate", "--trajectory", str(traj), "--duration", "4", "--sample-rate", "1000",
                    "--out", str(log)], check=True, capture_output=True)
    return {"dir": d, "traj": traj, "log": str(log), "excite_json": json.loads(out)}


def test_excite_alike(log, tmp_path):
    out = tmp_path / "py_excite.csv"
    p = jointdyn.excite(ARM, duration=4, harmonics=3, base_frequency=0.25, evals=200, out=str(out))
    c = log["excite_json"]
    assert p["condition_number"] == c["condition_number"]
    assert timeless(p) == timeless(c)
    assert out.read_text() == log["traj"].read_text()


def test_fit_and_validate_alike(log, tmp_path):
    rc, out, err = cli("fit", ARM, "--data", log["log"], "--format", "json")
    assert rc == 0, err
    c = json.loads(out)
    fit_json = tmp_path / "fit.json"
    p = jointdyn.fit_arm(ARM, log["log"], out=str(fit_json))
    assert c["base_parameter_count"] == p["base_parameter_count"] > 0
    assert timeless(p) == timeless(c)
    # validate_arm on the file fit_arm wrote, as `jointdyn validate` on it
    v = jointdyn.validate_arm(str(fit_json), log["log"])
    rc, out, err = cli("validate", str(fit_json), "--data", log["log"], "--format", "json")
    assert rc == 0, err
    assert timeless(v) == timeless(json.loads(out))
    for j in v["records"][0]["joints"]:
        assert j["fit_pct"] > 95.0, j  # the log it was fitted on


def test_refused_alike(log):
    # A joint record is no arm log: the same message (file:line, the missing column) from both.
    rc, _, err = cli("fit", ARM, "--data", "datasets/paper_joint1_step.csv")
    assert rc == 2
    with pytest.raises(ValueError) as e:
        jointdyn.fit_arm(ARM, "datasets/paper_joint1_step.csv")
    assert "column 'joint1_position_rad' missing" in str(e.value)
    assert str(e.value) in err, (str(e.value), err)
    with pytest.raises(ValueError, match="duration"):
        jointdyn.excite(ARM, duration=-1)

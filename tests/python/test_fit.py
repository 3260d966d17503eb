"""jointdyn.fit on numpy arrays: the truth of datasets/ recovered, the CLI's JSON, the CLI's errors."""
import math

import numpy as np
import pytest

import jointdyn
from conftest import run_cli, without

TRUTH = {"J": 0.001, "B": 0.001, "R": 2.5, "L": 0.004, "Kt": 0.1, "Ke": 0.1}  # datasets/paper_joint1_step.truth.yaml


@pytest.fixture(scope="module")
def step():
    d = np.genfromtxt("datasets/paper_joint1_step.csv", delimiter=",", names=True)
    return d["time_s"], d["voltage_V"], d["position_rad"], d["current_A"]


@pytest.fixture(scope="module")
def step_fit(step):
    t, v, q, i = step
    return jointdyn.fit(t, v, position=q, current=i)


def test_recovers_the_truth(step_fit):
    r = step_fit
    assert r["status"] == "converged"
    assert r["identifiable"] is True
    for name, truth in TRUTH.items():
        p = r["parameters"][name]
        assert p["value"] == pytest.approx(truth, rel=1e-3), name  # README: all within 0.01 %
        assert abs(p["value"] - truth) <= 3 * p["std"] or name == "Ke", name


def test_equals_the_cli(step_fit):
    cli = run_cli("fit", "--data", "datasets/paper_joint1_step.csv", "--format", "json", "-q")
    assert cli["data"] == ["datasets/paper_joint1_step.csv"] and step_fit["data"] == ["arrays"]
    varying = ("data", "solver.time_s", "solver.stages.time_s", "records.source")
    assert without(step_fit, *varying) == without(cli, *varying)


def test_options(step):
    t, v, q, i = step
    r = jointdyn.fit(t, v, position=q, current=i, fix={"R": 2.5}, loss="huber", untie_ke=True, name="joint1")
    assert r["parameters"]["R"]["fixed"] is True and r["parameters"]["R"]["value"] == 2.5
    assert r["parameters"]["Ke"]["value"] == pytest.approx(0.1, rel=1e-3)
    assert r["parameters"]["Ke"]["std"] > 0  # fitted on its own, not tied to Kt
    squared = jointdyn.fit(t, v, position=q, current=i, fix={"R": 2.5}, untie_ke=True)
    assert r["solver"]["final_cost"] != squared["solver"]["final_cost"]  # the Huber loss changed the cost


def test_nan_names_the_field_and_sample(step):
    t, v, q, i = step
    q = q.copy()
    q[10] = math.nan
    with pytest.raises(ValueError, match=r"^position\[10\]: value nan is not a finite number"):
        jointdyn.fit(t, v, position=q, current=i)


def test_mismatched_lengths_name_the_field(step):
    t, v, q, i = step
    with pytest.raises(ValueError, match=r"^current: has 5000 samples, t has 5001"):
        jointdyn.fit(t, v, position=q, current=i[:-1])
    with pytest.raises(ValueError, match=r"^voltage: expected a 1-D array, got 2 dimensions"):
        jointdyn.fit(t, np.vstack([v, v]), position=q)


def test_record_checks_as_the_cli(step):
    t, v, q, i = step
    with pytest.raises(ValueError, match=r"^t\[3\]: duplicate time"):
        jointdyn.fit(np.r_[t[:3], t[2:-1]], v, position=q)
    with pytest.raises(ValueError, match=r"a constant zero input does not excite the joint"):
        jointdyn.fit(t, 0 * v, position=q)
    with pytest.raises(ValueError, match=r"no output"):
        jointdyn.fit(t, v)


def test_bad_option_values_get_the_cli_message(step):
    t, v, q, i = step
    with pytest.raises(ValueError, match=r"fix Q=1: unknown parameter 'Q'"):
        jointdyn.fit(t, v, position=q, fix={"Q": 1.0})
    with pytest.raises(ValueError, match=r"loss: unknown loss 'hubber' \(did you mean 'huber'\?\)"):
        jointdyn.fit(t, v, position=q, loss="hubber")


def test_unknown_option_names_it(step):
    t, v, q, i = step
    with pytest.raises(TypeError, match=r"unexpected keyword argument 'untie_k' \(did you mean 'untie_ke'\?\)"):
        jointdyn.fit(t, v, position=q, untie_k=True)

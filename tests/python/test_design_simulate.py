"""jointdyn.design and jointdyn.simulate: the CLI's design JSON and simulate CSV."""
import csv
import io
import subprocess

import numpy as np
import pytest

import jointdyn
from conftest import BIN, run_cli, without


def test_design_equals_cli():
    py = jointdyn.design("configs/paper_joint1.yaml", preset="paper", vary={"B": (1e-5, 10)})
    cli = run_cli("design", "configs/paper_joint1.yaml", "--preset", "paper", "--vary", "B=1e-05:10", "--format", "json")
    assert without(py, "joints.wall_time_s") == without(cli, "joints.wall_time_s")
    j = py["joints"][0]
    assert j["status"] == "converged"
    assert all(c["satisfied"] for c in j["constraints"])
    assert j["preset"] == "paper" and j["objective"]["unit"] == "dB"


def test_design_errors():
    with pytest.raises(ValueError, match=r"preset: unknown preset 'papr'"):
        jointdyn.design("configs/paper_joint1.yaml", preset="papr")
    with pytest.raises(TypeError, match=r"did you mean 'preset'"):
        jointdyn.design("configs/paper_joint1.yaml", prest="paper")


def cli_csv(*args):
    p = subprocess.run([BIN, "simulate", *args], capture_output=True, text=True, check=True)
    rows = list(csv.reader(io.StringIO(p.stdout)))
    return {name: np.array([float(r[c]) for r in rows[1:]]) for c, name in enumerate(rows[0])}


def test_simulate_equals_cli_csv():
    py = jointdyn.simulate("configs/paper_joint1.yaml", input="prbs", amplitude=6, duration=0.2, dt=1e-3,
                           bit=0.01, noise_position=1e-4, noise_current=1e-3, seed=3, channels="position,velocity,current")
    cli = cli_csv("configs/paper_joint1.yaml", "--input", "prbs", "--amplitude", "6", "--duration", "0.2", "--dt", "1e-3",
                  "--bit", "0.01", "--noise-position", "1e-4", "--noise-current", "1e-3", "--seed", "3",
                  "--channels", "position,velocity,current")
    assert list(py) == list(cli) == ["time_s", "voltage_V", "position_rad", "velocity_rad_s", "current_A"]
    assert len(py["time_s"]) == 201
    for k in py:  # the CSV has 10 significant digits
        np.testing.assert_allclose(py[k], cli[k], rtol=1e-9, atol=1e-15, err_msg=k)
    assert set(np.abs(py["voltage_V"])) == {6.0}


def test_simulate_frf_and_fit_round_trip():
    frf = jointdyn.simulate("configs/paper_joint1.yaml", input="frf", f0=0.1, f1=100, points=20)
    assert list(frf) == ["frequency_hz", "magnitude_db", "phase_deg"] and len(frf["frequency_hz"]) == 20
    rec = jointdyn.simulate("configs/paper_joint1.yaml", input="step", amplitude=12, duration=0.5, dt=2e-4,
                            noise_position=1e-4, noise_current=1e-3, seed=11)
    r = jointdyn.fit(rec["time_s"], rec["voltage_V"], position=rec["position_rad"], current=rec["current_A"])
    assert r["parameters"]["R"]["value"] == pytest.approx(2.5, rel=1e-2)


def test_simulate_errors():
    with pytest.raises(ValueError, match=r"input: unknown input 'stp'"):
        jointdyn.simulate("configs/paper_joint1.yaml", input="stp")
    with pytest.raises(ValueError, match=r"channels: unknown channel 'speed'"):
        jointdyn.simulate("configs/paper_joint1.yaml", channels=["speed"])

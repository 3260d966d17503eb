"""One table of cases run through every front end: the CLI, the Python module and the report (issue 23
item 9). Each workflow lives once in pipeline/ (fit_prep, design_prep), so the three must refuse with
the same message, warn alike and design the same joint to the same numbers."""
import csv
import json
import subprocess

import numpy as np
import pytest

import jointdyn
from conftest import BIN, run_cli, without


def cli(*args):
    """(exit code, stdout, the first stderr line that starts with 'error: ', without that prefix)."""
    p = subprocess.run([BIN, *args], capture_output=True, text=True)
    err = next((l[len("error: "):] for l in p.stderr.splitlines() if l.startswith("error: ")), "")
    return p.returncode, p.stdout, err


@pytest.fixture(scope="module")
def fit_yaml(tmp_path_factory):
    """A fit of the paper's joint 1 (lumped J only: no Jm)."""
    out = tmp_path_factory.mktemp("fit") / "fit.yaml"
    subprocess.run([BIN, "fit", "datasets/paper_joint1_step.csv", "--out", str(out), "-q"], check=True,
                   capture_output=True)
    return str(out)


# --- refusals: exit 2 from the CLI, ValueError with the same message from Python -------------------

BAD_KEY = "--set joint2.gear_ration=80: unknown joint parameter 'gear_ration' (did you mean 'gear_ratio'?)"

REFUSED = [
    # (CLI arguments, the Python call as (function, args, kwargs), a part of the message)
    (["design", "configs/paper_joint1.yaml", "--preset", "papr"],
     ("design", ["configs/paper_joint1.yaml"], {"preset": "papr"}), "unknown preset 'papr' (did you mean 'paper'?)"),
    (["design", "configs/paper_joint1.yaml", "--objective", "crossovr"],
     ("design", ["configs/paper_joint1.yaml"], {"objective": "crossovr"}), "unknown objective 'crossovr'"),
    (["design", "configs/paper_joint1.yaml", "--global", "isrs"],
     ("design", ["configs/paper_joint1.yaml"], {"global_algorithm": "isrs"}), "unknown global algorithm 'isrs'"),
    (["design", "configs/paper_joint1.yaml", "--vary", "Q=1:2"],
     ("design", ["configs/paper_joint1.yaml"], {"vary": "Q=1:2"}), "Q"),
    (["design", "configs/puma560.yaml", "--set", "joint9.n=50"],
     ("design", ["configs/puma560.yaml"], {"set": ["joint9.n=50"]}), "no joint named 'joint9'"),
    (["design", "configs/paper_joint1.yaml", "--computation-delay"],
     ("design", ["configs/paper_joint1.yaml"], {"computation_delay": True}), "a computation delay needs a digital loop"),
    (["report", "configs/paper_joint1.yaml", "--preset", "papr", "--out", "/dev/null"],
     ("report", ["configs/paper_joint1.yaml"], {"preset": "papr"}), "unknown preset 'papr'"),
    # A bad --set key on a rigid-body arm config: one message from every command that takes --set.
    (["margins", "configs/puma560.yaml", "--set", "joint2.gear_ration=80"],
     ("margins", ["configs/puma560.yaml"], {"set": ["joint2.gear_ration=80"]}), BAD_KEY),
    (["arm", "configs/puma560.yaml", "--workspace", "--set", "joint2.gear_ration=80"],
     ("arm", ["configs/puma560.yaml"], {"workspace": True, "set": ["joint2.gear_ration=80"]}), BAD_KEY),
    (["design", "configs/puma560.yaml", "--set", "joint2.gear_ration=80"],
     ("design", ["configs/puma560.yaml"], {"set": ["joint2.gear_ration=80"]}), BAD_KEY),
    (["report", "configs/puma560.yaml", "--set", "joint2.gear_ration=80", "--out", "/dev/null"],
     ("report", ["configs/puma560.yaml"], {"set": ["joint2.gear_ration=80"]}), BAD_KEY),
    (["margins", "configs/puma560.yaml", "--joint", "joint9"],
     ("margins", ["configs/puma560.yaml"], {"joint": "joint9"}), "joint9"),
]


def assert_refused_alike(args, call, part):
    """The CLI exits 2 with a message holding `part`; Python's call raises ValueError with that message."""
    code, _, msg = cli(*args)
    assert code == 2, (args, msg)
    assert part in msg
    fn, pargs, kwargs = call
    with pytest.raises(ValueError) as e:
        getattr(jointdyn, fn)(*pargs, **kwargs)
    assert str(e.value) == msg


@pytest.mark.parametrize("args,call,part", REFUSED, ids=[" ".join(c[0][:4]) for c in REFUSED])
def test_refused_alike(args, call, part):
    assert_refused_alike(args, call, part)


def test_design_on_a_fit_without_jm_refused_alike(fit_yaml):
    # The drift of issue 23: Python designed n = 1.26 from the file the CLI refuses.
    code, _, msg = cli("design", "--model", fit_yaml, "--vary", "n=1:50")
    assert code == 2 and "needs the motor inertia Jm" in msg
    with pytest.raises(ValueError) as e:
        jointdyn.design("", model=fit_yaml, vary="n=1:50")
    assert str(e.value) == msg


def test_fit_settings_refused_alike():
    code, _, msg = cli("fit", "datasets/paper_joint1_step.csv", "--loss-scale", "2")
    assert code == 2 and "--loss-scale applies to a robust loss" in msg
    t, v, q, i = read_record("datasets/paper_joint1_step.csv")
    with pytest.raises(ValueError) as e:
        jointdyn.fit(t, v, position=q, current=i, loss_scale=2.0)
    assert str(e.value) == msg


# --- designs: the same joint, the same numbers -------------------------------------------------------

DESIGNS = [
    (["configs/puma560.yaml", "--robust", "workspace"], {"robust": "workspace"}),
    (["configs/paper_joint1.yaml", "--vary", "Kp=0.1:100", "--objective", "crossover", "--rate", "1000"],
     {"vary": "Kp=0.1:100", "objective": "crossover", "rate": 1000}),
    (["configs/paper_joint1.yaml", "--vary", "B=1e-5:10", "--range", "J=0.0005:0.004"],
     {"vary": "B=1e-5:10", "range": {"J": (0.0005, 0.004)}}),
    (["configs/paper_arm.yaml", "--joint", "shoulder", "--set", "Kp=4", "--rate", "1000", "--computation-delay"],
     {"joint": "shoulder", "set": {"Kp": 4}, "rate": 1000, "computation_delay": True}),
    (["configs/puma560.yaml", "--set", "joint2.gear_ratio=80", "--vary", "Kp=1:1000", "--objective", "crossover"],
     {"set": ["joint2.gear_ratio=80"], "vary": "Kp=1:1000", "objective": "crossover"}),
]


@pytest.mark.parametrize("args,kwargs", DESIGNS, ids=[" ".join(a) for a, _ in DESIGNS])
def test_design_alike(args, kwargs):
    c = run_cli("design", *args, "--format", "json")
    p = jointdyn.design(args[0], **kwargs)
    drop = ("joints.wall_time_s", "joints.robust.wall_time_s")
    assert without(p, *drop) == without(c, *drop)
    for j in c["joints"]:
        assert j["status"] == "converged", j
        assert j["robust"]["certified"] if "robust" in j else all(x["satisfied"] for x in j["constraints"]), j


def test_design_on_a_fit_with_jm_alike(fit_yaml):
    args = ["--model", fit_yaml, "--set", "Jm=0.0002", "--vary", "n=5,10,20,50", "--objective", "crossover"]
    c = run_cli("design", *args, "--format", "json")
    p = jointdyn.design("", model=fit_yaml, set={"Jm": 0.0002}, vary={"n": [5, 10, 20, 50]}, objective="crossover")
    assert without(p, "joints.wall_time_s") == without(c, "joints.wall_time_s")
    # J(n) = n Jm + Jl/n with Jl = n0 (J - n0 Jm) at the fit's n0 = 1 (paper joint 1: J = 1e-3).
    g = c["gear_from_fit"]
    assert g["Jl"] == pytest.approx(g["n_fit"] * (g["J_fit"] - g["n_fit"] * 0.0002), rel=1e-12)


# --- warnings: fit, report and Python see the same record screen and outliers -------------------------

def read_record(path):
    with open(path) as f:
        rows = list(csv.DictReader(r for r in f if not r.startswith("#")))
    col = lambda k: np.array([float(r[k]) for r in rows])
    return col("time_s"), col("voltage_V"), col("position_rad"), col("current_A")


def fit_warnings_cli(*args):
    return run_cli("fit", *args, "--format", "json", "-q")["warnings"]


def test_outliers_warned_by_every_front_end(tmp_path):
    # The drift of issue 23: fit warned of 5 outliers in spiky_prbs, the report of none.
    fit_w = fit_warnings_cli("datasets/spiky_prbs.csv")
    assert sum("outlier" in w for w in fit_w) == 2  # position (3) and current (2): one warning per channel
    code, out, _ = cli("report", "datasets/spiky_prbs.csv", "--out", str(tmp_path / "r.html"), "--format", "json", "-q")
    assert code == 0
    assert json.loads(out)["warnings"][:len(fit_w)] == fit_w
    py = jointdyn.report(data="datasets/spiky_prbs.csv", out=str(tmp_path / "p.html"))
    assert py["warnings"][:len(fit_w)] == fit_w
    assert (tmp_path / "p.html").read_text().count("outlier") >= 2
    t, v, q, i = read_record("datasets/spiky_prbs.csv")
    arrays = jointdyn.fit(t, v, position=q, current=i)["warnings"]
    assert sum("outlier" in w for w in arrays) == 2


def test_constant_channel_dropped_by_every_front_end(tmp_path):
    # A current channel that holds one value carries no information: each front end drops it with the
    # same warning (identify::screen_records), and the fit then rests on the position alone.
    t, v, q, i = read_record("datasets/paper_joint1_step.csv")
    path = tmp_path / "flat_current.csv"
    with open(path, "w") as f:
        f.write("time_s,voltage_V,position_rad,current_A\n")
        for k in range(len(t)):
            f.write(f"{t[k]!r},{v[k]!r},{q[k]!r},0.25\n")
    fit_w = fit_warnings_cli(str(path))
    dropped = [w for w in fit_w if "current is constant" in w and "dropped from the fit" in w]
    assert len(dropped) == 1, fit_w
    code, out, _ = cli("report", str(path), "--out", str(tmp_path / "r.html"), "--format", "json", "-q")
    assert dropped[0] in json.loads(out)["warnings"]
    assert dropped[0] in jointdyn.report(data=str(path))["warnings"]
    arrays = jointdyn.fit(t, v, position=q, current=np.full_like(t, 0.25), source=str(path))["warnings"]
    assert dropped[0] in arrays


def test_report_takes_a_rigid_body_arm_config(tmp_path):
    code, out, msg = cli("report", "configs/puma560.yaml", "--out", str(tmp_path / "r.html"), "--format", "json", "-q")
    assert code == 0, msg
    c = json.loads(out)
    p = jointdyn.report("configs/puma560.yaml")
    assert [j["name"] for j in c["joints"]] == ["joint1", "joint2", "joint3"]
    drop = ("joints.design.wall_time_s", "out")
    assert without(p, *drop) == without(c, *drop)
    assert all(j["closed_loop_stable"] for j in c["joints"])


# --- an arm's margins over its workspace: the CLI, Python and the report agree ------------------------

ARM_MARGINS = [
    (["configs/puma560.yaml"], {}),
    (["configs/puma560.yaml", "--set", "Kp=250", "--set", "joint2.gear_ratio=80"], {"set": ["Kp=250", "joint2.gear_ratio=80"]}),
    (["configs/puma560.yaml", "--joint", "joint1", "--set", "Kp=250", "--rate", "1000", "--computation-delay"],
     {"joint": "joint1", "set": {"Kp": 250}, "dt": 0.001, "computation_delay": True}),
]


@pytest.mark.parametrize("args,kwargs", ARM_MARGINS, ids=[" ".join(a) for a, _ in ARM_MARGINS])
def test_arm_margins_alike(args, kwargs):
    c = run_cli("margins", *args, "--format", "json")
    p = jointdyn.margins(args[0], **kwargs)
    assert p == c
    assert c["kind"] == "arm_workspace_margins"
    for j in c["joints"]:
        assert len(j["gain_margin_pose_rad"]) == len(j["phase_margin_pose_rad"]) == 3
        assert j["phase_margin_deg"] <= j["nominal"]["loop"]["pm_deg"]


def test_report_on_an_arm_has_the_margins_over_the_workspace(tmp_path):
    s = ["Kp=250", "joint2.gear_ratio=80"]
    m = run_cli("margins", "configs/puma560.yaml", *sum((["--set", x] for x in s), []), "--format", "json")
    code, out, msg = cli("report", "configs/puma560.yaml", *sum((["--set", x] for x in s), []),
                         "--out", str(tmp_path / "r.html"), "--format", "json", "-q")
    assert code == 0, msg
    r = json.loads(out)
    p = jointdyn.report("configs/puma560.yaml", set=s)
    for i, j in enumerate(m["joints"]):
        assert r["joints"][i]["workspace_margins"] == j
        assert p["joints"][i]["workspace_margins"] == j
        # The report's nominal margins are the nominal pose's.
        assert r["joints"][i]["pm_deg"] == j["nominal"]["loop"]["pm_deg"]
    assert "Margins over the workspace" in (tmp_path / "r.html").read_text()


def test_arm_set_alike():
    for mode, kw in ((["--workspace", "--grid", "25"], {"workspace": True, "grid": 25}),
                     (["--q", "0,0.5,-1"], {"q": [0, 0.5, -1]}),
                     (["--simulate", "--step", "joint2=0.5", "--duration", "0.05", "--loop-gain", "250"],
                      {"simulate": True, "step": "joint2=0.5", "duration": 0.05, "loop_gain": 250})):
        c = run_cli("arm", "configs/puma560.yaml", *mode, "--set", "joint2.gear_ratio=80", "--format", "json")
        p = jointdyn.arm("configs/puma560.yaml", set=["joint2.gear_ratio=80"], **kw)
        plain = jointdyn.arm("configs/puma560.yaml", **kw)
        drop = ("time_s", "estimate_s")
        assert without(p, *drop) == without(c, *drop), mode
        assert without(p, *drop) != without(plain, *drop), mode


def test_margins_rate_as_the_cli():
    """rate= is the CLI's --rate (design's keyword too), equal to the last digit; dt= and rate= together refused."""
    c = run_cli("margins", "configs/puma560.yaml", "--rate", "1000", "--format", "json")
    p = jointdyn.margins("configs/puma560.yaml", rate=1000)
    drop = ("joints.wall_time_s", "wall_time_s")
    assert without(p, *drop) == without(c, *drop)
    j = run_cli("margins", "configs/paper_joint1.yaml", "--rate", "500", "--format", "json")
    assert without(jointdyn.margins("configs/paper_joint1.yaml", rate=500), *drop) == without(j, *drop)
    with pytest.raises(ValueError, match="not both"):
        jointdyn.margins("configs/paper_joint1.yaml", rate=500, dt=0.002)

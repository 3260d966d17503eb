"""The drive workflow (issue 22) from Python and from the CLI: design with a task on a rigid-body arm
(pipeline::DesignSettingsArgs: move, trajectory, voltage_headroom, tracking_tolerance) and arm()
(pipeline/arm.hpp, pipeline/arm_simulation.hpp, pipeline/drive_design.hpp) give the CLI's JSON and
refuse what it refuses with its message."""
import pytest

import jointdyn
from conftest import run_cli, without
from test_front_ends import assert_refused_alike, cli

TRIAL = "configs/puma560_re40.yaml"
MOVES = ["joint1=1:1", "joint2=1:1", "joint3=1:1"]

REFUSED = [
    (["design", "configs/paper_joint1.yaml", "--move", "joint=1:1"],
     ("design", ["configs/paper_joint1.yaml"], {"move": "joint=1:1"}), "needs a rigid-body arm config"),
    (["design", TRIAL, "--move", "joint2=1:1", "--voltage-headroom", "1.5"],
     ("design", [TRIAL], {"move": ["joint2=1:1"], "voltage_headroom": 1.5}), "in [0, 0.99], got 1.5"),
    (["design", TRIAL, "--move", "joint2=1:1", "--tracking-tolerance", "0"],
     ("design", [TRIAL], {"move": ["joint2=1:1"], "tracking_tolerance": 0.0}), "expected a number > 0"),
    (["design", TRIAL, "--move", "joint9=1:1"],
     ("design", [TRIAL], {"move": ["joint9=1:1"]}), "joint9"),
    (["arm", TRIAL, "--simulate", "--grid", "9"], ("arm", [TRIAL], {"simulate": True, "grid": 9}), "belongs to --workspace"),
    (["arm", TRIAL, "--workspace", "--q", "0,0,0"], ("arm", [TRIAL], {"workspace": True, "q": [0, 0, 0]}),
     "give it without --q/--qd/--qdd"),
    (["arm", TRIAL], ("arm", [TRIAL], {}), "give --q Q1,Q2,..."),
    (["arm", TRIAL, "--simulate", "--step", "joint9=0.5"], ("arm", [TRIAL], {"simulate": True, "step": ["joint9=0.5"]}),
     "joint9"),
]


@pytest.mark.parametrize("args,call,part", REFUSED, ids=[" ".join(c[0][:5]) for c in REFUSED])
def test_refused_alike(args, call, part):
    assert_refused_alike(args, call, part)


def test_design_with_a_task_alike():
    # --robust workspace: certified means the margins hold at every pose (a nominal design of this
    # arm misses PM 45 deg at joint1's worst pose), every rating and the tracking.
    args = [TRIAL, "--vary", "n=1:500", "--rate", "1000", "--tracking-tolerance", "2", "--robust", "workspace"]
    for m in MOVES:
        args += ["--move", m]
    c = run_cli("design", *args, "--format", "json")
    p = jointdyn.design(TRIAL, vary="n=1:500", rate=1000, move=MOVES, tracking_tolerance=2.0, robust="workspace")
    drop = ("joints.wall_time_s", "joints.robust.wall_time_s")
    assert without(p, *drop) == without(c, *drop)
    assert c["certified"] is True
    for j in c["joints"]:  # each n inside the interval it was searched in
        d = j["drive"]
        n, s = d["gear_ratio"], d["n_searched"]
        assert d["inside"] and s["lo"] * (1 - 1e-9) <= n <= s["hi"] * (1 + 1e-9), d


ARMS = [
    (["--q", "0,0.3,0.5", "--qd", "0.1,0,0", "--qdd", "1,1,1"], {"q": [0, 0.3, 0.5], "qd": [0.1, 0, 0], "qdd": [1, 1, 1]}),
    (["--workspace", "--grid", "9"], {"workspace": True, "grid": 9}),
    (["--simulate", "--move", "joint2=1:1", "--duration", "1.2", "--sample-rate", "1000"],
     {"simulate": True, "move": ["joint2=1:1"], "duration": 1.2, "sample_rate": 1000}),
    (["--simulate", "--step", "joint2=0.5", "--loop-gain", "250", "--duration", "0.3", "--gravity", "off"],
     {"simulate": True, "step": "joint2=0.5", "loop_gain": 250, "duration": 0.3, "gravity": False}),
    (["--gear-range", "--move", "joint1=1:1", "--move", "joint2=1:1", "--voltage-headroom", "0.2"],
     {"gear_range": True, "move": ["joint1=1:1", "joint2=1:1"], "voltage_headroom": 0.2}),
]


@pytest.mark.parametrize("args,kwargs", ARMS, ids=[" ".join(a[:2]) for a, _ in ARMS])
def test_arm_alike(args, kwargs):
    c = run_cli("arm", TRIAL, *args, "--format", "json")
    p = jointdyn.arm(TRIAL, **kwargs)
    drop = ("time_s", "estimate_s", "seconds_per_evaluation", "integrator.wall_time_s")
    assert without(p, *drop) == without(c, *drop)


def test_trial_with_pid_and_feedforward_is_certified_alike():
    # Issue 22's acceptance case: PUMA 560 links 1-3, RE 40 class motors, 48 V / 10 A, every joint
    # 1 rad in 1 s at a 1 kHz loop, designed with a PID and gravity + task feed-forward, then
    # simulated on the coupled arm with the amplifiers: inside every rating, end error < 1 % of the move.
    config = "configs/puma560_re40_pid.yaml"
    vary = ["n=1:500", "Kp=10:1000", "Kd=0.01:10", "Ki=1:1000"]
    moves = ["joint1=1:1", "joint2=1:1", "joint3=1:1"]
    args = [config, "--objective", "crossover", "--rate", "1000", "--feedforward", "gravity+task"]
    for v in vary:
        args += ["--vary", v]
    for m in moves:
        args += ["--move", m]
    c = run_cli("design", *args, "--format", "json")
    p = jointdyn.design(config, vary=vary, move=moves, objective="crossover", rate=1000, feedforward="gravity+task")
    assert without(p, "joints.wall_time_s") == without(c, "joints.wall_time_s")
    assert c["certified"] is True
    for j in c["joints"]:
        d, sim = j["drive"], j["drive"]["simulated"]
        assert j["certified"] is True, j["name"]
        assert j["design"]["controller"] == "pid"
        n = j["design"]["n"]  # an end of the interval is bisected to 1e-12: inside to 1e-9 relative
        assert d["gear_ratio_min"] * (1 - 1e-9) <= n <= d["gear_ratio_max"] * (1 + 1e-9)
        assert sim["end_error_pct"] < 1.0, (j["name"], sim["end_error_pct"])
        assert sim["peak_current_A"] <= 10.0 + 1e-9 and sim["peak_voltage_V"] <= 48.0 + 1e-9
        assert sim["rms_current_A"] <= 3.0 and sim["peak_motor_speed_rad_s"] <= 1256.6
        assert sim["exceeded"] == []
    # The same task without feed-forward and with the P loop's sag under gravity: not certified.
    code, _, _ = cli("design", "configs/puma560_re40.yaml", "--rate", "1000", *sum((["--move", m] for m in moves), []))
    assert code == 1


def test_arm_grid_refused_alike():
    # A grid that cannot finish in the budget is refused by Python as by the CLI (Python ran the
    # sampled search instead).
    code, _, msg = cli("arm", "configs/ur5.yaml", "--workspace", "--grid", "73")
    assert code == 2 and "over the budget" in msg
    with pytest.raises(ValueError) as e:
        jointdyn.arm("configs/ur5.yaml", workspace=True, grid=73)
    # The same refusal; its time estimate is measured on the machine, so compared up to it.
    assert "over the budget" in str(e.value) and str(e.value).split(" at ")[0] == msg.split(" at ")[0]

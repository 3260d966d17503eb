"""jointdyn from Python: the CLI's commands as functions, numpy arrays in, the CLI's JSON out.

    margins(num, den, delay=0.0, dt=None, **options)   # jointdyn margins --num --den --format json
    margins("configs/paper_joint1.yaml")                # jointdyn margins CONFIG --format json
    fit(t, voltage, position=None, velocity=None, current=None, **options)   # jointdyn fit --format json
    design("configs/paper_joint1.yaml", preset="paper") # jointdyn design CONFIG --format json
    simulate("configs/paper_joint1.yaml", input="step", duration=1.0, dt=1e-4)  # CSV columns as arrays
    report("", data="datasets/spiky_prbs.csv", out="r.html")   # jointdyn report --format json
    arm("configs/puma560_re40.yaml", simulate=True, move=["joint2=1:1"], duration=1.5)  # jointdyn arm --format json
    design("configs/puma560_re40.yaml", vary="n=1:500", move=["joint2=1:1"], rate=1000)  # drive check + task run
    excite("configs/puma560_re40.yaml", duration=10, harmonics=5, base_frequency=0.1, out="excite.csv")  # jointdyn excite
    fit_arm("configs/puma560_re40.yaml", "log.csv", out="arm_fit.json")   # jointdyn fit ARM_CONFIG --data LOG.csv
    validate_arm("arm_fit.json", "other_log.csv")                      # jointdyn validate IDENTIFIED --data OTHER

Dicts carry the CLI's keys and values: "inf"/"-inf" strings where the JSON has them, None for null.
Bad input raises ValueError with the CLI's message; an unknown option raises TypeError.
"""
from ._jointdyn import arm, design, excite, fit, fit_arm, margins, report, simulate, validate_arm

__all__ = ["margins", "fit", "design", "report", "simulate", "arm", "excite", "fit_arm", "validate_arm"]

"""`cmake --install` puts an importable jointdyn under PREFIX/lib/python3.X/site-packages."""
import glob
import os
import subprocess
import sys

import pytest

BUILD = os.environ.get("JOINTDYN_BUILD_DIR", "")


@pytest.mark.skipif(not BUILD, reason="JOINTDYN_BUILD_DIR not set (ctest sets it)")
def test_installed_module_imports(tmp_path):
    subprocess.run(["cmake", "--install", BUILD, "--prefix", str(tmp_path)], check=True, capture_output=True)
    site = glob.glob(str(tmp_path / "lib" / "python3*" / "site-packages"))
    assert len(site) == 1, site
    code = "import jointdyn; print(jointdyn.__file__); print(jointdyn.margins([0.1], [1.0, 1.0])['pm_deg'])"
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = site[0]
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=str(tmp_path), check=True)
    path, pm = p.stdout.split()
    assert path.startswith(site[0]) and pm == "inf"

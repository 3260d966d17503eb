#!/usr/bin/env python3
"""The CMake package (issue 14 item 6), used the way a C++ project outside jointdyn uses it.

1. `cmake --install BUILD --prefix T/stage`, then the tree is moved to T/prefix (the package must
   be relocatable: no path of the source or build tree in its CMake files). The moved tree's
   `jointdyn fit` loads the moved tree's Ceres plugin (lib*/jointdyn/libjointdyn_ceres.so).
2. tests/package_consumer/ is configured with -DCMAKE_PREFIX_PATH=T/prefix (find_package(jointdyn)),
   built with the same compiler and build type, and run on the installed configs/paper_joint1.yaml.
3. Its margins of the paper's joint I (model built in code, and the config loaded through io) agree
   with each other, with the installed `jointdyn margins --format json` and with the paper's
   Table 3 (B = 0.001: GM 37.9 dB, PM 42.3 deg, as tests/io_paper_tables_test.cpp checks).
A sanitized build (JOINTDYN_SANITIZE) exports the sanitizer flags in jointdyn::core's interface,
so the consumer is built and run with ASan + UBSan too (nothing is skipped).
Exit 0 on success, 1 with the failing step's output otherwise.
"""
import argparse
import glob
import json
import re
import os
import shutil
import subprocess
import sys
import tempfile
import time


def run(cmd, **kw):
    t0 = time.monotonic()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kw)
    if p.returncode != 0:
        sys.exit(f"FAIL: {' '.join(cmd)} exited {p.returncode}:\n{p.stdout[-4000:]}")
    print(f"ok ({time.monotonic() - t0:.1f} s): {' '.join(cmd)}")
    return p.stdout


def check(cond, msg):
    if not cond:
        sys.exit(f"FAIL: {msg}")
    print(f"ok: {msg}")


def parse_margins(out):
    rows = {}
    for line in out.splitlines():
        source, *fields = line.split()
        rows.setdefault(source, {}).update(f.split("=", 1) for f in fields)
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True, help="the configured and built jointdyn build folder")
    ap.add_argument("--source", required=True)
    ap.add_argument("--cxx", required=True, help="the compiler the build used")
    ap.add_argument("--build-type", default="Release")
    ap.add_argument("--cmake", default="cmake", help="the cmake that configured the build")
    ap.add_argument("--keep", action="store_true", help="keep the temporary folder")
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="jointdyn-package-")
    try:
        stage, prefix = os.path.join(tmp, "stage"), os.path.join(tmp, "prefix")
        run([a.cmake, "--install", a.build, "--prefix", stage])
        os.rename(stage, prefix)
        cmake_files = glob.glob(os.path.join(prefix, "lib*", "cmake", "jointdyn", "*.cmake"))
        names = sorted(os.path.basename(f) for f in cmake_files)
        check({"jointdynConfig.cmake", "jointdynConfigVersion.cmake", "jointdynTargets.cmake"} <= set(names),
              f"package files installed: {', '.join(names)}")
        for f in cmake_files:
            text = open(f).read()
            for tree in (os.path.realpath(a.build), os.path.realpath(a.source), stage):
                check(tree not in text, f"{os.path.basename(f)} names no path of {tree}")
        for h in ("core/error.hpp", "analysis/loop_report.hpp", "io/config/model_config.hpp", "pipeline/suite.hpp"):
            check(os.path.isfile(os.path.join(prefix, "include", "jointdyn", h)), f"include/jointdyn/{h} installed")
        libs = sorted(os.path.basename(f) for f in glob.glob(os.path.join(prefix, "lib*", "libjointdyn_*.a")))
        check(len(libs) == 7, f"7 module libraries installed: {' '.join(libs)}")

        plugins = glob.glob(os.path.join(prefix, "lib*", "jointdyn", "libjointdyn_ceres.so"))
        check(len(plugins) == 1, "the Ceres plugin installed in <libdir>/jointdyn/")
        # The moved tree's jointdyn fits with its own plugin (found from bin/, not from the build
        # tree's path compiled in as a fallback): glibc's loader names every file it maps.
        data = os.path.join(a.source, "datasets", "delayed_prbs.csv")
        env = dict(os.environ, LD_DEBUG="files")
        env.pop("JOINTDYN_CERES_PLUGIN", None)
        p = subprocess.run([os.path.join(prefix, "bin", "jointdyn"), "fit", data, "--format", "json", "-q"],
                           capture_output=True, text=True, env=env)
        check(p.returncode == 0, f"installed jointdyn fit exits 0 (got {p.returncode}: {p.stderr[-400:]})")
        loaded = re.findall(r"file=(\S*libjointdyn_ceres\.so)", p.stderr)
        check(bool(loaded) and all(os.path.realpath(f) == os.path.realpath(plugins[0]) for f in loaded),
              f"installed jointdyn fit loaded the installed plugin ({', '.join(loaded) or 'none'})")
        check("J" in json.loads(p.stdout)["parameters"], "installed jointdyn fit printed the parameters")
        # The installed Python module (when built) fits with its own copy of the plugin, too.
        mods = glob.glob(os.path.join(prefix, "lib*", "python3*", "*-packages", "jointdyn", "_jointdyn*.so"))
        if mods:
            code = ("import numpy as np, jointdyn; d = np.genfromtxt(%r, delimiter=',', names=True); "
                    "f = jointdyn.fit(d['time_s'], d['voltage_V'], position=d['position_rad'], current=d['current_A']); "
                    "print(f['status'])") % os.path.join(a.source, "datasets", "paper_joint1_step.csv")
            env_py = dict(env, PYTHONPATH=os.path.dirname(os.path.dirname(mods[0])))
            p = subprocess.run(["/usr/bin/python3", "-c", code], capture_output=True, text=True, env=env_py)
            check(p.returncode == 0 and p.stdout.strip() == "converged",
                  f"installed Python module fits ({p.returncode}: {p.stdout.strip()} {p.stderr[-300:] if p.returncode else ''})")
            loaded = re.findall(r"file=(\S*libjointdyn_ceres\.so)", p.stderr)
            check(bool(loaded) and all(os.path.realpath(f).startswith(os.path.realpath(prefix)) for f in loaded),
                  f"installed Python module loaded the installed plugin ({', '.join(loaded) or 'none'})")

        consumer = os.path.join(tmp, "consumer")
        run([a.cmake, "-S", os.path.join(a.source, "tests", "package_consumer"), "-B", consumer,
             f"-DCMAKE_PREFIX_PATH={prefix}", f"-DCMAKE_CXX_COMPILER={a.cxx}",
             f"-DCMAKE_BUILD_TYPE={a.build_type}", "-DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF"])
        run([a.cmake, "--build", consumer, "-j2"])
        config = os.path.join(prefix, "share", "jointdyn", "configs", "paper_joint1.yaml")
        out = run([os.path.join(consumer, "paper_margins")])
        print(out, end="")
        rows = parse_margins(out)
        check(set(rows) == {"model", "config"}, "the consumer printed the model and config margins")
        cli = json.loads(run([os.path.join(prefix, "bin", "jointdyn"), "margins", config, "--format", "json"]))
        for key, cli_key in (("gm_dB", "gm_db"), ("pm_deg", "pm_deg"), ("wg_rad_s", "wg_rad_s"), ("wp_rad_s", "wp_rad_s")):
            m, c, j = float(rows["model"][key]), float(rows["config"][key]), float(cli[cli_key])
            check(abs(m - c) <= 1e-6 * abs(c) and abs(c - j) <= 1e-5 * abs(j),
                  f"{key}: model {m} = config {c} = installed jointdyn margins {j}")
        gm, pm = float(rows["config"]["gm_dB"]), float(rows["config"]["pm_deg"])
        check(abs(gm - 37.9) <= 0.5 and abs(pm - 42.3) <= 0.1,
              f"paper Table 3, B = 0.001: GM {gm:.2f} dB ~ 37.9, PM {pm:.2f} deg ~ 42.3")
        rule = "true" if cli["verdict"]["paper_rule"] else "false"
        check(rows["config"]["paper_rule"] == rule, f"paper rule {rule}, as the installed jointdyn says")
    finally:
        if a.keep:
            print(f"kept {tmp}")
        else:
            shutil.rmtree(tmp, ignore_errors=True)
    print("package_consumer: passed")


if __name__ == "__main__":
    main()

"""The built wheel works outside the repository (issue 11): configs and shipped models travel as package
data, nothing generic lands at the top level of site-packages, and the commands a new user runs work
from any folder.

The wheel is built from a copy of the sources and installed without dependencies into a fresh venv
that sees the test interpreter's site-packages through a ``.pth`` line (no download of torch & co.;
``.pth`` files in that folder, such as an editable install's finder, are not processed from there)."""
import importlib.util
import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent


def _run(cmd, cwd, env, timeout=600):
    r = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    assert r.returncode == 0, f"{' '.join(map(str, cmd))}\nstdout: {r.stdout[-3000:]}\nstderr: {r.stderr[-3000:]}"
    return r.stdout


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("wheel")
    src = tmp / "src"
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "*.nbi", "*.nbc")
    src.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(REPO / name, src / name)
    for name in ("artic_env", "configs", "agents"):
        shutil.copytree(REPO / name, src / name, ignore=ignore)
    isolation = [] if importlib.util.find_spec("setuptools") is None else ["--no-build-isolation"]
    _run([sys.executable, "-m", "pip", "wheel", str(src), "--no-deps", "-q", "-w", str(tmp / "dist"), *isolation],
         cwd=tmp, env=os.environ)
    wheel, = (tmp / "dist").glob("artic_env-*.whl")
    venv = tmp / "venv"
    _run([sys.executable, "-m", "venv", "--without-pip", str(venv)], cwd=tmp, env=os.environ)
    py = venv / "bin" / "python"
    site = Path(_run([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                     cwd=tmp, env=os.environ).strip())
    _run([sys.executable, "-m", "pip", "--python", str(py), "install", "--no-deps", "--ignore-installed", "-q",
          str(wheel)], cwd=tmp, env=os.environ)
    (site / "_shared_deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")  # after: pip would see artic-env
    run_dir = tmp / "elsewhere"
    run_dir.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    env["PATH"] = f"{venv / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    return {"py": py, "site": site, "cwd": run_dir, "env": env, "artic": venv / "bin" / "artic", "wheel": wheel}


def test_wheel_contents(installed):
    import zipfile
    names = zipfile.ZipFile(installed["wheel"]).namelist()
    tops = {n.split("/")[0] for n in names}
    assert tops == {"artic_env", "artic_agents", installed["wheel"].name.split("-py3")[0] + ".dist-info"}
    assert "artic_env/py.typed" in names
    assert "artic_env/configs/vehicles/tractor-semitrailer.yaml" in names
    assert "artic_env/configs/envs/ArticBrakeBend-v0.yaml" in names
    assert "artic_env/configs/scenarios/_defaults.yaml" in names
    assert "artic_env/configs/agents/ppo.yaml" in names
    assert {"artic_env/configs/pbs/au-pbs.yaml", "artic_env/configs/pbs/se-hct.yaml",
            "artic_env/configs/pbs/published.yaml"} <= set(names)
    assert "artic_env/configs/tune/ppo.yaml" in names
    assert {"artic_agents/models/ArticBrakeBend-v0_ppo.zip",
            "artic_agents/models/ArticBrakeBend-v0_ppo_vecnormalize.pkl"} <= set(names)


def test_installed_package_works_from_another_folder(installed):
    i = installed
    code = ("import gymnasium as gym, artic_env, artic_agents, importlib.util, pathlib;"
            "from artic_agents.train import train; from artic_agents.evaluate import evaluate;"
            "env = gym.make('ArticBrakeBend-v0'); env.reset(seed=0);"
            "o, r, term, trunc, info = env.step(env.action_space.sample() * 0);"
            "assert o.shape == env.observation_space.shape;"
            "print(artic_env.__file__); print(artic_agents.__path__[0]);"
            "print(importlib.util.find_spec('agents'), importlib.util.find_spec('configs'))")
    out = _run([str(i["py"]), "-c", code], cwd=i["cwd"], env=i["env"]).splitlines()
    assert Path(out[0]).is_relative_to(i["site"]) and Path(out[1]).is_relative_to(i["site"])
    assert out[2] == "None None"  # no generic top-level packages
    out = _run([str(i["artic"]), "list"], cwd=i["cwd"], env=i["env"])
    assert "tractor-semitrailer" in out and "ArticBrakeBend-v0_ppo" in out
    _run([str(i["artic"]), "simulate", "circle", "--set", "duration_s=2", "--quiet", "--csv", "c.csv",
          "--summary", "s.json"], cwd=i["cwd"], env=i["env"])
    assert (i["cwd"] / "c.csv").stat().st_size > 1000 and (i["cwd"] / "s.json").exists()
    out = _run([str(i["artic"]), "evaluate", "ArticBrakeBend-v0", "--controller", "ArticBrakeBend-v0_ppo",
                "--episodes", "2", "--json", "e.json"], cwd=i["cwd"], env=i["env"])
    assert "ArticBrakeBend-v0_ppo" in out
    out = _run([str(i["artic"]), "describe", "a-double"], cwd=i["cwd"], env=i["env"])
    assert "60.25 t" in out

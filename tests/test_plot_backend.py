"""The library never switches the matplotlib backend (issue 11: it broke inline figures in Jupyter); only
the CLI chooses Agg."""
import subprocess
import sys

CODE = r"""
import matplotlib
matplotlib.use("svg")  # what a notebook or a user chose
import gymnasium as gym
import numpy as np
import artic_env, artic_env.plot, artic_env.render, artic_env.describe
import artic_agents.evaluate, artic_agents.train
from artic_env.scenarios import load_scenario, run
env = gym.make("ArticBrakeBend-v0", render_mode="rgb_array")
env.reset(seed=0)
frame = env.render()
assert frame.ndim == 3 and frame.shape[2] == 3 and frame.std() > 0
env.close()
res = run(load_scenario("circle", {"duration_s": 0.5}))
artic_env.plot.plot_run(res.columns, "OUT/run.png", title="t")
artic_agents.evaluate.plot({"x": [{"t": [0, 1], "xy0": [[0, 0], [1, 0]], "xyr": [[-1, 0], [0, 0]],
                                   "art": [0, 1], "speed": [1, 1]}]}, "OUT/eval.png", "t")
from artic_env.vehicles import load_vehicle
v = load_vehicle("car-trailer")
artic_env.describe.plot_vehicle(v, artic_env.describe.describe_vehicle(v), "OUT/veh.png")
print(matplotlib.get_backend())
"""


def test_importing_and_plotting_keep_the_users_backend(tmp_path):
    r = subprocess.run([sys.executable, "-c", CODE.replace("OUT", str(tmp_path))], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    assert r.stdout.strip().splitlines()[-1] == "svg"
    for name in ("run.png", "eval.png", "veh.png"):
        assert (tmp_path / name).read_bytes()[:4] == b"\x89PNG"

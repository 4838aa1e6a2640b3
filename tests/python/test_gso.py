"""The Python package gso (python/gso), run under ctest (label python) with build/python on PYTHONPATH.

Each test holds gso's Python face to its command line: the same files from gso.run, gso.batch and gso.sweep as from
`gso run`, `gso batch` and `gso sweep`, the same messages for refused input, and tables read by gso's own readers.
"""

import json
import os
import random
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import gso

GSO = os.environ["GSO_EXE"]
SCENES = Path(os.environ["GSO_SOURCE_DIR"]) / "scenes"
SINE = str(SCENES / "sphere_sine.yaml")

# What differs between two runs of one scene and seed: when, how fast, and the hash over the real-time factor.
VOLATILE = ("started_utc", "wall_time_s")


def cli(*args, cwd=None):
    return subprocess.run([GSO, *args], cwd=cwd, capture_output=True, text=True)


def stable(meta_file):
    meta = json.loads(Path(meta_file).read_text())
    for k in VOLATILE:
        meta.pop(k, None)
    meta.pop("summary_fnv1a64", None)
    meta["summary"].pop("real_time_factor", None)
    return meta


def test_run_writes_what_the_command_line_writes(tmp_path):
    r = gso.run(SINE, seed=4, duration="3s", set={"physics.dt": 0.005, "output.trace_every": 2},
                out=str(tmp_path / "py"))
    c = cli("run", SINE, "--seed", "4", "--duration", "3s", "--set", "physics.dt=0.005", "--set",
            "output.trace_every=2", "--out", str(tmp_path / "cli"))
    assert c.returncode == 0, c.stderr
    assert (tmp_path / "py" / "trace.csv").read_bytes() == (tmp_path / "cli" / "trace.csv").read_bytes()
    assert stable(tmp_path / "py" / "meta.json") == stable(tmp_path / "cli" / "meta.json")
    assert r.provenance["seed"] == 4
    assert r.params["physics"]["dt"] == 0.005


def test_a_shipped_scene_is_named_as_on_the_command_line(tmp_path):
    assert gso.scenes_dir() == str(SCENES)
    r = gso.run("sphere_sine", duration="1s", out=str(tmp_path / "py"))
    c = cli("run", "sphere_sine.yaml", "--duration", "1s", "--out", str(tmp_path / "cli"), cwd=str(tmp_path))
    assert c.returncode == 0, c.stderr
    assert (tmp_path / "py" / "trace.csv").read_bytes() == (tmp_path / "cli" / "trace.csv").read_bytes()
    assert r.params == stable(tmp_path / "cli" / "meta.json")["params"]
    assert stable(tmp_path / "py" / "meta.json")["scene"] == stable(tmp_path / "cli" / "meta.json")["scene"]
    with pytest.raises(gso.Error) as e:
        gso.run("no_such_scene", out=str(tmp_path / "none"))
    c = cli("run", "no_such_scene", "--out", str(tmp_path / "none"), cwd=os.getcwd())
    assert "gso: error: " + str(e.value) in c.stderr


def test_a_run_reads_as_a_dataframe_with_its_units(tmp_path):
    r = gso.run(SINE, duration="2s", out=str(tmp_path / "run"))
    listed = cli("columns", SINE).stdout
    assert list(r.trace.columns)[:4] == ["t", "x0", "x1", "x2"]
    assert len(r.trace) == 100
    assert r.trace.attrs["units"]["speed"] == "m/s"
    assert r.trace.attrs["units"]["omega_z"] == "rad/s"
    assert set(r.trace.attrs["units"]) == set(r.trace.columns)
    for name in ("speed", "pos_x", "energy"):
        assert name in listed
    assert r.summary["mean_speed"] == pytest.approx(r.trace["speed"].mean(), rel=1e-12)
    assert r.provenance["program"]["name"] == "gso"
    assert set(gso.metrics()["metric"]) >= {"mean_speed", "distance", "phi_range"}


def test_refused_input_raises_the_command_lines_message(tmp_path):
    scene = tmp_path / "bad.yaml"
    scene.write_text("physics:\n  dt: 0.01\n  dtt: 2\n")
    with pytest.raises(gso.Error) as e:
        gso.run(str(scene), duration="1s", out=str(tmp_path / "out"))
    c = cli("run", str(scene), "--duration", "1s", "--out", str(tmp_path / "out"))
    assert c.returncode == 2
    assert c.stderr.strip() == "gso: error: " + str(e.value)
    assert "bad.yaml:3: unknown key 'physics.dtt' (did you mean 'physics.dt'?)" in str(e.value)
    assert not (tmp_path / "out").exists()
    with pytest.raises(gso.Error, match=r"--seed: key 'seed' = -3 is out of range"):
        gso.run(SINE, seed=-3, out=str(tmp_path / "out"))
    assert isinstance(e.value, ValueError)


def test_a_diverged_run_raises_with_its_error_json(tmp_path):
    with pytest.raises(gso.DivergedError, match="mechanical energy") as e:
        gso.run(SINE, duration="2s", set={"physics.max_energy": 1}, out=str(tmp_path / "out"))
    assert "error.json" in str(e.value)
    err = json.loads((tmp_path / "out" / "error.json").read_text())
    assert err["status"] == "diverged" and err["quantity"] == "energy"
    assert not (tmp_path / "out" / "trace.csv").exists()
    assert isinstance(e.value, gso.Error)


def test_a_batch_or_sweep_with_diverged_runs_raises_as_the_command_line_exits(tmp_path):
    # gso batch and gso sweep exit 3 when runs diverged; gso.batch and gso.sweep raise, after writing the tables.
    with pytest.raises(gso.DivergedError, match="2 runs of .* diverged") as e:
        gso.batch(SINE, runs=2, set={"duration": "2s", "physics.max_energy": 1}, out=str(tmp_path / "b"))
    assert isinstance(e.value, gso.Error)
    assert (tmp_path / "b" / "summary.csv").exists()
    assert json.loads((tmp_path / "b" / "run-001" / "error.json").read_text())["status"] == "diverged"
    with pytest.raises(gso.DivergedError, match="2 runs of .* diverged"):
        gso.sweep(SINE, grid={"physics.max_energy": [1]}, runs=2, set={"duration": "2s"}, out=str(tmp_path / "s"))
    assert (tmp_path / "s" / "cells.csv").exists()
    # Runs that do not diverge return the study.
    assert len(gso.batch(SINE, runs=1, set={"duration": "1s"}, out=str(tmp_path / "ok")).runs) == 1


def test_a_damaged_record_raises_what_the_readers_say(tmp_path):
    gso.run(SINE, duration="1s", out=str(tmp_path / "run"))
    meta = tmp_path / "run" / "meta.json"
    j = json.loads(meta.read_text())
    del j["summary"]["mean_speed"]
    meta.write_text(json.dumps(j))
    with pytest.raises(gso.Error, match=r"holds no complete run: its meta.json's summary has another hash than it records"):
        gso.open_run(str(tmp_path / "run"))
    trace = tmp_path / "run" / "trace.csv"
    lines = trace.read_text().splitlines(keepends=True)
    lines[3] = "x" + lines[3]
    trace.write_text("".join(lines))
    with pytest.raises(gso.Error, match=r"trace.csv:4: column 't' value 'x0.04' is not a number"):
        gso._gso.read_trace(str(trace))


def test_open_run_refuses_a_trace_its_record_does_not_vouch_for(tmp_path):
    """A trace cut short, with a row dropped or another run's was read as the run."""
    gso.run(SINE, duration="1s", out=str(tmp_path / "run"))
    gso.run("sphere_homeokinetic", duration="1s", out=str(tmp_path / "other"))
    trace = tmp_path / "run" / "trace.csv"
    good = trace.read_bytes()
    lines = good.splitlines(keepends=True)
    for damaged, why in ((good[: len(good) // 2], "size"), (b"".join(lines[:5] + lines[6:]), "size"),
                         ((tmp_path / "other" / "trace.csv").read_bytes(), "size"),
                         (good.replace(b"0.02,", b"0.03,", 1), "hash")):
        trace.write_bytes(damaged)
        with pytest.raises(gso.Error, match=f"holds no complete run: its trace.csv has another {why} than its meta.json"):
            gso.open_run(str(tmp_path / "run"))
    trace.write_bytes(good)
    assert len(gso.open_run(str(tmp_path / "run")).trace) == len(lines) - 1


def test_batch_writes_what_the_command_line_writes(tmp_path):
    b = gso.batch(SINE, runs=3, seed0=2, jobs=2, set={"duration": "2s"}, out=str(tmp_path / "py"))
    c = cli("batch", SINE, "--runs", "3", "--seed0", "2", "--jobs", "1", "--set", "duration=2s", "--out",
            str(tmp_path / "cli"))
    assert c.returncode == 0, c.stderr
    for f in ("summary.csv", "summary.json", "batch.json", "run-001/trace.csv"):
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f
    assert list(b.runs["seed"]) == [2, 3, 4]
    assert b.runs["mean_speed"].dtype == np.float64
    assert b.summary["statistics"]["mean_speed"]["n"] == 3
    assert b.summary["statistics"]["mean_speed"]["mean"] == pytest.approx(b.runs["mean_speed"].mean(), rel=1e-12)
    assert b.run(1).provenance["seed"] == 3


def test_sweep_tables_read_with_typed_grid_columns(tmp_path):
    s = gso.sweep(SINE, grid={"physics.contact.friction": [0.8, 1.6], "robot.servo.enabled": ["true", "false"]},
                  runs=2, set={"duration": "1s"}, out=str(tmp_path / "py"))
    c = cli("sweep", SINE, "--grid", "physics.contact.friction=0.8,1.6", "--grid", "robot.servo.enabled=true,false",
            "--runs", "2", "--set", "duration=1s", "--out", str(tmp_path / "cli"))
    assert c.returncode == 0, c.stderr
    for f in ("runs.csv", "cells.csv", "sweep.json"):
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f
    assert s.runs["physics.contact.friction"].dtype == np.float64
    assert len(s.runs) == 8
    assert set(s.cells["metric"]) == {"mean_speed", "mean_abs_omega_z", "distance"}
    table = s.cells[s.cells["metric"] == "mean_speed"].pivot_table(
        index="physics.contact.friction", columns="robot.servo.enabled", values="mean")
    assert table.shape == (2, 2)
    assert s.grid == {"physics.contact.friction": ["0.8", "1.6"], "robot.servo.enabled": ["true", "false"]}
    assert isinstance(gso.open_sweep(str(tmp_path / "cli")).cells, pd.DataFrame)
    with pytest.raises(gso.Error, match="holds no sweep"):
        gso.open_sweep(str(tmp_path / "py" / "physics.contact.friction=0.8,robot.servo.enabled=true"))


def sine_motors(t):
    """The motors of scenes/sphere_sine.yaml's sine controller (src/control/open_loop.cpp), in Python."""
    import math
    amplitude, frequency, phase = (0.8, 0.8, 0.8), (0.25, 0.15, 0.2), (0.0, 1.0, 2.0)
    return [max(-1.0, min(1.0, a * math.sin(2.0 * math.pi * f * t + p))) for a, f, p in zip(amplitude, frequency, phase)]


def test_a_python_controller_steps_the_robot_as_the_scenes_controller_would(tmp_path):
    with gso.Simulation(SINE, seed=2, duration="10s", out=str(tmp_path / "py")) as sim:
        assert (sim.num_sensors, sim.num_motors) == (3, 3)
        steps = 0
        while not sim.done:
            o = sim.observe()
            assert o["sensors"].shape == (3,) and o["sliders"].shape == (3,) and o["quaternion"].shape == (4,)
            sim.step(sine_motors(o["t"]))
            steps += 1
    assert steps == 500  # 10 s at 50 Hz
    c = cli("run", SINE, "--seed", "2", "--duration", "10s", "--out", str(tmp_path / "cli"))
    assert c.returncode == 0, c.stderr
    # The same motors at the same sensors: the same run, to the last bit of every column.
    assert (tmp_path / "py" / "trace.csv").read_bytes() == (tmp_path / "cli" / "trace.csv").read_bytes()
    py, ref = stable(tmp_path / "py" / "meta.json"), stable(tmp_path / "cli" / "meta.json")
    assert py.pop("driver") == "external"
    assert py == ref
    assert sim.run.summary["mean_speed"] == pytest.approx(gso.open_run(str(tmp_path / "cli")).summary["mean_speed"])
    r = cli("render", str(tmp_path / "py"), "--set", "video.width=64", "--set", "video.height=48", "--set",
            "video.fps=5", "--set", "video.msaa=0")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "py" / "video.mp4").stat().st_size > 0


def test_a_simulation_refuses_bad_motors_and_records_only_when_closed(tmp_path):
    sim = gso.Simulation(SINE, duration="1s", out=str(tmp_path / "a"))
    with pytest.raises(gso.Error, match=r"expects 3 motor values, got an array of shape \(2,\)"):
        sim.step([0.1, 0.2])
    with pytest.raises(gso.Error, match="motor 1 is not a finite number"):
        sim.step([0.1, float("nan"), 0.0])
    for _ in range(10):
        sim.step([3.0, -2.0, 0.0])
    run = sim.close()  # before the duration: the run as far as it went
    assert run.trace["y0"].max() == 1.0 and run.trace["y1"].min() == -1.0, "recorded as applied: clipped"
    assert run.summary["simulated_time"] == pytest.approx(0.2)
    assert len(run.trace) == 10
    with pytest.raises(gso.Error, match="closed"):
        sim.observe()
    dropped = gso.Simulation(SINE, duration="1s", out=str(tmp_path / "b"))
    dropped.step([0.0, 0.0, 0.0])
    del dropped
    assert not (tmp_path / "b" / "trace.csv").exists() and not (tmp_path / "b" / "meta.json").exists()
    with pytest.raises(gso.DivergedError, match="mechanical energy"):
        with gso.Simulation(SINE, duration="2s", set={"physics.max_energy": 1}, out=str(tmp_path / "c")) as s:
            while not s.done:
                s.step([0.0, 0.0, 0.0])
    assert json.loads((tmp_path / "c" / "error.json").read_text())["driver"] == "external"


def test_two_simulations_never_write_one_directory(tmp_path):
    out = str(tmp_path / "s")
    first = gso.Simulation(SINE, duration="1s", out=out)
    first.step([0.1, 0.0, 0.0])
    with pytest.raises(gso.Error, match="is being written by another run"):
        gso.Simulation(SINE, duration="1s", out=out)
    with pytest.raises(gso.Error, match="is being written by another run"):
        gso.run(SINE, duration="1s", out=out)
    while not first.done:
        first.step([0.1, 0.0, 0.0])
    run = first.close()
    assert len(run.trace) == 50, "the first run was not disturbed"
    with gso.Simulation(SINE, duration="1s", out=out) as again:  # its lock went with it
        again.step([0.0, 0.0, 0.0])


def test_importing_gso_loads_no_video_library_until_a_frame_is_drawn(tmp_path):
    # In a fresh interpreter: what /proc/self/maps holds after `import gso`, then after the first frame.
    probe = f"""
import re, gso
video = re.compile(r"libOSMesa|libLLVM|libopencv|libavcodec|libavformat|libswscale|gso-video")
def loaded():
    return sorted({{m.group(0) for m in video.finditer(open("/proc/self/maps").read())}})
print(loaded())
with gso.Simulation({SINE!r}, duration="0.2s", set={{"video.width": 64, "video.height": 48}},
                    out={str(tmp_path / "sim")!r}) as sim:
    frame = sim.render()
print(frame.shape, loaded())
"""
    r = subprocess.run(["/usr/bin/python3", "-c", probe], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    before, after = r.stdout.splitlines()
    assert before == "[]"
    assert after.startswith("(48, 64, 3)")
    for lib in ("gso-video", "libOSMesa", "libLLVM"):
        assert lib in after
    assert gso.video_module() is not None and gso.video_module().endswith("gso-video.so")


def test_without_the_video_module_only_drawing_fails(tmp_path):
    # A copy of the package where neither of its places holds gso-video.so: it runs, and render() says what is missing.
    import shutil

    package = tmp_path / "a" / "b" / "gso"
    shutil.copytree(Path(gso.__file__).parent, package)
    probe = f"""
import gso
assert gso.video_module() is None, gso.video_module()
with gso.Simulation({SINE!r}, duration="0.2s", out={str(tmp_path / "sim")!r}) as sim:
    sim.step([0.0, 0.0, 0.0])
    try:
        sim.render()
    except gso.VideoError as e:
        print(e)
import gso.envs
try:  # an environment that is to draw says so when it is made, not at an episode's end
    gso.envs.SphereEnv(render_mode="rgb_array", duration="1s", out={str(tmp_path / "env")!r})
except gso.VideoError as e:
    print("env:", e)
gso.envs.SphereEnv(duration="1s", out={str(tmp_path / "env2")!r}).close()
"""
    env = dict(os.environ, PYTHONPATH=str(package.parent))
    r = subprocess.run(["/usr/bin/python3", "-c", probe], capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    assert "filming needs the video module gso-video.so, which is not installed: looked for" in r.stdout
    assert str(tmp_path / "a" / "gso-video.so") in r.stdout
    assert "env: filming needs the video module" in r.stdout


def test_the_papers_controller_in_numpy_drives_the_sphere_as_the_cpp_one(tmp_path):
    """examples/homeokinetic.py, the homeokinetic controller in numpy through the step API, against the C++
    controller on the same scene and seed for 10 s (500 control steps, 449 of them learning): every column the two
    traces share agrees to round-off."""
    import sys
    sys.path.insert(0, str(Path(os.environ["GSO_SOURCE_DIR"]) / "examples"))
    import homeokinetic

    scene = str(SCENES / "sphere_homeokinetic.yaml")
    py = homeokinetic.run(scene, "10s", str(tmp_path / "py"))
    cpp = gso.run(scene, duration="10s", out=str(tmp_path / "cpp"))
    shared = [c for c in py.trace.columns if c in cpp.trace.columns]
    assert len(shared) == len(py.trace.columns) == 29  # all but the controller's internals
    assert len(py.trace) == len(cpp.trace) == 500
    for c in shared:
        scale = max(1.0, float(np.abs(cpp.trace[c]).max()))
        assert np.abs(py.trace[c] - cpp.trace[c]).max() <= 1e-12 * scale, c
    assert not np.array_equal(py.trace["y0"][:60], py.trace["y0"][:60] * 0)  # it moved
    assert cpp.trace["C_0_0"].iloc[-1] != 1.0  # and the C++ controller learnt in that time


def test_the_environments_follow_the_gymnasium_api(tmp_path):
    """gso.envs' Sphere and Barrel against Gymnasium's contract, checked here without the gymnasium package (not in
    Debian 12): reset gives (observation, info), step a 5-tuple, actions clipped to [-1, 1], episodes truncated at
    the scene's duration and reproducible from their seed, rgb_array frames, and every episode a gso run."""
    from gso.envs import BarrelEnv, SphereEnv

    small = {"video.width": 64, "video.height": 48, "video.msaa": 0}
    env = SphereEnv(duration="0.5s", render_mode="rgb_array", set=small, out=str(tmp_path / "sphere"))
    assert env.observation_shape == (3,) and env.action_shape == (3,)

    def episode(seed):
        obs, info = env.reset(seed=seed)
        observations, rewards, frames = [obs], [], [env.render()]
        while True:
            obs, reward, terminated, truncated, info = env.step([2.0, -0.3, 0.1])  # 2.0 is clipped to 1
            assert isinstance(reward, float) and isinstance(terminated, bool) and isinstance(truncated, bool)
            if terminated or truncated:
                assert np.all(np.isfinite(obs)) and np.any(obs != 0), "the final observation is the state reached"
                return np.array(observations), rewards, frames, truncated, info
            assert obs.shape == (3,) and obs.dtype == np.float64 and np.all(np.isfinite(obs))
            observations.append(obs)
            rewards.append(reward)
            frames.append(env.render())

    a, rewards, frames, truncated, info = episode(5)
    assert truncated and len(a) == 25  # 0.5 s at 50 Hz
    assert env.render() is not None, "the last frame stays after the time limit"
    assert frames[0].shape == (48, 64, 3) and frames[0].dtype == np.uint8 and frames[0].std() > 0
    b, *_ = episode(5)
    assert np.array_equal(a, b), "the same seed gives the same episode"
    # Gymnasium's checks, made here: the observations in their bounds (the sensors within 1 + 0.05 / sqrt(0.25)),
    # and one seed and one action sequence give the same observations, rewards, flags and infos.
    assert np.all(env.observation_high == 1.1) and np.all(env.observation_low == -1.1)
    assert np.all(a <= env.observation_high) and np.all(a >= env.observation_low) and np.abs(a).max() > 0.9

    def steps(seed):
        env.reset(seed=seed)
        return [env.step([0.4, -0.2, 0.9]) for _ in range(5)]

    first, second = steps(11), steps(11)
    for one, other in zip(first, second):
        assert np.array_equal(one[0], other[0]) and one[1:] == other[1:]
    c, _, _, _, info = episode(6)
    assert not np.array_equal(a, c), "another seed another episode (the sensor noise)"
    assert info == {"t": pytest.approx(0.5)}, "a step's info is of the step alone"
    run = gso.open_run(env.episode_dir)
    assert run.record["driver"] == "external" and run.provenance["seed"] == 6
    assert run.trace["y0"].max() == 1.0, "the action was clipped to [-1, 1]"
    env.close()

    noise = {"noise.strength": 0.03, "noise.tau": 0.05}  # the Dec-2006 Barrel's
    barrel = BarrelEnv(duration="0.2s", observables=True, set=noise, out=str(tmp_path / "barrel"))
    obs, reset_info = barrel.reset()
    assert obs.shape == (2 + 3 + 4 + 3 + 3 + 2,) and barrel.action_shape == (2,)
    obs, reward, terminated, truncated, info = barrel.step([0.5, -0.5])
    assert obs.shape == (17,) and not terminated and not truncated
    # The sensors' bound follows the scene's noise, 0.03 / sqrt(0.05); the quaternion within 1, the rest unbounded.
    assert barrel.observation_high[:2] == pytest.approx(1 + 0.03 / 0.05**0.5)
    assert np.array_equal(barrel.observation_high[5:9], np.ones(4)) and np.all(np.isinf(barrel.observation_high[2:5]))
    assert np.all(obs <= barrel.observation_high) and np.all(obs >= barrel.observation_low)
    barrel.close()  # an episode cut short is recorded as far as it went
    assert gso.open_run(reset_info["dir"]).summary["simulated_time"] == pytest.approx(0.02)
    # Besides the episodes only the run locks' directory (.locks, beside every run gso writes).
    entries = [p.name for p in (tmp_path / "barrel").iterdir() if p.name != ".locks"]
    assert entries == [Path(reset_info["dir"]).name], "no probe left"
    own = SphereEnv(duration="0.1s")
    own.reset()
    own.close()
    assert not Path(own.out).exists(), "an environment's own temporary directory goes with it"


def test_gymnasiums_own_checker_passes_where_gymnasium_is_installed():
    gymnasium = pytest.importorskip("gymnasium", reason="gymnasium is not a Debian 12 package")
    from gymnasium.utils.env_checker import check_env

    import gso.envs  # registers gso/Sphere-v0 and gso/Barrel-v0

    for env_id in ("gso/Sphere-v0", "gso/Barrel-v0"):
        check_env(gymnasium.make(env_id, duration="1s").unwrapped)


# ---- Python values as the command line takes them


def nothing_under(path):
    """No file or directory at `path` (a refusal writes nothing)."""
    return not Path(path).exists()


def test_a_nul_in_a_string_is_refused_not_cut(tmp_path):
    scene = tmp_path / "a.yaml"
    scene.write_text("duration: 0.2s\n")
    with pytest.raises(gso.Error, match=r"scene '.*a\.yaml\\x00junk'.* holds a NUL"):
        gso.run(str(scene) + "\0junk", out=str(tmp_path / "o1"))
    assert nothing_under(tmp_path / "o1")
    with pytest.raises(gso.Error, match=r"set: key 'name' = 'a\\x00b' holds a NUL"):
        gso.run(SINE, duration="0.2s", set={"name": "a\0b"}, out=str(tmp_path / "o2"))
    with pytest.raises(gso.Error, match=r"set: key 'name\\x00x' holds a NUL"):
        gso.run(SINE, duration="0.2s", set={"name\0x": "a"}, out=str(tmp_path / "o2"))
    assert nothing_under(tmp_path / "o2")
    with pytest.raises(gso.Error, match=r"out '.*n3\\x00x'.* holds a NUL"):
        gso.run(SINE, duration="0.2s", out=str(tmp_path / "n3") + "\0x")
    assert nothing_under(tmp_path / "n3")
    with pytest.raises(gso.Error, match=r"seed '3\\x00' \(str\) is not an integer"):
        gso.run(SINE, seed="3\0", duration="0.2s", out=str(tmp_path / "o4"))
    with pytest.raises(gso.Error, match=r"duration = '1s\\x00x' holds a NUL"):
        gso.run(SINE, duration="1s\0x", out=str(tmp_path / "o4"))
    with pytest.raises(gso.Error, match="holds a NUL"):
        gso.Simulation(SINE, duration="0.2s", out=str(tmp_path / "n5") + "\0")
    with pytest.raises(gso.Error, match="holds a NUL"):
        gso.batch(SINE, runs=1, set={"duration": "0.2s"}, out=str(tmp_path / "n6") + "\0")
    with pytest.raises(gso.Error, match=r"grid: key 'name' = 'a\\x00' holds a NUL"):
        gso.sweep(SINE, grid={"name": ["a\0"]}, runs=1, set={"duration": "0.2s"}, out=str(tmp_path / "n7"))
    with pytest.raises(gso.Error, match="holds a NUL"):
        gso.open_run(str(tmp_path / "o4") + "\0")
    for n in ("o4", "n5", "n6", "n7"):
        assert nothing_under(tmp_path / n)


def test_list_and_grid_values_keep_their_commas(tmp_path):
    # A string in a list is one entry, however many commas it holds: never joined into more entries.
    with pytest.raises(gso.Error, match=r"key 'controller.amplitude' entry 1 expects a real number, got '0.1, 0.2'"):
        gso.run(SINE, duration="0.2s", set={"controller.amplitude": ["0.1, 0.2", 0.3]}, out=str(tmp_path / "a"))
    assert nothing_under(tmp_path / "a")
    # A string reaches its parameter as it is: commas, colons, '#', a leading '[' or quote.
    for i, name in enumerate(["a, b: #c [d", "[x", "#1", "- y", '"q"', "null", "1,2", " pad "]):
        r = gso.run(SINE, duration="0.1s", set={"name": name}, out=str(tmp_path / f"n{i}"))
        assert r.params["name"] == name
    # Numbers arrive exactly: a double as nlohmann writes it is the double.
    r = gso.run(SINE, duration="0.1s", set={"physics.dt": 0.1 / 7, "controller.amplitude": [1 / 3, 0.1 + 0.2, 1e-7]},
                out=str(tmp_path / "x"))
    assert r.params["physics"]["dt"] == 0.1 / 7
    assert r.params["controller"]["amplitude"] == [1 / 3, 0.1 + 0.2, 1e-7]
    # batch.json records the overrides as --set texts that read back as the same values.
    b = gso.batch(SINE, runs=1, set={"duration": "0.1s", "name": "x: y, z"}, out=str(tmp_path / "b"))
    assert b.record["overrides"] == ["duration=0.1s", 'name="x: y, z"']
    c = cli("batch", SINE, "--runs", "1", *[a for o in b.record["overrides"] for a in ("--set", o)], "--out",
            str(tmp_path / "b"))
    assert c.returncode == 0, c.stderr  # the same batch: kept, not refused as a different one
    assert b.run(0).params["name"] == "x: y, z"
    # A grid value is one value: 'a,b' is refused by the rule for grid values (a plain number or word), as on the
    # command line, and not split into the cells a and b.
    with pytest.raises(gso.Error, match=r"--grid name: value 'a,b' is not a plain number or word"):
        gso.sweep(SINE, grid={"name": ["a,b"]}, runs=1, set={"duration": "0.1s"}, out=str(tmp_path / "s"))
    assert nothing_under(tmp_path / "s")


def test_integers_are_never_truncated(tmp_path):
    # A float where an integer goes is refused, even a whole one, as `--runs 2.7` and `--runs 2.0` are.
    for runs in (2.7, 2.0, np.float64(2.0), True, "2", None, [2]):
        with pytest.raises(gso.Error, match=r"runs .* is not an integer from 1 to 1000000"):
            gso.batch(SINE, runs=runs, set={"duration": "0.1s"}, out=str(tmp_path / "b"))
        with pytest.raises(gso.Error, match=r"runs .* is not an integer from 1 to 1000000"):
            gso.sweep(SINE, grid={"name": ["a"]}, runs=runs, set={"duration": "0.1s"}, out=str(tmp_path / "b"))
    for kwargs, message in (({"seed0": 1.5}, r"seed0 '1.5' \(float\) is not an integer from 0 to"),
                            ({"seed0": -1}, r"seed0 '-1' is not an integer from 0 to"),
                            ({"jobs": 1.5}, r"jobs '1.5' \(float\) is not an integer from 0 to 1000000"),
                            ({"jobs": -1}, r"jobs '-1' is not an integer from 0 to 1000000"),
                            ({"runs": 2**70}, r"runs '1180591620717411303424' is not an integer from 1 to 1000000")):
        with pytest.raises(gso.Error, match=message):
            gso.batch(SINE, **{"runs": 1, **kwargs}, set={"duration": "0.1s"}, out=str(tmp_path / "b"))
    assert nothing_under(tmp_path / "b")
    # The seed: refused alike by gso.run and gso.Simulation (and an environment's reset, tested with it).
    for seed in (1.5, 2.0, True, np.float64(3.0)):
        with pytest.raises(gso.Error, match=r"seed .* is not an integer"):
            gso.run(SINE, seed=seed, duration="0.1s", out=str(tmp_path / "r"))
        with pytest.raises(gso.Error, match=r"seed .* is not an integer"):
            gso.Simulation(SINE, seed=seed, duration="0.1s", out=str(tmp_path / "r"))
    assert nothing_under(tmp_path / "r")
    # numpy integers are integers; a seed past 64 bits is out of range as `--seed` says it.
    r = gso.run(SINE, seed=np.int64(7), duration="0.1s", out=str(tmp_path / "np"))
    assert r.provenance["seed"] == 7
    with pytest.raises(gso.Error, match=r"--seed: key 'seed' = '18446744073709551615' is out of range"):
        gso.run(SINE, seed=2**64 - 1, duration="0.1s", out=str(tmp_path / "r"))
    with pytest.raises(gso.Error, match=r"--seed: key 'seed' = '18446744073709551616' is out of range"):
        gso.run(SINE, seed=2**64, duration="0.1s", out=str(tmp_path / "r"))
    b = gso.batch(SINE, runs=np.int32(2), seed0=np.uint8(3), jobs=np.int64(1), set={"duration": "0.1s"},
                  out=str(tmp_path / "b2"))
    assert list(b.runs["seed"]) == [3, 4]
    with pytest.raises(gso.Error, match=r"Batch.run: index '-1' is not an integer from 0 to 1"):
        b.run(-1)
    with pytest.raises(gso.Error, match=r"Batch.run: index '2' is not an integer from 0 to 1"):
        b.run(2)
    with pytest.raises(gso.Error, match=r"Batch.run: index '1.0' \(float\) is not an integer"):
        b.run(1.0)
    assert b.run(np.int64(1)).provenance["seed"] == 4


def test_numpy_values_are_parameters_as_their_python_kin(tmp_path):
    r = gso.run(SINE, duration="0.2s", out=str(tmp_path / "np"),
                set={"robot.servo.enabled": np.bool_(False), "physics.dt": np.float64(0.005),
                     "physics.contact.friction": np.float32(0.5), "output.trace_every": np.int64(2),
                     "controller.amplitude": np.array([0.1, 0.2, 0.3]), "controller.phase": (np.int8(1), 2.5, 0)})
    assert r.params["robot"]["servo"]["enabled"] is False
    assert r.params["physics"]["dt"] == 0.005
    assert r.params["physics"]["contact"]["friction"] == float(np.float32(0.5))
    assert r.params["output"]["trace_every"] == 2
    assert r.params["controller"]["amplitude"] == [0.1, 0.2, 0.3]
    assert r.params["controller"]["phase"] == [1.0, 2.5, 0.0]
    with pytest.raises(gso.Error, match=r"set: key 'controller.amplitude' expects .* got a numpy array of shape \(1, 3\)"):
        gso.run(SINE, duration="0.1s", set={"controller.amplitude": np.zeros((1, 3))}, out=str(tmp_path / "x"))
    with pytest.raises(gso.Error, match=r"set: key 'physics.dt' expects a finite number, got nan"):
        gso.run(SINE, duration="0.1s", set={"physics.dt": np.float64("nan")}, out=str(tmp_path / "x"))
    with pytest.raises(gso.Error, match=r"set: key 'controller.amplitude' entry 2 expects a finite number, got inf"):
        gso.run(SINE, duration="0.1s", set={"controller.amplitude": [0.1, float("inf")]}, out=str(tmp_path / "x"))
    assert nothing_under(tmp_path / "x")


def test_no_type_error_reaches_the_user(tmp_path):
    """What pybind's argument conversion, int() or str() used to make of a wrong value (a TypeError, an
    AttributeError, a value run as its repr) is a gso.Error naming the argument and the Python type."""
    out = str(tmp_path / "x")
    cases = [
        (lambda: gso.run(SINE, set={"name": object()}, out=out), r"set: key 'name' expects a bool, an int, a float"
                                                                   r", a str or a list of them, got object"),
        (lambda: gso.run(SINE, set={"name": b"a"}, out=out), r"set: key 'name' .* got bytes"),
        (lambda: gso.run(SINE, set={"name": None}, out=out), r"set: key 'name' .* got NoneType"),
        (lambda: gso.run(SINE, set={"physics": {"dt": 0.01}}, out=out), r"set: key 'physics' .* got dict"),
        (lambda: gso.run(SINE, set={"controller.amplitude": [[0.1]]}, out=out),
         r"set: key 'controller.amplitude' entry 1 expects a bool, an int, a float or a str, got list"),
        (lambda: gso.run(SINE, set={3: 1}, out=out), r"set: key '3' \(int\) is not a str"),
        (lambda: gso.run(SINE, set={"name=x": "y"}, out=out), r"set: key 'name=x' holds '='"),
        (lambda: gso.run(SINE, set=3, out=out), r"set: expects a mapping of keys to values .*, got int"),
        (lambda: gso.run(SINE, set=[("name", "a")], out=out), r"set: expects a mapping .* got list"),
        (lambda: gso.run(SINE, duration=object(), out=out), r"duration expects a bool, an int, .* got object"),
        (lambda: gso.run(3, out=out), r"scene: expects a path \(str, bytes or os.PathLike\), got int"),
        (lambda: gso.run(SINE, duration="0.1s", out=3), r"out: expects a path .* got int"),
        (lambda: gso.batch(SINE, runs="x", out=out), r"runs 'x' \(str\) is not an integer from 1 to 1000000"),
        (lambda: gso.batch(SINE, runs=None, out=out), r"runs 'None' \(NoneType\) is not an integer"),
        (lambda: gso.sweep(SINE, grid=3, runs=1, out=out), r"grid: expects a mapping of keys to lists of values"),
        (lambda: gso.sweep(SINE, grid={"name": "ab"}, runs=1, out=out),
         r"grid: key 'name' expects a list of values, got str"),
        (lambda: gso.sweep(SINE, grid={"name": [None]}, runs=1, out=out), r"grid: key 'name' .* got NoneType"),
        (lambda: gso.open_run(3), r"dir: expects a path"),
        (lambda: gso.Rng(-1), r"seed '-1' is not an integer from 0 to 18446744073709551615"),
        (lambda: gso.Rng(1.5), r"seed '1.5' \(float\) is not an integer"),
        (lambda: gso.Rng(1).uniform("a", 1), r"lo 'a' \(str\) is not a number"),
    ]
    for call, message in cases:
        with pytest.raises(gso.Error, match=message):
            call()
        assert nothing_under(out), message
    with gso.Simulation(SINE, duration="0.1s", out=str(tmp_path / "sim")) as sim:
        with pytest.raises(gso.Error, match=r"motors \['a', 'b', 'c'\] are not numbers"):
            sim.step(["a", "b", "c"])
        sim.step(np.zeros(3))
    assert gso.Rng(2**64 - 1).uniform01() == gso.Rng(np.uint64(2**64 - 1)).uniform01()


def test_an_environment_refuses_without_changing_and_says_when_it_is_closed(tmp_path, monkeypatch):
    import tempfile

    from gso.envs import SphereEnv

    scene_seed = gso.Simulation(SINE, duration="0.1s", out=str(tmp_path / "probe")).seed
    (tmp_path / "a-file").write_text("notes\n")
    with pytest.raises(gso.Error, match=r"out '.*a-file': cannot be made a directory"):
        SphereEnv(duration="0.1s", out=str(tmp_path / "a-file"))
    assert (tmp_path / "a-file").read_text() == "notes\n"
    env = SphereEnv(duration="0.1s", out=str(tmp_path / "env"))
    for bad, message in ((2**64, r"--seed: key 'seed' = '18446744073709551616' is out of range"),
                         (-1, r"--seed: key 'seed' = -1 is out of range"),
                         (1.9, r"seed '1.9' \(float\) is not an integer"),  # as gso.run(seed=1.9): not run as 1
                         ("3", r"seed '3' \(str\) is not an integer"), (True, r"seed 'True' \(bool\) is not")):
        with pytest.raises(gso.Error, match=message):
            env.reset(seed=bad)
    assert env.reset()[1]["seed"] == scene_seed, "the first episode takes the scene's seed"
    with pytest.raises(gso.Error, match="seed"):
        env.reset(seed=2**64)
    obs, info = env.reset()
    assert info["seed"] == scene_seed + 1, "a refused reset leaves the sequence as it was"
    env.step([0.0, 0.0, 0.0])
    with pytest.raises(gso.Error, match="seed"):
        env.reset(seed=-1)
    env.step([0.0, 0.0, 0.0])  # the episode runs on
    episodes = sorted(p.name for p in (tmp_path / "env").iterdir() if p.name.startswith("episode-"))
    assert len(episodes) == 2, episodes
    assert env.reset(seed=np.int64(40))[1]["seed"] == 40
    assert env.reset()[1]["seed"] == 41
    env.close()
    env.close()  # twice is harmless
    for call in (env.reset, lambda: env.step([0.0, 0.0, 0.0])):
        with pytest.raises(RuntimeError, match="the environment is closed"):
            call()

    # A refused constructor leaves nothing: neither its probe nor its own temporary directory, nor an out it made.
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(tmp))
    with pytest.raises(gso.Error, match=r"out '.*made\\x00' holds a NUL"):
        SphereEnv(out=str(tmp_path / "made") + "\0")
    assert list(tmp.iterdir()) == [] and nothing_under(tmp_path / "made")
    for kwargs in ({"set": {"physics.dt": -1}}, {"duration": "1 fortnight"}, {"set": {"name": "a\0"}}):
        with pytest.raises(gso.Error):
            SphereEnv(**kwargs)
        assert list(tmp.iterdir()) == [], kwargs
        with pytest.raises(gso.Error):
            SphereEnv(out=str(tmp_path / "made"), **kwargs)
        assert nothing_under(tmp_path / "made"), kwargs
        given = tmp_path / "given"
        given.mkdir(exist_ok=True)
        with pytest.raises(gso.Error):
            SphereEnv(out=str(given), **kwargs)
        assert list(given.iterdir()) == [], kwargs
    own = SphereEnv(duration="0.1s")
    own.close()
    with pytest.raises(RuntimeError, match="the environment is closed"):
        own.reset()
    assert list(tmp.iterdir()) == []


class TestFuzzPythonValues:
    """Seeded fuzzing of what the Python surface takes: random Python values (NUL strings, commas, numpy scalars and
    arrays, floats where integers go, huge ints, nested lists, bytes, None, dicts, nan and inf) in random keys and
    arguments of gso.run, gso.batch, gso.sweep, gso.Simulation and an environment's reset and close. The contract:
    each call succeeds or raises gso.Error (gso.DivergedError among them), never another exception, and a refused
    call writes nothing. GSO_FUZZ_SALT=N draws another sequence; a failure names the salt and the case. Every value
    that is accepted keeps a run short (at most 3 s simulated, 2 runs), so the class takes well under a minute."""

    SEED = 3201
    SALT = int(os.environ.get("GSO_FUZZ_SALT", "0"))
    KEYS = ["physics.dt", "duration", "seed", "name", "controller.amplitude", "controller.phase", "robot.servo.enabled",
            "output.trace_every", "robot.type", "physics.contact.friction", "physics", "nope", "", "a\0b", "name=x",
            " name", 3, None, b"name", "\ud800"]
    # What each key takes, drawn as often as a hostile value, so that calls run as well as being refused.
    VALID = {"physics.dt": [0.005, 0.01, np.float64(0.01)], "duration": ["0.2s", 0.1, np.float32(0.25), 0],
             "seed": [0, 5, np.int64(9)], "name": ["x", "a, b: #c [d", "é", '"q"'],
             "controller.amplitude": [[0.1, 0.2, 0.3], np.array([0.5, 0.5, 0.5]), (1, 0, 0.5), [np.float32(0.5)]],
             "controller.phase": [[0, 1, 2], ("0.5", 1.5, np.int8(2))],
             "robot.servo.enabled": [True, np.bool_(False), "false"], "output.trace_every": [1, 2, np.int8(3), "2"],
             "robot.type": ["sphere"], "physics.contact.friction": [0.8, 1, "1.2"]}

    @staticmethod
    def scalar(rng):
        import decimal
        return rng.choice([
            0, 0.005, 0.01, 0.5, 0.8, 1.0, 2, 3, -1, 1.5, 2.0, -0.0, 1e300, 5e-324, 7, 2**31, 2**63 - 1, 2**63,
            2**64 - 1, 2**64, -2**63 - 1, 10**30, 10**5000, float("nan"), float("inf"), -float("inf"), True, False,
            np.bool_(True), np.float64(0.01), np.float32(0.5), np.float16(0.5), np.longdouble(0.1), np.int64(3),
            np.int8(-1), np.uint64(2**64 - 1), np.float64("nan"), "2s", "0.1s", "sphere", "barrel", "a\0b", "\0",
            "0.1,0.2", "a, b", "[0.1, 0.2", "#x", "a: b", "\ud800", "", " ", "é", "x" * 300, "true", "null", "-",
            "1e400", "0.01", "3", "2.0", b"0.1", bytearray(b"x"), None, {"dt": 0.01}, {}, object(), {1}, 1 + 2j,
            decimal.Decimal("0.1"),
        ])

    def value(self, rng, key=None):
        if key in self.VALID and rng.random() < 0.5:
            return rng.choice(self.VALID[key])
        kind = rng.random()
        if kind < 0.6:
            return self.scalar(rng)
        if kind < 0.8:
            entries = [self.scalar(rng) if rng.random() < 0.8 else [self.scalar(rng)] for _ in range(rng.randint(0, 4))]
            return entries if rng.random() < 0.7 else tuple(entries)
        return rng.choice([np.array([0.1, 0.2, 0.3]), np.array([0.5]), np.zeros((1, 3)), np.array(0.5),
                           np.array([], dtype=float), np.array(["a", "b"]), np.array([True, False, True]),
                           np.array([1, 2, 3], dtype=np.int16), np.array([0.1, None], dtype=object)])

    def integer(self, rng, valid):
        if rng.random() < 0.6:
            return rng.choice(valid)
        return rng.choice([-1, 2.0, 2.7, np.float64(1.0), True, "2", None, 2**64, 10**6 + 1, [1], b"1"])

    def out(self, rng, case):
        return rng.choice([str(case / "out")] * 12 + [case / "out", os.fsencode(str(case / "out")), str(case) + "/o\0x",
                                                      3, None])

    def settings(self, rng):
        s = {}
        for _ in range(rng.randint(0, 2)):
            key = rng.choice(self.KEYS[:10] * 3 + self.KEYS)
            s[key] = self.value(rng, key)
        return s if rng.random() < 0.95 else rng.choice([3, "physics.dt=0.01", [("name", "a")], None])

    def check(self, case, i, target, kwargs, call):
        """Calls `call`; says how it ended: "ran", "diverged" or "refused"."""
        try:
            where = f"salt {self.SALT} case {i}: {target}({kwargs!r:.300})"
        except ValueError:  # an int of more digits than Python writes
            where = f"salt {self.SALT} case {i}: {target}"
        try:
            call()
        except gso.DivergedError:
            return "diverged"
        except gso.Error:
            assert list(case.iterdir()) == [], f"{where}: refused, yet wrote {list(case.iterdir())}"
            return "refused"
        except Exception as e:  # the contract: nothing but gso.Error
            pytest.fail(f"{where} raised {type(e).__name__}: {e}")
        return "ran"

    def test_values_are_run_or_refused_with_gso_error(self, tmp_path, monkeypatch):
        rng = random.Random(self.SEED + self.SALT)
        ended = []
        for i in range(60):
            case = tmp_path / f"case{i}"
            case.mkdir()
            monkeypatch.chdir(case)  # out=None runs into ./outputs/NAME: this case's directory too
            target = rng.choice(["run", "simulation", "batch", "sweep"])
            settings = self.settings(rng)
            if isinstance(settings, dict) and target in ("batch", "sweep") and "duration" not in settings:
                settings["duration"] = "0.2s"  # the seed and duration arguments are gso.run's and Simulation's
            kwargs = {"set": settings, "out": self.out(rng, case)}
            scene = rng.choice([SINE] * 16 + ["sphere_sine", Path(SINE), SINE + "\0x", 3])
            if target in ("run", "simulation"):
                kwargs["duration"] = self.value(rng, "duration") if rng.random() < 0.3 else "0.2s"
                if rng.random() < 0.5:
                    kwargs["seed"] = self.value(rng) if rng.random() < 0.3 else self.integer(rng, [0, 5, np.int64(2)])
            else:
                kwargs["runs"] = self.integer(rng, [1, 2, np.int32(2)])
                if rng.random() < 0.5:
                    kwargs["seed0"] = self.integer(rng, [0, 5, np.uint64(3), 2**63 - 1])
                if rng.random() < 0.5:
                    kwargs["jobs"] = self.integer(rng, [0, 1, 2, np.int8(1)])
            if target == "sweep":
                key = rng.choice(self.KEYS[:10])
                values = [self.value(rng, key) if rng.random() < 0.5 else self.scalar(rng) for _ in range(rng.randint(0, 2))]
                kwargs["grid"] = rng.choice([{key: values}] * 4 + [{key: self.value(rng)}, self.value(rng)])

            def simulate():
                with gso.Simulation(scene, **kwargs) as sim:
                    for _ in range(3):
                        if not sim.done:
                            sim.step(np.zeros(sim.num_motors))

            call = {"run": lambda: gso.run(scene, **kwargs), "batch": lambda: gso.batch(scene, **kwargs),
                    "sweep": lambda: gso.sweep(scene, **kwargs), "simulation": simulate}[target]
            ended.append(self.check(case, i, target, kwargs, call))
        assert "ran" in ended and "refused" in ended, f"salt {self.SALT}: every call {ended[0]}"

    def test_an_environments_reset_and_close_keep_their_contract(self, tmp_path):
        from gso.envs import SphereEnv

        rng = random.Random(self.SEED + 1 + self.SALT)
        scene_seed = gso.Simulation(SINE, duration="0.1s", out=str(tmp_path / "probe")).seed
        env = SphereEnv(duration="0.2s", out=str(tmp_path / "env"))
        next_seed, episodes, closed = scene_seed, 0, False
        for i in range(60):
            op = rng.random()
            where = f"salt {self.SALT} op {i}"
            if op < 0.05:
                env.close()
                closed = True
            elif op < 0.3:
                try:
                    env.step(np.zeros(3))
                except RuntimeError as e:  # before the first reset, after an episode's end, or closed
                    assert ("the environment is closed" in str(e)) == closed, f"{where}: {e}"
            else:
                seed = (self.value(rng) if rng.random() < 0.6 else self.integer(rng, [0, 9, np.int64(4), 2**63 - 1]))
                given = seed is not None and rng.random() < 0.75
                try:
                    _, info = env.reset(seed=seed) if given else env.reset()
                except gso.Error:
                    assert not closed, where
                    assert given or next_seed > 2**63 - 1, f"{where}: reset() without a seed refused"
                    continue
                except RuntimeError as e:
                    assert closed and "the environment is closed" in str(e), f"{where}: {e}"
                    continue
                except Exception as e:
                    pytest.fail(f"{where}: reset(seed of type {type(seed).__name__}) raised {type(e).__name__}: {e}")
                assert not closed, where
                want = next_seed if not given else info["seed"]
                assert info["seed"] == want, f"{where}: seed {info['seed']}, the sequence says {want}"
                if given:
                    assert isinstance(seed, (int, np.integer)) and not isinstance(seed, bool), f"{where}: took {seed!r}"
                    assert info["seed"] == int(seed), where
                next_seed, episodes = info["seed"] + 1, episodes + 1
        if not closed:
            made = sorted(p.name for p in (tmp_path / "env").iterdir() if p.name.startswith("episode-"))
            assert len(made) == episodes, f"salt {self.SALT}: {episodes} episodes in {made}"
        env.close()
        with pytest.raises(RuntimeError, match="the environment is closed"):
            env.reset()


def test_a_simulation_goes_back_to_a_state_and_steps_as_before(tmp_path):
    """Simulation.state() and restore(), and the environments' reset to a state."""
    sim = gso.Simulation("sphere_homeokinetic", duration="20s", set={"noise.strength": 0.05}, out=str(tmp_path / "a"))
    motors = lambda k: np.tanh(np.array([np.sin(0.05 * k), np.cos(0.03 * k), np.sin(0.02 * k + 1)]))
    for k in range(300):
        sim.step(motors(k))
    state = sim.state()
    assert isinstance(state, bytes)
    seen = []
    for k in range(300, 600):
        sim.step(motors(k))
        seen.append(sim.observe())
    sim.restore(state)
    for k in range(300, 600):
        sim.step(motors(k))
        again = sim.observe()
        for key in ("sensors", "seen_sensors", "position", "quaternion", "velocity", "omega", "sliders"):
            assert np.array_equal(again[key], seen[k - 300][key]), (k, key)
        assert again["reward"] == seen[k - 300]["reward"]
    while not sim.done:
        sim.step(motors(0))
    run = sim.close()
    straight = gso.Simulation("sphere_homeokinetic", duration="20s", set={"noise.strength": 0.05},
                              out=str(tmp_path / "b"))
    k = 0
    while not straight.done:
        straight.step(motors(k) if k < 600 else motors(0))
        k += 1
    straight_run = straight.close()
    assert (tmp_path / "a" / "trace.csv").read_bytes() == (tmp_path / "b" / "trace.csv").read_bytes()
    assert run.summary["mean_speed"] == straight_run.summary["mean_speed"]

    other = gso.Simulation(SINE, duration="5s", out=str(tmp_path / "c"))
    with pytest.raises(gso.Error, match="it is of another run"):
        other.restore(state)
    with pytest.raises(gso.Error, match="expects the bytes Simulation.state"):
        other.restore("not bytes")
    later = None
    for k in range(10):
        other.step(np.zeros(3))
        if k == 5:
            later = other.state()
    early = other.state()
    other.restore(later)  # back 4 steps
    with pytest.raises(gso.Error, match="are not the ones its checkpoint recorded"):
        other.restore(early)  # a state of steps since undone
    other.step(np.zeros(3))
    other.abort()

    # The state at the run's end (its last interval need not be whole) restores; a damaged one is refused and
    # changes nothing: the run still records whole.
    short = gso.Simulation("fig3_speed", duration="0.05s", out=str(tmp_path / "short"))
    while not short.done:
        short.step(np.zeros(3))
    end = short.state()
    short.restore(end)
    with pytest.raises(gso.Error):
        short.restore(end[:-9])
    with pytest.raises(gso.Error):
        short.restore(end[:-9] + b"\x00" * 9)
    short.close()
    plain = gso.Simulation("fig3_speed", duration="0.05s", out=str(tmp_path / "plain"))
    while not plain.done:
        plain.step(np.zeros(3))
    plain.close()
    assert (tmp_path / "short" / "trace.csv").read_bytes() == (tmp_path / "plain" / "trace.csv").read_bytes()

    from gso.envs import SphereEnv

    env = SphereEnv(duration="5s", out=str(tmp_path / "env"))
    with pytest.raises(gso.Error, match="is none of its episodes'"):
        env.reset(options={"state": state})
    env.reset(seed=3)
    for _ in range(20):
        env.step(np.full(3, 0.5))
    s = env.state()
    after = [env.step(np.full(3, -0.5))[0] for _ in range(20)]
    first, info = env.reset(options={"state": s})
    assert info["seed"] == 3
    again = [env.step(np.full(3, -0.5))[0] for _ in range(20)]
    assert all(np.array_equal(a, b) for a, b in zip(after, again))
    # From a later episode, the state of an earlier one starts a new episode, a branch of that one's run.
    episode_dir = info["dir"]
    env.reset(seed=4)
    branched, info = env.reset(options={"state": s})
    assert info["seed"] == 3 and info["dir"] != episode_dir and env.episode == 2
    assert np.array_equal(branched, first)
    assert all(np.array_equal(a, env.step(np.full(3, -0.5))[0]) for a in after)
    with pytest.raises(gso.Error, match="expects the bytes"):
        env.reset(options={"state": "s"})
    with pytest.raises(gso.Error, match="a seed or options"):
        env.reset(seed=5, options={"state": s})
    assert env.reset()[1]["seed"] == 5, "after a branch the seeds go on from the last fresh episode's (4)"
    env.close()


def test_a_simulation_starts_from_another_ones_state(tmp_path):
    """A Simulation started from a state of another (a branch) is that run from there on: with
    the same motors after it, its trace is the parent's to the bit, whether the parent is still open or closed."""
    motors = lambda k: np.tanh(np.array([np.sin(0.05 * k), np.cos(0.03 * k), np.sin(0.02 * k + 1)]))
    args = dict(duration="10s", set={"noise.strength": 0.05})
    parent = gso.Simulation("sphere_homeokinetic", **args, out=str(tmp_path / "parent"))
    for k in range(200):
        parent.step(motors(k))
    state = parent.state()
    branches = [parent.branch(str(tmp_path / "open"))]  # from the open parent, at its pending step
    k = 200
    while not parent.done:
        parent.step(motors(k))
        k += 1
    parent.close()
    branches.append(gso.Simulation("sphere_homeokinetic", **args, out=str(tmp_path / "closed"), state=state,
                                   parent=str(tmp_path / "parent")))
    for b in branches:
        assert b.observe()["t"] == pytest.approx(200 * 0.02)
        k = 200
        while not b.done:
            b.step(motors(k))
            k += 1
        run = b.close()
        assert (Path(run.dir) / "trace.csv").read_bytes() == (tmp_path / "parent" / "trace.csv").read_bytes()
        timeless = lambda summary: {k: v for k, v in summary.items() if k != "real_time_factor"}
        assert timeless(run.summary) == timeless(gso.open_run(str(tmp_path / "parent")).summary)

    # Another branch goes its own way from the same state; the parent's directory is untouched.
    other = gso.Simulation("sphere_homeokinetic", **args, out=str(tmp_path / "other"), state=state,
                           parent=str(tmp_path / "parent"))
    while not other.done:
        other.step(np.full(3, -0.7))
    assert other.close().summary["mean_speed"] != gso.open_run(str(tmp_path / "parent")).summary["mean_speed"]

    # Refused by name, nothing made: another scene's state, no parent, a parent without its rows, not bytes.
    with pytest.raises(gso.Error, match="it is of another run"):
        gso.Simulation(SINE, duration="10s", out=str(tmp_path / "x1"), state=state, parent=str(tmp_path / "parent"))
    with pytest.raises(gso.Error, match="needs parent"):
        gso.Simulation("sphere_homeokinetic", **args, out=str(tmp_path / "x2"), state=state)
    with pytest.raises(gso.Error, match="holds no trace with its rows"):
        gso.Simulation("sphere_homeokinetic", **args, out=str(tmp_path / "x3"), state=state, parent=str(tmp_path))
    with pytest.raises(gso.Error, match="expects the bytes"):
        gso.Simulation("sphere_homeokinetic", **args, out=str(tmp_path / "x4"), state="s", parent=str(tmp_path))
    for name in ("x1", "x2", "x3", "x4"):
        assert not (tmp_path / name).exists()
    # Never into the parent's own directory, whose run it would replace.
    before = (tmp_path / "parent" / "trace.csv").read_bytes()
    with pytest.raises(gso.Error, match="is the one it was taken in"):
        gso.Simulation("sphere_homeokinetic", **args, out=str(tmp_path / "parent"), state=state,
                       parent=str(tmp_path / "parent"))
    assert (tmp_path / "parent" / "trace.csv").read_bytes() == before
    assert (tmp_path / "parent" / "meta.json").exists()

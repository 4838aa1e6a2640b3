"""gso's robots as Gymnasium environments: gso/Sphere-v0 and gso/Barrel-v0.

observation: the robot's sensors (what the paper's controller sees: with the scene's sensor noise), optionally
followed by the observables (position, quaternion, velocity, angular velocity, slider positions); action: the
motors in [-1, 1]; reward: the scene's reward at the step reached (speed or spin, as `reward.type` says; 0 for
none); an episode ends by time (truncated) at the scene's duration, or when the run diverges (terminated). The
observation space bounds the seen sensors by 1 plus the noise's bound (gso.Simulation.seen_sensor_bound) and the
quaternion by 1. reset()'s info holds the time, the seed and the episode's run directory (also episode_dir); step()'s
the time alone, the same for two episodes of one seed and one action sequence.
`render_mode="rgb_array"` draws the current step with gso's off-screen renderer at the scene's video size.

Every episode is recorded as a gso run (trace.csv and meta.json, "driver": "external") in `out` (a temporary
directory unless given, removed by close()), so `gso render` films it. With the gymnasium package installed the classes are
gymnasium.Env subclasses with Box spaces and are registered under those ids; without it they keep the same API
(reset, step, render, close) for any loop written against it.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import tempfile
from typing import Optional

import numpy as np

from . import DivergedError, Error, Simulation, _gso

try:  # gymnasium is optional: not a Debian 12 package
    import gymnasium
    from gymnasium import spaces

    _Base = gymnasium.Env
except ImportError:  # pragma: no cover - depends on the machine
    gymnasium = None
    spaces = None
    _Base = object


_OBSERVABLES = ("position", "quaternion", "velocity", "omega", "sliders")


class RobotEnv(_Base):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(self, scene: str, *, duration="60s", observables: bool = False, render_mode: Optional[str] = None,
                 set: Optional[dict] = None, out: Optional[str] = None) -> None:
        if render_mode not in (None, "rgb_array"):
            raise Error(f"render_mode {render_mode!r}: gso draws only 'rgb_array'")
        if render_mode == "rgb_array":
            _gso.load_video_module()  # gso.VideoError now, not at an episode's end, when it cannot be loaded
        self.episode = -1
        self.episode_dir: Optional[str] = None  # the running (or last) episode's run directory
        self._sim: Optional[Simulation] = None
        self._ended: Optional[str] = None  # why the episode ended, for a step after it
        self._closed = False
        self._made_out: Optional[str] = None  # our own temporary out, which goes with close()
        self._taken: dict = {}  # of each state() given: the hash of its bytes -> (its episode's directory, seed)
        self._fresh_seed: Optional[int] = None  # the seed of the last episode reset() started from t = 0
        given_out = None if out is None else os.fsdecode(_gso.path_argument(out, "out"))
        # The robot's sizes and the scene's seed, from a probe that records nothing (aborted), in a temporary
        # directory of its own that goes with it. It opens the scene with every argument, so a refused one raises
        # here, before `out` is made, and leaves nothing behind.
        probe_dir = tempfile.mkdtemp(prefix="gso-env-probe-")
        try:
            probe = Simulation(scene, duration=duration, set=set, out=os.path.join(probe_dir, "probe"))
            self.num_sensors, self.num_motors, self._seed = probe.num_sensors, probe.num_motors, probe.seed
            sensor_bound = probe.seen_sensor_bound
            self._sliders = len(probe.observe()["sliders"])
            probe.abort()
        finally:
            shutil.rmtree(probe_dir, ignore_errors=True)
        self.scene, self.duration, self.observables = scene, duration, observables
        self.render_mode, self.settings = render_mode, None if set is None else dict(set)
        if given_out is None:
            self._made_out = self.out = tempfile.mkdtemp(prefix="gso-env-")
        else:
            self.out = given_out
            try:
                os.makedirs(self.out, exist_ok=True)
            except OSError as e:  # a file in its place, no permission: refused input, as gso run refuses it
                raise Error(f"out '{given_out}': cannot be made a directory ({e.strerror})") from None
        # The bounds of each part of the observation: the seen sensors within the sensors' and the noise's bound, the
        # quaternion's components within 1; the position, the velocities and the sliders (hit to round-off at their
        # stops) unbounded.
        high = [np.full(self.num_sensors, sensor_bound)]
        if observables:
            high += [np.full(3, np.inf), np.ones(4), np.full(3 + 3 + self._sliders, np.inf)]
        self.observation_high = np.concatenate(high)
        self.observation_low = -self.observation_high
        size = len(self.observation_high)
        self.observation_shape, self.action_shape = (size,), (self.num_motors,)
        if spaces is not None:
            self.observation_space = spaces.Box(self.observation_low, self.observation_high, dtype=np.float64)
            self.action_space = spaces.Box(-1.0, 1.0, shape=(self.num_motors,), dtype=np.float64)

    def _observation(self, o: dict) -> np.ndarray:
        parts = [o["seen_sensors"]] + ([o[k] for k in _OBSERVABLES] if self.observables else [])
        return np.concatenate(parts).astype(np.float64)

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        """A new episode, seeded by `seed` (an int or numpy integer; else the scene's seed for the first, then one
        more for each). A refused seed raises gso.Error and changes nothing: the episode in progress runs on, and
        the next reset() continues the sequence as before. options={"state": s}, s from state(): back to s within
        the episode it was taken in while that one runs, else a new episode from s, a branch of that one's run (its
        seed, its trace's rows up to s), whose steps are those the episode took after s with the same actions."""
        self._require_open("reset()")
        if options is not None and "state" in options:
            if seed is not None:
                raise Error("gso env: reset() takes a seed or options={'state': ...}, not both: a state has its seed")
            return self._reset_to_state(options["state"])
        if seed is not None:
            seed_now = _gso.seed_value(seed)
        else:
            # each new episode its own seed, in order (a branch's is its origin's), so a sequence is reproducible
            seed_now = _gso.seed_value(self._seed if self._fresh_seed is None else self._fresh_seed + 1)
        if gymnasium is not None:
            super().reset(seed=None if seed is None else seed_now)
        self._close()
        self._enter(self._episode_simulation(seed_now), seed_now)
        self._fresh_seed = seed_now
        return self._pending()

    def _episode_simulation(self, seed: int, **start) -> Simulation:
        """The next episode's Simulation in a directory of its own under `out` (from t = 0, or from `start`'s state
        and parent); the directory goes again when the Simulation cannot be made."""
        episode_dir = tempfile.mkdtemp(prefix=f"episode-{self.episode + 1:04d}-", dir=self.out)
        try:
            return Simulation(self.scene, seed=seed, duration=self.duration, set=self.settings, out=episode_dir,
                              **start)
        except BaseException:
            shutil.rmtree(episode_dir, ignore_errors=True)
            raise

    def _enter(self, sim: Simulation, seed: int) -> None:
        self._sim, self._seed, self._ended = sim, seed, None
        self.episode += 1
        self.episode_dir = sim.dir

    def _pending(self):
        """reset()'s answer: the pending control step's observation and its info."""
        o = self._sim.observe()
        return self._observation(o), {"t": o["t"], "seed": self._seed, "dir": self._sim.dir}

    def state(self) -> bytes:
        """The episode's whole state now (gso.Simulation.state): reset(options={"state": s}) goes back to it. The
        environment remembers which episode each state is of (32 bytes and a path per call) while it is open."""
        self._require_open("state()")
        if self._sim is None:
            raise Error(f"gso env: state() {self._ended or 'before reset()'}: no episode is running")
        state = self._sim.state()
        self._taken[hashlib.sha256(state).digest()] = (self._sim.dir, self._seed)
        return state

    def _reset_to_state(self, state):
        """Back to a state() of this environment: within the episode running when it is that one's (the same episode,
        its trace losing the rows since), else a new episode branched from the episode it was taken in. Either way
        the steps after it are those after the state was taken, to the bit."""
        if not isinstance(state, bytes):
            raise Error(f"gso env: reset(options={{'state': ...}}) expects the bytes state() gave, got "
                        f"{type(state).__name__}")
        origin = self._taken.get(hashlib.sha256(state).digest())
        if self._sim is not None and (origin is None or origin[0] == self._sim.dir):
            self._sim.restore(state)  # refuses, changing nothing, a state of no episode of this environment
        elif origin is None:
            raise Error("gso env: reset(options={'state': ...}) takes a state() of this environment, and this one "
                        f"is none of its episodes' ({self._ended or 'before reset()'})")
        else:
            parent, seed = origin
            sim = self._episode_simulation(seed, state=state, parent=parent)  # the episode running goes on if refused
            self._close()
            self._enter(sim, seed)
        return self._pending()

    def _require_open(self, call: str) -> None:
        if self._closed:
            raise RuntimeError(f"gso env: {call} after close(): the environment is closed; make a new one")

    def step(self, action):
        self._require_open("step()")
        if self._sim is None:
            raise RuntimeError(f"gso env: step() {self._ended or 'before reset()'}; reset() starts an episode")
        try:
            a = np.clip(np.asarray(action, dtype=np.float64).reshape(self.action_shape), -1.0, 1.0)
        except (TypeError, ValueError) as e:
            raise Error(f"gso env: step() expects {self.num_motors} motor values, got {action!r:.80} ({e})") from None
        try:
            self._sim.step(a)
        except DivergedError as e:
            self._sim, self._ended = None, "after the episode diverged"
            return np.zeros(self.observation_shape), 0.0, True, False, {"diverged": str(e)}
        o = self._sim.observe()  # once done, the state the run ends in
        # The step's info is of the step alone, so that two episodes of one seed and one action sequence give the same
        # (Gymnasium's determinism check); the episode's directory is reset()'s info and episode_dir.
        observation, reward, info = self._observation(o), float(o["reward"]), {"t": o["t"]}
        if self._sim.done:  # the scene's duration: a time limit, not an end of the task
            try:
                self._frame = self.render()
            finally:  # the episode is recorded even when its last frame cannot be drawn
                self._sim._sim.close()  # meta.json, without reading the run back
                self._sim, self._ended = None, "after the episode's time limit"
            return observation, reward, False, True, info
        return observation, reward, False, False, info

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        if self._sim is None:
            return getattr(self, "_frame", None)  # the last step's, after the episode's end
        return self._sim.render()

    def _close(self) -> None:
        if self._sim is not None:
            self._sim._sim.close()  # an episode cut short is recorded as far as it went
        self._sim = None

    def close(self) -> None:
        """Records the episode in progress and ends the environment; its own temporary out goes. Twice is harmless;
        reset() and step() after it raise RuntimeError."""
        if self._closed:
            return
        self._closed = True
        try:
            self._close()
        finally:
            if self._made_out is not None:
                shutil.rmtree(self._made_out, ignore_errors=True)


class SphereEnv(RobotEnv):
    """gso/Sphere-v0: the Sphere of scenes/sphere_sine.yaml (the April-2007 robot), its motors set by the agent."""

    def __init__(self, **kwargs) -> None:
        super().__init__(kwargs.pop("scene", "sphere_sine"), **kwargs)


class BarrelEnv(RobotEnv):
    """gso/Barrel-v0: the Barrel of scenes/barrel_sine.yaml, two sliders and two sensors."""

    def __init__(self, **kwargs) -> None:
        super().__init__(kwargs.pop("scene", "barrel_sine"), **kwargs)


if gymnasium is not None:  # pragma: no cover - depends on the machine
    for _id, _entry in (("gso/Sphere-v0", "gso.envs:SphereEnv"), ("gso/Barrel-v0", "gso.envs:BarrelEnv")):
        if _id not in gymnasium.registry:
            gymnasium.register(id=_id, entry_point=_entry)

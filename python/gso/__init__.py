"""gso from Python: runs, batches and sweeps as pandas DataFrames, and scenes run from a script or notebook.

Reading goes through gso's own readers (the native module ``_gso``), so a damaged file raises the message the
command line prints; running goes through the functions behind ``gso run``, ``gso batch`` and ``gso sweep`` and
writes the same files.

    >>> import gso
    >>> run = gso.open_run("outputs/sphere_homeokinetic")
    >>> run.trace[["t", "speed"]].describe()
    >>> run.trace.attrs["units"]["speed"]
    'm/s'
    >>> sweep = gso.open_sweep("outputs/sweep")
    >>> sweep.cells.pivot_table(index="reward.scale", columns="metric", values="mean")

The functions take their arguments by Python type (converted in the native module, never through str(), so that
nothing is truncated, joined or cut short) and refuse what the command line refuses, always with gso.Error:

    scene, out         a path (str, bytes or os.PathLike) without NUL; scene may be a shipped scene's name
    set                a mapping of parameter keys to values: a bool or numpy bool, an int or numpy integer, a float
                       or numpy floating (finite), a str (without NUL, taken as it is: commas, colons and '#' stay in
                       it), or a list, tuple or 1-D numpy array of those; each is validated as --set KEY=VALUE is
    seed               an int or numpy integer from 0 to 2**63-1; a float is refused, even 2.0
    duration           as the scene file takes it: "90s", "1.5m", or a number of seconds
    runs, seed0, jobs  ints or numpy integers in the ranges of --runs, --seed0 and --jobs; a float is refused even
                       when whole, as `--runs 2.7` is
    grid               a mapping of keys to lists of values, each value as in set= and then a plain number or word,
                       as --grid takes it ('a,b' is refused, not split)
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Dict, Iterable, Mapping, Optional, Sequence

import numpy as np
import pandas as pd

from . import _gso

__all__ = [
    "Error",
    "DivergedError",
    "VideoError",
    "Run",
    "Batch",
    "Sweep",
    "Simulation",
    "Rng",
    "streams",
    "open_run",
    "open_batch",
    "open_sweep",
    "run",
    "batch",
    "sweep",
    "metrics",
    "version",
    "video_module",
    "scenes_dir",
]

Error = _gso.Error  # refused input: the command line's message (file, line, key, value); a ValueError
DivergedError = _gso.DivergedError  # a run diverged; its error.json says when and what
# Filming failed: the video module (gso-video.so) cannot be loaded, or its renderer or encoder failed; a RuntimeError
VideoError = _gso.VideoError
version = _gso.version
Rng = _gso.Rng  # gso's generator: Rng(seed).split() gives a run's robot, controller and noise streams in turn


def scenes_dir() -> Optional[str]:
    """The directory of the shipped scenes (scenes/ of the source tree, or PREFIX/share/gso/scenes), or None."""
    return _gso.scenes_dir()


def video_module() -> Optional[str]:
    """The file of gso's video module (the renderer behind Simulation.render), or None when it is not installed.
    It is loaded only when the first frame is drawn: importing gso loads no GL, OpenCV or FFmpeg."""
    return _gso.video_module()


def streams(seed: int):
    """The random streams of a run with this seed, as gso makes them: (robot, controller, noise)."""
    master = Rng(seed)
    return master.split(), master.split(), master.split()


def _frame(header: Sequence[str], rows: Sequence[Sequence[str]]) -> pd.DataFrame:
    """A table of strings, each column typed: integers, then floats (an empty cell is NaN), else text."""
    df = pd.DataFrame(list(rows), columns=list(header), dtype=object)
    for c in df.columns:
        col = df[c]
        try:
            df[c] = col.astype(np.int64)
            continue
        except (TypeError, ValueError):
            pass
        try:
            df[c] = col.replace("", np.nan).astype(float)
        except (TypeError, ValueError):
            df[c] = col.astype(str)
    return df


def _path(p):
    """A path argument as a str (bytes and os.PathLike too); anything else as given, for the native reader to refuse
    with gso.Error."""
    try:
        return os.fsdecode(p)
    except TypeError:
        return p


def _table(file: str) -> pd.DataFrame:
    header, rows = _gso.read_table(file)
    return _frame(header, rows)


def metrics() -> pd.DataFrame:
    """The metric table (``gso metrics``): name, unit and meaning of everything gso measures per run."""
    return pd.DataFrame(_gso.metrics(), columns=["metric", "unit", "meaning"])


@dataclass
class Run:
    """A run directory: its trace, and its record (meta.json) split into parameters, provenance and summary."""

    dir: str
    trace: pd.DataFrame  # columns as `gso columns` names them; .attrs["units"], .attrs["meanings"] by column
    record: dict  # meta.json as written
    params: dict = field(init=False)  # every parameter, by section
    provenance: dict = field(init=False)  # program, scene, seed, start
    summary: dict = field(init=False)  # the metrics of gso.metrics()

    def __post_init__(self) -> None:
        self.params = self.record.get("params", {})
        self.summary = self.record.get("summary", {})
        self.provenance = {k: self.record[k] for k in ("program", "scene", "seed", "started_utc") if k in self.record}


def open_run(dir: str) -> Run:
    """The run in ``dir`` (written by ``gso run``, ``gso.run`` or a batch)."""
    dir = _path(dir)
    record = json.loads(_gso.run_record(dir))
    header, values = _gso.read_trace(os.path.join(dir, _gso.trace_file))
    trace = pd.DataFrame(values, columns=header)
    columns = _gso.trace_columns(dir)
    trace.attrs["units"] = {name: unit for name, unit, _ in columns}
    trace.attrs["meanings"] = {name: meaning for name, _, meaning in columns}
    return Run(dir, trace, record)


@dataclass
class Batch:
    """A batch directory: a row per run (summary.csv), the statistics (summary.json) and the record (batch.json)."""

    dir: str
    runs: pd.DataFrame
    summary: dict
    record: dict

    def run(self, index: int) -> Run:
        """The run of this index, 0 .. runs-1 (an int or numpy integer)."""
        return open_run(os.path.join(self.dir, _gso.run_dir_name(index, self.record["runs"])))


def open_batch(dir: str) -> Batch:
    """The finished batch in ``dir`` (``gso merge`` writes the summaries of a sharded one)."""
    dir = _path(dir)
    record = json.loads(_gso.batch_record(dir))
    summary = json.loads(_gso.batch_summary(dir))
    return Batch(dir, _table(os.path.join(dir, "summary.csv")), summary, record)


@dataclass
class Sweep:
    """A sweep directory: a row per run (runs.csv) and per cell and metric (cells.csv), the grid keys as columns."""

    dir: str
    runs: pd.DataFrame
    cells: pd.DataFrame
    record: dict

    @property
    def grid(self) -> Dict[str, list]:
        return {a["key"]: a["values"] for a in self.record["grid"]}


def open_sweep(dir: str) -> Sweep:
    """The finished sweep in ``dir``; its grid keys are typed columns of both tables."""
    dir = _path(dir)
    record = json.loads(_gso.sweep_record(dir))
    return Sweep(dir, _table(os.path.join(dir, "runs.csv")), _table(os.path.join(dir, "cells.csv")), record)


class Simulation:
    """A scene run one control step at a time, its motors set from Python in place of the scene's controller.

        with gso.Simulation("scenes/sphere_sine.yaml", seed=1, duration="60s", out="outputs/py") as sim:
            while not sim.done:
                o = sim.observe()              # sensors, seen_sensors (with the scene's noise), reward, pose, ...
                sim.step(np.tanh(C @ o["seen_sensors"] + h))
        run = sim.run                          # trace.csv and meta.json, as any run; `gso render` films it

    The scene's robot, sensor noise and reward run as in `gso run`; the trace records the given motors (no
    controller internals) and meta.json says "driver": "external". close() (or leaving the with block) writes
    meta.json, also before the duration is reached; a Simulation dropped unclosed leaves no trace. The GIL is
    released while the physics steps run. A diverged step raises gso.DivergedError (its error.json is written).

    A Simulation starts from a state() of another of the same scene and arguments when given it and that one's
    directory (`state`, `parent`): a branch, whose trace holds the parent's rows up to the state and whose steps
    after it are those the parent takes with the same motors, to the bit. branch() makes one."""

    def __init__(
        self,
        scene: str,
        *,
        seed: Optional[int] = None,
        duration: Optional[object] = None,
        set: Optional[Mapping[str, object]] = None,
        out: Optional[str] = None,
        state: Optional[bytes] = None,
        parent: Optional[str] = None,
    ) -> None:
        self._sim = _gso.Simulation(scene, set, seed, duration, out, state, parent)
        self._arguments = dict(scene=scene, seed=seed, duration=duration, set=None if set is None else dict(set))
        self.run: Optional[Run] = None

    @property
    def seed(self) -> int:
        """The seed in force (the scene's, or the one given): gso.streams(seed) gives its random streams."""
        return self._sim.seed

    @property
    def num_sensors(self) -> int:
        return self._sim.num_sensors

    @property
    def num_motors(self) -> int:
        return self._sim.num_motors

    @property
    def seen_sensor_bound(self) -> float:
        """What every sensor the controller sees stays within, +- this: 1 (a component of a unit axis) plus the
        scene's noise bound, noise.strength / sqrt(noise.tau)."""
        return self._sim.seen_sensor_bound

    @property
    def done(self) -> bool:
        """Simulated to the scene's duration (or closed)."""
        return self._sim.done

    @property
    def dir(self) -> str:
        return self._sim.dir

    def observe(self) -> dict:
        """The pending control step (once done, the state the run ends in): t [s], sensors x, seen_sensors (x with
        the scene's noise, what a controller sees), reward, position [m], quaternion (w, x, y, z), velocity [m/s],
        omega [rad/s], sliders [m]."""
        return self._sim.observe()

    def step(self, motors) -> None:
        """Sets the motors (num_motors values in [-1, 1]) for this control step, records it, and simulates to the
        next one."""
        try:
            values = np.asarray(motors, dtype=float)
        except (TypeError, ValueError) as e:  # refused input, as every refusal here: a gso.Error
            raise Error(f"gso.Simulation.step: motors {motors!r:.80} are not numbers ({e})") from None
        self._sim.step(values)

    def render(self) -> np.ndarray:
        """The pending control step drawn by gso's off-screen renderer with the scene's video.* settings (camera,
        size): a height x width x 3 array of RGB bytes. The first call loads the video module (gso.video_module());
        raises gso.VideoError when it cannot be loaded or the renderer fails."""
        return self._sim.render()

    def state(self) -> bytes:
        """The run's whole state at the pending control step: the robot, the sensor noise, the reward's step, the
        summary so far and the trace's rows so far (by their size and hash). restore() goes back to it."""
        return self._sim.state()

    def restore(self, state: bytes) -> None:
        """Takes the run back to a state() of this run: the steps after it are the steps after the state was taken,
        to the bit, and the trace loses the rows recorded since. Raises gso.Error for another run's state, or one
        of a step since undone; the run is unchanged then."""
        self._sim.restore(state)

    def branch(self, out: str, state: Optional[bytes] = None) -> "Simulation":
        """A new Simulation in `out` starting from `state` (a state() of this one; default: the pending control
        step's), with this one's scene and arguments. This one goes on unchanged."""
        return Simulation(**self._arguments, out=out, state=self.state() if state is None else state, parent=self.dir)

    def close(self) -> Run:
        """Writes meta.json and returns the run."""
        if self.run is None:
            self.run = open_run(self._sim.close())
        return self.run

    def __enter__(self) -> "Simulation":
        return self

    def abort(self) -> None:
        """Ends the run without recording it: no trace.csv or meta.json is left."""
        self._sim.abort()

    def __exit__(self, kind, value, traceback) -> None:
        if kind is None:
            self.close()
        else:
            self.abort()


def run(
    scene: str,
    *,
    seed: Optional[int] = None,
    duration: Optional[object] = None,
    set: Optional[Mapping[str, object]] = None,
    out: Optional[str] = None,
) -> Run:
    """Runs a scene (a file, or a shipped scene's name such as "fig3_speed") as
    ``gso run SCENE [--seed S] [--duration D] [--set K=V ...] --out OUT`` does, writing the
    same trace.csv and meta.json, and returns the run. Raises gso.Error for refused input, gso.DivergedError when
    the run diverges (its error.json is written)."""
    return open_run(_gso.run(scene, set, seed, duration, out))


def batch(
    scene: str,
    *,
    runs: int,
    out: str,
    seed0: int = 0,
    jobs: int = 0,
    set: Optional[Mapping[str, object]] = None,
) -> Batch:
    """Runs ``gso batch SCENE --runs N --seed0 S --jobs J --out OUT``; resumes as it does. runs, seed0 and jobs are
    ints (or numpy integers): a float is refused, even 2.0. Where the command line exits non-zero this raises: gso.Error
    when runs are being run by another gso process, gso.DivergedError when runs diverged (the tables are written;
    open_batch(out) reads them)."""
    _gso.batch(scene, runs, seed0, jobs, set, out)
    return open_batch(out)


def sweep(
    scene: str,
    *,
    grid: Mapping[str, Iterable[object]],
    runs: int,
    out: str,
    seed0: int = 0,
    jobs: int = 0,
    set: Optional[Mapping[str, object]] = None,
) -> Sweep:
    """Runs ``gso sweep SCENE --grid K=V1,V2 ... --runs N --out OUT``; the cells are the grid's product. Each grid
    value is one value (as set= takes it, then a plain number or word as --grid wants it): 'a,b' is refused, not
    split. Raises as batch() does for runs another process holds and for diverged runs."""
    _gso.sweep(scene, grid, runs, seed0, jobs, set, out)
    return open_sweep(out)

"""Pipelines (``dexwrench run``), the plugin list and hands."""
import json
import os

from . import _core
from ._results import RunResult, load_dataset, load_run


def _assignments(overrides):
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        # {"batch": 10, "hand.path": "..."} -> the CLI's --set batch=10 --set hand.path="..."
        return [f"{key}={json.dumps(value)}" for key, value in overrides.items()]
    return [str(item) for item in overrides]  # already "key=value" strings


def run(pipeline, overrides=None, quiet=True, base_dir=None):
    """Run a pipeline as ``dexwrench run`` does and return its result as numpy arrays.

    ``pipeline`` is a file name or a dict (the JSON of a pipeline file; its relative file
    names and "extends" resolve against ``base_dir``, default the working folder).
    ``overrides`` is a dict of ``--set`` assignments ({"size": "quick", "batch": 10}).
    Returns a RunResult (one run folder), a Dataset (several objects) or, for jobs that
    write something else (tables), a RunResult of that folder's JSON and .npy files.
    """
    assignments = _assignments(overrides)
    if isinstance(pipeline, dict):
        code, resolved = _core.run_pipeline("", json.dumps(pipeline), "pipeline", base_dir or ".",
                                            assignments, quiet)
    else:
        code, resolved = _core.run_pipeline(os.fspath(pipeline), "", "", "", assignments, quiet)
    resolved = json.loads(resolved)
    output = resolved.get("output")
    if not isinstance(output, str) or not os.path.isdir(output):
        return RunResult(None, {"pipeline": resolved}, {}, code)
    if os.path.exists(os.path.join(output, "objects.json")):
        result = load_dataset(output)
    elif os.path.exists(os.path.join(output, "summary.json")):
        result = load_run(output)
    else:
        import numpy as np
        summary, arrays = {"pipeline": resolved}, {}
        for name in sorted(os.listdir(output)):
            full = os.path.join(output, name)
            if name.endswith(".json"):
                with open(full) as f:
                    summary[name[:-5]] = json.load(f)
            elif name.endswith(".npy"):
                arrays[name[:-4]] = np.load(full)
        result = RunResult(output, summary, arrays)
    result.exit_code = code
    return result


def plugins(kind=None):
    """Every loaded plugin: dicts of name, kind, summary, library and keys (name, type,
    default, range, choices, doc); only those of ``kind`` ("contact", "energy", ...) if given."""
    found = _core.plugins()
    return [p for p in found if kind is None or p["kind"] == kind]


class Hand:
    """A hand (``hand.urdf``): ``Hand("hands/allegro/allegro.json")`` or a plugin block dict.

    ``forward(q)`` for q (D,) or (B, D) (root translation, quaternion w x y z, joints) gives
    ``link_frames`` (B, L, 4, 4), ``spheres`` (B, S, 3) (collision sphere centres; radii in
    ``sphere_radii``) and ``contacts`` (B, m, 3) of ``fingers`` (default: all), object frame.
    """

    def __init__(self, hand):
        block = hand if isinstance(hand, dict) else {"type": "hand.urdf", "path": os.fspath(hand)}
        self._hand = _core.Hand(json.dumps(block))

    def __getattr__(self, name):
        return getattr(self.__dict__["_hand"], name)

    def forward(self, q, fingers=None):
        return self._hand.forward(q, list(fingers or []))

    def __repr__(self):
        return f"Hand({self._hand.name!r}: {len(self._hand.dof_names)} joints, fingers {self._hand.finger_names})"

"""Results as numpy: GWS samples, run folders (summary.json + .npy) and dataset folders
(objects.json + one run folder per object)."""
import json
import os
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Gws:
    directions: np.ndarray
    points: np.ndarray
    epsilon: object  # float, or (B,) for a batch
    center: np.ndarray
    scale: object
    epsilon_support: object = None  # float, or (B,); only with gws(..., support=True)
    epsilon_t_support: object = None  # likewise, only with support=True and a tws


class RunResult:
    """A synthesis run folder: ``summary`` (dict), ``arrays`` (name -> numpy array, one per
    .npy file), and each array as an attribute (``result.poses``, ``result.epsilon``)."""

    def __init__(self, path, summary, arrays, exit_code=0):
        self.path = path
        self.summary = summary
        self.arrays = arrays
        self.exit_code = exit_code

    def __getattr__(self, name):
        arrays = self.__dict__.get("arrays", {})
        if name in arrays:
            return arrays[name]
        raise AttributeError(f"{self.__dict__.get('path', 'run')}: no array or attribute {name!r} "
                             f"(arrays: {', '.join(sorted(arrays))})")

    def __getitem__(self, name):
        return self.arrays[name]

    def __repr__(self):
        shapes = ", ".join(f"{k}{list(v.shape)}" for k, v in sorted(self.arrays.items()))
        return f"RunResult({self.path!r}: {shapes})"


class Dataset:
    """A folder of several objects' runs: ``objects`` (objects.json's list) and ``runs``
    (a RunResult per object, in that order); ``stacked(name)`` concatenates one array."""

    def __init__(self, path, objects, runs, exit_code=0):
        self.path = path
        self.objects = objects
        self.runs = runs
        self.exit_code = exit_code

    def __len__(self):
        return len(self.runs)

    def __getitem__(self, i):
        return self.runs[i]

    def stacked(self, name):
        return np.concatenate([r.arrays[name] for r in self.runs], axis=0)

    def __repr__(self):
        return f"Dataset({self.path!r}: {len(self.runs)} objects)"


def _read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except FileNotFoundError:
        raise FileNotFoundError(f"{path}: no such file") from None
    except json.JSONDecodeError as e:
        from . import Error
        raise Error(f"{path}: not valid JSON: {e}") from None


def load_run(path, mmap=False):
    """A run folder as a RunResult: summary.json and every .npy file."""
    summary = _read_json(os.path.join(path, "summary.json"))
    arrays = {}
    for name in sorted(os.listdir(path)):
        if name.endswith(".npy"):
            arrays[name[:-4]] = np.load(os.path.join(path, name), mmap_mode="r" if mmap else None)
    return RunResult(path, summary, arrays)


def load_dataset(path, mmap=False):
    """A dataset folder (objects.json and one run folder per object) as a Dataset."""
    doc = _read_json(os.path.join(path, "objects.json"))
    objects = doc["objects"] if isinstance(doc, dict) and "objects" in doc else doc
    if not isinstance(objects, list):
        from . import Error
        raise Error(f"{os.path.join(path, 'objects.json')}: expected a list of objects")
    runs = []
    for i, obj in enumerate(objects):
        folder = obj.get("folder") if isinstance(obj, dict) else None
        if not isinstance(folder, str):
            from . import Error
            raise Error(f"{os.path.join(path, 'objects.json')}: objects[{i}].folder: expected a folder name")
        runs.append(load_run(folder if os.path.isabs(folder) else os.path.join(path, folder), mmap))
    return Dataset(path, objects, runs)


def load(path, mmap=False):
    """A run folder or a dataset folder, whichever ``path`` is."""
    if os.path.exists(os.path.join(path, "objects.json")):
        return load_dataset(path, mmap)
    if os.path.exists(os.path.join(path, "summary.json")):
        return load_run(path, mmap)
    raise FileNotFoundError(f"{path}: neither a run folder (summary.json) nor a dataset folder (objects.json)")

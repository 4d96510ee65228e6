"""dexwrench from Python: the grasp wrench space estimator, the task energy, pipelines,
run folders and hands, on numpy arrays (and PyTorch tensors through ``dexwrench.autograd``).

    import dexwrench as dw
    g = dw.gws(points, normals, mu=0.5, samples=100000, delta=15)   # g.points (K, 6), g.epsilon
    result = dw.run("tasks/knob_turn.json", overrides={"size": "quick"})
    result.poses, result.epsilon                                     # numpy arrays

Errors in the input raise ``dexwrench.Error`` (a ValueError) with the messages of the CLI.
Long calls release the GIL. See docs/python.md.
"""
import os as _os

from . import _core
from ._core import Error, TaskEnergy, cuda_available, cuda_device, directions, epsilon, epsilon_t
from ._results import Gws, RunResult, Dataset, load_run, load_dataset, load
from ._pipelines import run, plugins, Hand

__version__ = _core.__version__


def _installed_plugin_dir():
    # PREFIX/lib/python3/dist-packages/dexwrench -> PREFIX/lib/dexwrench/plugins
    here = _os.path.dirname(_os.path.abspath(__file__))
    return _os.path.normpath(_os.path.join(here, "..", "..", "..", "dexwrench", "plugins"))


_core.load_plugins([_installed_plugin_dir()])


def gws(points, normals, mu, samples, delta, model="pcf", mu2=0.0, seed=0, normalize=True, backend="cpu",
        support=False, tws=None, gamma_deg=180.0):
    """Boundary samples of the grasp wrench space of contacts ``points``, ``normals``
    ((m, 3) or a batch (B, m, 3); object frame, inward unit normals).

    Returns a ``Gws``: ``directions`` (K, 6) float32 (shared by the batch), ``points``
    (K, 6) or (B, K, 6) float32 (in the normalized frame when ``normalize``), ``epsilon``,
    ``center`` (3,), ``scale`` (with a leading B axis for a batch). No copies: the arrays
    view the C++ buffers (the (K, 6) arrays are column-major views). ``epsilon`` is the paper's
    estimate (the smallest sampled |w|); with ``support=True`` also ``epsilon_support``, Eq. 3's
    epsilon by the support function refined from the samples (about 40 ms a case at K = 20,000;
    docs/gws.md), else None; with ``support=True`` and ``tws`` (the task wrench direction, 6
    numbers; ``gamma_deg`` the half-angle) also ``epsilon_t_support``, Eq. 3's epsilon_t likewise
    (``epsilon_t(points, directions, tws, gamma_deg)`` is the samples' value), else None.
    """
    out = _core.gws(points, normals, mu, samples, delta, model, mu2, seed, normalize, backend, support,
                    [] if tws is None else list(tws), gamma_deg)
    return Gws(**out)


if hasattr(_core, "exact_ray_length"):
    def exact_ray_length(points, normals, direction, mu, delta=0.0, model="pcf", mu2=0.0):
        """rho(t) = max{s : s t in W_g} for a unit direction t (6,), one case (m, 3)
        (NLopt; the frame is the one the contacts are given in)."""
        return _core.exact_ray_length(points, normals, list(direction), mu, delta, model, mu2)

__all__ = ["Error", "gws", "directions", "epsilon", "epsilon_t", "TaskEnergy", "run", "plugins", "Hand",
           "load", "load_run", "load_dataset", "RunResult", "Dataset", "Gws", "cuda_available", "cuda_device"]
if hasattr(_core, "exact_ray_length"):
    __all__.append("exact_ray_length")

"""aerolin - the aerolin runtime from Python (numpy and ctypes only): load a model, trim, linearise, modes, simulate.

    import aerolin
    m = aerolin.load("models/navion.aero")        # generated and compiled by `aerolin compile` (cached)
    t = m.trim("level", V=176)                      # TrimResult
    lin = m.linearize(trim=t)                       # Linearization: lin.A["q", "w"], lin.derivatives["M_w"]
    modes = lin.modes()                             # Modes: modes["phugoid"].wn, modes.eigenvalues
    sys = lin.to_scipy()                            # scipy.signal.StateSpace (scipy imported only then)

docs/python.md describes every call; the numbers are those of `aerolin linearize/trim/modes` with the
same arguments.
"""
import os

from . import _compile, _lib
from ._lib import AerolinError, CompileError, SimulationError, TrimError
from .model import Model
from .results import Linearization, Matrix, Mode, Modes, Names, TrimResult

__all__ = ["load", "Model", "Linearization", "TrimResult", "Modes", "Mode", "Matrix", "Names", "AerolinError",
           "CompileError", "TrimError", "SimulationError", "deg"]
__version__ = "0.1.0"


def deg(value):
    """Degrees to radians (model angles are in rad): m.trim("turn", V=176, bank=aerolin.deg(30))."""
    import math
    return value * math.pi / 180.0


def load(path, *, name=None, aerolin=None, runtime=None, no_cache=False):
    """Loads a model. path: a model file (.aero, or DAVE-ML .dml), generated and compiled with
    `aerolin compile` through the compiled-model cache; or a shared object (.so) that
    `aerolin compile -o FILE` wrote, whose descriptor is NAME_model (name defaults to the file's stem).
    aerolin: the aerolin executable (default $AEROLIN, the one installed with this module, then PATH);
    runtime: libaerolin_rt.so (default $AEROLIN_RT_LIBRARY, the installed one, then next to aerolin);
    no_cache: compile afresh (`--no-cache`). Raises CompileError with the command's message."""
    path = os.fspath(path)
    if path.endswith(".so") or ".so." in os.path.basename(path):
        obj, exe = _compile.load_object(path, name), _compile.find_command(aerolin)
    else:
        obj, exe = _compile.compile_model(path, aerolin, no_cache)
    return Model(obj, _lib.runtime(runtime, exe), exe, path)

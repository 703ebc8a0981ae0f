"""simulate.py - the nonlinear simulation (the runtime's aerolin_sim: SUNDIALS CVODE) and, beside it, the linear model's response, as `aerolin simulate` computes them.

The run starts from a linearisation's point (a trim, or a point with values set), adds the input signals to
its inputs and samples every state, output and input at a fixed step. With linear=True the linear model of
that point is stepped at the same samples with the exact zero-order-hold discretisation (aerolin_lsim), the
inputs' deviations held over each step and the point's own der(x) (zero at a trim) as a constant input, as
cli/simulate.c does, so both columns come out as the CLI writes them (NAME and NAME_linear).
"""
import ctypes as C
import math

import numpy as np

from . import _structs as S
from ._lib import OK, ERR_ARGUMENT, ERR_VALUE, AerolinError, SimulationError
from .results import Names

STOPS = ("done", "nonfinite", "limit", "table", "solver")  # aerolin_sim_stop
_SIGNAL_TABLE = 6  # AEROLIN_SIGNAL_TABLE
STAT_NAMES = ("steps", "rhs_evals", "jac_evals", "lin_setups", "newton_iters", "error_test_fails", "conv_fails",
              "restarts", "model_f_calls", "model_jac_calls")


class Simulation:
    """A time history: t (s); columns (Names, with units: t, the states, the outputs, the inputs, and with
    linear=True NAME_linear of every state and output; an output named like a state or input is y_NAME, as
    in the CLI's table); data (rows x columns, read-only); sim["q"] is a column; x, y, u (rows x nx, ny, nu)
    and x_linear, y_linear (or None); start (the Linearization it started from); stop ("done",
    "nonfinite", "limit", "table", "solver"), status, status_name, message, t_end; stats (what CVODE did:
    steps, rhs_evals, jac_evals, ...)."""

    def __init__(self, model, start, r, status, linear_x, linear_y):
        self.model, self.start = model, start
        rows, cols = r.rows, r.cols
        raw = np.ctypeslib.as_array(r.data, shape=(rows * cols,)).reshape((rows, cols), order="F").copy() \
            if rows > 0 else np.zeros((0, cols))
        names = [r.col_names[k].decode() for k in range(cols)]
        units = [r.col_units[k].decode() if r.col_units[k] else "" for k in range(cols)]
        nx, ny, nu = len(model.states), len(model.outputs), len(model.inputs)
        for i, name in enumerate(model.outputs):
            if name == "t" or name in model.states or name in model.inputs:
                names[r.col_output + i] = "y_" + name
        blocks = [raw]
        if linear_x is not None:
            names += [n + "_linear" for n in names[1:1 + nx + ny]]
            units += units[1:1 + nx + ny]
            blocks += [linear_x, linear_y]
        self.data = np.hstack(blocks) if len(blocks) > 1 else raw
        self.data.flags.writeable = False
        self.columns = Names(names, units)
        self.t = self.data[:, 0]
        self.x = self.data[:, r.col_state:r.col_state + nx]
        self.y = self.data[:, r.col_output:r.col_output + ny]
        self.u = self.data[:, r.col_input:r.col_input + nu]
        self.x_linear = self.data[:, cols:cols + nx] if linear_x is not None else None
        self.y_linear = self.data[:, cols + nx:cols + nx + ny] if linear_x is not None else None
        self.status = status
        self.status_name = model._rt.status_name(status)
        self.stop = STOPS[r.stop] if 0 <= r.stop < len(STOPS) else str(r.stop)
        self.message = r.message.decode() if r.message else ""
        self.t_end = r.t_end
        self.stats = {k: getattr(r, k) for k in STAT_NAMES}

    def __getitem__(self, name):
        try:
            return self.data[:, self.columns.index(name)]
        except ValueError:
            raise KeyError("no column %r (%s)" % (name, ", ".join(self.columns))) from None

    def __repr__(self):
        return "<aerolin.Simulation of %s: %d samples to t = %g s, %s>" % (self.model.name, len(self.t),
                                                                          self.t_end, self.stop)


def _limits(model, sim, limits):
    lib = model._lib
    for name, bounds in (limits or {}).items():
        lo, hi = bounds
        lo = -math.inf if lo is None else model._number(name, lo, True)
        hi = math.inf if hi is None else model._number(name, hi, True)
        if lib.aerolin_sim_set_limit(sim, name.encode(), lo, hi) != OK:
            raise model._rt.error(ERR_VALUE, lib.aerolin_sim_message(sim).decode())


def _inputs(model, sim, inputs):
    """Specs "de=doublet:amp=1deg,width=1" (the CLI's --input), {name: spec after '='}, or {name: (t, v)}
    sample arrays (linear between samples, the end values held)."""
    lib = model._lib
    items = inputs.items() if isinstance(inputs, dict) else ((None, s) for s in (inputs or ()))
    keep = []
    for name, spec in items:
        if isinstance(spec, str):
            text = spec if name is None else "%s=%s" % (name, spec)
            st = lib.aerolin_sim_add_input(sim, text.encode())
        else:
            t, v = (np.ascontiguousarray(a, dtype=float) for a in spec)
            if name not in model.inputs or t.ndim != 1 or t.shape != v.shape or len(t) < 1:
                raise model._rt.error(ERR_VALUE, "input %r: give an input name and two arrays t, value of one "
                                                 "length" % name)
            sig = S.aerolin_signal(kind=_SIGNAL_TABLE, input=model.inputs.index(name), nsamples=len(t),
                                   t=t.ctypes.data_as(S.c_double_p), value=v.ctypes.data_as(S.c_double_p))
            keep.append((t, v))
            st = lib.aerolin_sim_add_signal(sim, C.byref(sig))
        if st != OK:
            raise model._rt.error(st, lib.aerolin_sim_message(sim).decode())


def _linear(model, sim, start, t, dt):
    """The linear model's states and outputs at the samples t (cli/simulate.c's linear_run)."""
    lib = model._lib
    nx, nu, ny = len(model.states), len(model.inputs), len(model.outputs)
    nb = nu + nx
    B = np.zeros((nx, nb), order="F")
    B[:, :nu] = np.asarray(start.B)
    B[:, nu:] = np.eye(nx)
    D = np.zeros((max(ny, 1), nb), order="F")
    D[:ny, :nu] = np.asarray(start.D)
    A = np.asfortranarray(np.asarray(start.A))
    Cm = np.asfortranarray(np.asarray(start.C))
    ls = lib.aerolin_lsim_create(nx, nb, ny)
    if not ls:
        raise model._rt.error(-2, "out of memory")
    dp = lambda a: a.ctypes.data_as(S.c_double_p)
    try:
        st = lib.aerolin_lsim_discretize(ls, dp(A), dp(B), dp(Cm) if ny else None, dp(D) if ny else None, dt)
        if st != OK:
            raise model._rt.error(st, "the linear model could not be discretised at dt = %g s" % dt)
        lx, ly = np.zeros((len(t), nx)), np.zeros((len(t), ny))
        dx, nxt = np.zeros(nx), np.zeros(nx)
        du, dy = np.zeros(nb + 1), np.zeros(ny + 1)
        for k, tk in enumerate(t):
            lib.aerolin_sim_input_deviation(sim, tk, dp(du))
            du[nu:nu + nx] = start.xd
            st = lib.aerolin_lsim_step(ls, dp(dx), dp(du), dp(nxt), dp(dy) if ny else None)
            if st != OK:
                raise model._rt.error(st, "the linear model's step failed")
            lx[k] = start.x + dx
            ly[k] = start.y + dy[:ny]
            dx, nxt = nxt, dx
        return lx, ly
    finally:
        lib.aerolin_lsim_free(ls)


def simulate(model, start, duration, dt=0.01, inputs=None, limits=None, linear=False, rtol=None, atol=None,
             max_steps=None, max_step=None, check=True):
    """Runs the simulation from the Linearization start; see Model.simulate."""
    lib = model._lib
    if model._rt.missing:
        raise AerolinError("this runtime (%s) has no simulation: %s missing" % (model._rt.path,
                                                                                 ", ".join(model._rt.missing)))
    opts = S.aerolin_sim_options()
    lib.aerolin_sim_options_init(C.byref(opts))
    for key, value in (("duration", duration), ("dt", dt), ("rtol", rtol), ("atol", atol), ("max_step", max_step)):
        if value is not None:
            setattr(opts, key, model._number(key, value, False))
    if max_steps is not None:
        opts.max_steps = int(max_steps)
    if not opts.duration > 0 or not opts.dt > 0:
        raise model._rt.error(ERR_ARGUMENT, "duration and dt must be > 0 (seconds): %r, %r" % (duration, dt))
    with model._lock:
        sim = lib.aerolin_sim_create(model._workspace())
        if not sim:
            raise model._ws_error(-2)
        try:
            _inputs(model, sim, inputs)
            _limits(model, sim, limits)
            r = S.aerolin_sim_result()
            x0, u0, p = (np.ascontiguousarray(a) for a in (start.x, start.u, start.p))
            dp = lambda a: a.ctypes.data_as(S.c_double_p)
            st = lib.aerolin_sim_run(sim, dp(x0), dp(u0), dp(p), C.byref(opts), C.byref(r))
            if st != OK and r.rows == 0:
                raise model._rt.error(st, lib.aerolin_sim_message(sim).decode())
            lx = ly = None
            if linear:
                t = np.ctypeslib.as_array(r.data, shape=(r.rows,)).copy()
                lx, ly = _linear(model, sim, start, t, opts.dt)
            result = Simulation(model, start, r, st, lx, ly)
        finally:
            lib.aerolin_sim_free(sim)
    if st != OK and check:
        raise model._rt.error(st, result.message, lambda *a: _stopped(*a, result=result))
    return result


def _stopped(message, status, status_name, status_text, result):
    e = SimulationError(message, status, status_name, status_text)
    e.result = result
    return e

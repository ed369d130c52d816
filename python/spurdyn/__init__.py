"""spurdyn — nonlinear dynamics of a spur gear pair with backlash, multi-state
meshing and meshing impact, from Python: the C library libspurdyn through
ctypes (spurdyn/embed.h), results as dicts and numpy arrays.

    import spurdyn
    sets = {"model.omega": 1.1, "solver.periods": 100}
    run = spurdyn.simulate(sets)
    run.summary["period"], run.poincare[:, 0]       # x at every mesh period
    sw = spurdyn.sweep("model.omega", numpy.linspace(0.8, 1.6, 41), sets, impact="on", tle=True)
    spurdyn.lyapunov(sets)["exponents"]

`sets` is a dict of configuration keys ("section.key": value), exactly the
CLI's --set assignments (`spurdyn config --dump` lists every key);
`config` names an INI file read before them (the CLI's -c FILE). Values
may be numbers, booleans or strings. Every quantity is dimensionless unless
its key or column says otherwise (docs/MODEL.md); times are tau = omega_n t.

Errors raise InputError (also a ValueError) for a bad key, value or
argument, with the one-line message the CLI prints for the same input, or
NumericalError (also a RuntimeError) when a run fails part way; its
`partial` holds what was computed up to there. Calls release the GIL and
share no state, so threads may run them concurrently.

    br = spurdyn.continue_("model.omega", 0.5, 1.5, {"impact.hertz": "paper"}, start="sweep", period=1)
    br["value"][br["stable"] == 1], br["bifurcations"]["type"]
"""
import ctypes
import json

import numpy as np

from . import _lib

__all__ = ["Error", "InputError", "NumericalError", "Simulation", "info", "simulate", "sweep", "lyapunov",
           "continue_", "library_path", "__version__"]

__version__ = _lib.VERSION
library_path = _lib.path

_ERRLEN = 2048
# Numeric columns that hold counts or flags.
_INTEGER_COLUMNS = {"n", "period", "back_contact", "impact", "branch", "stable", "events", "child"}


class Error(Exception):
    """A failure the library reported; str() is its one-line message."""


class InputError(Error, ValueError):
    """Bad configuration key or value, or a bad argument: nothing ran."""


class NumericalError(Error, RuntimeError):
    """The run failed part way (e.g. an event storm); `partial` is the
    result up to there, of the type the call returns."""

    def __init__(self, message, partial=None):
        super().__init__(message)
        self.partial = partial


def _text(v):
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return repr(float(v))  # shortest text that reads back as the same double
    if isinstance(v, str):
        return v
    raise TypeError("spurdyn: configuration value %r: not a number, boolean or string" % (v,))


class _Config:
    """A C configuration (sd_config) for the duration of a with-block."""

    def __init__(self, sets, config):
        if sets is None:
            sets = {}
        if not hasattr(sets, "items"):
            raise TypeError("spurdyn: sets must be a dict of \"section.key\": value, not %s" % type(sets).__name__)
        items = []
        for k, v in sets.items():
            if not isinstance(k, str):
                raise TypeError("spurdyn: configuration key %r: not a string \"section.key\"" % (k,))
            items.append(("%s=%s" % (k, _text(v))).encode())
        arr = (_lib._s * max(len(items), 1))(*items)
        err = _buffer()
        path = None if config is None else str(config).encode()
        self.ptr = _lib.lib.sd_embed_config(path, arr, len(items), err, _ERRLEN)
        if not self.ptr:
            raise InputError(err.value.decode(errors="replace"))

    def __enter__(self):
        return self.ptr

    def __exit__(self, *exc):
        _lib.lib.sd_config_free(self.ptr)
        self.ptr = None


def _buffer():
    return ctypes.create_string_buffer(_ERRLEN)


def _column(r, t, j, nrows):
    ptr = _lib.lib.sd_embed_column(r, t, j)
    a = np.ctypeslib.as_array(ptr, (nrows,)).copy() if nrows else np.empty(0)
    levels = _lib.lib.sd_embed_column_levels(r, t, j)
    name = _lib.lib.sd_embed_column_name(r, t, j).decode()
    if levels is not None:
        return np.array(levels.decode().split("|"))[a.astype(np.intp)]
    if name in _INTEGER_COLUMNS:
        return a.astype(np.int64)
    return a


def _convert(r):
    """(JSON as a dict, {table: {column: array}}) of an sd_embed_result."""
    doc = json.loads(_lib.lib.sd_embed_json(r).decode())
    tables = {}
    for t in range(_lib.lib.sd_embed_ntables(r)):
        nrows = _lib.lib.sd_embed_table_rows(r, t)
        cols = {}
        for j in range(_lib.lib.sd_embed_table_ncols(r, t)):
            cols[_lib.lib.sd_embed_column_name(r, t, j).decode()] = _column(r, t, j, nrows)
        tables[_lib.lib.sd_embed_table_name(r, t).decode()] = cols
    return doc, tables


def _call(fn, make, *args):
    """Runs an entry point of embed.h; make(doc, tables) builds the value
    returned (and a NumericalError's partial)."""
    out = ctypes.c_void_p()
    err = _buffer()
    rc = fn(*args, ctypes.byref(out), err, _ERRLEN)
    msg = err.value.decode(errors="replace")
    try:
        value = make(*_convert(out)) if out.value else None
    finally:
        if out.value:
            _lib.lib.sd_embed_result_free(out)
    if rc == _lib.OK:
        return value
    if rc == _lib.ERR_INPUT:
        raise InputError(msg)
    if rc == _lib.ERR_NUMERICAL:
        raise NumericalError(msg, value)
    raise MemoryError("spurdyn: " + msg)


class Simulation:
    """One run of `spurdyn simulate`, in memory.

    summary     dict: summary.json (period, extremes, time fractions, event
                counts, scales, solver counts, "complete", "config", ...)
    poincare    (n, 2) array of (x, v) at every mesh period (poincare.csv)
    sections    dict of poincare.csv's columns: n, tau, x, v
    timeseries  dict of timeseries.csv's columns: tau, x, v, F, state
                (names: drive_single, ...), impact (0/1); empty arrays when
                output.samples_per_period = 0
    events      dict of events.csv's columns: tau, kind (names), x_before,
                v_before, x_after, v_after, F_impact (the Hertz peak of a
                boundary impact, dimensionless; 0 at other events)
    spectrum    dict of spectrum.csv's columns (order, amp_x, amp_F), or
                None when output.spectrum_periods = 0
    """

    def __init__(self, summary, tables):
        self.summary = summary
        self.sections = tables["poincare"]
        self.poincare = np.column_stack([self.sections["x"], self.sections["v"]])
        empty = {k: np.empty(0) for k in ("tau", "x", "v", "F", "state", "impact")}
        self.timeseries = tables.get("timeseries", empty)
        self.events = tables["events"]
        self.spectrum = tables.get("spectrum")

    @property
    def complete(self):
        return bool(self.summary.get("complete"))

    def __repr__(self):
        return "<spurdyn.Simulation period %s, %d Poincare points%s>" % (
            self.summary.get("period"), len(self.poincare), "" if self.complete else ", INCOMPLETE")


def info(sets=None, config=None):
    """`spurdyn info --json` as a dict: geometry [m], mesh stiffness [N/m],
    physical scales and the torque-ratio quantities, plus "version" and
    "config" (the effective configuration as INI text)."""
    with _Config(sets, config) as c:
        return _call(_lib.lib.sd_embed_info, lambda doc, tables: doc, c)


def simulate(sets=None, config=None):
    """`spurdyn simulate` in memory: a Simulation (see there)."""
    with _Config(sets, config) as c:
        return _call(_lib.lib.sd_embed_simulate, Simulation, c)


def _impact_text(impact):
    if impact is None:
        return None
    if isinstance(impact, (bool, np.bool_)):
        return b"on" if impact else b"off"
    return str(impact).encode()


def sweep(param, values, sets=None, impact=None, tle=False, direction="up", threads=0, config=None,
          points_only=False):
    """`spurdyn sweep` in memory: param (a real-valued "section.key") over
    values, which must be the CLI's evenly spaced grid (numpy.linspace(A, B,
    N)): each value starts from the previous one's final state.

    impact: None (as configured), "on"/True, "off"/False or "both";
    direction: "up", "down" or "both"; tle: also the top Lyapunov exponent
    per value; threads: 0 = all cores (the result does not depend on it);
    points_only: the bifurcation diagram alone (`--points-only`): no uniform
    samples, so x_min, x_max, x_rms and F_max are NaN, everything else the
    same bit for bit, at about 1/6 less work on an impact-free closed form.

    Returns a dict of arrays, one entry per row (value, direction, impact)
    with sweep.csv's columns (value, direction, impact, period, tle, x_min,
    x_max, x_rms, F_max, disengaged_fraction, back_contact, tle_error,
    motion; tle NaN without tle) plus x_end, v_end (the final state), and
    "bifurcation": a dict of bifurcation.csv's columns (value, direction,
    impact, x, v), every recorded Poincare point.
    """
    vals = np.ascontiguousarray(np.asarray(values, dtype=float).ravel())
    cvals = vals.ctypes.data_as(ctypes.POINTER(ctypes.c_double))

    def make(doc, tables):
        out = dict(tables["rows"])
        out["bifurcation"] = tables["bifurcation"]
        return out

    with _Config(sets, config) as c:
        return _call(_lib.lib.sd_embed_sweep, make, c, str(param).encode(), cvals, vals.size,
                     None if direction is None else str(direction).encode(), _impact_text(impact),
                     (1 if tle else 0) | (2 if points_only else 0), int(threads))


def lyapunov(sets=None, method="variational", nexp=2, config=None):
    """Lyapunov exponents of the steady state the simulation of `sets`
    reaches (solver.transient + solver.periods mesh periods from initial.x,
    initial.v), over solver.periods more mesh periods from its final state.

    method: "variational" (tangent equations with saltation matrices; nexp
    1 or 2) or "two-trajectory" (nexp 1). With nexp=1 the variational top
    exponent is the TLE `spurdyn sweep --tle` reports for this
    configuration at its first value.

    Returns a dict: "exponents" (array, descending, per unit of tau),
    "top_error" (standard error of the top one), "exponent_sum" (nexp=2,
    else None), "events", "time" (averaging window in tau), "start" (the
    state (x, v) the estimate starts from), "method", "config".
    """
    def make(doc, tables):
        doc["exponents"] = np.array(doc["exponents"], dtype=float)
        doc["start"] = np.array(doc["start"], dtype=float)
        return doc

    with _Config(sets, config) as c:
        return _call(_lib.lib.sd_embed_lyapunov, make, c, None if method is None else str(method).encode(),
                     int(nexp))


def continue_(param, a, b, sets=None, period=1, start=None, pd_depth=3, ds=None, max_points=None, tol=None,
              sweep_points=None, config=None):
    """`spurdyn continue` in memory (the name avoids the keyword): periodic
    orbits of the configured pair followed in param (a real-valued
    "section.key") from a toward b by pseudo-arclength continuation, with
    Floquet multipliers and every bifurcation located.

    start: None (Newton from the end of a simulation at a, as the CLI
    without --start), (x, v) (Newton from that state at a, --start X,V) or
    "sweep" (every attractor a coarse up sweep of sweep_points values meets,
    --start-sweep; then period, when not None, keeps only the sweep's
    period-`period` attractors, as --period N with --start-sweep).
    pd_depth: period-doubling branch switches followed; ds, max_points, tol:
    the CLI's --ds, --max-points, --tol (None: its defaults).

    Returns a dict of arrays with branch.csv's columns (branch, value,
    period, x, v, stable, mu_max_abs, x_min, x_max, mu1_re, mu1_im, mu2_re,
    mu2_im, events, approach, residual), "bifurcations": a dict of
    bifurcations.csv's columns (type: "fold", "period-doubling",
    "neimark-sacker", "grazing" or "event-change"; value, period, x, v,
    mu_re, mu_im, branch, bracket, child), and "args" (the equivalent CLI
    arguments), "complete", "fault". A branch that ended on a numerical
    failure raises NumericalError with the result as .partial (the CLI's
    exit 3).
    """
    x = v = float("nan")
    filt = 0
    if start is None:
        mode = b"simulation"
    elif isinstance(start, str):
        mode = start.encode()
        filt = int(period is not None)
    else:
        x, v = (float(s) for s in start)
        mode = b"state"
    per = 1 if period is None else int(period)

    def make(doc, tables):
        out = dict(tables["branch"])
        out["bifurcations"] = tables["bifurcations"]
        for k in ("args", "complete", "fault", "config"):
            out[k] = doc[k]
        return out

    with _Config(sets, config) as c:
        return _call(_lib.lib.sd_embed_continue, make, c, str(param).encode(), float(a), float(b), per, mode, x, v,
                     0 if sweep_points is None else int(sweep_points), filt, int(pd_depth),
                     0.0 if ds is None else float(ds), 0 if max_points is None else int(max_points),
                     0.0 if tol is None else float(tol))

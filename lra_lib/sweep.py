r"""Sweeps: any parameters as the dimensions of a labelled N-D dataset.

:func:`sweep` evaluates a network over a grid: each dimension is a field of
:class:`~lra_lib.parameters.LRAParameters` (``zeta``, ``m2``, ``n_contact``,
...), or the drive's ``frequency`` [Hz], or its ``ratio`` to the LRA's
``f_n``. The result is an :class:`xarray.Dataset` whose dimensions are named
after them, with a variable per quantity, each with ``units`` and
``long_name`` attributes:

``<flow>_power`` [W] (steady state) or ``<flow>_energy`` [J] (time domain)
    Every flow of the network's system (:mod:`lra_lib.network`).
``<signal>_amplitude``
    The amplitudes of each body's displacement, the stroke, the actuator's
    force, the coil's current and voltage, and the housing's acceleration
    (a datasheet's figure, on a jig): the phasor's magnitude, or in the time
    domain sqrt(2) times its RMS about the window's mean.
``ee``, ``eo_displacement``, ... (:data:`lra_lib.metrics.FIGURES`)
    The figures of merit the network defines.
``peak_stroke``, ``exceeds_stroke_limit``
    The stroke's peak (in the time domain over the analysis window: the
    steady vibration, start-up left out) and whether it exceeds the
    actuator's limit.
``residual``, ``relative_residual`` (and ``stored_change``, ``leak_percent``)
    The declared balance's residual and, in the time domain, the draft's leak.

Three methods: ``"steady"`` (the periodic steady state of a sine,
:mod:`lra_lib.steady`, elementwise over the whole grid), ``"exact"`` and
``"trapezoid"`` (a simulation from rest for ``cycles`` cycles of the base
``f_n``, and the ledger of its final ``window``, :mod:`lra_lib.ledger`).
The time-domain methods simulate a block of grid points at once without
forming the window's states (:func:`lra_lib.moments.window_moments`); only
distinct systems and distinct drives are built, because the parameters stay
in broadcast (open-mesh) shapes.

A sweep is evaluated in blocks, as a Dask array whose tasks each evaluate
one block of the grid (all its variables at once): on this machine's cores
by default, or on a Dask distributed cluster (``scheduler=``). The memory it
needs is estimated before anything runs; the blocks are sized to the limit,
and ``compute=False`` returns the dataset unevaluated, so that a grid larger
than memory can be reduced, or written to netCDF block by block. Besides
grids, a *sample* (:func:`lra_lib.grids.sample`) is one dimension,
``sample``, with the sampled parameters as coordinates along it; ``network``
and ``actuator`` dimensions join one sweep per name.

:func:`draft_study` is the draft's 10 x 10 study, in either of its two
experiments (erratum 11): ``"drive"`` (the text: the drive frequency swept
at a fixed f_n) and ``"natural"`` (Listing 1: f_n swept at a fixed drive).
"""

from __future__ import annotations

import itertools
import os
import warnings

import numpy as np
import xarray as xr

from . import metrics
from .checks import (DEFAULT_MEMORY_LIMIT, AccuracyWarning, check_contractive, check_memory,
                     check_sampling)
from .drives import DRIVES, make_drive, time_grid
from .ledger import METHODS as LEDGER_METHODS, ledger_from_moments, window_start
from .moments import window_moments
from .networks import NETWORKS, build
from .parameters import LRAParameters
from .simulate import discretize
from .steady import steady_state

__all__ = ["SWEEP_METHODS", "EXPERIMENTS", "DRIVE_DIMENSIONS", "sweep", "draft_study",
           "progress_callback", "sweep_blocks"]

SWEEP_METHODS = LEDGER_METHODS + ("steady",)
#: Grid points evaluated at once by the steady method (a block of the sweep).
STEADY_CHUNK = 2**16
EXPERIMENTS = ("drive", "natural")
#: How long to wait for a distributed scheduler to answer.
CONNECT_TIMEOUT = "10s"
#: Dimensions that are not parameters: name -> (long name, unit).
DRIVE_DIMENSIONS = {"frequency": ("drive frequency", "Hz"),
                    "ratio": ("drive frequency / f_n", "-"),
                    "amplitude": ("drive amplitude", "N, A or V")}


def _attrs(name, system, method):
    """``long_name`` and ``units`` of an output variable."""
    for suffix, unit, text in (("_power", "W", "mean power of"),
                               ("_energy", "J", "energy over the window of")):
        if name.endswith(suffix) and name[:-len(suffix)] in system.flows:
            return {"long_name": f"{text} {name[:-len(suffix)]}", "units": unit}
    if name.endswith("_amplitude") and name[:-10] in system.signals:
        return {"long_name": f"amplitude of {name[:-10]}",
                "units": system.signal_units[name[:-10]]}
    if name in metrics.FIGURES:
        text, unit = metrics.FIGURES[name]
        return {"long_name": text, "units": unit}
    table = {
        "peak_stroke": ("peak stroke |x_moving - x_housing|", "m"),
        "exceeds_stroke_limit": ("peak stroke above the actuator's limit", "1"),
        "residual": ("residual of the energy balance", "W" if method == "steady" else "J"),
        "relative_residual": ("|residual| / sources", "-"),
        "stored_change": ("change of stored energy over the window", "J"),
        "leak_percent": ("the draft's leak 100 (sources - losses) / sources", "%"),
    }
    text, unit = table[name]
    return {"long_name": text, "units": unit}


def _reported_signals(system):
    """The signals whose amplitudes a sweep reports (velocities follow from them)."""
    housing = "a_" + system.roles["housing"]
    return [k for k in system.signals
            if k.startswith("x_") or k in ("stroke", "force", "current", "voltage", housing)]


def _steady_values(system, frequency, amplitude):
    s = steady_state(system, frequency, amplitude)
    out = {f"{k}_power": v for k, v in s.flows.items()}
    out.update({f"{k}_amplitude": s.amplitude(k) for k in _reported_signals(system)})
    out.update(metrics.figures(s))
    out["peak_stroke"] = s.amplitudes["stroke"]
    out["residual"] = s.residual
    out["relative_residual"] = np.abs(s.residual) / np.abs(s.source_total)
    return out


def _time_values(system, frequency, waveform, amplitude, t, start, method):
    dt = float(t[1] - t[0])
    f = np.asarray(frequency)
    if waveform == "sine":
        check_sampling(f, dt, "the sweep's sine")       # once, for the highest frequency
    u = np.empty(f.shape + t.shape)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AccuracyWarning)   # said once above
        for idx in np.ndindex(f.shape):
            u[idx] = make_drive(waveform, t, float(f[idx]), amplitude)
    phi, g0, g1 = discretize(system.a, system.b, dt)
    check_contractive(phi, system, dt)
    mom = window_moments(phi, g0, g1, u, start, dt,
                         peak_weights=system.signal_vectors(["stroke"]))
    led = ledger_from_moments(system, mom, method, peak_signals=("stroke",))
    out = {f"{k}_energy": v for k, v in led.flows.items()}
    out.update({f"{k}_amplitude": led.amplitudes[k] for k in _reported_signals(system)})
    out.update(metrics.figures(led))
    out["peak_stroke"] = led.peaks["stroke"]
    out["stored_change"] = led.stored_change
    out["residual"] = led.residual
    out["relative_residual"] = led.relative_residual
    out["leak_percent"] = led.leak_percent
    return out


def _validated_columns(grid, sample):
    """The sweep's axes: (dimension, {column: 1-D values}) in order."""
    axes = []
    if sample:
        columns = {}
        n = None
        for name, vals in dict(sample).items():
            _check_name(name)
            arr = _values(name, vals)
            if n is not None and arr.size != n:
                raise ValueError(f"the sample's columns differ in length ({name}: {arr.size}, "
                                 f"others: {n})")
            n = arr.size
            columns[name] = arr
        if not columns:
            raise ValueError("a sample needs at least one parameter")
        axes.append(("sample", columns))
    for name, vals in dict(grid or {}).items():
        _check_name(name)
        if sample and name in axes[0][1]:
            raise ValueError(f"{name} is both sampled and a grid dimension")
        axes.append((name, {name: _values(name, vals)}))
    if not axes:
        raise ValueError("a sweep needs at least one dimension")
    names = [c for _, cols in axes for c in cols]
    if "frequency" in names and "ratio" in names:
        raise ValueError("sweep the drive's frequency or its ratio to f_n, not both")
    return axes


def _check_name(name):
    known = set(LRAParameters.field_names()) | set(DRIVE_DIMENSIONS)
    if name not in known:
        raise ValueError(f"cannot sweep {name!r}; dimensions are the parameters "
                         f"({', '.join(LRAParameters.field_names())}), "
                         f"{', '.join(DRIVE_DIMENSIONS)}, and network and actuator")


def _values(name, vals):
    arr = np.atleast_1d(np.asarray(vals, dtype=float))
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name}: the values must be a non-empty 1-D list")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: the values must be finite")
    if name == "amplitude" and not np.all(arr > 0):
        raise ValueError(f"amplitude: the values must be > 0, got {arr.min():g}")
    return arr


def _mesh(axes):
    """Every column shaped to broadcast along its own axis."""
    nd = len(axes)
    return {c: v.reshape((1,) * k + (-1,) + (1,) * (nd - k - 1))
            for k, (_, cols) in enumerate(axes) for c, v in cols.items()}


def _scale(name, value, amplitude):
    """A variable at amplitude 1 scaled to ``amplitude``: the model is linear."""
    if name.endswith(("_power", "_energy")) or name in ("residual", "stored_change"):
        return value * amplitude**2
    if name.endswith("_amplitude") or name == "peak_stroke":
        return value * amplitude
    return value


def _chunks(shape, per_chunk):
    """Chunk sizes per axis: whole trailing axes, the leading ones split."""
    chunks, room = [], max(1, int(per_chunk))
    for n in reversed(shape):
        size = max(1, min(n, room))
        chunks.append(size)
        room = max(1, room // n)
    return tuple(tuple(min(c, n - lo) for lo in range(0, n, c))
                 for c, n in zip(reversed(chunks), shape))


def progress_callback(total: int, report, prefix: str = "lra-sweep-"):
    """A Dask callback that reports finished sweep blocks as ``report(done, total)``.

    For the local (threaded) scheduler: use it as a context manager around a
    computation, e.g. writing an unevaluated sweep to netCDF.
    """
    import dask.callbacks

    done = [0]

    class Blocks(dask.callbacks.Callback):
        def _posttask(self, key, result, dsk, state, worker_id):
            if isinstance(key, tuple) and key and str(key[0]).startswith(prefix):
                done[0] += 1
                report(done[0], total)

    return Blocks()


def sweep_blocks(ds) -> int:
    """The number of sweep blocks an unevaluated dataset will compute (0 if evaluated)."""
    if not any(v.chunks for v in ds.data_vars.values()):
        return 0
    return sum(1 for k in dict(ds.__dask_graph__())
               if isinstance(k, tuple) and str(k[0]).startswith("lra-sweep-"))


class _Evaluator:
    """One block of a sweep: its points evaluated, all variables stacked on a first axis.

    Picklable, so that a distributed cluster's workers can run it.
    """

    def __init__(self, axes, chunks, params, network, drive, method, waveform, frequency,
                 ratio, amplitude, time, names=None):
        self.axes, self.chunks = axes, chunks
        self.mesh = _mesh(axes)
        self.params, self.network, self.drive = params, network, drive
        self.method, self.waveform = method, waveform
        self.frequency, self.ratio, self.amplitude = frequency, ratio, amplitude
        self.time = time                     # (t, start, rows_per_batch) or None
        self.names = names

    def part(self, index):
        """The block's columns, each in its broadcast shape."""
        bounds = [sum(c[:i]) for c, i in zip(self.chunks, index)]
        slices = tuple(slice(lo, lo + c[i]) for lo, c, i in zip(bounds, self.chunks, index))
        out = {}
        for name, values in self.mesh.items():
            sl = tuple(s if values.shape[k] > 1 else slice(None) for k, s in enumerate(slices))
            out[name] = values[sl]
        shape = tuple(c[i] for c, i in zip(self.chunks, index))
        return out, shape

    def evaluate(self, part):
        swept = {k: v for k, v in part.items() if k not in DRIVE_DIMENSIONS}
        batch = self.params.batch(**swept) if swept else self.params
        system = build(self.network, batch, self.drive).system()
        if "frequency" in part:
            f = part["frequency"]
        elif self.frequency is not None:
            f = np.asarray(float(self.frequency))
        else:
            f = np.asarray(batch.f_n) * part.get("ratio", 1.0 if self.ratio is None
                                                  else self.ratio)
        if self.method == "steady":
            values = _steady_values(system, f, 1.0)
        else:
            t, start, _ = self.time
            values = _time_values(system, f, self.waveform, 1.0, t, start, self.method)
        amplitude = part.get("amplitude", self.amplitude)
        values = {k: _scale(k, v, amplitude) for k, v in values.items()}
        limit = part.get("stroke_limit", self.params.stroke_limit)
        values["exceeds_stroke_limit"] = (values["peak_stroke"] > limit).astype(float)
        return values

    def __call__(self, index):
        part, shape = self.part(index)
        if self.method == "steady":
            pieces = [(slice(None), part)]
        else:
            rows = self.time[2]
            pieces = []
            for lo in range(0, shape[0], rows):
                sl = slice(lo, min(lo + rows, shape[0]))
                pieces.append((sl, {k: (v[sl] if v.shape[0] > 1 else v)
                                    for k, v in part.items()}))
        out = np.empty((len(self.names),) + shape)
        for sl, piece in pieces:
            values = self.evaluate(piece)
            for k, name in enumerate(self.names):
                target = out[k][sl]
                target[...] = values[name]
                if name not in metrics.FIGURES and not np.all(np.isfinite(target)):
                    raise ValueError(f"the sweep's {name} is not finite in double precision "
                                     f"at some points: a swept value is too extreme")
        return out


def _client(scheduler):
    import distributed

    if isinstance(scheduler, distributed.Client):
        return scheduler, False
    try:
        return distributed.Client(scheduler, timeout=CONNECT_TIMEOUT, set_as_default=False), True
    except (OSError, TimeoutError, ValueError) as exc:
        raise ValueError(f"cannot reach the Dask scheduler at {scheduler!r}: {exc}") from None


def _compute(arr, name, n_blocks, scheduler, workers, progress):
    """The array's values, computed locally (threads) or on a distributed cluster."""
    if scheduler is None:
        if progress is None:
            return arr.compute(scheduler="threads", num_workers=workers, optimize_graph=False)
        with progress_callback(n_blocks, progress, prefix=name):
            return arr.compute(scheduler="threads", num_workers=workers, optimize_graph=False)
    import distributed

    client, owned = _client(scheduler)
    try:
        persisted = client.persist(arr)
        futures = distributed.futures_of(persisted)
        for done, _ in enumerate(distributed.as_completed(futures), 1):
            if progress is not None:
                progress(done, len(futures))
        return client.compute(persisted).result()
    finally:
        if owned:
            client.close()


def sweep(grid=None, params: LRAParameters | None = None, network: str = "draft",
          drive: str = "force", amplitude: float = 1.0, method: str = "steady",
          waveform: str = "sine", frequency: float | None = None, ratio: float | None = None,
          cycles: float = 400, dt: float = 1.0e-4, window: float = 0.25,
          rows_per_batch: int = 10, progress=None, memory_limit: float | None = None, *,
          sample=None, variables=None, chunk_points: int | None = None, scheduler=None,
          compute: bool = True, workers: int | None = None) -> xr.Dataset:
    """Evaluate a network over a grid (or a sample) of parameters and drives.

    Parameters
    ----------
    grid : dict of str -> array_like, optional
        Dimension name -> values, in order: fields of ``params``,
        ``"frequency"`` [Hz] or ``"ratio"`` (frequency / f_n),
        ``"amplitude"`` (the drive's, in its unit), and ``"network"`` or
        ``"actuator"`` (names, :data:`lra_lib.networks.NETWORKS`,
        :data:`lra_lib.actuators.ACTUATORS`). :func:`lra_lib.grids.parse_values`
        reads them from text.
    params : LRAParameters, optional
        The values of everything not swept; the draft's by default.
    network : str
        A shipped network, unless ``network`` is a dimension.
    drive : str
        ``"force"``, ``"current"`` or ``"voltage"``.
    amplitude : float
        The drive's amplitude, in its unit (N, A or V).
    method : str
        ``"steady"``, ``"exact"`` or ``"trapezoid"``.
    waveform : str
        ``"sine"`` or ``"pulse"`` (Listing 1's pulse train; time domain only).
    frequency, ratio : float, optional
        The drive frequency [Hz] or its ratio to f_n, when neither is a
        dimension; ``ratio=1`` by default.
    cycles, dt, window : float
        Time domain: run length in cycles of the base ``params.f_n`` [-],
        time step [s], and the final fraction of the run the ledger covers [-].
    rows_per_batch : int
        Time domain: values of the first dimension simulated at once.
    progress : callable, optional
        Called as ``progress(done, total)`` as blocks of the sweep finish.
    memory_limit : float, optional
        Most bytes the sweep may hold at once
        (:data:`lra_lib.checks.DEFAULT_MEMORY_LIMIT` by default): the computed
        result, and the blocks being evaluated. Checked before anything runs;
        the blocks are made small enough for it.
    sample : dict of str -> array_like, optional
        Points to evaluate, one per row (:func:`lra_lib.grids.sample`): the
        first dimension, ``sample``, with each sampled parameter as a
        coordinate along it. The grid's dimensions follow it.
    variables : sequence of str, optional
        The variables to return; all by default.
    chunk_points : int, optional
        Grid points per block (steady state); about 65 000 by default, fewer
        if the memory limit needs it.
    scheduler : str or distributed.Client, optional
        A Dask distributed scheduler's address (or a client): the blocks
        run on that cluster. By default on this machine's cores (threads).
    compute : bool
        ``False`` returns the dataset unevaluated, backed by Dask arrays, so
        that a sweep larger than memory can be reduced or written to netCDF
        block by block (:func:`lra_lib.io.save_dataset`).
    workers : int, optional
        Threads of the local scheduler; all cores by default.

    Returns
    -------
    xarray.Dataset
        Dimensions named after the swept names (``sample`` first for a
        sample), coordinates with ``units`` and ``long_name``, a variable
        per quantity (``units``, ``long_name``).

    Raises
    ------
    ValueError
        For an unknown dimension, network, actuator, drive, method, waveform
        or variable, a bad value, a pulse drive with the steady method, a
        result that would not fit in the memory limit (the message says how
        to stream it), an unreachable scheduler, or results that are not
        finite (the message names the first). Points where a ratio is
        undefined (a lossless system's ee) are NaN, with an
        :class:`~lra_lib.checks.AccuracyWarning`.
    """
    params = LRAParameters() if params is None else params
    grid = dict(grid or {})
    categories = [(k, grid.pop(k)) for k in list(grid) if k in ("network", "actuator")]
    common = dict(drive=drive, amplitude=amplitude, method=method, waveform=waveform,
                  frequency=frequency, ratio=ratio, cycles=cycles, dt=dt, window=window,
                  rows_per_batch=rows_per_batch, progress=progress,
                  memory_limit=memory_limit, sample=sample, variables=variables,
                  chunk_points=chunk_points, scheduler=scheduler, compute=compute,
                  workers=workers)
    if categories:
        return _categorical(categories, grid, params, network, common)
    return _numeric(grid, params, network, **common)


def _categorical(categories, grid, params, network, common):
    """One sweep per name of the first categorical dimension, joined along it."""
    from .actuators import ACTUATORS, actuator

    (dim, names), rest = categories[0], dict(categories[1:])
    names = [names] if isinstance(names, str) else list(names)
    known = NETWORKS if dim == "network" else ACTUATORS
    for n in names:
        if n not in known:
            raise ValueError(f"{dim} must be one of {', '.join(known)}, got {n!r}")
    if len(set(names)) != len(names):
        raise ValueError(f"{dim}: repeated names")
    parts = []
    for n in names:
        p, net = (params, n) if dim == "network" else (actuator(n, params), network)
        parts.append(sweep({**rest, **grid}, p, net, **common))
    every = list(dict.fromkeys(v for part in parts for v in part.data_vars))
    filled = []
    for part in parts:
        for v in every:
            if v not in part:
                like = next(q[v] for q in parts if v in q)
                part[v] = xr.full_like(part[every[0]], np.nan, dtype=float).assign_attrs(
                    like.attrs)
        filled.append(part[every])
    index = xr.DataArray(names, dims=dim, attrs={
        "long_name": "network" if dim == "network" else "actuator preset", "units": "-"})
    out = xr.concat(filled, dim=index, combine_attrs="drop_conflicts")
    out.attrs[dim] = ", ".join(names)
    return out.transpose(dim, ...)


def _numeric(grid, params, network, drive, amplitude, method, waveform, frequency, ratio,
             cycles, dt, window, rows_per_batch, progress, memory_limit, sample, variables,
             chunk_points, scheduler, compute, workers):
    axes = _validated_columns(grid, sample)
    if network not in NETWORKS:
        raise ValueError(f"network must be one of {', '.join(NETWORKS)}, got {network!r}")
    if method not in SWEEP_METHODS:
        raise ValueError(f"method must be one of {', '.join(SWEEP_METHODS)}, got {method!r}")
    if waveform not in DRIVES:
        raise ValueError(f"waveform must be one of {', '.join(DRIVES)}, got {waveform!r}")
    if method == "steady" and waveform != "sine":
        raise ValueError("method 'steady' needs the sine waveform (a steady state of one "
                         "frequency)")
    if not (np.isfinite(amplitude) and amplitude > 0):
        raise ValueError(f"amplitude must be finite and > 0, got {amplitude!r}")
    if frequency is not None and ratio is not None:
        raise ValueError("give the drive's frequency or its ratio, not both")
    columns = {c for _, cols in axes for c in cols}
    if ({"frequency", "ratio"} & columns) and (frequency is not None or ratio is not None):
        raise ValueError("the drive's frequency is a dimension; do not also give it")
    if isinstance(rows_per_batch, bool) or not isinstance(rows_per_batch, (int, np.integer)) \
            or rows_per_batch < 1:
        raise ValueError(f"rows_per_batch must be an integer >= 1, got {rows_per_batch!r}")
    if chunk_points is not None and (isinstance(chunk_points, bool) or not isinstance(
            chunk_points, (int, np.integer)) or chunk_points < 1):
        raise ValueError(f"chunk_points must be an integer >= 1, got {chunk_points!r}")
    if workers is not None and (isinstance(workers, bool) or not isinstance(
            workers, (int, np.integer)) or workers < 1):
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    # every swept value valid, before anything runs (the batch checks each field)
    swept = {c: v for c, v in _mesh(axes).items() if c not in DRIVE_DIMENSIONS}
    if swept:
        params.batch(**swept)
    time = None
    if method != "steady":
        if not (np.isfinite(cycles) and cycles > 0):
            raise ValueError(f"cycles must be finite and > 0, got {cycles!r}")
        t = time_grid(cycles / params.f_n, dt)
        time = (t, window_start(len(t), window), int(rows_per_batch))
    shape = tuple(len(next(iter(cols.values()))) for _, cols in axes)
    dims = tuple(d for d, _ in axes)
    points = int(np.prod(shape))

    # the variables, from one point
    first = {c: v[(0,) * v.ndim].reshape((1,) * v.ndim) for c, v in _mesh(axes).items()}
    probe_eval = _Evaluator(axes, tuple((1,) for _ in shape), params, network, drive, method,
                            waveform, frequency, ratio, amplitude, time)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AccuracyWarning)
        probe = probe_eval.evaluate(first)
    names = list(probe)
    if variables is not None:
        variables = [variables] if isinstance(variables, str) else list(variables)
        unknown = [v for v in variables if v not in probe]
        if unknown:
            raise ValueError(f"unknown variable {unknown[0]!r}; the sweep's variables: "
                             f"{', '.join(probe)}")
        names = list(dict.fromkeys(variables))

    # memory: the result (when computed), and the blocks in flight
    workers = workers or os.cpu_count() or 1
    n_states = build(network, params, drive).system().n_states
    # a block's working set per point: its variables twice (evaluated, stacked) and
    # the phasor solve's temporaries (measured: about 400 B for the draft's network)
    per_point = 8.0 * (2 * len(probe) + 8 * (n_states + 2))
    limit = DEFAULT_MEMORY_LIMIT if memory_limit is None else float(memory_limit)
    if compute:
        check_memory(points * len(names) * 8.0,
                     f"the result of a sweep of {points:,} points ({len(names)} variables; "
                     f"pass compute=False, or lra sweep --out FILE.nc, to write it block by "
                     f"block, or choose fewer variables)", limit)
    if method == "steady":
        per_chunk = chunk_points or STEADY_CHUNK
        per_chunk = int(max(1, min(per_chunk, limit / (2 * workers * per_point))))
        chunks = _chunks(shape, per_chunk)
    else:
        chunks = ((tuple(min(rows_per_batch, shape[0] - lo)
                         for lo in range(0, shape[0], rows_per_batch)),)
                  + tuple((n,) for n in shape[1:]))
        block_points = rows_per_batch * int(np.prod(shape[1:]))
        check_memory(workers * block_points * 8.0 * (len(time[0]) + 4 * len(probe)),
                     f"the time-domain blocks of a sweep of {points:,} points "
                     f"({rows_per_batch} rows at once on {workers} threads; lower "
                     f"rows_per_batch)", limit)
    evaluator = _Evaluator(axes, chunks, params, network, drive, method, waveform, frequency,
                           ratio, amplitude, time, names)

    import dask.array as da
    from dask.base import tokenize
    from dask.highlevelgraph import HighLevelGraph

    token = tokenize(axes, params, network, drive, method, waveform, frequency, ratio,
                     amplitude, cycles, dt, window, rows_per_batch, names, chunks)
    name = f"lra-sweep-{token}"
    layer = {(name, 0) + idx: (evaluator, idx)
             for idx in itertools.product(*(range(len(c)) for c in chunks))}
    graph = HighLevelGraph.from_collections(name, layer, dependencies=())
    arr = da.Array(graph, name, ((len(names),),) + chunks, dtype=float)
    if compute or scheduler is not None:
        values = _compute(arr, name, len(layer), scheduler, workers, progress)
    else:
        values = arr

    system = build(network, params, drive).system()
    coords = {}
    for d, cols in axes:
        if d == "sample":
            coords["sample"] = ("sample", np.arange(shape[0]), {"long_name": "sample point",
                                                                 "units": "1"})
        for c, v in cols.items():
            if c in DRIVE_DIMENSIONS:
                long_name, unit = DRIVE_DIMENSIONS[c]
            else:
                meta = LRAParameters.describe(c)
                long_name, unit = meta["description"], meta["unit"]
            coords[c] = (d, v, {"long_name": long_name, "units": unit})
    data = {}
    for k, v in enumerate(names):
        if v == "exceeds_stroke_limit":
            attrs = _attrs(v, system, method)
            data[v] = (dims, values[k] > 0.5, attrs)
        else:
            data[v] = (dims, values[k], _attrs(v, system, method))
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update(network=network, drive=drive, amplitude=float(amplitude),
                    amplitude_units=system.input_unit, method=method,
                    waveform=waveform, system=system.name,
                    **({"frequency": float(frequency)} if frequency is not None else {}),
                    **({"ratio": float(ratio)} if ratio is not None else {}))
    if method != "steady":
        t = time[0]
        ds.attrs.update(cycles=float(cycles), dt=float(dt), window=float(window),
                        window_duration=float((len(t) - 1 - time[1]) * dt))
    for pname, value in params.as_dict().items():
        if pname not in columns:
            ds.attrs[f"param_{pname}"] = value
    if compute or scheduler is not None:
        undefined = sorted(v for v in set(metrics.FIGURES) & set(names)
                           if np.isnan(ds[v].values).any())
        if undefined:
            warnings.warn(f"{', '.join(undefined)} undefined (NaN) at the points that dissipate "
                          f"nothing", AccuracyWarning)
    return ds


def draft_study(params: LRAParameters | None = None, experiment: str = "drive",
                waveform: str = "sine", method: str = "exact", n_ratio: int = 10,
                n_zeta: int = 10, ratio_range=(0.95, 1.05), zeta_range=(0.01, 1.0),
                cycles: float = 400, dt: float = 1.0e-4, window: float = 0.25,
                network: str = "draft", drive: str = "force", amplitude: float = 1.0,
                rows_per_batch: int = 10, progress=None,
                memory_limit: float | None = None) -> xr.Dataset:
    """The draft's study: a grid of frequency ratios and damping ratios.

    Every argument not listed here is :func:`sweep`'s.

    Parameters
    ----------
    experiment : str
        ``"drive"`` (the draft's text: the drive frequency swept, ``ratio`` =
        drive / f_n) or ``"natural"`` (its Listing 1: the LRA's f_n swept at a
        fixed drive of ``params.f_n``, ``ratio`` = f_n / drive).
    n_ratio, n_zeta : int
        Grid size; the draft's ``npar`` = 10.
    ratio_range, zeta_range : (float, float)
        Ranges, spaced geometrically as Listing 1 (``np.geomspace``).

    Returns
    -------
    xarray.Dataset
        Dimensions ``ratio`` and ``zeta``; in the "natural" experiment also
        the coordinate ``f_n`` along ``ratio``, and ``frequency`` in the
        attributes.
    """
    params = LRAParameters() if params is None else params
    n_ratio, n_zeta = _count("n_ratio", n_ratio), _count("n_zeta", n_zeta)
    if experiment not in EXPERIMENTS:
        raise ValueError(f"experiment must be one of {', '.join(EXPERIMENTS)}, "
                         f"got {experiment!r}")
    ratios = np.geomspace(*_range("ratio_range", ratio_range), num=n_ratio)
    zetas = np.geomspace(*_range("zeta_range", zeta_range), num=n_zeta)
    common = dict(params=params, network=network, drive=drive, amplitude=amplitude,
                  method=method, waveform=waveform, cycles=cycles, dt=dt, window=window,
                  rows_per_batch=rows_per_batch, progress=progress, memory_limit=memory_limit)
    if experiment == "drive":
        ds = sweep({"ratio": ratios, "zeta": zetas}, **common)
    else:
        ds = sweep({"f_n": params.f_n * ratios, "zeta": zetas}, frequency=params.f_n,
                   **common)
        ds = ds.assign_coords(ratio=("f_n", ratios, {
            "long_name": "LRA natural frequency / drive frequency", "units": "-"}))
        ds = ds.swap_dims(f_n="ratio")
    ds.attrs["experiment"] = experiment
    return ds


def _count(name, n):
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"{name} must be an integer >= 1, got {n!r}")
    return int(n)


def _range(name, bounds):
    try:
        lo, hi = (float(v) for v in bounds)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be two numbers (low, high), got {bounds!r}") from None
    if not (np.isfinite(lo) and np.isfinite(hi) and 0 < lo <= hi):
        raise ValueError(f"{name} must be two finite numbers 0 < low <= high, got {bounds!r}")
    return lo, hi

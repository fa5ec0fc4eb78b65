"""swelldem for Python: the fit of eq. 2, the DEM oedometer and the calibration, without a process.

Every function calls the same library functions as the ``swelldem`` command of the same name and
returns what that command prints or writes: ``fit`` is ``swelldem fit --json``, ``simulate`` is
``swelldem simulate``'s ``curve.csv`` (as numpy arrays) and ``summary.json``, and so on, bit for
bit. Options have the command line's names with ``_`` for ``-`` (``--window-um`` is
``window_um=``), its defaults and its units. Nothing is printed; long runs release the GIL, stop
at Ctrl-C (KeyboardInterrupt) and take an optional ``progress`` callback. docs/python.md
describes every function.
"""

import csv
import io
import math
import os
from pathlib import Path

from . import _core
from ._errors import InputError, NumericalError

__all__ = ["InputError", "NumericalError", "Scene", "calibrate", "data_dir", "fit", "infer", "model1d",
           "prepare", "simulate", "__version__"]

__version__ = _core.VERSION


def data_dir():
    """The folder of the data swelldem ships (compression tests, a measured curve, the scene).

    Installed, it is PREFIX/share/swelldem/data beside the package; in a build, the source
    tree's data/.
    """
    here = Path(__file__).resolve()
    for prefix in here.parents:
        installed = prefix / "share" / "swelldem" / "data"
        if (installed / "scenes").is_dir():
            return str(installed)
    return _core.DATA_DIR


def _default_scene():
    return os.path.join(data_dir(), "scenes", "oedometer.toml")


def _words(value, name):
    """A repeatable option: None, one string, or a list of strings."""
    if value is None:
        return []
    if isinstance(value, str):
        return [value]
    try:
        return [str(v) for v in value]
    except TypeError:
        raise InputError(f"{name}: expected a string or a list of strings, got {value!r}") from None


def _scene_value(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def _overrides(set):
    """--set key=value from a dict {key: value} or a list of "key=value" strings."""
    if set is None:
        return []
    if hasattr(set, "items"):
        return [f"{k}={_scene_value(v)}" for k, v in set.items()]
    return _words(set, "set")


def _fix_words(fix):
    """--fix NAME=VALUE from a dict {name: value} or "NAME=VALUE" strings."""
    if fix is not None and hasattr(fix, "items"):
        return [f"{k}={_scene_value(float(v))}" for k, v in fix.items()]
    return _words(fix, "fix")


def _column_words(column):
    """--column ROLE=HEADER[:unit] from a dict {role: header} or such strings."""
    if column is not None and hasattr(column, "items"):
        return [f"{k}={v}" for k, v in column.items()]
    return _words(column, "column")


def _given(**options):
    """The options the caller gave (None means: the command line's default)."""
    return {k: v for k, v in options.items() if v is not None}


_FIT_OPTIONS = ("mode", "weights", "loss", "loss_scale", "beta", "fix", "free", "brittle", "starts",
                "max_iterations", "min_r2", "flag_z", "lack_of_fit_level", "accept_lack_of_fit")


def _record(contact, contact_sd, baseline_readings, at_break, cyclic, cycle_tolerance):
    """The compression records' options (how contact, breaks and cycles are read) that were given."""
    return _given(contact=contact, contact_sd=contact_sd, baseline_readings=baseline_readings, at_break=at_break,
                  cyclic=cyclic, cycle_tolerance=cycle_tolerance)


def _fit_and_read(options, repeatable):
    """`options` with the repeatable ones (fix, free, column, measured_column) as lists of words."""
    convert = {"fix": _fix_words, "free": lambda v: _words(v, "free"), "column": _column_words,
               "measured_column": _column_words}
    for key, value in repeatable.items():
        options[key] = convert[key](value) if key in convert else value
    return options


def _cell(value):
    if value is None:
        return ""
    if isinstance(value, str):
        return value
    if isinstance(value, (bool, int)) or type(value).__name__.startswith("int"):
        return str(int(value))
    v = float(value)
    return "" if math.isnan(v) else repr(v)


def _tests_csv(tests):
    """Columns in memory (a dict or a pandas DataFrame) as the CSV text the reader takes: the
    columns' names carry their units as a file's headers do (displacement_um, force_N, ...)."""
    if not hasattr(tests, "items"):
        raise InputError("tests: expected columns by name (a dict of sequences or a pandas DataFrame)")
    names, columns = [], []
    for name, values in tests.items():
        names.append(str(name))
        columns.append(list(values))
    if not names or len({len(c) for c in columns}) != 1:
        raise InputError("tests: expected columns of one common length")
    text = io.StringIO()
    writer = csv.writer(text, lineterminator="\n")
    writer.writerow(names)
    for row in zip(*columns):
        writer.writerow([_cell(v) for v in row])
    return text.getvalue()


def fit(path=None, *, tests=None, out=None, no_plot=None, window_um=None, diameter_um=None, column=None,
        header_row=None, delimiter=None, decimal=None, contact=None, contact_sd=None, baseline_readings=None,
        at_break=None, cyclic=None, cycle_tolerance=None, mode=None, weights=None, loss=None, loss_scale=None,
        beta=None, fix=None, free=None, brittle=None, starts=None, max_iterations=None, min_r2=None,
        flag_z=None, lack_of_fit_level=None, accept_lack_of_fit=None):
    """Fit eq. 2 to single-particle compression tests: the dict ``swelldem fit --json`` prints.

    ``path`` is a compression-test CSV or a manifest; or ``tests`` gives the columns in memory
    (a dict or a DataFrame whose column names are a file's headers, with their units). With
    ``out`` (a file's fit) the folder ``swelldem fit --out`` writes is written too. When the
    lack-of-fit test rejects eq. 2 (and ``accept_lack_of_fit`` is not set), NumericalError is
    raised with the result in its ``result`` attribute, as ``swelldem fit`` prints and exits 3.
    """
    if (path is None) == (tests is None):
        raise InputError("fit: give either a file path or tests=columns")
    options = _fit_and_read(
        _given(out=out and os.fspath(out), no_plot=no_plot, window_um=window_um, diameter_um=diameter_um,
               header_row=header_row, delimiter=delimiter, decimal=decimal, **_record(
                   contact, contact_sd, baseline_readings, at_break, cyclic, cycle_tolerance)),
        _given(column=column, mode=mode, weights=weights, loss=loss, loss_scale=loss_scale, beta=beta, fix=fix,
               free=free, brittle=brittle, starts=starts, max_iterations=max_iterations, min_r2=min_r2,
               flag_z=flag_z, lack_of_fit_level=lack_of_fit_level, accept_lack_of_fit=accept_lack_of_fit))
    if tests is not None:
        result, refusal = _core.fit("<tests>", _tests_csv(tests), options)
    else:
        result, refusal = _core.fit(os.fspath(path), "", options)
    if refusal:
        raise NumericalError(refusal, result=result)
    return result


class Scene:
    """A DEM scene: a TOML file and key=value overrides, validated as the command line does.

    Keys are attributes and items (``scene.force``, ``scene["n_particles"] = 30``); setting one
    adds an override and validates again (InputError, and the scene unchanged, when refused).
    ``Scene`` can be given wherever a function takes ``config``.
    """

    def __init__(self, path=None, set=None):
        object.__setattr__(self, "path", os.fspath(path) if path is not None else _default_scene())
        object.__setattr__(self, "overrides", [])
        object.__setattr__(self, "_keys", {})
        object.__setattr__(self, "_toml", "")
        self._apply(_overrides(set))

    def _apply(self, overrides):
        keys, toml = _core.load_scene(self.path, self.overrides + overrides)
        object.__setattr__(self, "overrides", self.overrides + overrides)
        object.__setattr__(self, "_keys", keys)
        object.__setattr__(self, "_toml", toml)

    def __getitem__(self, key):
        return self._keys[key]

    def __setitem__(self, key, value):
        self._apply([f"{key}={_scene_value(value)}"])

    def __getattr__(self, key):
        try:
            return self._keys[key]
        except KeyError:
            raise AttributeError(f"no scene key {key!r}") from None

    def __setattr__(self, key, value):
        self[key] = value

    def __contains__(self, key):
        return key in self._keys

    def __iter__(self):
        return iter(self._keys)

    def keys(self):
        return self._keys.keys()

    def to_dict(self):
        """Every key with its value, in SI (summary.json's "scene")."""
        return dict(self._keys)

    def to_toml(self):
        """The scene as a TOML file that reads back to the same scene."""
        return self._toml

    def __repr__(self):
        return f"Scene({self.path!r}, set={self.overrides!r})"


def _scene_arguments(config, set):
    """(path, overrides, given): a Scene's file and overrides, then `set`'s."""
    if isinstance(config, Scene):
        return config.path, config.overrides + _overrides(set), True
    if config is None:
        return _default_scene(), _overrides(set), False
    return os.fspath(config), _overrides(set), True


def simulate(config=None, set=None, packing=None, *, force=None, threads=None, progress=None,
             snapshot_every=None):
    """One DEM oedometer run, as ``swelldem simulate``: {"curve", "summary", "scene"}.

    ``curve`` holds curve.csv's columns as numpy arrays (step, t, x, h, dh_h0, ...), ``summary``
    summary.json's content, ``scene`` the scene as run (TOML). ``config`` is a scene file or a
    Scene (default: the shipped scene, or the packing's own scene when ``packing`` is given),
    ``set`` overrides keys, ``packing`` is a file of ``swelldem prepare``. ``progress(phase,
    fraction)`` is called now and then. With ``snapshot_every`` N > 0, ``snapshots`` holds the
    frames ``simulate --vtk-every N`` writes: per frame its ``step``, ``x``, ``plate_height`` (m)
    and ``particles``, numpy arrays x, y, vx, vy, fx, fy, r, k, omega (and in the 3D cell z, vz,
    fz, omega_x, omega_y). A run a stability guard stops raises NumericalError with the curve so
    far in ``result``.
    """
    path, overrides, given = _scene_arguments(config, set)
    options = _given(config=path, config_given=given, set=overrides, force=force, threads=threads,
                     progress=progress, snapshot_every=snapshot_every)
    if packing is not None:
        options["packing"] = os.fspath(packing)
    result = _core.simulate(options)
    summary = result["summary"]
    if not summary.get("complete", True):
        raise NumericalError(f"the run stopped early: {summary.get('stop_message')}", result=result)
    return result


def prepare(config=None, set=None, *, count=None, threads=None, out=None, progress=None):
    """Loaded packings, as ``swelldem prepare``: {"summary": prepare.json, "packings": [...]}.

    Packing i is the scene prepared with seed = scene seed + i; each entry has its seed, file
    name, h0 (m), step counts, the packing file's text and, when a stability guard stopped it,
    its message (then NumericalError is raised, the result in ``result``). With ``out`` the
    folder is written as ``swelldem prepare --out`` writes it. ``progress(done, total)``.
    """
    path, overrides, _ = _scene_arguments(config, set)
    options = _given(config=path, set=overrides, count=count, threads=threads, progress=progress,
                     out=os.fspath(out) if out is not None else None)
    result = _core.prepare(options)
    stopped = [p for p in result["packings"] if not p["complete"]]
    if stopped:
        raise NumericalError(f"{len(stopped)} of {len(result['packings'])} packings stopped on a stability "
                             f"guard; first: {stopped[0]['stop_message']}", result=result)
    return result


def calibrate(*, compression=None, measured=None, config=None, set=None, force=None, stress_kpa=None,
              tau_h=None, window_um=None, members=None, driver=None, packings=None, seed=None,
              noise_sd=None, threads=None, out=None, no_plot=None, progress=None, column=None,
              header_row=None, delimiter=None, decimal=None, measured_column=None,
              measured_header_row=None, measured_delimiter=None, measured_decimal=None, t0_h=None,
              t0_at=None, h0_mm=None, contact=None, contact_sd=None, baseline_readings=None, at_break=None, cyclic=None,
              cycle_tolerance=None, mode=None, weights=None, loss=None, loss_scale=None, beta=None, fix=None,
              free=None, brittle=None, starts=None, max_iterations=None, min_r2=None, flag_z=None,
              lack_of_fit_level=None, accept_lack_of_fit=None):
    """The main job, as ``swelldem calibrate``: fit, ensemble prediction, comparison.

    Returns {"summary": calibrate.json's content, "band": {"x", "mean", "sd", "lo", "hi"},
    "members": [{"index", "packing_seed", "k0", "beta_k", "gamma_k", "complete", "x", "dh_h0"}]},
    and with ``out`` also "files", the folder's files as ``swelldem calibrate --out`` writes them.
    With no arguments it runs on the shipped data. ``progress(done, total)`` after each member.
    """
    path, overrides, _ = _scene_arguments(config, set)
    options = _fit_and_read(
        _given(data_dir=data_dir(), compression=compression and os.fspath(compression),
               measured=measured and os.fspath(measured), config=path, set=overrides, force=force,
               stress_kpa=stress_kpa, tau_h=tau_h, window_um=window_um, members=members, driver=driver,
               packings=packings and os.fspath(packings), seed=seed, noise_sd=noise_sd, threads=threads,
               out=out and os.fspath(out), no_plot=no_plot, progress=progress, header_row=header_row,
               delimiter=delimiter, decimal=decimal, measured_header_row=measured_header_row,
               measured_delimiter=measured_delimiter, measured_decimal=measured_decimal, t0_h=t0_h,
               t0_at=t0_at, h0_mm=h0_mm, **_record(contact, contact_sd, baseline_readings, at_break, cyclic,
                                      cycle_tolerance)),
        _given(column=column, measured_column=measured_column, mode=mode, weights=weights, loss=loss,
               loss_scale=loss_scale, beta=beta, fix=fix, free=free, brittle=brittle, starts=starts,
               max_iterations=max_iterations, min_r2=min_r2, flag_z=flag_z,
               lack_of_fit_level=lack_of_fit_level, accept_lack_of_fit=accept_lack_of_fit))
    return _core.calibrate(options)


def _measured_pairs(measured, force):
    """(files, forces): `measured` one path or a list of paths with `force` one number or a list
    of numbers in the same order; or `measured` (path, force) pairs or a dict {path: force}, and
    no `force`. The counts are compared by the library, as for the command line."""
    if measured is None:
        return [], _numbers(force)
    if hasattr(measured, "items"):
        measured = list(measured.items())
    if isinstance(measured, (str, os.PathLike)):
        return [os.fspath(measured)], _numbers(force)
    measured = list(measured)
    pairs = [m for m in measured if isinstance(m, (tuple, list))]
    if not pairs:
        return [os.fspath(m) for m in measured], _numbers(force)
    if len(pairs) != len(measured) or any(len(p) != 2 for p in pairs):
        raise InputError("measured: expected paths, or (path, force) pairs, not a mixture")
    if force is not None:
        raise InputError("force: the measured curves came as (path, force) pairs already")
    return [os.fspath(p[0]) for p in pairs], [float(p[1]) for p in pairs]


def _numbers(value):
    if value is None:
        return []
    if isinstance(value, (int, float)) or type(value).__name__.startswith(("int", "float")):
        return [float(value)]
    return [float(v) for v in value]


def infer(*, measured=None, force=None, compression=None, config=None, set=None, params=None, tau_h=None,
          noise_sd=None, budget=None, members=None, box_widen=None, seed=None, threads=None, out=None, no_plot=None,
          progress=None, window_um=None, t0_h=None, t0_at=None, h0_mm=None, column=None, header_row=None, delimiter=None,
          decimal=None,
          measured_column=None, measured_header_row=None, measured_delimiter=None, measured_decimal=None,
          mode=None, weights=None, loss=None, loss_scale=None, beta=None, fix=None, free=None, brittle=None,
          starts=None, max_iterations=None, min_r2=None, flag_z=None, lack_of_fit_level=None,
          accept_lack_of_fit=None):
    """The inverse calibration, as ``swelldem infer``: a posterior of k0, beta_k, gamma_k and tau.

    ``measured`` is one curve file or a list, each with its plate force in ``force`` (N, same
    order), or (path, force) pairs. Returns {"summary": infer.json's content, "samples": the joint
    posterior's samples as arrays (chain, k0, beta_k, gamma_k, tau in SI, mu, log_posterior), the
    columns of posterior.csv, "compression_samples": the same for the compression tests alone,
    "predictive": one band per curve (force, x, mean, lo, hi, sd)}, and with ``out`` also "files".
    ``progress(done, total)`` after each DEM run.
    """
    files, forces = _measured_pairs(measured, force)
    path, overrides, _ = _scene_arguments(config, set)
    options = _fit_and_read(
        _given(data_dir=data_dir(), compression=compression and os.fspath(compression), measured=files,
               force=forces, config=path, set=overrides, params=params, tau_h=tau_h, noise_sd=noise_sd,
               budget=budget, members=members, box_widen=box_widen, seed=seed, threads=threads,
               out=out and os.fspath(out), no_plot=no_plot, progress=progress, window_um=window_um, t0_h=t0_h, t0_at=t0_at, h0_mm=h0_mm,
               header_row=header_row,
               delimiter=delimiter, decimal=decimal, measured_header_row=measured_header_row,
               measured_delimiter=measured_delimiter, measured_decimal=measured_decimal),
        _given(column=column, measured_column=measured_column, mode=mode, weights=weights, loss=loss,
               loss_scale=loss_scale, beta=beta, fix=fix, free=free, brittle=brittle, starts=starts,
               max_iterations=max_iterations, min_r2=min_r2, flag_z=flag_z,
               lack_of_fit_level=lack_of_fit_level, accept_lack_of_fit=accept_lack_of_fit))
    return _core.infer(options)


def model1d(*, K0=None, beta=None, gamma=None, alpha_r=None, p=None, x_max=None, points=None):
    """The two-particle model (eqs. 4-9), as ``swelldem model1d``: {"summary", "curve"}.

    ``summary`` is what ``model1d --json`` prints; ``curve`` holds --out's columns (x, eps_n,
    eps_swelling, eps_softening, deps_dx) as numpy arrays of ``points`` points up to ``x_max``.
    """
    return _core.model1d(_given(K0=K0, beta=beta, gamma=gamma, alpha_r=alpha_r, p=p, x_max=x_max,
                                points=points))

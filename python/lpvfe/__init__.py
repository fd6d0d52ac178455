"""lpvfe: fault estimation for electro-rheological dampers with an LPV observer (docs/python.md).

The functions run the library's workflows, the code under the `lpvfe` command line tool, so a call does
what the command does, with the same checks and numbers:

    design, load_gains, analyze      the observer's gains (Gains: numpy arrays, verification)
    simulate                          run a scenario: its columns as numpy arrays and the metrics
    estimate, estimate_file           the estimators on a log's arrays or on a log file
    Estimator                         the estimator as a stateful object, step() per sample
    identify, calibrate               a damper's parameters from a force log / from the car's own sensors
    codegen                           the estimator as dependency-free C99
    run_campaign                      a campaign of cases (docs/campaigns.md)
    read_log                          a CSV or MAT log as numpy arrays, read as the CLI reads it

Bad input (a file, key, column or option; the CLI's exit code 2) raises ValueError with the message the
CLI prints after "lpvfe <command>: ". A failure of the computation (exit code 1) raises RuntimeError.
Units are SI throughout (m, m/s^2, N, s; d_c a duty fraction in [0, 1]).

Results with columns (simulate, estimate, estimate_file) are a Run: a dict of column name -> 1-D
float64 numpy array, with the JSON summary of the command's --json in .summary and the lines the
command prints on stderr in .log.

Built-in data (vehicles/, designs/, scenarios/) is found in $LPVFE_DATA_DIR (':'-separated), then in
the directory set by set_data_dir(), by default share/lpvfe beside the installation, or the source tree
when the package is used from the build tree.
"""

import os as _os
import pathlib as _pathlib

from . import _lpvfe
from ._lpvfe import Estimator, Gains

__version__ = _lpvfe.__version__

__all__ = [
    "Gains", "Estimator", "Run", "design", "load_gains", "analyze", "simulate", "estimate", "estimate_file",
    "read_log", "identify", "calibrate", "codegen", "run_campaign", "set_data_dir", "data_dirs",
    "DEFAULT_ALARM_THRESHOLD", "DEFAULT_ALARM_PERSISTENCE", "DEFAULT_VERIFICATION_POINTS",
]

DEFAULT_ALARM_THRESHOLD = _lpvfe.DEFAULT_ALARM_THRESHOLD  # loss 1 - alpha_hat that raises the alarm
DEFAULT_ALARM_PERSISTENCE = _lpvfe.DEFAULT_ALARM_PERSISTENCE  # s the loss must persist
DEFAULT_VERIFICATION_POINTS = _lpvfe.DEFAULT_VERIFICATION_POINTS  # frozen rho values analyze verifies (1001)


class Run(dict):
    """Columns of a run: name -> 1-D numpy array; .summary (dict, the command's --json) and .log (str)."""

    def __init__(self, columns, summary, log):
        super().__init__(columns)
        self.summary = summary
        self.log = log

    def __repr__(self):
        return "Run(columns=%r, samples=%r)" % (list(self.keys()), self.summary.get("samples"))


def _default_data_dir():
    """share/lpvfe of the prefix the package is installed under, else the source tree of a build tree."""
    package = _pathlib.Path(__file__).resolve().parent
    for ancestor in list(package.parents)[:5]:
        candidate = ancestor / "share" / "lpvfe"
        if (candidate / "vehicles").is_dir():
            return str(candidate)
    try:
        from . import _build_tree
    except ImportError:
        return None
    return _build_tree.SOURCE_DIR


def set_data_dir(directory):
    """Sets the directory of the built-in vehicles, designs and scenarios (its vehicles/, ...).

    $LPVFE_DATA_DIR, when set, is still searched first, as by the CLI."""
    _lpvfe.set_data_dir(directory)


def data_dirs():
    """The directories searched for built-in data, in order."""
    return list(_lpvfe.data_dirs())


_found = _default_data_dir()
if _found is not None:
    _lpvfe.set_data_dir(_found)


def _optional_path(path):
    return None if path is None else _os.fspath(path)


def load_gains(path, allow_edited=False):
    """Reads and checks a gains file (written by lpvfe design) -> Gains.

    allow_edited: load a file whose content no longer matches its digest (its warnings are in
    Gains.load_warnings) instead of raising ValueError."""
    gains, _log = _lpvfe.load_gains(path, allow_edited)
    return gains


def design(vehicle=None, config=None, output=None, export_sdp=""):
    """Synthesises and verifies the LPV observer, as `lpvfe design` -> Gains.

    vehicle: vehicle file or built-in name (None: soben-car). config: design configuration TOML (None:
    the built-in defaults, designs/default.toml). output: the gains file to write (None: none is kept;
    Gains.to_toml(path) writes it later). The Gains is what the written file reads back as, with the
    design's summary in .design_summary and the dense verification in .verification["table"].
    Raises ValueError for contradicting settings and RuntimeError when the design does not hold."""
    gains, _log = _lpvfe.design(_optional_path(vehicle), _optional_path(config), _optional_path(output), export_sdp)
    return gains


def analyze(gains, out="out/analysis", points=DEFAULT_VERIFICATION_POINTS, rate_bound=0.0, allow_edited=False, pareto=0):
    """Verifies a gains file on `points` frozen rho values and computes Figs 6-7, as `lpvfe analyze`.

    gains: Gains or a path. rate_bound (N/s, as --rate-bound): the bound on |d rho/dt| of the rate-bounded
    H-inf bound of a banded design (summary["rate_bounded_hinf"]); 0: the damper's own, 2 force_max / tau.
    pareto (as --pareto): solve the weighted-sum front at this many theta values (summary["pareto"], and
    out/pareto.csv); 0: none.
    Writes out/verification.csv, sigma_road_error.csv, sigma_noise.csv. Returns a
    dict: summary (the --json), verification (numpy columns rho, in_scope, alpha_frozen,
    alpha_unobservable, spectral_abscissa, h2, hinf, ok), figure_rhos, road_error and noise (a list of
    {rho, status, peak, sigma} per curve), omega_road_error / omega_noise (rad/s), guarantee_holds, log."""
    analysis, log = _lpvfe.analyze(gains, out, int(points), float(rate_bound), int(pareto), allow_edited)
    analysis["log"] = log
    return analysis


def simulate(scenario, gains=None, output=None, allow_edited=False, overwrite_input=False):
    """Runs a scenario, as `lpvfe simulate` -> Run.

    scenario: a scenario file path, or a built-in name such as "paper-sim" (scenarios/<name>.toml).
    gains: Gains or a gains file for the LPV observer (None: designed with the defaults, as the CLI).
    output: also write the time series (.csv or .mat); None: not written. The columns are those of
    docs/interfaces.md (t, z_def, zs_ddot, d_c, alpha, ... alpha_hat_<estimator>, alarm_<estimator>, ...);
    .summary holds the metrics per estimator (rmse, bias_end, settle_time, detect_delay, false_alarms)."""
    columns, summary, log = _lpvfe.simulate(scenario, gains, _optional_path(output), allow_edited, overwrite_input)
    return Run(columns, summary, log)


def _as_list(items):
    if items is None:
        return []
    if isinstance(items, str):
        return [item for item in items.split(",") if item]
    return [str(item) for item in items]


def estimate(gains, data=None, *, t=None, z_def=None, zs_ddot=None, d_c=None, z_def_dot=None, alpha=None,
             estimators=("lpv",), maps=(), scales=(), corner="", full_vehicle="",
             alarm_threshold=DEFAULT_ALARM_THRESHOLD, alarm_persistence=DEFAULT_ALARM_PERSISTENCE,
             source="<arrays>", allow_edited=False, shifts=(), fill_gaps=0):
    """Runs the fault estimators on a log held in numpy arrays, exactly as `lpvfe estimate` -> Run.

    gains: Gains or a gains file path.
    data: a dict (or any mapping) of column name -> 1-D array, e.g. read_log(path) or a pandas DataFrame's
      columns; or None and the columns as keywords:
    t: s, uniformly sampled at the gains' sample_time; z_def: m; zs_ddot: m/s^2; d_c: duty fraction;
    z_def_dot: m/s, a measured rate (optional); alpha: the true factor (optional: then the metrics).
    estimators: names among lpv, smo, ekf, lti (a list or "lpv,smo").
    maps: ["NAME=COLUMN", ...] reads COLUMN as NAME; scales: ["COLUMN=FACTOR", ...] converts to SI;
    shifts: ["COLUMN=SECONDS", ...] realigns a lagging sensor (> 0 delays the column, < 0 brings it
      earlier; e.g. "zs_ddot=-0.003" for an accelerometer 3 ms late: the sensor-lag warning gives the figure).
    fill_gaps: N fills a gap of up to N missing samples (dropped frames) by holding the row before it,
      reported in .summary["filled_gaps"]; 0 (the default) refuses a gap.
    corner: fl, fr, rl or rr (the _<corner> columns of a full-vehicle log); full_vehicle: a vehicle file
      with [full_vehicle] to run all four corners coupled.
    alarm_threshold: loss 1 - alpha_hat of the fault alarm; alarm_persistence: s.
    source: how messages name the log (give the file's path to get the CLI's messages word for word).

    The log is checked like a file (bad time, wrong units, gaps raise ValueError; NaN and implausible
    samples are held and reported in .summary["held_samples"]). Returns the output columns: the log's plus
    alpha_hat_<name>, alarm_<name>, rho_<name>, updating_<name>, verdict_<name>; alpha_hat is bit for bit
    the CLI's on the same numbers."""
    columns = {} if data is None else dict(data)
    for name, values in (("t", t), ("z_def", z_def), ("zs_ddot", zs_ddot), ("d_c", d_c), ("z_def_dot", z_def_dot),
                         ("alpha", alpha)):
        if values is not None:
            columns[name] = values
    names = [str(name) for name in columns]
    out, summary, log = _lpvfe.estimate_arrays(
        gains, names, list(columns.values()), source, _as_list(estimators), _as_list(maps), _as_list(scales), corner,
        _os.fspath(full_vehicle), float(alarm_threshold), float(alarm_persistence), allow_edited, _as_list(shifts),
        int(fill_gaps))
    return Run(out, summary, log)


def estimate_file(gains, data, output=None, *, estimators=("lpv",), maps=(), scales=(), corner="", full_vehicle="",
                  alarm_threshold=DEFAULT_ALARM_THRESHOLD, alarm_persistence=DEFAULT_ALARM_PERSISTENCE,
                  allow_edited=False, overwrite_input=False, shifts=(), fill_gaps=0):
    """Runs `lpvfe estimate --gains GAINS --data DATA [-o OUTPUT]` in process -> Run.

    data: a .csv (streamed in constant memory) or .mat log. output: the file written (None: the CLI's
    default out/<log stem>-estimate.csv). The other options as in estimate(). Returns the written
    output's columns, the --json summary and the log lines."""
    written, summary, log = _lpvfe.estimate_file(
        gains, data, _optional_path(output), _as_list(estimators), _as_list(maps), _as_list(scales), corner,
        _os.fspath(full_vehicle), float(alarm_threshold), float(alarm_persistence), allow_edited, overwrite_input,
        _as_list(shifts), int(fill_gaps))
    return Run(_lpvfe.read_log(written), summary, log)


def read_log(path):
    """Reads a CSV or MAT time series as the CLI does -> dict of column name -> numpy array."""
    return _lpvfe.read_log(path)


def identify(data, output=None, *, prior=None, fit_csv=None, loss="huber", loss_scale=0.0, force_column="F_ER",
             derivative_cutoff=0.0, max_relative_error=0.5, force_limit="identify"):
    """Identifies the damper model from a logged force, as `lpvfe identify` -> summary dict (+ "log").

    data: log with t, z_def, d_c and the force column (N). Writes the vehicle file `output` (None:
    out/<log stem>-damper.toml); prior: vehicle file of what is not identified (None: soben-car)."""
    options = _lpvfe.IdentifyOptions()
    options.data = _os.fspath(data)
    options.output = _optional_path(output) or ""
    options.prior = _optional_path(prior) or ""
    options.fit_csv = _optional_path(fit_csv) or ""
    options.loss = loss
    options.loss_scale = float(loss_scale)
    options.force_column = force_column
    options.derivative_cutoff = float(derivative_cutoff)
    options.max_relative_error = float(max_relative_error)
    options.force_limit = force_limit
    summary, log = _lpvfe.identify(options)
    summary["log"] = log
    return summary


def calibrate(vehicle, data, output=None, *, fit_csv=None, maps=(), scales=(), shifts=(), loss="huber", loss_scale=0.0,
              derivative_cutoff=0.0, max_relative_error=0.0, force_limit="identify", rate="estimator",
              uncertain_sign=-1.0):
    """Calibrates the damper from a healthy drive (car sensors only), as `lpvfe calibrate` -> summary dict.

    vehicle: vehicle file or built-in name (m_s, the spring; rewritten with the calibrated [damper]).
    data: log with t, z_def, zs_ddot, d_c. output: None = out/<vehicle stem>-calibrated.toml.
    maps, scales, shifts: as estimate_file's ("NAME=COLUMN", "COLUMN=FACTOR", "COLUMN=SECONDS")."""
    options = _lpvfe.CalibrateOptions()
    options.vehicle = _os.fspath(vehicle)
    options.data = _os.fspath(data)
    options.output = _optional_path(output) or ""
    options.fit_csv = _optional_path(fit_csv) or ""
    options.maps = _as_list(maps)
    options.scales = _as_list(scales)
    options.shifts = _as_list(shifts)
    options.loss = loss
    options.loss_scale = float(loss_scale)
    options.derivative_cutoff = float(derivative_cutoff)
    options.max_relative_error = float(max_relative_error)
    options.force_limit = force_limit
    options.rate = rate
    options.uncertain_sign = float(uncertain_sign)
    summary, log = _lpvfe.calibrate(options)
    summary["log"] = log
    return summary


def codegen(gains, out_dir, float=False, allow_edited=False):  # noqa: A002 (the CLI's --float)
    """Writes the estimator of `gains` as dependency-free C99 into out_dir, as `lpvfe codegen` -> summary.

    float: every real a float (single precision) instead of a double."""
    summary, log = _lpvfe.codegen(gains, out_dir, bool(float), allow_edited)
    summary["log"] = log
    return summary


def run_campaign(path, out_dir="out/campaign", jobs=0, resume=False, limit=None, only=(), page=False, progress=False):
    """Runs a campaign file, as `lpvfe campaign PATH --out OUT_DIR` -> its summary.json as a dict.

    jobs: worker threads (0: the core count). resume: keep the cases already in out_dir. limit: at most
    this many new cases. only: case indices. page: also draw out_dir/index.html (needs gnuplot).
    progress: the progress line on stderr."""
    summary, log = _lpvfe.run_campaign(path, out_dir, int(jobs), resume, limit, [int(i) for i in only], page, progress)
    summary["log"] = log
    return summary

"""Plan CSV reading (the trajectory format of sbmpo-plan).

Header, exactly: ``t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,ux,uy,uz,taux,tauy,tauz``. Row i is
the state at t_i (SI units: m, m/s, quaternion body->T scalar first, rad/s body axes) and the
control (thrust N, torque N m, body axes) held over [t_i, t_(i+1)).

Structural problems (unreadable file, wrong header, wrong number of fields, a field that is not
a finite number, no data row) raise InputError: the plan cannot be checked at all. Semantic
problems (t_0 != 0, t not strictly increasing, a quaternion whose norm is off by more than
1e-6, a number beyond +-1e12) are failures of the ``format`` check (check_format).
"""
import math

import numpy as np

from .errors import InputError

HEADER = "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,ux,uy,uz,taux,tauy,tauz"
COLUMNS = HEADER.split(",")
# An executed closed-loop run (sbmpo-plan --closed-loop, NAME/run-NNN.csv): the plan's columns
# with the APPLIED controls in ux..tauz, then the commanded ones, which are read and dropped;
# runs that record guidance also carry the mode each row was flown in and the navigation
# estimate (EXECUTED_GUIDANCE, read and dropped too: the verifier replays the truth only).
EXECUTED_EXTRA = ",cmd_ux,cmd_uy,cmd_uz,cmd_taux,cmd_tauy,cmd_tauz"
EXECUTED_GUIDANCE = (",mode,est_x,est_y,est_z,est_vx,est_vy,est_vz,est_qw,est_qx,est_qy,est_qz,"
                     "est_wx,est_wy,est_wz")
QUATERNION_TOL = 1e-6
MAX_MAGNITUDE = 1e12            # m, m/s, s, N...: anything larger is not a plan


def read_plan(source, where=None):
    """(N, 20) float array from a CSV path, or from rows (array-like, no header)."""
    if isinstance(source, (str, bytes)) or hasattr(source, "__fspath__"):
        return _read_file(source)
    where = where or "<rows>"
    try:
        rows = np.asarray(source, dtype=float)
    except (TypeError, ValueError) as e:
        raise InputError("%s: the rows are not numbers: %s" % (where, e))
    if rows.ndim != 2 or rows.shape[1] != len(COLUMNS) or rows.shape[0] == 0:
        raise InputError("%s: expected rows of %d numbers, got shape %s"
                         % (where, len(COLUMNS), rows.shape))
    bad = np.argwhere(~np.isfinite(rows))
    if len(bad):
        i, j = bad[0]
        raise InputError("%s: row %d: %s is not finite" % (where, i, COLUMNS[j]))
    return rows


def read_commanded(path):
    """(N, 6) float array of an executed run's COMMANDED controls (cmd_ux..cmd_tauz), or None
    for a file without them. They say which thrusters fire (the plume rule is about the
    thrusters, not about the applied force, which a thrust misalignment tilts); read_plan has
    checked the file."""
    if not (isinstance(path, (str, bytes)) or hasattr(path, "__fspath__")):
        return None
    with open(path, "r", encoding="utf-8", newline="") as f:
        lines = f.read().split("\n")
    if not lines or not lines[0].rstrip("\r").startswith(HEADER + EXECUTED_EXTRA):
        return None
    n = len(COLUMNS)
    out = [[float(v) for v in ln.rstrip("\r").split(",")[n:n + 6]] for ln in lines[1:] if ln.strip()]
    return np.asarray(out, dtype=float)


def _read_file(path):
    try:
        with open(path, "r", encoding="utf-8", newline="") as f:
            text = f.read()
    except OSError as e:
        raise InputError("%s: cannot read the plan: %s" % (path, e.strerror or e))
    except UnicodeDecodeError:
        raise InputError("%s: not a UTF-8 text file" % path)
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    lines = [ln[:-1] if ln.endswith("\r") else ln for ln in lines]
    if not lines:
        raise InputError("%s: empty file (expected the header %s)" % (path, HEADER))
    extra = 0
    if lines[0] == HEADER + EXECUTED_EXTRA:
        extra = EXECUTED_EXTRA.count(",")
    elif lines[0] == HEADER + EXECUTED_EXTRA + EXECUTED_GUIDANCE:
        extra = (EXECUTED_EXTRA + EXECUTED_GUIDANCE).count(",")
    elif lines[0] != HEADER:
        raise InputError("%s: line 1: wrong header %r (expected %s)"
                         % (path, _short(lines[0]), HEADER))
    rows = []
    for number, line in enumerate(lines[1:], 2):
        fields = line.split(",")
        if len(fields) != len(COLUMNS) + extra:
            raise InputError("%s: line %d: %d fields, expected %d"
                             % (path, number, len(fields), len(COLUMNS) + extra))
        fields = fields[:len(COLUMNS)]
        row = []
        for name, field in zip(COLUMNS, fields):
            try:
                value = float(field)
            except ValueError:
                raise InputError("%s: line %d: %s is not a number: %r"
                                 % (path, number, name, _short(field)))
            if not math.isfinite(value):
                raise InputError("%s: line %d: %s is not finite: %r"
                                 % (path, number, name, _short(field)))
            row.append(value)
        rows.append(row)
    if not rows:
        raise InputError("%s: no data rows after the header" % path)
    return np.asarray(rows, dtype=float)


def _short(text):
    return text if len(text) <= 40 else text[:37] + "..."


def check_format(rows):
    """The ``format`` check on parsed rows: dict with pass, problems and the worst values."""
    t = rows[:, 0]
    problems = []
    if t[0] != 0.0:
        problems.append("t at row 0 is %.17g, expected 0" % t[0])
    dt = np.diff(t)
    bad = np.nonzero(~(dt > 0.0))[0]
    if len(bad):
        i = int(bad[0])
        problems.append("t is not strictly increasing at row %d (t=%.17g after %.17g)"
                        % (i + 1, t[i + 1], t[i]))
    big = np.argwhere(np.abs(rows) > MAX_MAGNITUDE)
    if len(big):
        i, j = big[0]
        problems.append("%s at row %d is %.6g, beyond the +-%g this checker accepts"
                        % (COLUMNS[j], i, rows[i, j], MAX_MAGNITUDE))
        return {"pass": False, "problems": problems, "rows": int(len(rows)), "margin": None}
    qn = np.linalg.norm(rows[:, 7:11], axis=1)
    err = np.abs(qn - 1.0)
    k = int(np.argmax(err))
    if err[k] > QUATERNION_TOL:
        problems.append("quaternion at row %d has norm %.12g (off by %.3g > %g)"
                        % (k, qn[k], err[k], QUATERNION_TOL))
    return {"pass": not problems, "problems": problems, "rows": int(len(rows)),
            "worst_quaternion_norm_error": float(err[k]), "worst_quaternion_row": k,
            "min_dt_s": float(dt.min()) if len(dt) else None,
            "margin": float(QUATERNION_TOL - err[k]),
            "unit": "1 - |q| slack (the time checks are pass/fail only)"}

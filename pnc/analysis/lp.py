"""Linear and integer programmes, by HiGHS, for the methods that prove
without a search (the state equation, the siphons' traps, implicit places).

One function, `minimise`, over the one solver.  HiGHS comes from `highspy`
(its own thin wrapper: about 0.03 s of CPU to import) where that is
installed, else from the copy scipy bundles (the same solver and the same
interface, but reached through `scipy.optimize`, whose import costs about
0.4 s of CPU: on the small nets most answers take less than that).

Every answer is one of: "infeasible" (a proof: HiGHS's model status
kInfeasible, never the "unbounded or infeasible" it may give after
presolve), the optimum, or nothing; callers turn only "infeasible" and
proven bounds into verdicts.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

INFEASIBLE, OPTIMAL, UNBOUNDED, STOPPED = "infeasible", "optimal", "unbounded", "stopped"


@dataclass(frozen=True)
class Answer:
    """What HiGHS found: `status`, the objective of the solution it has
    (None: none), the integer programme's dual bound (a proven lower bound
    of the minimum, also when it stopped at a gap; None: none), its gap,
    and the solution."""

    status: str
    value: float | None = None
    dual_bound: float | None = None
    gap: float | None = None
    x: np.ndarray | None = None


def _core():
    try:
        from highspy import _core
    except ImportError:
        from scipy.optimize._highspy import _core
    return _core


def minimise(cost, rows: np.ndarray, limits, *, lower=None, upper=None, integral: bool = False,
             seconds: float | None = None) -> Answer:
    """min cost . x subject to lower <= rows x <= limits (`lower` None: no
    lower limit), 0 <= x <= upper (None: unbounded above), x integer if
    `integral`; `rows` dense, (m, n)."""
    core = _core()
    rows = np.asarray(rows, np.float64)
    n = rows.shape[1]
    lp = core.HighsLp()
    lp.num_col_, lp.num_row_ = n, rows.shape[0]
    lp.col_cost_ = np.asarray(cost, np.float64)
    lp.col_lower_ = np.zeros(n)
    lp.col_upper_ = np.full(n, np.inf) if upper is None else np.asarray(upper, np.float64)
    lp.row_lower_ = np.full(rows.shape[0], -np.inf) if lower is None else np.asarray(lower, np.float64)
    lp.row_upper_ = np.asarray(limits, np.float64)
    columns, places = np.nonzero(rows.T)  # column by column: HiGHS's compressed-column form
    matrix = lp.a_matrix_
    matrix.format_ = core.MatrixFormat.kColwise
    matrix.num_col_, matrix.num_row_ = n, rows.shape[0]
    matrix.start_ = np.concatenate([[0], np.cumsum(np.bincount(columns, minlength=n))]).astype(np.int32)
    matrix.index_ = places.astype(np.int32)
    matrix.value_ = rows[places, columns]
    if integral:
        lp.integrality_ = [core.HighsVarType.kInteger] * n
    highs = core._Highs()
    highs.setOptionValue("output_flag", False)
    if seconds is not None:
        highs.setOptionValue("time_limit", float(seconds))
    highs.passModel(lp)
    highs.run()
    return _answer(core, highs, integral)


def _answer(core, highs, integral: bool) -> Answer:
    status = highs.getModelStatus()
    statuses = core.HighsModelStatus
    if status == statuses.kInfeasible:
        return Answer(INFEASIBLE)
    if status == statuses.kUnbounded:
        return Answer(UNBOUNDED)
    info = highs.getInfo()
    if not integral:
        if status != statuses.kOptimal:
            return Answer(STOPPED)
        return Answer(OPTIMAL, float(info.objective_function_value), x=np.array(highs.getSolution().col_value))
    if status not in (statuses.kOptimal, statuses.kTimeLimit, statuses.kIterationLimit, statuses.kSolutionLimit):
        return Answer(STOPPED)
    dual = float(info.mip_dual_bound)
    value = float(info.objective_function_value)
    return Answer(OPTIMAL if status == statuses.kOptimal else STOPPED,
                  value if np.isfinite(value) else None, dual if np.isfinite(dual) else None,
                  float(info.mip_gap), np.array(highs.getSolution().col_value))

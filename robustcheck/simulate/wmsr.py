"""The W-MSR simulator (docs/definitions.md, *W-MSR*), vectorised with numpy.

At each step t every normal agent i

1. collects x_j[t] for j in J_i = V_i ∪ {i} (a Byzantine j sends a value per arc);
2. removes, among the values strictly greater than x_i[t], all of them when
   there are F or fewer, else the F largest; symmetrically for the values
   strictly smaller; values equal to x_i[t] are never removed;
3. sets x_i[t+1] to a convex combination of the remaining set R_i[t] (own
   value included): uniform weights by default, seeded random weights with
   every weight >= alpha and the weights summing to 1, or fixed weights from
   the graph file (:mod:`.weights`), renormalised proportionally over R_i[t].

Leaders that do not misbehave set x[t+1] = x_r[t+1]; misbehaving agents follow
a :class:`~robustcheck.simulate.adversaries.Behavior`.

Why the vectorisation is exact: once the received values of row i (own value
included) are sorted ascending, the values strictly smaller than x_i[t] come
first and the strictly greater ones last, so R_i[t] is the contiguous block of
sorted positions [min(less, F), |J_i| - min(greater, F)). Rows are padded to
the largest in-degree with +inf, which sorts last and is never counted as
"greater" (the padding count is subtracted).

Measurements (:class:`Measurements`), with ``tol``:

* ``final_spread``: max - min of the normal agents at the final step T.
* ``max_error``: max over normal i of |x_i[T] - x_r[T]| (None without leaders).
* ``converged_step``: the first step t such that at every step s in t..T
  every normal agent is within ``tol`` of the target: x_r[s] with leaders,
  else the consensus estimate c = (min + max)/2 of the normal agents at T.
  None when the condition fails at T.
* ``in_hull``: the invariant of the paper's Lemma 3 (m̄[t], M̄[t]). For every
  interval [t1, t2) on which x_r is constant (clipped to 0..T, the last one
  including T), every normal agent stays, for t in [t1, t2), inside
  [m̄[t1], M̄[t1]] with m̄[t1] = min(min_i x_i[t1], x_r[t1]) and
  M̄[t1] = max(max_i x_i[t1], x_r[t1]) over normal i. At a switch t1 the normal
  values are those computed from step t1-1, before they could see the new
  x_r. Without leaders the single interval is 0..T and the hull is that of the
  normal agents' initial values (the resilient asymptotic consensus
  guarantee of LeBlanc et al. 2013). A slack of 1e-9 * max(1, |bound|)
  absorbs floating-point rounding.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass
from functools import partial
from typing import Any

import numpy as np

from ..errors import InvalidParameter, brief
from ..graph import Digraph
from .adversaries import Behavior, adversary_model
from .weights import ArcWeights

__all__ = ["MAX_VALUES", "check_steps", "check_seed", "check_tol", "check_range",
           "Reference", "Simulation", "Measurements", "simulate", "wmsr_step", "random_weights",
           "uniform_initial", "HULL_SLACK"]

#: Relative slack of the hull check, for floating-point rounding.
HULL_SLACK = 1e-9


@dataclass(frozen=True)
class Reference:
    """A piecewise-constant reference x_r: ``pieces`` = ((start step, value), ...), first at step 0."""

    pieces: tuple[tuple[int, float], ...]

    def __post_init__(self) -> None:
        if not self.pieces:
            raise InvalidParameter("the reference needs at least one (step, value) piece")
        starts = [s for s, _ in self.pieces]
        if starts[0] != 0:
            raise InvalidParameter(f"the reference must start at step 0, not {starts[0]}")
        if any(b <= a for a, b in zip(starts, starts[1:])):
            raise InvalidParameter("the reference's steps must increase strictly")
        if not all(np.isfinite(v) for _, v in self.pieces):
            raise InvalidParameter("the reference's values must be finite")

    @classmethod
    def constant(cls, value: float) -> Reference:
        return cls(((0, float(value)),))

    @classmethod
    def parse(cls, text: str) -> Reference:
        """``"0:30,100:-20,200:0"`` (step:value pairs), or one number for a constant.

        >>> Reference.parse("0:30,100:-20").pieces
        ((0, 30.0), (100, -20.0))
        """
        pieces = []
        for item in (x.strip() for x in text.split(",")):
            step, sep, value = item.partition(":")
            try:
                pieces.append((int(step), float(value)) if sep else (0, float(step)))
            except ValueError:
                raise InvalidParameter(f"--reference: {item!r} is not STEP:VALUE (e.g. 0:30,100:-20)") from None
        return cls(tuple(pieces))

    def values(self, steps: int) -> np.ndarray:
        """x_r[t] for t = 0..steps."""
        out = np.empty(steps + 1)
        for start, end, value in self.intervals(steps):
            out[start:end] = value
        return out

    def intervals(self, steps: int) -> list[tuple[int, int, float]]:
        """(t1, t2, value): x_r = value on [t1, t2), clipped to 0..steps (the last t2 is steps+1)."""
        out = []
        for (start, value), following in zip(self.pieces, list(self.pieces[1:]) + [(steps + 1, 0.0)]):
            if start <= steps:
                out.append((start, min(following[0], steps + 1), float(value)))
        return out

    def to_list(self) -> list[list[float]]:
        return [[int(s), float(v)] for s, v in self.pieces]


@dataclass(frozen=True)
class Measurements:
    """What a run showed; see the module docstring for the exact definitions."""

    final_spread: float
    max_error: float | None
    converged_step: int | None
    in_hull: bool
    tol: float
    intervals: tuple[dict[str, Any], ...] = ()

    def to_dict(self) -> dict[str, Any]:
        return {"final_spread": self.final_spread, "max_error": self.max_error,
                "converged_step": self.converged_step, "in_hull": self.in_hull,
                "tol": self.tol, "intervals": [dict(i) for i in self.intervals]}


@dataclass(frozen=True, eq=False)
class Simulation:
    """A finished run: the trajectory of every agent and the measurements.

    Everything a user reads is keyed by node label: :attr:`leaders`,
    :attr:`adversaries` and :attr:`normal` (labels), :attr:`trajectories`
    (label -> x[t] for t = 0..T), :attr:`final_values` (label -> x[T]) and
    :meth:`role`. The index-level record stays for the simulator's own
    code: ``values[t, i]`` is x_i[t] for the node of index i (columns in
    node order, ``D.labels``; for a Byzantine adversary, its phase-0 value),
    and ``leader_indices``, ``adversary_indices``, :attr:`normal_indices`.
    ``reference`` is x_r[t] (None without leaders).
    """

    D: Digraph
    F: int
    leader_indices: frozenset[int]
    adversary_indices: frozenset[int]
    behavior: Behavior
    steps: int
    values: np.ndarray
    reference: np.ndarray | None
    reference_pieces: Reference | None
    measurements: Measurements
    model: dict[str, Any]
    seed: int
    weights: str = "uniform"
    sent: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None

    # ``sent`` (Byzantine runs only): (sources, receivers, values) by node
    # index, with values[t, e] the value that sources[e] sent to receivers[e] at step t.

    @property
    def leaders(self) -> frozenset[Hashable]:
        """The leaders' labels (those in :attr:`adversaries` misbehave; the others follow x_r)."""
        return frozenset(self.D.labels[i] for i in self.leader_indices)

    @property
    def adversaries(self) -> frozenset[Hashable]:
        """The misbehaving agents' labels."""
        return frozenset(self.D.labels[i] for i in self.adversary_indices)

    @property
    def normal_indices(self) -> list[int]:
        return [i for i in range(self.D.n) if i not in self.leader_indices and i not in self.adversary_indices]

    @property
    def normal(self) -> list[Hashable]:
        """The normal agents' labels, in node order."""
        return [self.D.labels[i] for i in self.normal_indices]

    @property
    def trajectories(self) -> dict[Hashable, np.ndarray]:
        """Label -> the agent's values x[0..T] (a read-only view of a column of ``values``)."""
        view = self.values.view()
        view.flags.writeable = False
        return {label: view[:, i] for i, label in enumerate(self.D.labels)}

    @property
    def final_values(self) -> dict[Hashable, float]:
        """Label -> the agent's value x[T] at the last step."""
        return {label: float(value) for label, value in zip(self.D.labels, self.values[-1])}

    def role(self, label: Hashable) -> str:
        """``"adversary"``, ``"leader"`` or ``"normal"`` for the agent ``label``."""
        return self.role_at(self.D.resolve_each([label], "the agent")[0])

    def role_at(self, i: int) -> str:
        """:meth:`role` of the node of index ``i``."""
        return "adversary" if i in self.adversary_indices else "leader" if i in self.leader_indices else "normal"


#: The most values one run records: (steps + 1) x n, 8 bytes each (160 MB). simulate and replay both
#: keep every agent's value at every step, so both refuse a longer run before allocating it.
MAX_VALUES = 20_000_000


def check_steps(n: int, steps: Any, name: str = "steps", least: int = 0) -> int:
    """``steps`` if it is an integer >= ``least`` whose (steps + 1) x n values fit :data:`MAX_VALUES`.

    The one bound on the length of a run, for :func:`simulate` and the
    replay; ``name`` is how the message names the parameter (``--steps`` on
    the command line).
    """
    if isinstance(steps, bool) or not isinstance(steps, (int, np.integer)):
        raise InvalidParameter(f"{name} must be an integer, got {brief(steps)}")
    if steps < least:
        raise InvalidParameter(f"{name} must be >= {least}, got {steps}")
    n = max(n, 1)
    if (steps + 1) * n > MAX_VALUES:
        raise InvalidParameter(f"{name} {steps} is too many for {n} agent{'s' if n != 1 else ''}: a run keeps "
                               f"(steps + 1) x n values, at most {MAX_VALUES:,} (so at most "
                               f"{MAX_VALUES // n - 1:,} steps here)")
    return int(steps)


def check_seed(seed: Any, name: str = "seed") -> int:
    """``seed`` if it is a non-negative integer (what numpy's SeedSequence takes)."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InvalidParameter(f"{name} must be a non-negative integer, got {brief(seed)}")
    return int(seed)


def check_tol(tol: Any, name: str = "tol") -> float:
    """``tol`` if it is a finite positive number (nan and inf say nothing about convergence)."""
    try:
        value = float(tol)
    except (TypeError, ValueError, OverflowError):
        raise InvalidParameter(f"{name} must be a positive number, got {brief(tol)}") from None
    if not (np.isfinite(value) and value > 0):
        raise InvalidParameter(f"{name} must be a finite positive number, got {brief(tol)}")
    return value


def check_range(low: Any, high: Any, name: str = "initial") -> tuple[float, float]:
    """(low, high) for uniform initial values: finite, low <= high, and high - low finite too."""
    try:
        a, b = float(low), float(high)
    except (TypeError, ValueError, OverflowError):
        raise InvalidParameter(f"{name}: LOW and HIGH must be numbers, got {brief(low)}, {brief(high)}") from None
    if not (np.isfinite(a) and np.isfinite(b)):
        raise InvalidParameter(f"{name}: LOW and HIGH must be finite, got {a:g}, {b:g}")
    if not a <= b:
        raise InvalidParameter(f"{name}: LOW must not exceed HIGH, got {a:g}, {b:g}")
    if not np.isfinite(b - a):
        raise InvalidParameter(f"{name}: HIGH - LOW must be a finite number, got {a:g}, {b:g}")
    return a, b


def uniform_initial(n: int, low: float, high: float, rng: np.random.Generator) -> np.ndarray:
    """Initial values uniform in [low, high] (Section 6 of the paper uses [-25, 25])."""
    return rng.uniform(low, high, size=n)


def random_weights(mask: np.ndarray, alpha: float, rng: np.random.Generator) -> np.ndarray:
    """Random weights on the True entries of each row: each >= alpha, each row sums to 1.

    w = alpha + (1 - m alpha) u / sum(u), u uniform in (0, 1], m = entries of
    the row; this needs m alpha <= 1, which the caller guarantees.
    """
    u = rng.uniform(1e-12, 1.0, size=mask.shape) * mask
    m = mask.sum(axis=1, keepdims=True)
    return np.where(mask, alpha + (1.0 - m * alpha) * u / u.sum(axis=1, keepdims=True), 0.0)


def wmsr_step(received: np.ndarray, degree_plus_one: np.ndarray, F: int,
              alpha: float | None = None, rng: np.random.Generator | None = None,
              fixed: np.ndarray | None = None) -> np.ndarray:
    """One W-MSR update for a batch of agents.

    Parameters
    ----------
    received
        Shape (rows, width): column 0 is the agent's own value, the next
        ``degree_plus_one[k] - 1`` columns the values it received, the rest
        padding, which must be +inf.
    degree_plus_one
        |J_i| for each row.
    F
        The W-MSR parameter.
    alpha, rng
        Random weights bounded below by ``alpha`` (see :func:`random_weights`);
        None for uniform weights.
    fixed
        Fixed weights aligned with ``received`` (0 on padding): w_ij of the
        value in each column. The kept ones are renormalised to sum to 1
        (:mod:`robustcheck.simulate.weights`); ties are cut in column order.

    Returns
    -------
    numpy.ndarray
        x_i[t+1] for each row.
    """
    own = received[:, :1]
    if fixed is not None:
        # A stable sort, so that equal values keep their column order and the
        # weight removed with one of them is always the same.
        permutation = np.argsort(received, axis=1, kind="stable")
        ordered = np.take_along_axis(received, permutation, axis=1)
    else:
        ordered = np.sort(received, axis=1)
    width = received.shape[1]
    less = (ordered < own).sum(axis=1)
    greater = (ordered > own).sum(axis=1) - (width - degree_plus_one)  # padding is +inf, not a value
    low = np.minimum(less, F)
    high = degree_plus_one - np.minimum(greater, F)
    position = np.arange(width)[None, :]
    kept = (position >= low[:, None]) & (position < high[:, None])
    values = np.where(kept, ordered, 0.0)
    if fixed is not None:
        weight = np.where(kept, np.take_along_axis(fixed, permutation, axis=1), 0.0)
        return (values * weight).sum(axis=1) / weight.sum(axis=1)
    if alpha is None or rng is None:
        return values.sum(axis=1) / (high - low)
    return (values * random_weights(kept, alpha, rng)).sum(axis=1)


def _interval_report(normal_values: np.ndarray, xr: np.ndarray | None, start: int, end: int,
                     target: np.ndarray, tol: float) -> dict[str, Any]:
    block = normal_values[start:end]
    low, high = block[0].min(), block[0].max()
    if xr is not None:
        low, high = min(low, xr[start]), max(high, xr[start])
    slack_low = HULL_SLACK * max(1.0, abs(low))
    slack_high = HULL_SLACK * max(1.0, abs(high))
    inside = bool((block >= low - slack_low).all() and (block <= high + slack_high).all())
    error = np.abs(block - target[start:end, None]).max(axis=1)
    return {"start": start, "end": end - 1, "hull": [float(low), float(high)], "in_hull": inside,
            "final_error": float(error[-1]), "converged_step": _settled(error, tol, start)}


def _settled(error: np.ndarray, tol: float, offset: int) -> int | None:
    """First index after which ``error`` stays <= tol (plus offset), None if it ends above."""
    bad = np.flatnonzero(error > tol)
    if bad.size == 0:
        return offset
    last = int(bad[-1]) + 1
    return offset + last if last < error.size else None


def measure_run(values: np.ndarray, normal: Sequence[int], xr: np.ndarray | None,
                intervals: list[tuple[int, int, float]], tol: float) -> Measurements:
    """The :class:`Measurements` of a trajectory (module docstring gives the definitions)."""
    normal_values = values[:, list(normal)]
    final = normal_values[-1]
    spread = float(final.max() - final.min())
    if xr is None:
        target = np.full(values.shape[0], (final.max() + final.min()) / 2)
        max_error = None
        intervals = [(0, values.shape[0], float("nan"))]
    else:
        target = xr
        max_error = float(np.abs(final - xr[-1]).max())
    error = np.abs(normal_values - target[:, None]).max(axis=1)
    reports = []
    for start, end, value in intervals:
        report = _interval_report(normal_values, xr, start, end, target, tol)
        if xr is not None:
            report["value"] = value
        reports.append(report)
    return Measurements(final_spread=spread, max_error=max_error, converged_step=_settled(error, tol, 0),
                        in_hull=all(r["in_hull"] for r in reports), tol=tol, intervals=tuple(reports))


def simulate(
    D: Digraph,
    F: int,
    *,
    leaders: Sequence[int] = (),
    adversaries: Sequence[int] = (),
    behavior: Behavior | None = None,
    reference: Reference | None = None,
    initial: np.ndarray | tuple[float, float] = (-25.0, 25.0),
    steps: int = 200,
    seed: int = 0,
    alpha: float | None = None,
    tol: float = 1e-3,
    weights: ArcWeights | None = None,
) -> Simulation:
    """Run W-MSR with parameter F on D.

    Parameters
    ----------
    D
        The communication digraph.
    F
        W-MSR parameter (values filtered on each side).
    leaders, adversaries
        Node indices. A leader in ``adversaries`` misbehaves (the paper's
        untrusted leaders); the others follow x_r.
    behavior
        The rule of every misbehaving agent (default: constant 100).
    reference
        x_r; required when some leader follows it, ignored otherwise.
    initial
        (low, high) for seeded uniform initial values, or an array of n
        values (entries of leaders and adversaries are ignored).
    steps
        Number of updates T; the trajectory has T+1 rows.
    seed
        Seeds the initial values, random rules and random weights (separate
        streams, so changing one never changes another).
    alpha
        None for uniform weights; else random weights with every weight >= alpha.
    weights
        Fixed weights (:func:`robustcheck.simulate.weights.read_weights`),
        renormalised over the kept values at each step; not with ``alpha``.
    tol
        Tolerance of the convergence measurement.

    Raises
    ------
    InvalidParameter
        On F < 0, steps < 0, no normal agent, missing reference, an alpha that
        no weight vector can meet (alpha * |J_i| > 1), or a bad initial array.
    """
    n = D.n
    L, A = frozenset(leaders), frozenset(adversaries)
    behavior = behavior or Behavior("constant", {"value": 100.0})
    if F < 0:
        raise InvalidParameter(f"F must be >= 0, got {F}")
    steps = check_steps(n, steps)
    seed = check_seed(seed)
    tol = check_tol(tol)
    if isinstance(initial, tuple):
        initial = check_range(*initial)
    normal = [i for i in range(n) if i not in L and i not in A]
    following = L - A
    width = _check_agents(D, normal, following, reference, weights, alpha)

    init_seed, behavior_seed, weight_seed = np.random.SeedSequence(seed).spawn(3)
    rng_weights = np.random.default_rng(weight_seed)
    x0 = _initial_values(n, initial, init_seed)
    xr = reference.values(steps) if (reference is not None and L) else None
    adversary_list = sorted(A)
    behavior_rng = np.random.default_rng(behavior_seed)
    states = behavior.states(steps, [D.labels[a] for a in adversary_list], behavior_rng)

    table, size = _received_table(D, normal, width)
    fixed = weights.table(normal, table) if weights is not None else None
    byzantine = None
    sent = None
    if behavior.byzantine and A:
        arc_rows, arc_cols = np.nonzero(np.isin(table[:, 1:], adversary_list))
        arc_cols = arc_cols + 1
        arc_values = behavior.arc_values(steps, arc_rows.size, behavior_rng)
        byzantine = (arc_rows, arc_cols, arc_values)
        sent = (table[arc_rows, arc_cols], np.asarray(normal)[arc_rows], arc_values)

    step = partial(wmsr_step, F=F, alpha=alpha, rng=rng_weights, fixed=fixed)
    values = _trajectory(x0, steps, table, size, step, normal, following, xr, adversary_list, states, byzantine)
    intervals = reference.intervals(steps) if xr is not None and reference is not None else []
    measurements = measure_run(values, normal, xr, intervals, tol)
    model = adversary_model(D.in_neighbors, F, A, normal)
    return Simulation(D=D, F=F, leader_indices=L, adversary_indices=A, behavior=behavior, steps=steps, values=values,
                      reference=xr, reference_pieces=reference if xr is not None else None,
                      measurements=measurements, model=model, seed=seed,
                      weights=(weights.describe() if weights is not None else
                               "uniform" if alpha is None else f"random, alpha = {alpha:g}"), sent=sent)


def _check_agents(D: Digraph, normal: Sequence[int], following: frozenset[int], reference: Reference | None,
                  weights: ArcWeights | None, alpha: float | None) -> int:
    """Refuse a run with no normal agent, leaders without x_r, or weights that cannot apply; returns the
    table width, the largest |J_i| of a normal agent."""
    if not normal:
        raise InvalidParameter("every agent is a leader or an adversary: there is no normal agent to simulate")
    if following and reference is None:
        raise InvalidParameter("leaders need a reference x_r (reference)")
    width = max(D.in_degrees[i] for i in normal) + 1
    if weights is not None and alpha is not None:
        raise InvalidParameter("give either alpha (random weights) or fixed weights, not both")
    if weights is not None and len(weights.own) != D.n:
        raise InvalidParameter(f"the weights are for {len(weights.own)} agents, the graph has {D.n}")
    if alpha is not None and not (alpha > 0 and alpha * width <= 1):
        raise InvalidParameter(f"alpha must be in (0, 1/{width}] so that weights >= alpha can sum to 1 "
                               f"(the largest |J_i| of a normal agent is {width}), got {alpha}")
    return width


def _initial_values(n: int, initial: np.ndarray | tuple[float, float], init_seed: np.random.SeedSequence
                    ) -> np.ndarray:
    """x[0]: seeded uniform values in a (low, high) range, or the n finite values given."""
    if isinstance(initial, tuple):
        return uniform_initial(n, initial[0], initial[1], np.random.default_rng(init_seed))
    x0 = np.asarray(initial, dtype=float)
    if x0.shape != (n,) or not np.isfinite(x0).all():
        raise InvalidParameter(f"initial values must be {n} finite numbers, got shape {x0.shape}")
    return x0


def _received_table(D: Digraph, normal: Sequence[int], width: int) -> tuple[np.ndarray, np.ndarray]:
    """Row k of the received-value table is normal agent normal[k]; column 0 is its own value, then its
    in-neighbours; index n points at a +inf pad. Also |J_i| of each row."""
    n = D.n
    table = np.full((len(normal), width), n, dtype=np.intp)
    size = np.empty(len(normal), dtype=np.intp)
    for k, i in enumerate(normal):
        sources = sorted(D.in_neighbors[i])
        table[k, 0] = i
        table[k, 1:1 + len(sources)] = sources
        size[k] = len(sources) + 1
    return table, size


def _trajectory(x0: np.ndarray, steps: int, table: np.ndarray, size: np.ndarray,
                step: Callable[[np.ndarray, np.ndarray], np.ndarray], normal: Sequence[int],
                following: frozenset[int], xr: np.ndarray | None, adversary_list: list[int], states: np.ndarray,
                byzantine: tuple[np.ndarray, np.ndarray, np.ndarray] | None) -> np.ndarray:
    """x[0..T]: normal agents by ``step`` (W-MSR), leaders following x_r, misbehaving agents their states
    (and, when Byzantine, the value of each of their arcs, ``byzantine``: rows, columns, values per step)."""
    n = x0.size
    values = np.empty((steps + 1, n))
    current = np.append(x0, np.inf)
    follow_idx = np.fromiter(following, dtype=np.intp, count=len(following))
    adv_idx = np.asarray(adversary_list, dtype=np.intp)
    if follow_idx.size and xr is not None:
        current[follow_idx] = xr[0]
    if adv_idx.size:
        current[adv_idx] = states[0]
    normal_idx = np.asarray(normal, dtype=np.intp)
    values[0] = current[:n]
    for t in range(steps):
        received = current[table]
        if byzantine is not None:
            arc_rows, arc_cols, arc_values = byzantine
            received[arc_rows, arc_cols] = arc_values[t]
        current[normal_idx] = step(received, size)
        if follow_idx.size and xr is not None:
            current[follow_idx] = xr[t + 1]
        if adv_idx.size:
            current[adv_idx] = states[t + 1]
        values[t + 1] = current[:n]
    return values


def downsample(steps: int, limit: int = 200) -> np.ndarray:
    """At most ``limit`` recorded steps, evenly spread, always including 0 and ``steps``."""
    if steps + 1 <= limit:
        return np.arange(steps + 1)
    return np.unique(np.round(np.linspace(0, steps, limit)).astype(int))


def trajectory_dict(sim: Simulation, limit: int = 200) -> dict[str, Any]:
    """The ``trajectory`` object of the replay JSON contract (labels, downsampled)."""
    chosen = downsample(sim.steps, limit)
    labels: list[Hashable] = list(sim.D.labels)
    return {
        "steps": [int(t) for t in chosen],
        "agents": labels,
        "values": [[float(v) for v in sim.values[t]] for t in chosen],
        "roles": {str(label): sim.role_at(i) for i, label in enumerate(labels)},
    }

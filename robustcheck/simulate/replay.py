"""Counterexample replay: turn a ``fails`` certificate into a W-MSR attack and run it.

Values used: a = -10, b = 10, x_r = 20 (:data:`LOW`, :data:`HIGH`,
:data:`REFERENCE`). Agents that the construction does not pin start strictly
between the pinned values (seeded).

``r-robust`` with (S1, S2), replayed with F = r - 1
    S1 starts at a, S2 at b, everyone else strictly between; no adversaries.
    Each node of S1 has at most r - 1 = F in-neighbours outside S1, all with
    values >= a, so W-MSR removes every one that differs from a: S1 stays at
    a, and symmetrically S2 at b, forever. The normal spread stays b - a.
``rs-robust`` with (S1, S2) at (r, s), replayed with F = max(r, s) - 1
    The adversaries are X_S1 ∪ X_S2 (at most s - 1 <= F of them: F-total);
    those in S1 hold a, those in S2 hold b. The other nodes of S1 and S2 have
    at most r - 1 <= F in-neighbours outside their set, so they never move
    (LeBlanc et al. 2013, the necessity half of Theorem 1 there). For r = s =
    F + 1 this is exactly "not (F+1, F+1)-robust, so F-total W-MSR fails".
``strong`` (r, leaders, C) and ``tlf`` (F, leaders, C)
    C stays at a while the leaders hold x_r = 20 != a. An adversary set A
    outside C (for TLF also outside the leaders, which are trusted) holding a
    makes every node of C filter all its other outside in-neighbours if each
    has at most F non-adversarial in-neighbours outside C; A must be F-local
    (|V_i ∩ A| <= F for every normal i). When every node of C already has at
    most F outside in-neighbours (the case r <= F + 1), A is empty. Otherwise
    (the case r = 2F + 1 of Theorem 1) A is synthesised with SAT (PySAT
    cardinality constraints), minimising |A|; when the formula is
    unsatisfiable, the report
    says plainly: "the sufficient condition fails, but no constant F-local
    attack exists" and runs C at a without adversaries to show what happens.
    Default F: tlf uses its F; strong uses F = (r-1)/2 for odd r (the
    Theorem 1 reading r = 2F+1) and F = r - 1 for even r.
``r-reachable``
    Not replayable: one set that is not r-reachable does not by itself stop
    consensus (the other agents may agree with it).

The replay asserts its failure at the final step: a normal spread of at least
b - a (robust, rs-robust), or a maximum error to x_r of at least |x_r - a|
with C still at a (strong, tlf).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..engines.base import Deadline
from ..engines.solvers import sat_solver, solve_sat
from ..errors import InternalError, InvalidParameter
from ..graph import Digraph
from ..properties import from_params
from ..records import REPLAY
from ..result import Result, Verdict
from .adversaries import Behavior
from .weights import ArcWeights
from .wmsr import MAX_VALUES, Reference, Simulation, simulate, trajectory_dict
from .wmsr import check_steps as wmsr_check_steps

__all__ = ["Attack", "Replay", "plan_attack", "replay", "synthesise_adversaries", "check_steps", "LOW", "HIGH",
           "REFERENCE", "NO_ATTACK", "MAX_VALUES"]

LOW, HIGH, REFERENCE = -10.0, 10.0, 20.0
#: The sentence the report uses when no constant F-local attack exists.
NO_ATTACK = "the sufficient condition fails, but no constant F-local attack exists"
_RELATIVE = 1e-9

def check_steps(D: Digraph | None, steps: int) -> None:
    """Refuse a number of replay steps below 1, or one whose trajectory would not fit :data:`MAX_VALUES`.

    The simulation keeps every agent's value at every step, so the limit is
    checked against the graph's n (against n = 1 when ``D`` is None) before
    anything is allocated; the rule is :func:`robustcheck.simulate.wmsr.check_steps`,
    the one :func:`~robustcheck.simulate.wmsr.simulate` applies.
    """
    wmsr_check_steps(D.n if D is not None else 1, steps, "--steps", least=1)


@dataclass(frozen=True)
class Attack:
    """A planned attack: who misbehaves, what everyone starts at, what failure to expect."""

    kind: str
    description: str
    F: int
    adversaries: frozenset[int]
    behavior: Behavior
    leaders: frozenset[int]
    reference: Reference | None
    initial: np.ndarray
    pinned: Mapping[str, tuple[frozenset[int], float]]  # name -> (nodes, value they must keep)
    exists: bool = True
    note: str = ""
    #: The construction (:data:`PLANS`): ``pairs`` or ``leaders``.
    plan: str = "pairs"


@dataclass(frozen=True, eq=False)
class Replay:
    """An attack and what running it measured."""

    attack: Attack
    simulation: Simulation
    failure_shown: bool
    failure: str
    certificate: Any = None

    def to_dict(self, limit: int = 200) -> dict[str, Any]:
        """The replay JSON contract (see the module docstring of ``robustcheck.cli.replay``); its keys, their
        order and types are declared in :data:`robustcheck.records.REPLAY`."""
        from types import SimpleNamespace

        sim, attack, D = self.simulation, self.attack, self.simulation.D
        m = sim.measurements
        return REPLAY.write(SimpleNamespace(
            attack=attack.description,
            F=attack.F,
            adversaries=D.label_list(attack.adversaries),
            behavior=attack.behavior.describe() if attack.adversaries else "none",
            leaders=D.label_list(attack.leaders),
            reference=attack.reference.to_list() if attack.reference is not None and attack.leaders else [],
            steps=sim.steps,
            measured={"final_spread": m.final_spread, "max_error": m.max_error,
                      "converged_step": m.converged_step, "in_hull": m.in_hull},
            failure_shown=self.failure_shown,
            failure=self.failure,
            trajectory=trajectory_dict(sim, limit),
            kind=attack.kind,
            attack_exists=attack.exists,
            adversary_model=dict(sim.model),
            certificate=self.certificate,
            pinned={name: {"nodes": D.label_list(nodes), "value": value}
                    for name, (nodes, value) in attack.pinned.items()},
            note=attack.note,
            weights=sim.weights,
        ))


def _between(n: int, low: float, high: float, rng: np.random.Generator) -> np.ndarray:
    """Values strictly inside (low, high)."""
    return low + (high - low) * rng.uniform(0.05, 0.95, size=n)


def _indices(D: Digraph, labels: Any, what: str) -> frozenset[int]:
    return D.resolve(labels or (), f"the certificate's {what}", by_text=True)


def synthesise_adversaries(D: Digraph, F: int, C: frozenset[int], leaders: frozenset[int],
                           trusted: bool, deadline: Deadline | None = None) -> tuple[str, frozenset[int] | None]:
    """Find a smallest F-local A outside C leaving each i in C at most F non-adversarial outside in-neighbours.

    Candidates are V \\ C, minus the leaders when they are ``trusted`` (TLF).
    Normal agents (neither leader nor adversary) must see at most F
    adversaries. The constraints are cardinality constraints over one SAT
    variable ("a", j) per candidate j (PySAT); |A| is minimised by trying
    bounds 0, 1, 2, ... Returns ``("found", A)``, ``("none", None)`` when
    even A = all candidates is unsatisfiable (a proof that no such set
    exists), or ``("limit", None)`` when the deadline passes first.
    """
    from pysat.card import CardEnc, EncType  # lazy: the solver is only needed here
    from pysat.formula import CNF, IDPool

    deadline = deadline or Deadline(None)

    candidates = [j for j in range(D.n) if j not in C and not (trusted and j in leaders)]
    pool = IDPool()
    chosen = {j: pool.id(("a", j)) for j in candidates}
    formula = CNF()
    for i in sorted(C):
        outside = D.in_neighbors[i] - C
        fixed = len(outside - set(chosen))  # non-adversarial whatever we choose
        if fixed > F:
            return "none", None
        attackable = [chosen[j] for j in sorted(outside) if j in chosen]
        # At most F non-adversarial outside in-neighbours: at least |outside| - F of them adversarial.
        need = len(outside) - F
        if need > 0:
            formula.extend(CardEnc.atleast(attackable, bound=need, vpool=pool, encoding=EncType.seqcounter).clauses)
    for i in range(D.n):
        if i in leaders:
            continue  # a leader is never a normal agent, adversary or not
        seen = [chosen[j] for j in sorted(D.in_neighbors[i]) if j in chosen]
        if len(seen) <= F:
            continue
        # F-local: a normal agent has at most F adversarial in-neighbours; an adversary (a_i true) is exempt,
        # so every clause of the encoding is relaxed by the literal a_i.
        relax = [chosen[i]] if i in chosen else []
        for clause in CardEnc.atmost(seen, bound=F, vpool=pool, encoding=EncType.seqcounter).clauses:
            formula.append(clause + relax)
    solver = sat_solver(clauses=formula.clauses)
    try:
        answer = solve_sat(solver, [], deadline)
        if not answer:
            return ("none" if answer is False else "limit"), None
        for bound in range(len(candidates) + 1):
            limit = CardEnc.atmost(list(chosen.values()), bound=bound, vpool=pool, encoding=EncType.seqcounter)
            # A fresh selector literal switches each bound's constraint on for this call only.
            selector = pool.id(("bound", bound))
            for clause in limit.clauses:
                solver.add_clause(clause + [-selector])
            answer = solve_sat(solver, [selector], deadline)
            if answer is None:
                return "limit", None
            if answer:
                model = {lit for lit in solver.get_model() if lit > 0}
                return "found", frozenset(j for j, var in chosen.items() if var in model)
    finally:
        solver.delete()
    return "none", None  # unreachable: the unbounded formula was satisfiable


def _check_blocking(D: Digraph, F: int, C: frozenset[int], A: frozenset[int], leaders: frozenset[int]) -> bool:
    """The attack condition, checked directly (independently of the SAT encoding)."""
    blocked = all(len(D.in_neighbors[i] - C - A) <= F for i in C)
    normal = [i for i in range(D.n) if i not in A and i not in leaders]
    local = all(len(D.in_neighbors[i] & A) <= F for i in normal)
    return blocked and local and not (A & C)


def plan_attack(D: Digraph, result: Result, F: int | None = None, seed: int = 0) -> Attack:
    """The attack a ``fails`` result's certificate predicts (module docstring gives the constructions).

    The property's type says which construction applies
    (:attr:`~robustcheck.properties.Property.replayed_by`: :data:`PLANS`).

    Raises
    ------
    InvalidParameter
        When the result is not ``fails``, the property is not replayable,
        the certificate does not match the graph, or the given F is too small
        for the construction.
    """
    if result.verdict is not Verdict.FAILS:
        raise InvalidParameter(f"replay needs a 'fails' verdict with a counterexample; this result {result.verdict}")
    prop = from_params(D, result.property, result.params, by_text=True)
    cert = result.certificate or {}
    rng = np.random.default_rng(np.random.SeedSequence(seed).spawn(2)[1])
    plan = PLANS.get(prop.replayed_by or "")
    if plan is None:
        raise InvalidParameter(prop.not_replayable or f"property {prop.name!r} is not replayable")
    if not isinstance(cert, Mapping):
        raise InvalidParameter(f"the certificate must be an object of sets, got {cert!r}"[:200])
    witness = {key: _indices(D, cert.get(key), key) for key in prop.counterexample_keys}
    if not all(witness.values()):
        raise InvalidParameter(f"the certificate has an empty {next(k for k, v in witness.items() if not v)}")
    if not prop.is_counterexample(D, witness):
        raise InvalidParameter(f"the certificate does not check: {' and '.join(witness)} is not a counterexample to "
                               f"{prop.describe(D)} in this graph, so there is no attack to replay")
    return plan(D, prop, witness, F, rng)


def _pair_attack(D: Digraph, prop: Any, witness: Mapping[str, frozenset[int]], F: int | None,
                 rng: np.random.Generator) -> Attack:
    """S1 held at LOW and S2 at HIGH; the members of X_S1^r and X_S2^r are adversaries holding their side's value.

    ``prop`` is (r, s)-robustness for s = ``prop.pair_s`` (r-robust: s = 1,
    where both X sets are empty and no adversary is needed).
    """
    S1, S2 = witness["S1"], witness["S2"]
    r, s = prop.r, prop.pair_s
    A1 = frozenset(i for i in S1 if len(D.in_neighbors[i] - S1) >= r)
    A2 = frozenset(i for i in S2 if len(D.in_neighbors[i] - S2) >= r)
    A = A1 | A2
    needed = max(r, s) - 1
    F = needed if F is None else F
    if max(r - 1, len(A)) > F:
        raise InvalidParameter(
            f"F = {F} is too small to replay this certificate: the nodes of S1 and S2 that must stay have up to "
            f"{r - 1} in-neighbours outside their set and there are {len(A)} adversaries; use F >= {max(r - 1, len(A))}")
    initial = _between(D.n, LOW, HIGH, rng)
    initial[list(S1)] = LOW
    initial[list(S2)] = HIGH
    adversary_list = sorted(A)
    behavior = Behavior.hold([LOW if a in S1 else HIGH for a in adversary_list])
    if prop.counts_reaching:
        description = (f"not {prop.describe(D)}: adversaries X_S1 ∪ X_S2 ({len(A)} <= F = {F}, F-total) hold "
                       f"{LOW:g} (in S1) and {HIGH:g} (in S2); the other nodes of S1 start at {LOW:g}, of S2 at "
                       f"{HIGH:g}, the rest strictly between (LeBlanc et al. 2013)")
    else:
        description = (f"not {prop.describe(D)}: S1 starts at {LOW:g}, S2 at {HIGH:g}, every other agent strictly "
                       f"between; {'no adversaries' if not A else f'{len(A)} adversaries'}; W-MSR with F = {F}")
    return Attack(kind=prop.name, description=description, F=F, adversaries=A, behavior=behavior,
                  leaders=frozenset(), reference=None, initial=initial,
                  pinned={"S1": (S1 - A, LOW), "S2": (S2 - A, HIGH)}, plan="pairs")


def _leader_attack(D: Digraph, prop: Any, witness: Mapping[str, frozenset[int]], F: int | None,
                   rng: np.random.Generator) -> Attack:
    """C held at LOW while the leaders hold the reference; an F-local adversary set blocks C where one exists."""
    C = witness["C"]
    leaders = prop.leaders
    trusted = prop.trusted
    r = prop.threshold
    F = prop.wmsr_F if F is None else F
    if F < 0:
        raise InvalidParameter(f"F must be >= 0, got {F}")
    A: frozenset[int]
    if all(len(D.in_neighbors[i] - C) <= F for i in C):
        status, A = "found", frozenset()
    else:
        status, found = synthesise_adversaries(D, F, C, leaders, trusted)
        A = found or frozenset()
    exists = status == "found"
    note = ""
    if exists and not _check_blocking(D, F, C, A, leaders):
        raise InternalError("the synthesised adversary set does not block C; this is a bug")
    if not exists:
        note = NO_ATTACK
        if not trusted and r - 1 > F:
            # Every node of C has at most r-1 outside in-neighbours, so W-MSR(r-1) is blocked with no adversary.
            note += (f" for F = {F} (with F = r - 1 = {r - 1} the certificate replays without "
                     f"adversaries: robustcheck replay RESULT.json -F {r - 1})")
        A = frozenset()
    initial = _between(D.n, LOW, REFERENCE, rng)
    initial[list(C)] = LOW
    adversary_list = sorted(A)
    what = "trusted leaders" if trusted else "leaders"
    if A:
        blocking = (f"an F-local adversary set of {len(A)} outside C{' and the leaders' if trusted else ''} "
                    f"holds {LOW:g}")
    elif exists:
        blocking = "no adversary is needed (each node of C has at most F in-neighbours outside C)"
    else:
        blocking = f"no adversaries ({note})"
    description = (f"{prop.condition} fails: "
                   f"C ({len(C)} agents) starts at {LOW:g} while the {what} hold x_r = {REFERENCE:g}; "
                   f"{blocking}; W-MSR with F = {F}")
    return Attack(kind=prop.name, description=description, F=F, adversaries=A,
                  behavior=Behavior.hold([LOW] * len(adversary_list)), leaders=leaders,
                  reference=Reference.constant(REFERENCE), initial=initial,
                  pinned={"C": (C, LOW)}, exists=exists, note=note, plan="leaders")


#: How each :attr:`~robustcheck.properties.Property.replayed_by` turns a counterexample into an attack.
PLANS = {"pairs": _pair_attack, "leaders": _leader_attack}


def replay(D: Digraph, result: Result, *, F: int | None = None, steps: int = 300, seed: int = 0,
           tol: float = 1e-3, weights: ArcWeights | None = None) -> Replay:
    """Plan the attack of a ``fails`` result, run it, and say whether the predicted failure is measured.

    ``weights``: fixed W-MSR weights (:mod:`robustcheck.simulate.weights`);
    default uniform. Raises InvalidParameter for a number of steps
    :func:`check_steps` refuses.
    """
    check_steps(D, steps)
    attack = plan_attack(D, result, F=F, seed=seed)
    sim = simulate(D, attack.F, leaders=sorted(attack.leaders), adversaries=sorted(attack.adversaries),
                   behavior=attack.behavior, reference=attack.reference, initial=attack.initial,
                   steps=steps, seed=seed, tol=tol, weights=weights)
    final = sim.values[-1]
    held = all(np.allclose(final[sorted(nodes)], value, rtol=0, atol=_RELATIVE * max(1.0, abs(value)))
               for nodes, value in attack.pinned.values() if nodes)
    m = sim.measurements
    if attack.plan == "pairs":
        gap = HIGH - LOW
        shown = held and m.final_spread >= gap * (1 - _RELATIVE)
        failure = (f"no consensus: S1 stays at {LOW:g} and S2 at {HIGH:g}; the normal agents' spread at step "
                   f"{steps} is {m.final_spread:g} (>= {gap:g})" if shown else
                   f"the predicted failure was not measured: final spread {m.final_spread:g}")
    else:
        gap = abs(REFERENCE - LOW)
        error = m.max_error if m.max_error is not None else 0.0
        shown = attack.exists and held and error >= gap * (1 - _RELATIVE)
        if not attack.leaders:
            failure = ("there are no leaders, so no agent holds x_r and there is no tracking to break (the paper's "
                       "Lemma 1: tracking an arbitrary x_r needs at least F+1 leaders)")
        elif shown:
            failure = (f"no tracking: C stays at {LOW:g} while x_r = {REFERENCE:g}; the maximum error to x_r at "
                       f"step {steps} is {error:g} (>= {gap:g})")
        elif not attack.exists:
            failure = f"{attack.note}; without adversaries the maximum error at step {steps} is {error:g}"
        else:
            failure = f"the predicted failure was not measured: maximum error {error:g}"
    return Replay(attack=attack, simulation=sim, failure_shown=bool(shown), failure=failure,
                  certificate=result.certificate)

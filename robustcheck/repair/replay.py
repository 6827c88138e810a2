"""The attack of the original counterexample, replayed before and after the repair.

:func:`robustcheck.simulate.replay.replay` turns the ``fails`` certificate of
the original graph into a W-MSR attack (docs/definitions.md, *W-MSR*) and
shows the failure it predicts: S1 and S2 held apart, or C kept away from the
leaders' reference. Here the *same* attack (the same F, misbehaving agents
and their behaviour, leaders, reference and initial values) is run again on
the repaired graph, and the same measurements say whether it still works:
for r-robust and rs-robust whether S1 and S2 still stay at their values (the
normal agents' spread), for strong and tlf whether C catches up with x_r
(the largest error to the reference).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..graph import Digraph
from ..result import Result

__all__ = ["replay_repair"]

_RELATIVE = 1e-9


def replay_repair(D: Digraph, before: Result, repaired: Digraph, *, new_leaders: frozenset[int] = frozenset(),
                  steps: int = 300, seed: int = 0) -> dict[str, Any]:
    """``{"before": <replay object>, "after": {...}}`` (see the module docstring).

    ``before`` is the ``fails`` verdict on D; ``repaired`` is D with the
    repair's arcs (same labels); ``new_leaders`` (indices) hold the
    reference too after a leader/arc repair.
    """
    from ..simulate.replay import HIGH, LOW, REFERENCE, replay
    from ..simulate.wmsr import simulate, trajectory_dict

    first = replay(D, before, steps=steps, seed=seed)
    attack = first.attack
    leaders = sorted(attack.leaders | new_leaders) if attack.leaders or new_leaders else []
    sim = simulate(repaired, attack.F, leaders=leaders, adversaries=sorted(attack.adversaries - new_leaders),
                   behavior=attack.behavior, reference=attack.reference, initial=attack.initial, steps=steps,
                   seed=seed)
    final = sim.values[-1]
    held = all(np.allclose(final[sorted(nodes)], value, rtol=0, atol=_RELATIVE * max(1.0, abs(value)))
               for nodes, value in attack.pinned.values() if nodes)
    m = sim.measurements
    before_data = first.to_dict()
    if attack.plan == "pairs":
        gap = HIGH - LOW
        defeated = not held and m.final_spread < gap * (1 - _RELATIVE)
        statement = (f"after the repair the attack no longer holds S1 and S2 apart: the normal agents' spread at "
                     f"step {steps} is {m.final_spread:.6g} (it stays {gap:g} on the original graph)" if defeated else
                     f"the attack still holds the sets apart after the repair: spread {m.final_spread:.6g}")
    else:
        gap = abs(REFERENCE - LOW)
        error = m.max_error if m.max_error is not None else 0.0
        defeated = not held and error < gap * (1 - _RELATIVE)
        statement = (f"after the repair C catches up with x_r = {REFERENCE:g}: the largest error to x_r at step "
                     f"{steps} is {error:.6g} (it stays {gap:g} on the original graph)" if defeated else
                     f"C is still kept from x_r after the repair: largest error {error:.6g}")
    after = {
        "attack": attack.description,
        "F": attack.F,
        "adversaries": repaired.label_list(attack.adversaries - new_leaders),
        "leaders": repaired.label_list(leaders),
        "reference": before_data["reference"],
        "steps": sim.steps,
        "measured": {"final_spread": m.final_spread, "max_error": m.max_error, "converged_step": m.converged_step,
                     "in_hull": m.in_hull},
        "sets_held": bool(held),
        "attack_defeated": bool(defeated),
        "statement": statement,
        "adversary_model": dict(sim.model),
        "trajectory": trajectory_dict(sim),
    }
    return {"before": before_data, "after": after}

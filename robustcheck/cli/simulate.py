"""``robustcheck simulate``: run W-MSR on a graph file and print the measurements."""

from __future__ import annotations

import argparse
import json
import os
from typing import Any

from ..errors import InvalidParameter, brief
from ..files import check_file_target, write_file
from ._common import (
    Text,
    about_file,
    add_graph_arguments,
    emit_json,
    load_from_args,
    parse_labels,
    printable,
    say,
    stamp,
    text_lines,
    warn,
    write_text,
)

__all__ = ["add_parser", "run", "parse_initial", "simulation_dict", "format_simulation", "model_warnings", "settling",
           "add_weights_argument", "file_weights"]


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "simulate", help="run the W-MSR algorithm with leaders and misbehaving agents",
        description="Run W-MSR with parameter F (docs/definitions.md, W-MSR). Behaviours: constant[:V], "
                    "sinusoid[:A,P,PHI], ramp[:SLOPE,START], random[:LOW,HIGH], byzantine[:A,P], or a script "
                    "file (.csv with header step,<label>,...; or .json {label: [[step, value], ...]}).")
    add_graph_arguments(p)
    p.add_argument("-F", type=int, required=True, help="the W-MSR parameter F")
    p.add_argument("--adversaries", metavar="LIST", default="",
                   help="misbehaving agents (labels, ranges a..b); leaders among them misbehave")
    p.add_argument("--behavior", default="constant", metavar="RULE|FILE",
                   help="rule of the misbehaving agents (default constant:100)")
    p.add_argument("--reference", metavar="STEP:VALUE,...",
                   help="piecewise-constant x_r followed by the leaders (default 0:40)")
    p.add_argument("--init", default="uniform:-25,25", metavar="uniform:LOW,HIGH|FILE",
                   help="initial values: seeded uniform (default, as in the paper), or a JSON file "
                        "{label: value} / list of n values")
    p.add_argument("--steps", type=int, default=200, help="number of steps T (default 200)")
    p.add_argument("--seed", type=int, default=0, help="seed of initial values, random rules and weights")
    p.add_argument("--alpha", type=float,
                   help="random weights, each >= ALPHA (default: uniform weights); with --weights file, the lower "
                        "bound the file's weights must meet")
    add_weights_argument(p)
    p.add_argument("--tol", type=float, default=1e-3, help="convergence tolerance (default 1e-3)")
    p.add_argument("--plot", metavar="PNG", help="write the trajectory figure here")
    p.add_argument("--force", action="store_true", help="overwrite an existing --plot file")
    p.add_argument("--json", action="store_true", help="print one JSON object and nothing else")


def add_weights_argument(p: argparse.ArgumentParser) -> None:
    """--weights uniform|file (simulate, replay and verify --replay)."""
    p.add_argument("--weights", choices=["uniform", "file"], default="uniform",
                   help="W-MSR weights: uniform (default; random with --alpha), or 'file': the graph file's 'weight' "
                        "edge attribute (GraphML, JSON, GML), CSV column or edge-list data column, w_ij on the edge j -> i, checked (each "
                        "positive, each agent's row summing to 1 over its in-neighbours and itself, the own weight "
                        "from a self-loop or 1 minus the rest) and renormalised over the values W-MSR keeps")


def file_weights(D, path: str, format: str, args: argparse.Namespace, *, alpha: float | None = None,
                 undirected: bool | None = None, delimiter: str | None = None, header: bool | None = None):
    """The checked weights of the graph file when ``--weights file`` was given, else None."""
    if getattr(args, "weights", "uniform") != "file":
        return None
    from ..simulate.weights import read_weights

    with about_file(path):
        return read_weights(D, path, format,
                            undirected=bool(getattr(args, "undirected", False) if undirected is None else undirected),
                            delimiter=getattr(args, "delimiter", None) if delimiter is None else delimiter,
                            alpha=alpha, header=getattr(args, "header", None) if header is None else header)


def parse_initial(D, text: str) -> Any:
    """``uniform:LOW,HIGH`` -> (low, high); a JSON file -> an array of n values."""
    import numpy as np

    from ..simulate.wmsr import check_range

    if text.startswith("uniform"):
        _, _, rest = text.partition(":")
        try:
            low, high = (float(x) for x in (rest or "-25,25").split(","))
        except ValueError:
            raise InvalidParameter(f"--init {brief(text)}: expected uniform:LOW,HIGH") from None
        return check_range(low, high, f"--init {brief(text)}")
    try:
        with open(text, encoding="utf-8") as handle:
            data = json.load(handle)
    except FileNotFoundError:
        raise InvalidParameter(f"--init {text!r}: not uniform:LOW,HIGH and no such file") from None
    except (OSError, json.JSONDecodeError) as error:
        raise InvalidParameter(f"{text}: cannot read initial values ({error})") from None
    if isinstance(data, list):
        if len(data) != D.n:
            raise InvalidParameter(f"{text}: {len(data)} initial values for {D.n} agents")
        values = data
    elif isinstance(data, dict):
        by_text = {str(label): i for i, label in enumerate(D.labels)}
        values = [0.0] * D.n
        unknown = [k for k in data if k not in by_text]
        if unknown:
            raise InvalidParameter(f"{text}: {', '.join(unknown)} not nodes of the graph")
        missing = [str(label) for label in D.labels if str(label) not in data]
        if missing:
            raise InvalidParameter(f"{text}: no initial value for {', '.join(missing[:5])}")
        for key, value in data.items():
            values[by_text[key]] = value
    else:
        raise InvalidParameter(f"{text}: expected a JSON list of n numbers or an object label -> number")
    try:
        return np.asarray([float(v) for v in values])
    except (TypeError, ValueError):
        raise InvalidParameter(f"{text}: initial values must be numbers") from None


def model_warnings(model: dict[str, Any], F: int) -> list[str]:
    """The warning to print when the adversary set is neither F-total nor F-local."""
    if model["f_total"] or model["f_local"]:
        return []
    return [f"the adversary set ({model['size']} agents) is neither F-total nor F-local for F = {F}: some normal "
            f"agent has {model['most_adversarial_in_neighbours']} misbehaving in-neighbours; W-MSR guarantees "
            "nothing here"]


def simulation_dict(sim) -> dict[str, Any]:
    """The JSON object of ``simulate --json`` (labels, measurements, downsampled trajectory)."""
    from ..simulate.wmsr import trajectory_dict

    D = sim.D
    return {
        "graph": D.summary(),
        "F": sim.F,
        "leaders": D.label_list(sim.leader_indices),
        "adversaries": D.label_list(sim.adversary_indices),
        "behavior": sim.behavior.describe() if sim.adversaries else "none",
        "reference": sim.reference_pieces.to_list() if sim.reference_pieces is not None else [],
        "steps": sim.steps,
        "seed": sim.seed,
        "weights": sim.weights,
        "adversary_model": dict(sim.model),
        "measured": sim.measurements.to_dict(),
        "trajectory": trajectory_dict(sim),
    }


def _number(value: float | None) -> str:
    return "none" if value is None else f"{value:.6g}"


def settling(step: int | None, tol: float, target: str) -> str:
    """``within 0.001 of x_r from step 15 on``, or that the agents were not within tol at the end."""
    if step is None:
        return f"not within {tol:g} of {target} at the final step (not converged)"
    return f"within {tol:g} of {target} from step {step} on"


def format_simulation(sim) -> Text:
    """Human-readable measurements."""
    m, model = sim.measurements, sim.model
    lines = [
        f"W-MSR with F = {sim.F}, {sim.steps} steps, {sim.weights} weights, seed {sim.seed}",
        f"  agents: {len(sim.normal)} normal, {len(sim.leader_indices - sim.adversary_indices)} leaders following x_r, "
        f"{len(sim.adversaries)} misbehaving ({printable(sim.behavior.describe()) if sim.adversaries else 'none'})",
        f"  adversary set: F-total {'yes' if model['f_total'] else 'no'} (|A| = {model['size']}), "
        f"F-local {'yes' if model['f_local'] else 'no'} (max |V_i ∩ A| = {model['most_adversarial_in_neighbours']})",
        f"  final spread of normal agents: {_number(m.final_spread)}",
        (f"  max distance to x_r at the final step: {_number(m.max_error)}" if m.max_error is not None else
         "  no leaders, so no x_r: convergence is measured to the normal agents' consensus"),
        f"  {settling(m.converged_step, m.tol, 'x_r' if sim.reference is not None else 'consensus')}",
        f"  stayed inside the hull (Lemma 3, per constant interval of x_r): {'yes' if m.in_hull else 'no'}",
    ]
    if sim.reference is not None and len(m.intervals) > 1:
        for interval in m.intervals:
            lines.append(f"    x_r = {interval['value']:g} on steps {interval['start']}..{interval['end']}: "
                         f"error at the end {interval['final_error']:.3g}, "
                         f"{settling(interval['converged_step'], m.tol, 'x_r')}, "
                         f"in hull {'yes' if interval['in_hull'] else 'no'}")
    return text_lines(lines)


def run(args: argparse.Namespace, argv: list[str]) -> int:
    from ..simulate import Reference, adversary_model, parse_behavior, simulate
    from ..simulate.wmsr import check_seed, check_steps, check_tol

    loaded, leaders = load_from_args(args)
    D = loaded.digraph
    adversaries = parse_labels(D, args.adversaries, "--adversaries") if args.adversaries else []
    if args.plot:
        check_file_target(args.plot, args.force)
    if args.F < 0:
        raise InvalidParameter(f"-F must be >= 0, got {args.F}")
    # The library's own checks (robustcheck.simulate.wmsr), here naming the flags, before any work.
    check_steps(D.n, args.steps, "--steps")
    check_seed(args.seed, "--seed")
    check_tol(args.tol, "--tol")
    behavior = parse_behavior(args.behavior)
    reference = Reference.parse(args.reference or "0:40")
    leader_idx = sorted(D.index[label] for label in (leaders or []))
    adversary_idx = sorted(D.index[label] for label in adversaries)
    if not leader_idx and args.reference is not None:
        warn("--reference is ignored: there are no leaders")
    # The adversary model is reported before the run, as the issue asks.
    normal = [i for i in range(D.n) if i not in leader_idx and i not in adversary_idx]
    for message in model_warnings(adversary_model(D.in_neighbors, args.F, frozenset(adversary_idx), normal), args.F):
        warn(message)
    weights = file_weights(D, loaded.path, loaded.format, args, alpha=args.alpha)
    sim = simulate(D, args.F, leaders=leader_idx, adversaries=adversary_idx, behavior=behavior,
                   reference=reference, initial=parse_initial(D, args.init), steps=args.steps, seed=args.seed,
                   alpha=None if weights is not None else args.alpha, tol=args.tol, weights=weights)
    if args.plot:
        from ..simulate.plot import plot_simulation

        write_file(args.plot, plot_simulation(sim, title=f"{os.path.basename(loaded.path)}: W-MSR, F = {args.F}"),
                   force=args.force)
    if args.json:
        out = stamp(simulation_dict(sim), args, loaded, argv)
        if args.plot:
            out["plot"] = args.plot
        emit_json(out)
    else:
        write_text(format_simulation(sim))
        if args.plot:
            say(f"  plot: {args.plot}")
    return 0

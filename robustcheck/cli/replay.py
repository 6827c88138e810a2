"""``robustcheck replay RESULT.json``: replay the counterexample of a ``verify --json`` result as an attack.

The JSON object printed with ``--json`` is ``{"replay": {...}}``, the same
object that ``verify --replay --json`` adds under the key ``replay``:
``attack``, ``F``, ``adversaries``, ``behavior``, ``leaders``, ``reference``,
``steps``, ``measured`` (``final_spread``, ``max_error``, ``converged_step``,
``in_hull``), ``failure_shown``, ``failure``, ``trajectory`` (``steps``,
``agents``, ``values``, ``roles``), plus ``kind``, ``attack_exists``,
``adversary_model``, ``certificate``, ``pinned`` and ``note``.

A ``repair --json`` result is replayed too, as ``repair --replay`` does: the
counterexample of its ``before`` verdict (re-checked against the graph first)
is the attack, run on the original graph and then, unchanged, on the graph
with the repair's arcs (and new leaders) added (:func:`robustcheck.repair.replay.replay_repair`).
``--json`` prints ``{"replay": {"before": ..., "after": ...}}``; the exit
status is 0 when the failure is shown before the repair and the attack is
defeated after it, 1 otherwise. A repair whose original graph did not fail
has nothing to replay (exit 2); one with no repair (impossible, or a limit)
replays the original counterexample alone, as for a verify result. ``-F``,
``--weights file`` and ``--plot`` apply to verify results only.
"""

from __future__ import annotations

import argparse

from ..errors import InvalidParameter, OutputError
from ..files import check_file_target, write_file
from ._common import Text, emit_json, printable, say, text_lines, warn, write_text

__all__ = ["add_parser", "run", "add_replay_arguments", "run_replay", "format_replay", "format_repair_replay", "check_replay_arguments",
           "replay_if_asked"]


def add_replay_arguments(p: argparse.ArgumentParser, plot: bool = True) -> None:
    """--steps, --seed, --weights (and --plot) shared with ``verify --replay``."""
    from .simulate import add_weights_argument

    p.add_argument("--steps", type=int, default=300, help="replay steps (default 300)")
    p.add_argument("--seed", type=int, default=0, help="seed of the replay's free initial values (default 0)")
    add_weights_argument(p)
    if plot:
        p.add_argument("--plot", metavar="PNG", help="write the replay's trajectory figure here")


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("replay", help="replay a 'fails' certificate of verify --json as a W-MSR attack",
                       description="Turn the counterexample of RESULT.json (the output of verify --json) into an "
                                   "attack, run W-MSR, and report the measured failure. The graph is the file the "
                                   "result names in the result file's folder, or --graph FILE; either way it must "
                                   "have the SHA-256 the result records, and the counterexample is re-checked "
                                   "against it first. Exit status 0 when the failure is shown, 1 when it is not, "
                                   "2 on error (a tampered result or another graph included).")
    from ..io import FORMATS

    p.add_argument("result", metavar="RESULT.json", help="output of robustcheck verify --json (or repair --json: "
                                                        "its original counterexample, before and after the repair)")
    p.add_argument("--graph", metavar="FILE", help="the graph file, instead of the one the result names (it must "
                                                   "have the SHA-256 the result records)")
    p.add_argument("--format", choices=sorted(FORMATS), help="format of --graph, overriding the extension")
    p.add_argument("--undirected", action="store_true", help="read --graph as undirected")
    p.add_argument("-F", type=int, help="the W-MSR parameter to attack (default: from the property, see docs)")
    add_replay_arguments(p)
    p.add_argument("--force", action="store_true", help="overwrite an existing --plot file")
    p.add_argument("--json", action="store_true", help="print one JSON object and nothing else")


def run_replay(D, result, *, F: int | None, steps: int, seed: int, plot: str | None, force: bool = False,
               weights=None, args: argparse.Namespace | None = None):
    """Replay, plot if asked (never over an existing file unless ``force``), and return the Replay.

    With ``args`` (the command's), a plot that cannot be written once the
    replay ran is recorded with :func:`~robustcheck.cli.late_error` instead
    of raised, so the replay is still printed.
    """
    from ..simulate.replay import check_steps, replay

    check_steps(D, steps)
    outcome = replay(D, result, F=F, steps=steps, seed=seed, weights=weights)
    if plot:
        from ..simulate.plot import plot_simulation

        highlight = {}
        colours = {"S1": "tab:blue", "S2": "tab:orange", "C": "tab:green"}
        for name, (nodes, _) in outcome.attack.pinned.items():
            highlight[name] = (sorted(nodes), colours.get(name, "tab:purple"))
        picture = plot_simulation(outcome.simulation, title=f"replay: {result.property} counterexample, F = "
                                                            f"{outcome.attack.F}", highlight=highlight)
        try:
            write_file(plot, picture, force=force)
        except OutputError as error:
            if args is None:
                raise
            from . import late_error

            late_error(args, error)
    return outcome


def format_replay(outcome) -> Text:
    from .simulate import settling

    data = outcome.to_dict()
    m = data["measured"]
    lines = [
        f"replay: {printable(data['attack'])}",
        f"  adversaries: {', '.join(map(printable, data['adversaries'])) or 'none'}"
        f" (F-total {'yes' if data['adversary_model']['f_total'] else 'no'}, "
        f"F-local {'yes' if data['adversary_model']['f_local'] else 'no'})",
        f"  {data['steps']} steps: final spread {m['final_spread']:.6g}, "
        + (f"max error to x_r {m['max_error']:.6g}, " if m["max_error"] is not None else "no leaders (no x_r), ")
        + settling(m["converged_step"], m.get("tol", 1e-3), "x_r" if m["max_error"] is not None else "consensus"),
        f"  {'FAILURE SHOWN' if data['failure_shown'] else 'failure not shown'}: {printable(data['failure'])}",
    ]
    if data.get("weights", "uniform") != "uniform":
        lines.insert(2, f"  weights: {data['weights']}")
    return text_lines(lines)


def format_repair_replay(replayed: dict) -> Text:
    """The text of a repair's replay: the attack before the repair and after it."""
    before, after = replayed["before"], replayed["after"]
    return text_lines([
        f"replay: {before['attack']}",
        f"  before the repair: {'FAILURE SHOWN' if before['failure_shown'] else 'failure not shown'}: "
        f"{before['failure']}",
        f"  after the repair: {'ATTACK DEFEATED' if after['attack_defeated'] else 'attack not defeated'}: "
        f"{after['statement']}",
    ])


def run(args: argparse.Namespace, argv: list[str]) -> int:
    """Load the result and its graph with every check ``report`` makes (:mod:`robustcheck.resultfile`), then replay."""
    from ..result import Result
    from ..resultfile import assess, is_measurement, is_repair, load_result, load_result_graph, result_graph_path

    data = load_result(args.result)  # the schema
    if is_measurement(data):
        raise InvalidParameter(f"{args.result}: is a measure result; replay takes the output of verify --json")
    if is_repair(data):
        return _run_repair(args, data)
    if data["verdict"] != "fails":
        raise InvalidParameter(f"{args.result}: replay needs a 'fails' verdict with a counterexample; this result "
                               f"{data['verdict']}")
    # only the user's --graph or a graph beside the result, with the recorded hash
    D = load_result_graph(data, args.result, graph=args.graph, format=args.format, undirected=args.undirected,
                          warn=warn)
    assess(data, D)  # the counterexample re-checked against the graph
    result = Result.from_dict(data)
    if args.plot:
        check_file_target(args.plot, args.force)
    weights = None
    if args.weights == "file":
        from .simulate import file_weights

        graph = data["graph"]
        path = result_graph_path(data, args.result, graph=args.graph)
        undirected = args.undirected if args.graph is not None else bool(graph.get("undirected"))
        weights = file_weights(D, path, (args.format if args.graph is not None else graph.get("format")) or "", args,
                               undirected=undirected, delimiter=graph.get("delimiter"),
                               header=graph.get("header") if args.graph is None else None)
    outcome = run_replay(D, result, F=args.F, steps=args.steps, seed=args.seed, plot=args.plot, force=args.force,
                         weights=weights, args=args)
    if args.json:
        emit_json({"replay": outcome.to_dict()})
    else:
        write_text(format_replay(outcome))
        if args.plot:
            say(f"  plot: {args.plot}")
    return 0 if outcome.failure_shown else 1


def check_replay_arguments(args: argparse.Namespace) -> None:
    """For ``verify``: reject bad --replay options before the (possibly long) verification."""
    if getattr(args, "plot", None) and not args.replay:
        raise InvalidParameter("--plot needs --replay")
    if args.replay and args.plot:
        check_file_target(args.plot, False)
    if args.replay:
        from ..simulate.replay import check_steps

        check_steps(None, args.steps)


def replay_if_asked(args: argparse.Namespace, D, result):
    """For ``verify --replay``: the Replay of a fails result, or None (with a warning when nothing to replay)."""
    from ..properties import property_type
    from ..result import Verdict

    if not args.replay:
        return None
    if result.verdict is not Verdict.FAILS:
        warn(f"--replay: nothing to replay, the verdict is {result.verdict} (only a 'fails' certificate is an attack)")
        return None
    kind = property_type(result.property)
    if kind.replayed_by is None:
        warn(f"--replay: {kind.not_replayable or f'a {kind.name} counterexample is not replayable'}")
        return None
    from .simulate import file_weights

    weights = file_weights(D, args.graph, result.graph.get("format") or "", args)
    return run_replay(D, result, F=None, steps=args.steps, seed=args.seed, plot=args.plot, weights=weights, args=args)


def _run_repair(args: argparse.Namespace, data: dict) -> int:
    """Replay a saved repair: its original counterexample before and after the repair (module docstring)."""
    from ..repair.replay import replay_repair
    from ..result import Result
    from ..resultfile import assess, load_result_graph, repaired_graph
    from ..simulate.replay import check_steps

    before = data["before"]
    if before["verdict"] != "fails":
        raise InvalidParameter(f"{args.result}: replay needs a 'fails' verdict with a counterexample; the original "
                               f"graph of this repair {before['verdict']}, so there is no attack to replay")
    for given, flag in ((args.F is not None, "-F"), (args.weights != "uniform", "--weights file"),
                        (bool(args.plot), "--plot")):
        if given:
            raise InvalidParameter(f"{args.result}: {flag} applies to a verify result; a repair result is replayed "
                                   "as repair --replay does (the original attack, uniform weights, no plot)")
    D = load_result_graph(data, args.result, graph=args.graph, format=args.format, undirected=args.undirected,
                          warn=warn)
    assess(data, D)  # the counterexample, the cuts and the repaired graph's certificate re-checked
    check_steps(D, args.steps)
    original = Result.from_dict(before)
    if data["arcs"] is None:  # no repair (impossible, or a limit): the original counterexample alone
        outcome = run_replay(D, original, F=None, steps=args.steps, seed=args.seed, plot=None, args=args)
        if args.json:
            emit_json({"replay": outcome.to_dict()})
        else:
            write_text(format_replay(outcome))
        return 0 if outcome.failure_shown else 1
    repaired = repaired_graph(data, D)
    new = frozenset(D.resolve_each(data.get("leaders_added") or [], "the new leaders", by_text=True))
    replayed = replay_repair(D, original, repaired, new_leaders=new, steps=args.steps, seed=args.seed)
    if args.json:
        emit_json({"replay": replayed})
    else:
        write_text(format_repair_replay(replayed))
    return 0 if replayed["before"]["failure_shown"] and replayed["after"]["attack_defeated"] else 1

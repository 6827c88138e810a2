"""``robustcheck generate``: write a graph of a named family (or the whole catalogue) to a file."""

from __future__ import annotations

import argparse
import json

from ..errors import InvalidParameter
from ._common import command_line, emit_json, parse_labels, say

#: Options each family needs (argparse dest names); ``undirected`` is optional where listed.
_NEEDS = {
    "circulant": ("n", "k"), "complete": ("n",), "cycle": ("n",), "path": ("n",), "star": ("n",),
    "bipartite": ("a", "b"), "random": ("n", "p", "seed"), "kin": ("n", "k", "seed"),
    "geometric": ("n", "radius", "seed"),
}
_UNDIRECTED = ("circulant", "cycle", "path", "random")
_FLAGS = {"n": "-n", "k": "-k", "p": "-p", "seed": "--seed", "radius": "--radius", "a": "-a", "b": "-b"}


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "generate", help="write a circulant, complete, random, k-in or geometric graph (or the catalogue)",
        description="Write a graph of a family to GraphML or node-link JSON, with leaders and expectations as "
                    "attributes. 'generate catalogue -o DIR' rewrites the whole instance catalogue. Random "
                    "families need --seed, so every file is reproducible. An existing file is never replaced "
                    "without --force.",
        epilog="example: robustcheck generate circulant -n 30 -k 15 --leaders 22..28 -o c30.graphml")
    p.add_argument("family", choices=list(_NEEDS) + ["catalogue"], help="graph family, or 'catalogue'")
    p.add_argument("-n", type=int, help="number of nodes")
    p.add_argument("-k", type=int, help="circulant: offsets 1..k; kin: in-degree of every node")
    p.add_argument("-p", type=float, help="random: edge probability")
    p.add_argument("-a", type=int, help="bipartite: size of the first part")
    p.add_argument("-b", type=int, help="bipartite: size of the second part")
    p.add_argument("--radius", type=float, help="geometric: connection radius in the unit square")
    p.add_argument("--seed", type=int, help="random families: the random seed (required)")
    p.add_argument("--undirected", action="store_true", help="circulant C_n(±1..±k), undirected cycle/path/G(n,p)")
    p.add_argument("--leaders", metavar="LIST", help="leader labels (1..n), e.g. 22..28 or 1,4,5")
    p.add_argument("--name", help="graph attribute 'name' (default: the file name)")
    p.add_argument("--source", help="graph attribute 'source': where the graph or its expectations come from")
    p.add_argument("--expect", action="append", metavar="JSON", default=[],
                   help="add an expectation (a JSON object, see instances/README.md); repeatable")
    p.add_argument("-o", "--output", required=True, metavar="FILE",
                   help="output file (.graphml or .json); for 'catalogue', the directory")
    p.add_argument("--force", action="store_true", help="replace existing files")
    p.add_argument("--json", action="store_true", help="print one JSON object describing what was written")


def _params(args: argparse.Namespace) -> dict:
    family = args.family
    needed = _NEEDS[family]
    missing = [_FLAGS[key] for key in needed if getattr(args, key) is None]
    if missing:
        raise InvalidParameter(f"family {family} needs {', '.join(missing)}")
    extra = [_FLAGS[key] for key in _FLAGS if key not in needed and getattr(args, key) is not None]
    if extra:
        raise InvalidParameter(f"family {family} does not take {', '.join(extra)}")
    if args.undirected and family not in _UNDIRECTED:
        raise InvalidParameter(f"family {family} does not take --undirected")
    params = {key: getattr(args, key) for key in needed}
    if family in _UNDIRECTED:
        params["undirected"] = args.undirected
    return params


def run(args: argparse.Namespace, argv: list[str]) -> int:
    import os

    from ..catalogue.expectations import encode_expectations, parse_expectations
    from ..families import build
    from ..io import write_graph

    if args.family == "catalogue":
        from ..catalogue.manifest import write_catalogue

        paths = write_catalogue(args.output, overwrite=args.force)
        if args.json:
            emit_json({"written": paths})
        else:
            say(f"wrote {len(paths)} instance files under {args.output}")
        return 0
    D = build(args.family, **_params(args))
    leaders = parse_labels(D, args.leaders, "--leaders") if args.leaders is not None else None
    attributes = {"name": args.name or os.path.splitext(os.path.basename(args.output))[0],
                  "family": args.family, "generator": command_line(argv)}
    if args.source:
        attributes["source"] = args.source
    if args.expect:
        checks = []
        for text in args.expect:
            try:
                checks.append(json.loads(text))
            except json.JSONDecodeError as error:
                raise InvalidParameter(f"--expect {text!r} is not JSON: {error.msg}") from None
        attributes["expectations"] = encode_expectations(checks)
        parse_expectations("--expect", attributes)  # validate before writing anything
    write_graph(D, args.output, attributes=attributes, leaders=leaders, overwrite=args.force)
    summary = {"file": args.output, "family": args.family, "nodes": D.n, "edges": D.edge_count,
               "directed": D.directed, "leaders": leaders}
    if args.json:
        emit_json(summary)
    else:
        kind = "arcs" if D.directed else "edges"
        say(f"wrote {args.output}: {args.family}, {D.n} nodes, {D.edge_count} {kind}"
            + (f", leaders {leaders}" if leaders is not None else ""))
    return 0

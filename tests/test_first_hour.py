"""A networkx user's first hour (issue 21): messages, version, results as text, start-up.

Each test names what the newcomer saw before and what the command now says.
"""

from __future__ import annotations

import networkx as nx
import pytest

import robustcheck as rc


def _edgelist(tmp_path, G, name="g.edgelist"):
    path = tmp_path / name
    nx.write_edgelist(G, path, data=False)
    return path


# -- item 8: --version, the command's own usage errors, "did you mean", a flag that does not apply ---------


def test_version_flag_prints_the_package_version(cli):
    res = cli("--version")
    assert res.code == 0
    assert res.out.strip() == f"robustcheck {rc.__version__}"


def test_unrecognized_argument_names_the_command(cli, tmp_path):
    """`measure -r 2`: measure takes no -r; the message names measure, not the top-level parser."""
    path = _edgelist(tmp_path, nx.cycle_graph(5))
    res = cli("measure", path, "--undirected", "-r", "2")
    assert res.code == 2
    lines = res.err.strip().splitlines()
    assert len(lines) == 1, res.err
    assert lines[0].startswith("robustcheck measure: error: unrecognized arguments: -r 2")
    assert "robustcheck measure --help" in lines[0]
    assert res.out == ""


def test_unrecognized_argument_with_json_prints_one_error_object(cli, tmp_path):
    path = _edgelist(tmp_path, nx.cycle_graph(5))
    res = cli("measure", path, "--undirected", "--json", "--bogus")
    assert res.code == 2
    assert "unrecognized arguments: --bogus" in res.json()["error"]


def test_mistyped_label_gets_a_suggestion(cli, tmp_path):
    path = _edgelist(tmp_path, nx.florentine_families_graph())
    res = cli("verify", path, "--undirected", "--property", "strong", "-r", "1", "--leaders", "Strozi,Medici")
    assert res.code == 2
    assert "'Strozi', which is not a node of the graph; did you mean 'Strozzi'?" in res.err


def test_mistyped_label_in_the_api_gets_a_suggestion():
    with pytest.raises(rc.InvalidParameter, match="did you mean 'Strozzi'"):
        rc.is_strongly_robust(nx.florentine_families_graph(), 1, leaders=["Strozi"])


def test_far_label_gets_no_suggestion():
    with pytest.raises(rc.InvalidParameter) as caught:
        rc.is_strongly_robust(nx.florentine_families_graph(), 1, leaders=["zz"])
    assert "did you mean" not in str(caught.value)


def test_a_flag_that_does_not_apply_is_named_before_a_missing_one(cli, tmp_path):
    """`-F 1` on r-robust: the problem is -F (it applies to tlf), not only the missing -r."""
    path = _edgelist(tmp_path, nx.cycle_graph(5))
    res = cli("verify", path, "--undirected", "--property", "r-robust", "-F", "1")
    assert res.code == 2
    assert "property r-robust does not take -F; it takes -r" in res.err


# -- item 6: str() of a result is the command's text; repr() is one short line -----------------------------


def _same_graph_and_text(cli, tmp_path, G, *argv):
    """The graph as the command reads it (same labels, same node order) and the command's stdout."""
    path = _edgelist(tmp_path, G)
    res = cli(*argv[:1], path, "--undirected", *argv[1:])
    assert res.code in (0, 1, 3), res.err
    return rc.read_graph(path, undirected=True), res.out


def _without_timings(text: str) -> str:
    """The text with every printed time replaced, since two runs take different times."""
    import re

    return re.sub(r"\d+\.\d+ s\b", "T s", text)


@pytest.mark.parametrize("args", [("r-robust", {"r": 2}), ("rs-robust", {"r": 1, "s": 3}),
                                  ("strong", {"r": 2, "leaders": [0, 1]}), ("tlf", {"F": 1, "leaders": [0, 1, 2]})])
def test_str_of_a_result_is_the_text_of_verify(cli, tmp_path, args):
    """Petersen (undirected): each property's verdict and certificate in the same words as `verify`."""
    name, params = args
    flags = []
    for key, value in params.items():
        flags += ["--leaders", ",".join(map(str, value))] if key == "leaders" else [f"-{key}", str(value)]
    D, out = _same_graph_and_text(cli, tmp_path, nx.petersen_graph(), "verify", "--property", name, *flags)
    result = rc.verify(D, name, **params)
    # the file line differs (the CLI names the file); every other line is the same
    assert _without_timings(str(result)).splitlines()[1:] == _without_timings(out).splitlines()[1:]
    assert str(result).splitlines()[0] == "graph: <memory> (10 nodes, 15 edges, undirected)"


def test_str_of_a_failing_result_shows_the_counterexample_node_by_node():
    result = rc.is_r_robust(nx.petersen_graph(), 2)
    text = str(result)
    assert "verdict: FAILS" in text
    assert "in-neighbours outside S1" in text
    assert "sha256" not in text and "stats" not in text


def test_str_of_a_result_read_back_from_json_lists_its_certificate():
    """A result rebuilt from its JSON has no graph: the certificate is listed without the per-node lines."""
    result = rc.Result.from_dict(rc.is_r_robust(nx.petersen_graph(), 2).to_dict())
    text = str(result)
    assert "verdict: FAILS" in text
    assert "S1 = {" in text and "S2 = {" in text


def test_str_of_a_measurement_and_a_bound_are_the_text_of_measure(cli, tmp_path):
    D, out = _same_graph_and_text(cli, tmp_path, nx.circulant_graph(8, [1, 2]), "measure", "--quiet")
    m = rc.measure(D)
    assert _without_timings(str(m)).splitlines()[1:] == _without_timings(out).splitlines()[1:]
    b = rc.r_robustness(D)
    assert b.value == 2
    bound_text = _without_timings(str(b)).splitlines()
    assert bound_text[0].startswith("r        = 2   exact")
    assert bound_text[0] in _without_timings(out).splitlines()


def test_str_of_a_leader_design_is_the_text_of_leaders(cli, tmp_path):
    D, out = _same_graph_and_text(cli, tmp_path, nx.petersen_graph(), "leaders", "--property", "strong", "-r", "2")
    design = rc.minimum_leaders(D, "strong", r=2)
    assert _without_timings(str(design)).splitlines()[1:] == _without_timings(out).splitlines()[1:]


def test_str_of_a_repair_is_the_text_of_repair():
    from robustcheck.repair.result import format_repair

    fixed = rc.repair(nx.path_graph(4), "r-robust", r=2)
    assert str(fixed) == format_repair(fixed.to_dict()).rstrip("\n")
    assert "status: OPTIMAL" in str(fixed)


def test_reprs_are_one_short_line():
    G = nx.petersen_graph()
    values = [rc.is_r_robust(G, 2), rc.is_strongly_robust(G, 1, [0, 1, 2]), rc.r_robustness(G), rc.measure(G),
              rc.minimum_leaders(G, "strong", r=2), rc.repair(nx.path_graph(4), "r-robust", r=2)]
    for value in values:
        text = repr(value)
        assert "\n" not in text and len(text) <= 200, text
        assert text.startswith(f"<{type(value).__name__} "), text
    assert "fails" in repr(values[0]) and "sha256" not in repr(values[0])


def test_a_result_pickles_without_its_graph():
    import pickle

    result = rc.is_r_robust(nx.petersen_graph(), 2)
    again = pickle.loads(pickle.dumps(result))
    assert again == result
    assert "_digraph" not in again.__dict__


def test_notebook_tables_are_unchanged():
    assert rc.is_r_robust(nx.petersen_graph(), 2)._repr_html_().startswith("<table>")


# -- item 10: start-up imports only what the command needs ----------------------------------------------

#: Heavy optional or third-party packages that neither `import robustcheck` nor a small `verify` needs
#: (networkx, about 0.1 s of each start-up, is loaded where a networkx graph is converted, GraphML
#: written or GML read).
HEAVY = ("matplotlib", "jinja2", "pulp", "highspy", "exact", "dask", "distributed", "tqdm", "networkx")


def _imported_after(code: str, *argv: str, watch: tuple[str, ...] = ()) -> list[str]:
    """The heavy top-level packages in sys.modules after running ``code`` in a fresh interpreter (with
    ``watch``: which of those modules, by full name, are in sys.modules)."""
    import json
    import subprocess
    import sys

    found = (f"set(sys.modules) & set({list(watch)!r})" if watch else
             f"{{m.split('.')[0] for m in sys.modules}} & set({list(HEAVY)!r})")
    probe = (f"import sys, json\nsys.argv = {['robustcheck', *argv]!r}\n{code}\n"
             f"print(json.dumps(sorted({found})))")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_import_robustcheck_loads_no_heavy_package():
    assert _imported_after("import robustcheck") == []


def test_import_robustcheck_defers_numpy_and_the_search_modules_until_a_name_is_used():
    """The public names are bound on first use (PEP 562), so ``import robustcheck`` and every
    ``import robustcheck.<module>`` (which runs the package's ``__init__`` first) load neither numpy
    nor the engines, the API or the repair search; the first use of a name loads its module."""
    import json
    import subprocess
    import sys

    watched = ["numpy", "robustcheck.graph", "robustcheck.api.core", "robustcheck.api.measurement",
               "robustcheck.repair.core", "robustcheck.engines"]
    probe = ("import sys, json\nimport robustcheck as rc\nbefore = [m for m in {w!r} if m in sys.modules]\n"
             "rc.repair\nafter = [m for m in {w!r} if m in sys.modules]\nprint(json.dumps([before, after]))")
    done = subprocess.run([sys.executable, "-c", probe.format(w=watched)], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    before, after = json.loads(done.stdout)
    assert before == []
    assert "robustcheck.repair.core" in after and "numpy" in after  # the repair's graphs are numpy-backed


def test_version_flag_loads_neither_numpy_nor_a_command():
    """``robustcheck --version`` answers before any parser is built: no command module, no numpy (the
    one writer, cli/_common.py, loads neither)."""
    import subprocess
    import sys

    probe = ("import sys\nfrom robustcheck.cli import main\ntry:\n    code = main(['--version'])\n"
             "except SystemExit as e:  # argparse's own --version action\n    code = e.code\nassert code in (0, None)\n"
             "print(sorted(m for m in sys.modules if m in ('numpy', 'robustcheck.graph') or\n"
             "             (m.startswith('robustcheck.cli.') and m != 'robustcheck.cli._common')))")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    version, loaded = done.stdout.strip().splitlines()
    assert version == f"robustcheck {rc.__version__}"
    assert loaded == "[]"


def test_the_name_repair_stays_the_function_when_its_subpackage_is_imported_first():
    """``robustcheck.repair`` is both a function and a subpackage; importing the subpackage (or one of its
    modules) before the name is used must not rebind the name to the module."""
    import subprocess
    import sys

    probe = ("import robustcheck.repair.pairs\nimport robustcheck as rc\nimport types\n"
             "assert callable(rc.repair) and not isinstance(rc.repair, types.ModuleType), rc.repair\n"
             "from robustcheck import repair\nassert repair is rc.repair\n"
             "from robustcheck.repair import pairs\nassert pairs is sys.modules['robustcheck.repair.pairs']")
    done = subprocess.run([sys.executable, "-c", "import sys\n" + probe], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr


def test_a_small_verify_on_the_command_line_loads_no_heavy_package(tmp_path):
    """`python -m robustcheck verify` on a 10-node file: the exhaustive engine, no solver, plot or template."""
    path = _edgelist(tmp_path, nx.circulant_graph(10, [1, 2, 3]))
    run = ("import runpy\ntry:\n    runpy.run_module('robustcheck', run_name='__main__')\n"
           "except SystemExit as e:\n    assert e.code == 0, e.code")
    assert _imported_after(run, "verify", str(path), "--undirected", "--property", "r-robust", "-r", "2") == []


def test_a_verify_without_certify_loads_no_certification_code(tmp_path):
    """robustcheck.certify (and html, for notebooks' tables) are loaded only when asked for."""
    path = _edgelist(tmp_path, nx.circulant_graph(10, [1, 2, 3]))
    run = ("import runpy\ntry:\n    runpy.run_module('robustcheck', run_name='__main__')\n"
           "except SystemExit as e:\n    assert e.code == 0, e.code")
    watch = ("robustcheck.certify", "robustcheck.certify.core", "robustcheck.certify.prove", "html")
    assert _imported_after(run, "verify", str(path), "--undirected", "--property", "r-robust", "-r", "2",
                           watch=watch) == []
    asked = "import robustcheck as rc\nrc.verify(rc.Digraph.from_edges('ab', [('a', 'b')]), 'r-robust', r=1)\n"
    assert _imported_after(asked + "rc.Result._repr_html_", watch=watch) == []
    assert _imported_after(asked + "rc.is_r_robust(__import__('networkx').path_graph(3), 1)._repr_html_()",
                           watch=watch) == ["html"]


def test_the_probe_sees_a_heavy_import():
    """The check above can fail: building the report templates does load jinja2."""
    assert _imported_after("import robustcheck.report.render as r\nr._environment()") == ["jinja2"]


def test_every_public_name_resolves():
    """The lazily imported names (PEP 562) are the same objects as their modules'."""
    import robustcheck.leaders
    import robustcheck.simulate

    for name in rc.__all__:
        assert getattr(rc, name) is not None, name
    assert rc.minimum_leaders is robustcheck.leaders.minimum_leaders
    assert rc.simulate_wmsr is robustcheck.simulate.simulate_wmsr
    assert callable(rc.repair) and rc.Repair.__name__ == "Repair"
    assert set(rc.__all__) <= set(dir(rc))
    import robustcheck.definitions

    assert rc.definitions is robustcheck.definitions  # submodules stay attributes, as when imported eagerly
    with pytest.raises(AttributeError):
        rc.no_such_name  # noqa: B018


# -- item 9: verify and leaders show a progress line; measure's line has one clock ------------------------


@pytest.mark.parametrize("argv", [("verify", "--property", "r-robust", "-r", "2"),
                                  ("leaders", "--property", "strong", "-r", "2")])
def test_verify_and_leaders_draw_a_progress_line_on_stderr(cli, tmp_path, argv):
    path = _edgelist(tmp_path, nx.circulant_graph(10, [1, 2, 3]))
    res = cli(argv[0], path, "--undirected", *argv[1:], "--progress")
    assert res.code == 0
    assert f"{argv[0]}: 00:0" in res.err  # the label and tqdm's elapsed time, the one clock
    assert "step" not in res.err  # no counter of steps that never come
    assert "graph: " in res.out and f"{argv[0]}: 00:0" not in res.out
    quiet = cli(argv[0], path, "--undirected", *argv[1:], "--progress", "--quiet")
    assert quiet.err == ""
    as_json = cli(argv[0], path, "--undirected", *argv[1:], "--progress", "--json")
    assert as_json.json()  # stdout is one JSON object, the line went to stderr


def test_ticking_redraws_the_line_during_a_silent_call():
    """The clock moves while one long call runs (verify reports nothing until it ends)."""
    import time

    from robustcheck.cli.progress import Progress

    with Progress("verify", enabled=True, clock_only=True) as bar:
        redraws = []
        original = bar._bar.refresh
        bar._bar.refresh = lambda *a, **k: (redraws.append(1), original(*a, **k))
        with bar.ticking("r-robust r 13", every=0.02):
            time.sleep(0.3)
        after = len(redraws)
        time.sleep(0.1)
    assert after >= 3
    assert len(redraws) == after  # the ticker stopped with the block


def test_measure_line_has_no_clock_of_its_own():
    from robustcheck.cli.measure import _bounds_text

    text = _bounds_text({"elapsed": 23.3, "activity": "r: sat at 4", "bounds": {"r": (3, 5), "s": (1, 1)}})
    assert text == "r 3..5  s 1  [r: sat at 4]"

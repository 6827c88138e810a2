"""CI's own plumbing: .ci/run runs the README's test command, found by .ci/test-command."""

from __future__ import annotations

import subprocess

from conftest import ROOT

SCRIPT = ROOT / ".ci" / "test-command"
#: The README's second set-up command, which must stay true word for word.
TEST_COMMAND = ("python3 -m venv .venv && . .venv/bin/activate && pip install -q -e '.[test]' -c .ci/constraints.txt "
                "&& python -m pytest")


def run(readme) -> subprocess.CompletedProcess:
    return subprocess.run(["bash", str(SCRIPT), str(readme)], capture_output=True, text=True, timeout=60)


def test_ci_finds_the_readme_test_command_word_for_word():
    done = run(ROOT / "README.md")
    assert done.returncode == 0, done.stderr
    assert done.stdout == TEST_COMMAND + "\n"
    assert f"    {TEST_COMMAND}\n" in (ROOT / "README.md").read_text(encoding="utf-8")


def test_ci_names_what_it_looked_for_when_the_readme_lacks_it(tmp_path):
    readme = tmp_path / "README.md"
    readme.write_text("Set up and run the whole test suite:\n\n    python -m pytest\n")
    done = run(readme)
    assert done.returncode == 1 and done.stdout == ""
    assert "<!-- ci: test-command" in done.stderr and str(readme) in done.stderr
    readme.write_text("<!-- ci: test-command -->\n\nrun python -m pytest, unindented\n")
    done = run(readme)
    assert done.returncode == 1 and done.stdout == ""
    assert "indented four spaces" in done.stderr and "python -m pytest" in done.stderr


def test_ci_takes_the_first_line_after_the_marker_and_ignores_crlf(tmp_path):
    readme = tmp_path / "README.md"
    readme.write_bytes(b"    python -m pytest -k other\r\n<!-- ci: test-command -->\r\n\r\n"
                       b"    python -m pytest -x\r\n    python -m pytest -k later\r\n")
    done = run(readme)
    assert done.returncode == 0, done.stderr
    assert done.stdout == "python -m pytest -x\n"


def test_ci_runs_the_command_the_readme_states():
    """.ci/run holds the command it runs and refuses a README that says otherwise."""
    run_script = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    assert f'expected="{TEST_COMMAND}"' in run_script
    assert '[ "$test_command" != "$expected" ]' in run_script


def test_the_toolchain_is_pinned_and_the_runtime_is_not():
    """Every tool of the test extra, and matplotlib (whose types mypy reads), has one exact pin in
    .ci/constraints.txt; pyproject.toml's runtime dependencies stay ranges (issue 23)."""
    import pytest

    tomllib = pytest.importorskip("tomllib")  # Python 3.11+
    pins = {}
    for line in (ROOT / ".ci" / "constraints.txt").read_text(encoding="utf-8").splitlines():
        if line and not line.startswith("#"):
            name, _, version = line.partition("==")
            assert version, f"not an exact pin: {line}"
            pins[name.lower().replace("_", "-")] = version
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    for requirement in project["optional-dependencies"]["test"] + ["matplotlib"]:
        name = requirement.split("[")[0].split(">")[0].split("=")[0].split("<")[0].strip().lower()
        assert name in pins, f"{name} is not pinned in .ci/constraints.txt"
    assert all("==" not in requirement for requirement in project["dependencies"])

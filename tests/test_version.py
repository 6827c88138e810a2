"""The version is written once (robustcheck/_version.py) and everything else reads it."""

from __future__ import annotations

import re
from importlib import metadata

import pytest
from conftest import ROOT

import robustcheck

DISTRIBUTION = "robustcheck-verifier"


def test_installed_distribution_version_is_the_package_version():
    """pyproject.toml reads the version from robustcheck._version, so the installed metadata agrees.

    A mismatch means a stale install: rerun pip install -e '.[test]'.
    """
    assert metadata.version(DISTRIBUTION) == robustcheck.__version__


def _pyproject() -> dict:
    tomllib = pytest.importorskip("tomllib")  # Python 3.11+
    return tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))


def test_distribution_name_is_not_the_unrelated_robustcheck():
    """`robustcheck` on the package index is an unrelated project (image classifiers).

    The import name stays robustcheck; the distribution is robustcheck-verifier.
    """
    assert _pyproject()["project"]["name"] == DISTRIBUTION
    assert _pyproject()["project"]["scripts"] == {"robustcheck": "robustcheck.cli:main"}


def test_every_install_hint_names_the_distribution():
    """Each `pip install` in the package, README and CONTRIBUTING installs this project or a checkout."""
    hints = []
    for path in [ROOT / "README.md", ROOT / "CONTRIBUTING.md", *sorted((ROOT / "robustcheck").rglob("*.py"))]:
        for line in path.read_text(encoding="utf-8").splitlines():
            hints += [(path.name, m) for m in re.findall(r"pip install (?:-q )?(?:-e )?'?([^\s'`)]+)", line)]
    assert hints
    for name, target in hints:
        assert target.startswith((".", DISTRIBUTION)) or target in {"python-sat", "selenium"}, (name, target)
    assert any(target == f"{DISTRIBUTION}[pb]" for _, target in hints)


def test_readme_names_every_extra():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    extras = _pyproject()["project"]["optional-dependencies"]
    assert {"pb", "cbc", "dask", "test"} <= set(extras)
    for extra in extras:
        assert f"| `{extra}` |" in readme, extra


def test_version_is_a_release_number():
    assert re.fullmatch(r"\d+\.\d+\.\d+", robustcheck.__version__)


def test_changelog_has_a_section_for_the_version():
    """Bumping robustcheck/_version.py without a CHANGELOG.md entry fails here."""
    changelog = (ROOT / "CHANGELOG.md").read_text(encoding="utf-8")
    headings = re.findall(r"^## \[(.+?)\]", changelog, flags=re.MULTILINE)
    assert any(robustcheck.__version__ in heading for heading in headings), headings

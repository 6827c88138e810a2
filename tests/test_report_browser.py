"""The HTML report in a real headless Chromium (Debian packages chromium and chromium-driver).

Checks what a reader sees: the page renders with no console errors, the
certificate tables list the certificate's nodes, every embedded image
decodes (natural width > 0), and a screenshot is not blank. Skipped locally
when Chromium, its driver or selenium is missing; with CI set it fails
instead, so CI cannot pass without having run it.
"""

from __future__ import annotations

import importlib.util
import io
import os
import shutil

import pytest
from conftest import ROOT
from test_report import outside, replay_dict

from robustcheck.api import verify
from robustcheck.io import load_graph
from robustcheck.report import write_report

EXAMPLE = ROOT / "instances" / "paper" / "example_n10_k7.graphml"


def _in_ci() -> bool:
    return os.environ.get("CI", "").strip().lower() in ("true", "1", "yes")


def _find(*names: str) -> str | None:
    for name in names:
        path = shutil.which(name)
        if path:
            return path
    return None


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    """One headless Chromium for the module, driven through the system chromedriver (never downloaded)."""
    missing = []
    if importlib.util.find_spec("selenium") is None:
        missing.append("the selenium package (pip install -e '.[test]')")
    chromium = _find("chromium", "chromium-browser", "google-chrome")
    driver_path = _find("chromedriver")
    if chromium is None:
        missing.append("a Chromium binary")
    if driver_path is None:
        missing.append("chromedriver")
    if missing:
        reason = ("the browser test needs " + ", ".join(missing)
                  + " (Debian: apt-get install chromium chromium-driver; CI installs .ci/apt-packages)")
        if _in_ci():
            pytest.fail(reason + "; CI is set, so it must run, not be skipped")
        pytest.skip(reason)
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    # The browser's profile and temporary files go in the module's own folder (a module fixture runs before
    # each test's temporary root is set; by default Chromium would leave a profile folder in /tmp).
    own = tmp_path_factory.mktemp("chromium")
    options = webdriver.ChromeOptions()
    options.binary_location = chromium
    for argument in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                     "--window-size=1200,2000", "--allow-file-access-from-files", f"--user-data-dir={own / 'profile'}"):
        options.add_argument(argument)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    # Naming the driver's path skips Selenium Manager, which would otherwise try to
    # download a driver (CI has no network beyond PyPI and Debian).
    service = Service(executable_path=driver_path, env={**os.environ, "TMPDIR": str(own)})
    driver = webdriver.Chrome(service=service, options=options)
    try:
        yield driver
    finally:
        driver.quit()


def _reports():
    D = load_graph(EXAMPLE).digraph
    robust = verify(D, "r-robust", r=5).to_dict()
    robust["graph"].update(file=str(EXAMPLE), format="graphml")
    robust["replay"] = replay_dict(D, adversaries=[3], leaders=[1])
    tlf = verify(D, "tlf", F=3, leaders=[1, 4, 5], engine="naive").to_dict()
    tlf["graph"].update(file=str(EXAMPLE), format="graphml")
    return D, {"r-robust with replay": (robust, 2), "tlf": (tlf, 1)}


@pytest.fixture(scope="module")
def pages(tmp_path_factory):
    D, cases = _reports()
    written = {}
    for name, (data, images) in cases.items():
        out = tmp_path_factory.mktemp("report")
        files = write_report(data, out / "report", D)
        written[name] = (data, images, files.html)
    return written


@pytest.mark.parametrize("case", ["r-robust with replay", "tlf"])
def test_report_in_chromium(browser, pages, case, tmp_path):
    """No console errors, the right nodes in the certificate tables, images decoded, a non-blank screenshot."""
    from PIL import Image
    from selenium.webdriver.common.by import By

    data, image_count, html = pages[case]
    graph = load_graph(EXAMPLE).digraph
    browser.get(html.resolve().as_uri())
    severe = [entry for entry in browser.get_log("browser") if entry.get("level") == "SEVERE"]
    assert severe == []
    assert data["verdict"].upper() in browser.find_element(By.ID, "verdict").text
    for set_name, members in data["certificate"].items():
        rows = browser.find_elements(By.CSS_SELECTOR, f'table.certificate[data-set="{set_name}"] tbody tr')
        shown = [row.find_elements(By.TAG_NAME, "td")[0].text for row in rows]
        assert shown == [str(label) for label in members]
        # each row states its outside in-neighbour count against the threshold (r, or 2F+1 for tlf)
        params = data["params"]
        threshold = 2 * params["F"] + 1 if data["property"] == "tlf" else params["r"]
        for row, label in zip(rows, members):
            count = len(outside(graph, label, members))
            assert f"{count} < {threshold}" in row.text
    sizes = browser.execute_script(
        "return Array.from(document.images).map(i => [i.complete, i.naturalWidth, i.naturalHeight]);")
    assert len(sizes) == image_count
    assert all(complete and width > 0 and height > 0 for complete, width, height in sizes)
    screenshot = browser.get_screenshot_as_png()
    (tmp_path / "screenshot.png").write_bytes(screenshot)
    colours = Image.open(io.BytesIO(screenshot)).convert("RGB").getcolors(maxcolors=1 << 16)
    assert colours is None or len(colours) > 1  # None: more colours than counted

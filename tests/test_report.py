"""A study's report in a real headless browser (Debian's chromium, driven
by selenium): the page loads from the file alone without console errors,
every plot is drawn (traces with paths, not an empty frame), the table
sorts, and a screenshot is taken; the PNG figures are written beside it."""

import os
import shutil
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from tirelab.errors import ParameterError
from tirelab.report import write_report
from tirelab.study import Study

from test_study_designs import ishigami_ride, quadratic_ride

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver")


@pytest.fixture(scope="module")
def browser():
    if not (CHROMIUM and DRIVER):
        if os.environ.get("TIRELAB_REQUIRE_BROWSER"):
            pytest.fail("chromium and chromedriver are required here (apt-get install chromium chromium-driver)")
        pytest.skip("no chromium and chromedriver (Debian: apt-get install chromium chromium-driver)")
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1300,2200"):
        opts.add_argument(arg)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(DRIVER), options=opts)
    yield driver
    driver.quit()


def look(driver, page, screenshot):
    """Open the page; its console's errors and, per plot, its traces and drawn paths."""
    driver.get(page.resolve().as_uri())
    driver.execute_script("return document.readyState")
    errors = [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
    plots = driver.execute_script("""
        return Array.from(document.querySelectorAll('.js-plotly-plot')).map(d => ({
          id: d.id, traces: (d._fullData || []).length, height: d.getBoundingClientRect().height,
          drawn: Array.from(d.querySelectorAll('.scatterlayer path.js-line, .scatterlayer path.point, .barlayer path'))
                   .filter(p => (p.getAttribute('d') || '').length > 4).length }));""")
    driver.save_screenshot(str(screenshot))
    return errors, plots


def test_the_report_of_a_ridden_study_loads_and_draws_every_plot(tmp_path, browser):
    """Two rides (the tight and wide line's first cones): the table, the
    layer temperatures with the window, the factor effects and the paper's
    Table 4; the page works offline (plotly inside), the table sorts."""
    path = tmp_path / "s.yaml"
    path.write_text(textwrap.dedent("""\
        name: lines
        base: {maneuver: {kind: straight, length: 40 m, speed: 12 m/s}}
        factors:
          tires.rear.inflation.pressure: [1.7 bar, 2.1 bar]
        """))
    Study.load(path).run(tmp_path / "out", workers=2)
    page = write_report(tmp_path / "out")
    text = page.read_text()
    assert "<script src=" not in text and "<link " not in text  # plotly inside: nothing to fetch
    errors, plots = look(browser, page, tmp_path / "report.png")
    print("plots", plots)
    assert not errors, errors
    assert {p["id"] for p in plots} == {"plot-temperatures", "plot-effects"}
    for p in plots:
        assert p["traces"] > 0 and p["drawn"] > 0 and p["height"] > 200, p
    assert "Table 4" in text and "The parameters of every run" in text
    # the table sorts by the clicked column, both ways
    from selenium.webdriver.common.by import By

    header = next(th for th in browser.find_elements(By.CSS_SELECTOR, "#study-table th")
                  if th.text == "tires.rear.inflation.pressure")
    column = [th.text for th in browser.find_elements(By.CSS_SELECTOR, "#study-table th")].index(header.text)
    firsts = []
    for _ in range(2):
        header.click()
        firsts.append(browser.find_element(By.CSS_SELECTOR, f"#study-table tbody tr td:nth-child({column + 1})").text)
    assert firsts == ["1.7 bar", "2.1 bar"]
    shot = _png(tmp_path / "report.png")
    assert shot.std() > 0.05  # not a blank page
    for name in ("temperatures.png", "pair.png", "effects.png"):
        assert _png(tmp_path / "out" / "figures" / name).std() > 0.02, name


def test_sobol_and_pareto_plots_are_drawn(tmp_path, browser, monkeypatch):
    """The Sobol indices of a Sobol design and the Pareto front of an
    optimization (stand-in rides of the designs' tests), as bars and
    points in the page, and as PNG figures."""
    sobol = tmp_path / "sobol.yaml"
    sobol.write_text("name: sobol\nbase: {maneuver: {kind: straight, length: 30 m}}\nfactors:\n"
                     "  weather.T_air: [280 K, 300 K]\n  weather.T_track: [290 K, 330 K]\n  weather.road_grip: [0.5, 1.5]\n"
                     "design: {sobol: {samples: 32, seed: 1}}\n")
    Study.load(sobol).run(tmp_path / "s", workers=2, ride=ishigami_ride)
    errors, plots = look(browser, write_report(tmp_path / "s"), tmp_path / "sobol.png")
    assert not errors, errors
    by_id = {p["id"]: p for p in plots}
    assert by_id["plot-sobol"]["traces"] == 2 and by_id["plot-sobol"]["drawn"] >= 6, by_id
    assert _png(tmp_path / "s" / "figures" / "sobol.png").std() > 0.02

    import tirelab.study.runner as runner

    opt = tmp_path / "opt.yaml"
    opt.write_text(textwrap.dedent("""\
        name: opt
        base: {maneuver: {kind: straight, length: 30 m}}
        factors:
          tires.rear.inflation.pressure: [1.5 bar, 2.3 bar]
          weather.T_track: [20 degC, 50 degC]
        design:
          optimize:
            trials: 16
            batch: 8
            objectives:
              f1[-]: minimize
              f2[-]: minimize
        """))
    monkeypatch.setattr(runner, "metric_names", lambda laps=False: ["f1[-]", "f2[-]", "p[bar]"])
    Study.load(opt).run(tmp_path / "o", workers=2, ride=quadratic_ride)
    errors, plots = look(browser, write_report(tmp_path / "o"), tmp_path / "pareto.png")
    assert not errors, errors
    by_id = {p["id"]: p for p in plots}
    assert by_id["plot-pareto"]["traces"] == 3 and by_id["plot-pareto"]["drawn"] >= 3, by_id
    assert _png(tmp_path / "o" / "figures" / "pareto.png").std() > 0.02


def test_a_folder_that_is_no_study_is_a_one_line_error(tmp_path):
    with pytest.raises(ParameterError, match="not a study's results folder"):
        write_report(tmp_path)
    r = subprocess.run([sys.executable, "-m", "tirelab.cli", "report", str(tmp_path)], capture_output=True, text=True)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr, r.stderr


def _png(path):
    import matplotlib.image

    return np.asarray(matplotlib.image.imread(path), dtype=float)


def failing_ride(where, case):
    """The Ishigami stand-in, failing for the road grip's upper quarter."""
    if float(case.resolved["weather"]["road_grip"]) > 1.25:
        raise RuntimeError("a stand-in failure")
    return ishigami_ride(where, case)


def test_a_sampled_design_with_failed_runs_is_reported(tmp_path):
    """A Latin hypercube whose runs partly fail: the failed rows are in the
    table with their error, effects are drawn from the others, a case list
    design too; no figure of an earlier report stays behind."""
    path = tmp_path / "l.yaml"
    path.write_text("name: lhs\nbase: {maneuver: {kind: straight, length: 30 m}}\nfactors:\n"
                    "  weather.T_air: [280 K, 300 K]\n  weather.T_track: [290 K, 330 K]\n  weather.road_grip: [0.5, 1.5]\n"
                    "design: {latin_hypercube: {samples: 12, seed: 2}}\n")
    table = Study.load(path).run(tmp_path / "out", workers=2, ride=failing_ride)
    assert (table["error"] != "").sum() == 3
    (tmp_path / "out" / "figures").mkdir(exist_ok=True)
    (tmp_path / "out" / "figures" / "pareto.png").write_bytes(b"old")
    text = write_report(tmp_path / "out").read_text()
    assert "a stand-in failure" in text and "plot-effects" in text
    assert not (tmp_path / "out" / "figures" / "pareto.png").exists()
    cases = tmp_path / "c.yaml"
    cases.write_text("name: cases\nbase: {maneuver: {kind: straight, length: 30 m}}\n"
                     "design: {cases: [{weather.T_air: 285 K}, {weather.T_track: 300 K, weather.road_grip: 0.8}]}\n")
    Study.load(cases).run(tmp_path / "c", workers=1, ride=ishigami_ride)
    assert "The study table" in write_report(tmp_path / "c").read_text()

"""A real browser: headless Chromium (Debian's), driven by Selenium through
chromedriver, opens the station's page, presses Measure, and sees the new
result in the panel, the table and the chart, then exports the CSV."""
import csv
import io
import os
import signal
import time

import pytest

webdriver = pytest.importorskip("selenium.webdriver")
from selenium.webdriver.chrome.service import Service  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402
from selenium.webdriver.support.ui import WebDriverWait  # noqa: E402
from selenium.common.exceptions import StaleElementReferenceException  # noqa: E402

from conftest import free_port, patience  # noqa: E402

CHROMIUM, CHROMEDRIVER = "/usr/bin/chromium", "/usr/bin/chromedriver"


@pytest.fixture
def browser(folder):
    if not (os.path.exists(CHROMIUM) and os.path.exists(CHROMEDRIVER)):
        pytest.skip("no chromium and chromedriver (scripts/install-deps installs them)")
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for argument in ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1400,1600",
                     f"--user-data-dir={folder}/chromium"]:
        options.add_argument(argument)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    driver.set_script_timeout(patience(30))
    yield driver
    driver.quit()


def text(driver, selector):
    """The text of the first element matching `selector` now, or None."""
    return driver.execute_script("const e = document.querySelector(arguments[0]); return e ? e.textContent : null", selector)


def click(driver, selector="#panel-door button.measure"):
    """A real click on the element; False when the page redrew it under the pointer (try again)."""
    try:
        driver.find_element(By.CSS_SELECTOR, selector).click()
        return True
    except StaleElementReferenceException:
        return False


def test_measure_from_the_page(demo, browser):
    browser.get(demo.url + "/")
    wait = WebDriverWait(browser, patience(90))  # a 5-megapixel measurement on a loaded machine
    wait.until(lambda d: d.find_elements(By.CSS_SELECTOR, "#panel-door button.measure"))
    wait.until(lambda d: text(d, "#connection") == "live")
    points = lambda d: int(d.execute_script("return document.getElementById('trend-door-gap_mm').dataset.points"))
    points_before = points(browser)

    wait.until(click)
    last_id = lambda d: d.execute_script("return document.getElementById('panel-door').dataset.lastId")
    wait.until(lambda d: last_id(d) not in ("", None))
    result_id = last_id(browser)
    result = demo.get(f"/api/results/{result_id}").json()
    assert result["module"] == "door" and result["status"] == "ok"

    # The panel: the value, the verdict and the overlay of this result. (The
    # page redraws as the continuous module's results arrive, so each look
    # reads the page afresh.)
    gap_text = text(browser, '#panel-door tr[data-value="gap_mm"] td.value')
    assert abs(float(gap_text) - result["values"]["gap_mm"]) < 1e-4
    assert text(browser, "#panel-door .badge") == "pass"
    assert browser.execute_script("return document.querySelector('#panel-door img').src").endswith(
        f"/api/results/{result_id}/overlay.jpg")
    wait.until(lambda d: d.execute_script("const i = document.querySelector('#panel-door img'); return i.complete && i.naturalWidth")
               == 800)

    # The table and the chart.
    wait.until(lambda d: text(d, f'#results-table tr[data-id="{result_id}"]'))
    row = text(browser, f'#results-table tr[data-id="{result_id}"]')
    assert "door" in row and "gap_mm" in row
    wait.until(lambda d: points(d) == points_before + 1)

    # The filter, then the CSV export of what it shows (the page changes the link with the rows).
    browser.execute_script("const s = document.getElementById('filter-module'); s.value = 'door'; s.dispatchEvent(new Event('change'))")
    wait.until(lambda d: "module=door" in d.find_element(By.ID, "export-csv").get_attribute("href"))
    rows = browser.execute_script("return [...document.querySelectorAll('#results-table tbody tr')].map(r => r.textContent)")
    assert rows and all("door" in r for r in rows)
    # The export takes every filter, and every row they select, not the 50 shown.
    browser.execute_script("const s = document.getElementById('filter-verdict'); s.value = 'pass'; s.dispatchEvent(new Event('change'))")
    wait.until(lambda d: "verdict=pass" in d.find_element(By.ID, "export-csv").get_attribute("href"))
    href = browser.find_element(By.ID, "export-csv").get_attribute("href")
    assert "module=door" in href and "limit" not in href
    exported_csv = browser.execute_async_script(
        "const done = arguments[0]; fetch(document.getElementById('export-csv').href).then(r => r.text()).then(done)")
    exported = list(csv.DictReader(io.StringIO(exported_csv)))
    assert [r["id"] for r in exported] == [result_id]
    assert abs(float(exported[0]["door.gap_mm"]) - result["values"]["gap_mm"]) < 1e-5

    assert not broken_images(browser)
    errors = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
    assert not errors, errors


def broken_images(driver):
    """The images on the page that are shown but did not load."""
    return driver.execute_script(
        "return [...document.images].filter(i => !i.hidden && i.getAttribute('src') && i.complete && !i.naturalWidth).map(i => i.src)")


def test_before_any_result_a_panel_shows_no_image_at_all(demo, browser):
    browser.get(demo.url + "/")
    wait = WebDriverWait(browser, patience(30))
    wait.until(lambda d: text(d, "#connection") == "live")
    assert text(browser, "#panel-door .no-overlay") == "no result yet"
    assert browser.execute_script("return document.querySelector('#panel-door img').hidden")
    assert not broken_images(browser)
    # Axis labels as a person writes them.
    labels = browser.execute_script("return [TrendChart.axisLabel(-0.0008, -0.0008, 0.0008), TrendChart.axisLabel(4.3, 3.7, 4.3),"
                                    " TrendChart.axisLabel(-0.00001, -0.45, 0.45)]")
    assert labels == ["-0.0008", "4.3", "0"]


def test_the_page_updates_in_place(demo, browser):
    """Events update the panels; they do not rebuild them: an element the page holds stays the same one."""
    browser.get(demo.url + "/")
    wait = WebDriverWait(browser, patience(30))
    wait.until(lambda d: text(d, "#connection") == "live")
    browser.execute_script("document.querySelector('#panel-door button.measure').marked = true;"
                           "document.querySelector('#panel-door img').marked = true")
    seen = int(panel_last_id(browser, "gripper") or 0)
    wait.until(lambda d: int(panel_last_id(d, "gripper") or 0) >= seen + 2)  # two results of the continuous module since
    assert browser.execute_script("return document.querySelector('#panel-door button.measure').marked === true")
    assert browser.execute_script("return document.querySelector('#panel-door img').marked === true")


def test_measure_stays_disabled_while_it_runs_whatever_arrives_meanwhile(demo, browser):
    browser.get(demo.url + "/")
    wait = WebDriverWait(browser, patience(90))  # a 5-megapixel measurement on a loaded machine
    wait.until(lambda d: text(d, "#connection") == "live")
    button = "#panel-door button.measure"
    disabled = lambda d: d.execute_script("return document.querySelector(arguments[0]).disabled", button)
    for attempt in range(20):
        gripper, door = panel_last_id(browser, "gripper"), panel_last_id(browser, "door")
        browser.find_element(By.CSS_SELECTOR, button).click()
        assert disabled(browser)
        # Until either the door's result or another result of the gripper has come.
        wait.until(lambda d: panel_last_id(d, "gripper") != gripper or panel_last_id(d, "door") != door)
        if panel_last_id(browser, "door") == door:  # the gripper's result came while the door measured
            assert disabled(browser), "an event re-enabled a Measure button whose measurement is running"
            wait.until(lambda d: not disabled(d))
            break
        wait.until(lambda d: not disabled(d))
    else:
        pytest.fail("the door always measured faster than the gripper's next result")


def test_every_press_of_measure_is_one_result(start_station, folder, browser):
    """Eight presses, a quarter of a second after the button comes back, as a person presses, while
    another module's results keep arriving: every press is one result, none lost, none sent twice."""
    config = os.path.join(folder, "hands.yaml")
    with open(config, "w") as f:
        f.write("station: demo\nmodules:\n  - {name: hand, measure: slip, sensor: slip, source: 'sim:slip_sequence?sensor=slip'}\n"
                "  - {name: gripper, measure: slip, sensor: slip, source: 'sim:slip_sequence?sensor=slip', trigger: continuous, "
                "interval_s: 0.5}\n")
    station = start_station("--config", config)
    browser.get(station.url + "/")
    wait = WebDriverWait(browser, patience(60))
    wait.until(lambda d: text(d, "#connection") == "live")
    count = lambda: len(station.get("/api/results?module=hand&limit=100").json()["results"])
    button = "#panel-hand button.measure"
    enabled = lambda d: not d.execute_script("return document.querySelector(arguments[0]).disabled", button)
    for _ in range(8):
        wait.until(enabled)
        time.sleep(0.25)
        browser.find_element(By.CSS_SELECTOR, button).click()
    wait.until(lambda d: count() >= 8 and enabled(d))
    assert count() == 8
    assert int(panel_last_id(browser, "gripper") or 0) > 0  # the other module's results came meanwhile
    assert not broken_images(browser)


def one_module_station(folder, trigger="request"):
    """A station of one quick module (the small simulated slip sensor), for tests that count events."""
    path = os.path.join(folder, "station.yaml")
    with open(path, "w") as f:
        f.write("station: demo\nmodules:\n  - {name: gripper, measure: slip, sensor: slip, source: 'sim:slip_sequence?sensor=slip', "
                f"trigger: {trigger}}}\n")
    return path


def panel_last_id(driver, module):
    return driver.execute_script("const p = document.getElementById(arguments[0]); return p ? p.dataset.lastId : null",
                                 f"panel-{module}")


def test_a_page_open_across_a_restart_follows_the_new_run(start_station, folder, browser):
    """Event numbers start again with the station; the page must not wait for the old ones."""
    config, port = one_module_station(folder), free_port()
    first = start_station("--config", config, port=port)
    browser.get(first.url + "/")
    wait = WebDriverWait(browser, patience(30))
    wait.until(lambda d: text(d, "#connection") == "live")
    ids = [first.post("/api/modules/gripper/measure").json()["id"] for _ in range(10)]
    wait.until(lambda d: panel_last_id(d, "gripper") == str(ids[-1]))
    assert first.stop() == 0
    wait.until(lambda d: text(d, "#connection") != "live")
    second = start_station("--config", config, port=port)
    new_id = second.post("/api/modules/gripper/measure").json()["id"]
    assert new_id == ids[-1] + 1
    wait.until(lambda d: panel_last_id(d, "gripper") == str(new_id))
    wait.until(lambda d: text(d, "#connection") == "live")
    newer = second.post("/api/modules/gripper/measure").json()["id"]
    wait.until(lambda d: panel_last_id(d, "gripper") == str(newer))


def test_a_stalled_stream_is_shown_as_stalled(demo, browser):
    """A stream that stays open but says nothing (here: the station paused) is not "live"."""
    browser.get(demo.url + "/")
    WebDriverWait(browser, patience(30)).until(lambda d: text(d, "#connection") == "live")
    os.kill(demo.process.pid, signal.SIGSTOP)
    try:
        # The station pings every 5 s; the page calls a stream stalled after 2.5 pings of silence.
        WebDriverWait(browser, patience(40)).until(lambda d: text(d, "#connection").startswith("stalled"))
    finally:
        os.kill(demo.process.pid, signal.SIGCONT)
    WebDriverWait(browser, patience(30)).until(lambda d: text(d, "#connection") == "live")

"""A real browser: headless Chromium (Debian's), driven by Selenium through
chromedriver, opens the station's page, presses Measure, and sees the new
result in the panel, the table and the chart, then exports the CSV."""
import csv
import io
import os
import shutil

import pytest

webdriver = pytest.importorskip("selenium.webdriver")
from selenium.webdriver.chrome.service import Service  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402
from selenium.webdriver.support.ui import WebDriverWait  # noqa: E402
from selenium.common.exceptions import StaleElementReferenceException  # noqa: E402

from conftest import patience  # noqa: E402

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
    wait = WebDriverWait(browser, patience(30))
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
        f"/api/results/{result_id}/overlay.png")
    wait.until(lambda d: d.execute_script("const i = document.querySelector('#panel-door img'); return i.complete && i.naturalWidth")
               == 1280)

    # The table and the chart.
    wait.until(lambda d: text(d, f'#results-table tr[data-id="{result_id}"]'))
    row = text(browser, f'#results-table tr[data-id="{result_id}"]')
    assert "door" in row and "gap_mm" in row
    wait.until(lambda d: points(d) == points_before + 1)

    # The filter, then the CSV export of what it shows.
    browser.execute_script("const s = document.getElementById('filter-module'); s.value = 'door'; s.dispatchEvent(new Event('change'))")
    wait.until(lambda d: "module=door" in d.find_element(By.ID, "export-csv").get_attribute("href"))
    rows = browser.execute_script("return [...document.querySelectorAll('#results-table tbody tr')].map(r => r.textContent)")
    assert rows and all("door" in r for r in rows)
    exported_csv = browser.execute_async_script(
        "const done = arguments[0]; fetch(document.getElementById('export-csv').href).then(r => r.text()).then(done)")
    exported = list(csv.DictReader(io.StringIO(exported_csv)))
    assert [r["id"] for r in exported] == [result_id]
    assert abs(float(exported[0]["gap_mm"]) - result["values"]["gap_mm"]) < 1e-5

    errors = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
    assert not errors, errors

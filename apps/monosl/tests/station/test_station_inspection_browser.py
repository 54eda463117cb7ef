"""The inspection view in headless Chromium: a part ID typed as a barcode
scanner types it, then a plan of six features on simulated joints measured
with the keyboard's shortcuts, one re-measured and one skipped; the markers'
colours, the highlighted feature and the report link checked on the DOM, a
screenshot taken at each step."""
import os

import pytest

from conftest import patience
from test_station_browser import CHROMIUM, CHROMEDRIVER, broken_images, text  # noqa: F401
from test_station_inspections import JOINTS, write_station

webdriver = pytest.importorskip("selenium.webdriver")
from selenium.webdriver.common.by import By  # noqa: E402
from selenium.webdriver.common.keys import Keys  # noqa: E402
from selenium.webdriver.support.ui import WebDriverWait  # noqa: E402

from test_station_browser import browser  # noqa: E402,F401  (the fixture)

GREEN, RED, GREY = "rgb(26, 127, 55)", "rgb(207, 34, 46)", "rgb(110, 119, 129)"


def marker(driver, name):
    return driver.execute_script(
        "const m = document.querySelector(`#markers [data-feature='${arguments[0]}']`);"
        "return m ? {state: m.dataset.state, current: m.classList.contains('current'), colour: getComputedStyle(m).backgroundColor,"
        " left: m.style.left} : null", name)


def press(driver, key):
    driver.find_element(By.TAG_NAME, "body").send_keys(key)


def test_a_whole_inspection_from_the_keyboard(start_station, folder, browser):  # noqa: F811
    station = start_station("--config", write_station(folder))
    shots = os.path.join(folder, "screenshots")
    os.makedirs(shots)
    browser.get(station.url + "/")
    wait = WebDriverWait(browser, patience(60))
    wait.until(lambda d: d.execute_script("return !document.getElementById('inspection').hidden"))
    assert browser.execute_script("return document.getElementById('plan-select').value") == "door"

    # A scanner types the code and presses Enter.
    browser.find_element(By.ID, "part-id").send_keys("WVWZZZ1KZ6W000042" + Keys.ENTER)
    wait.until(lambda d: d.execute_script("return document.getElementById('inspection-view').dataset.id"))
    inspection_id = browser.execute_script("return document.getElementById('inspection-view').dataset.id")
    assert "WVWZZZ1KZ6W000042" in text(browser, "#inspection-title")
    assert all(marker(browser, n)["state"] == "todo" and marker(browser, n)["colour"] == GREY for n, _, _ in JOINTS)
    assert marker(browser, "a-top")["current"] and marker(browser, "a-top")["left"] == "10%"
    browser.save_screenshot(os.path.join(shots, "0-started.png"))

    for step, (name, gap, _) in enumerate(JOINTS[:5], start=1):
        assert marker(browser, name)["current"], f"{name} is not the highlighted feature"
        press(browser, "m")
        wait.until(lambda d: marker(d, name)["state"] != "todo")
        wait.until(lambda d: d.execute_script("return document.getElementById('inspection-view').dataset.busy") == "false")
        browser.save_screenshot(os.path.join(shots, f"{step}-{name}.png"))
        expected = "fail" if name == "b-low" else "pass"
        assert marker(browser, name)["state"] == expected
        assert marker(browser, name)["colour"] == (RED if expected == "fail" else GREEN)
        assert text(browser, f"#feature-list tr[data-feature='{name}'] td.state") == expected
        assert abs(float(text(browser, f"#feature-list tr[data-feature='{name}'] td:nth-child(3)")) - gap) < 0.05

    # Re-measure the failed joint: the one just measured.
    assert marker(browser, "sill")["current"]
    press(browser, "r")
    wait.until(lambda d: "1 earlier" in (text(d, "#feature-list tr[data-feature='b-low']") or ""))
    wait.until(lambda d: d.execute_script("return document.getElementById('inspection-view').dataset.busy") == "false")
    assert text(browser, "#current-feature #feature-name").startswith("b-low")
    # The highlighted feature shows its values against its band, and its overlay.
    gap_text = text(browser, "#feature-values tr[data-value='gap_mm'] td.value")
    assert abs(float(gap_text) - 4.60) < 0.05
    wait.until(lambda d: d.execute_script("const i = document.getElementById('feature-overlay'); return !i.hidden && i.complete && i.naturalWidth > 0"))
    assert browser.execute_script("return document.querySelectorAll('#feature-spc canvas').length") == 2

    # n moves on to the sill; s skips it with a reason.
    press(browser, "n")
    wait.until(lambda d: marker(d, "sill")["current"])
    press(browser, "s")
    wait.until(lambda d: d.switch_to.alert)
    alert = browser.switch_to.alert
    alert.send_keys("sealer on the sill")
    alert.accept()
    wait.until(lambda d: marker(d, "sill")["state"] == "skipped")
    wait.until(lambda d: d.execute_script("return document.getElementById('inspection-view').dataset.complete") == "true")
    browser.save_screenshot(os.path.join(shots, "7-complete.png"))
    assert "complete" in text(browser, "#inspection-title")
    assert browser.find_element(By.ID, "inspection-report").get_attribute("href").endswith(f"/api/inspections/{inspection_id}/report.html")

    stored = station.get(f"/api/inspections/{inspection_id}").json()
    assert stored["complete"] and stored["counts"] == {"todo": 0, "pass": 4, "fail": 1, "not_ok": 0, "skipped": 1}
    for shot in os.listdir(shots):
        with open(os.path.join(shots, shot), "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    # A reload goes on with the inspection it showed.
    browser.get(station.url + f"/#inspection-{inspection_id}")
    wait.until(lambda d: d.execute_script("return document.getElementById('inspection-view').dataset.id") == inspection_id)
    assert not broken_images(browser)
    errors = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
    assert not errors, errors


def test_scanning_a_part_with_an_open_inspection_goes_on_with_it(start_station, folder, browser):  # noqa: F811
    from test_station_inspections import measure, post_json
    station = start_station("--config", write_station(folder))
    open_id = post_json(station, "/api/inspections", {"plan": "door", "part_id": "P-77"}).json()["id"]
    measure(station, open_id)
    browser.get(station.url + "/")
    wait = WebDriverWait(browser, patience(60))
    wait.until(lambda d: d.execute_script("return !document.getElementById('inspection').hidden"))
    browser.find_element(By.ID, "part-id").send_keys("P-77" + Keys.ENTER)
    wait.until(lambda d: d.execute_script("return document.getElementById('inspection-view').dataset.id") == str(open_id))
    assert marker(browser, "a-top")["state"] == "pass" and marker(browser, "a-mid")["current"]
    assert len(station.get("/api/inspections?part_id=P-77").json()["inspections"]) == 1, "a second inspection was started"

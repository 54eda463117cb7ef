// The inspection view: a part measured feature by feature against a plan.
// The plan's picture shows each feature as a marker, grey (to do), green
// (pass), red (fail), amber (measured, not ok), hatched grey (skipped); the
// highlighted feature shows its values, band and overlay. The part ID field
// takes typing or a barcode scanner (a scanner types and presses Enter); a
// part whose inspection is still open goes on with it.
// Keys outside a text field: m measure, r re-measure, s skip, n next.
"use strict";

const inspection = { plans: [], current: null, selected: null, last: null, busy: false, spc: null };

function authHeaders(extra = {}) {
  return state.token ? { ...extra, Authorization: `Bearer ${state.token}` } : extra;
}

// A JSON request that changes the station; asks for the token once when one is needed.
async function sendJson(url, body) {
  const send = () => fetch(url, { method: "POST", headers: authHeaders({ "Content-Type": "application/json" }), body: JSON.stringify(body) });
  let response = await send();
  if (response.status === 401) {
    state.token = prompt("This station asks for its token:") || "";
    sessionStorage.setItem("monosl-token", state.token);
    response = await send();
  }
  const answer = await response.json();
  if (!response.ok) throw new Error(answer.error || response.statusText);
  return answer;
}

function pictureUrl(picture) {
  if (!picture) return "";
  return picture.startsWith("builtin:") ? `/assets/${picture.slice(8)}.svg` : picture;
}

function featureOf(name) { return inspection.current.features.find((f) => f.name === name); }

function bandText(band) { return band ? `${band.nominal} ± ${band.tolerance}` : "–"; }

function renderInspection() {
  const view = $("#inspection-view"), i = inspection.current;
  view.hidden = !i;
  if (!i) return;
  if (!inspection.selected || !featureOf(inspection.selected)) inspection.selected = i.next || i.features[0].name;
  view.dataset.id = i.id;
  view.dataset.complete = String(i.complete);
  $("#inspection-title").textContent = `${i.part_id} · ${i.plan} · ${i.counts.pass} pass, ${i.counts.fail} fail, ` +
    `${i.counts.not_ok} not ok, ${i.counts.skipped} skipped, ${i.counts.todo} to do` + (i.complete ? " · complete" : "");
  $("#inspection-report").href = i.report;
  const picture = $("#plan-picture");
  const url = pictureUrl(i.picture);
  // Without a picture the markers stand on a blank area of the same proportions.
  picture.hidden = !url;
  picture.parentElement.classList.toggle("blank", !url);
  if (url && picture.getAttribute("src") !== url) picture.src = url;
  const markers = $("#markers");
  markers.replaceChildren(...i.features.map((f, index) => {
    const marker = element("button", { class: `marker ${f.state}${f.name === inspection.selected ? " current" : ""}`, "data-feature": f.name,
      "data-state": f.state, title: `${f.name}: ${f.state}`, text: String(index + 1) });
    marker.style.left = `${100 * f.marker[0]}%`;
    marker.style.top = `${100 * f.marker[1]}%`;
    marker.addEventListener("click", () => select(f.name));
    return marker;
  }));
  $("#feature-list tbody").replaceChildren(...i.features.map((f, index) => {
    const v = f.current && f.current.values ? f.current.values : {};
    const row = element("tr", { class: `${f.state}${f.name === inspection.selected ? " current" : ""}`, "data-feature": f.name },
      element("td", { text: String(index + 1) }), element("td", { text: f.name }), element("td", { text: format(v.gap_mm) }),
      element("td", { text: format(v.flush_mm) }), element("td", { class: "state", text: f.state.replace("_", " ") }),
      element("td", { text: f.current ? f.current.reason : "" }), element("td", { text: f.superseded.length ? `${f.superseded.length} earlier` : "" }));
    row.addEventListener("click", () => select(f.name));
    return row;
  }));
  renderFeature();
}

function renderFeature() {
  const f = featureOf(inspection.selected);
  const box = $("#current-feature");
  box.dataset.feature = f.name;
  box.dataset.state = f.state;
  $("#feature-name").textContent = `${f.name}${f.description ? " · " + f.description : ""}`;
  $("#feature-state").className = `badge ${f.state === "pass" ? "pass" : f.state === "fail" ? "fail" : f.state === "not_ok" ? "other amber" : "none"}`;
  $("#feature-state").textContent = f.state.replace("_", " ");
  const v = f.current && f.current.values ? f.current.values : {};
  $("#feature-values").replaceChildren(...["gap_mm", "flush_mm"].map((name) =>
    element("tr", { "data-value": name }, element("td", { text: name }), element("td", { class: "value", text: format(v[name]) }),
      element("td", { text: bandText(f.tolerances[name]) }))));
  $("#feature-reason").textContent = f.current && f.current.reason ? f.current.reason : "";
  const overlay = $("#feature-overlay");
  if (f.current && f.current.overlay) {
    if (overlay.getAttribute("src") !== f.current.overlay) overlay.src = f.current.overlay;
    overlay.hidden = false;
  } else {
    overlay.removeAttribute("src");
    overlay.hidden = true;
  }
  for (const b of document.querySelectorAll("#inspection-actions button")) b.disabled = inspection.busy;
  renderSpc();
}

// The highlighted feature's individuals charts over the plan's last parts.
function renderSpc() {
  const box = $("#feature-spc");
  const spc = inspection.spc && inspection.spc.features.find((f) => f.name === inspection.selected);
  box.replaceChildren();
  if (!spc) return;
  for (const [value, chart] of Object.entries(spc.charts)) {
    const canvas = element("canvas", { width: 360, height: 120, id: `spc-${value}` });
    const latest = chart.breaks.filter((b) => b.index === chart.values.length - 1).map((b) => `${b.rule} (${b.side})`);
    const caption = `${value} over ${chart.values.length} parts` + (chart.cp != null ? ` · Cp ${chart.cp.toFixed(2)}, Cpk ${chart.cpk.toFixed(2)}` : "") +
      (chart.ucl != null ? ` · control limits ${chart.lcl.toFixed(3)} … ${chart.ucl.toFixed(3)}` : "");
    box.append(element("div", { class: "trend" }, element("div", { class: "caption", text: caption }),
      element("div", { class: "rules", "data-rules": latest.join(" "), text: latest.length ? `SPC: ${latest.join(", ")}` : "" }), canvas));
    TrendChart.draw(canvas, chart.values, { nominal: chart.nominal, tolerance: (chart.usl - chart.lsl) / 2 },
      chart.ucl != null ? { centre: chart.centre, lower: chart.lcl, upper: chart.ucl } : null);
  }
}

async function loadSpc() {
  if (!inspection.current) return;
  inspection.spc = await getJson(`/api/plans/${inspection.current.plan}/spc?parts=25`);
  renderSpc();
}

function select(name) {
  inspection.selected = name;
  renderInspection();
}

// Runs one step (measure or skip) and shows its answer; one at a time.
async function step(run) {
  if (!inspection.current || inspection.busy) return;
  inspection.busy = true;
  renderFeature();
  $("#inspection-view").dataset.busy = "true";
  try {
    inspection.current = await run();
    loadSpc().catch((e) => showMessage(e.message));
  } catch (e) {
    showMessage(`inspection: ${e.message}`);
  } finally {
    inspection.busy = false;
    $("#inspection-view").dataset.busy = "false";
    renderInspection();
  }
}

function measureSelected() {
  const name = inspection.selected;
  return step(async () => {
    const answer = await sendJson(`/api/inspections/${inspection.current.id}/measure`, { feature: name });
    inspection.last = name;
    inspection.selected = answer.next || name;  // on to the next feature to do
    return answer;
  });
}

function remeasure() {
  const name = inspection.last || inspection.selected;
  return step(async () => {
    inspection.selected = name;
    return sendJson(`/api/inspections/${inspection.current.id}/measure`, { feature: name });
  });
}

function skipSelected() {
  const name = inspection.selected;
  const reason = prompt(`Skip ${name}: why?`);
  if (!reason) return Promise.resolve();
  return step(async () => {
    const answer = await sendJson(`/api/inspections/${inspection.current.id}/skip`, { feature: name, reason });
    inspection.selected = answer.next || name;
    return answer;
  });
}

function selectNext() {
  const names = inspection.current.features.map((f) => f.name);
  select(names[(names.indexOf(inspection.selected) + 1) % names.length]);
}

async function startInspection(event) {
  event.preventDefault();
  const part = $("#part-id").value.trim();
  if (!part) return showMessage("type or scan the part ID first");
  try {
    // The same part scanned again while its inspection is open (after a restart, another page) goes on with it.
    const plan = $("#plan-select").value;
    const { inspections } = await getJson(`/api/inspections?${new URLSearchParams({ plan, part_id: part, limit: "1" })}`);
    if (inspections.length && !inspections[0].completed) {
      inspection.current = await getJson(`/api/inspections/${inspections[0].id}`);
      showMessage(`${part}: its open inspection #${inspections[0].id} goes on`);
    } else {
      inspection.current = await sendJson("/api/inspections", { plan, part_id: part, operator: $("#operator").value.trim() || undefined });
    }
    inspection.selected = inspection.current.next;
    inspection.last = null;
    $("#part-id").value = "";
    renderInspection();
    await loadSpc();
    history.replaceState(null, "", `#inspection-${inspection.current.id}`);
  } catch (e) {
    showMessage(`inspection: ${e.message}`);
  }
}

function onInspectionEvent(data) {
  if (inspection.current && data.id === inspection.current.id && !inspection.busy && data.feature) {
    getJson(`/api/inspections/${data.id}`).then((i) => { inspection.current = i; renderInspection(); }).catch((e) => showMessage(e.message));
  }
}

function onSpcEvent(data) {
  showMessage(`SPC ${data.plan} · ${data.feature} · ${data.value}: ${data.rules.map((r) => r.rule).join(", ")}`);
}

function onKey(event) {
  const typing = ["INPUT", "SELECT", "TEXTAREA"].includes(event.target.tagName);
  if (typing || event.ctrlKey || event.altKey || event.metaKey || !inspection.current) return;
  const actions = { m: measureSelected, r: remeasure, s: skipSelected, n: selectNext };
  const action = actions[event.key.toLowerCase()];
  if (!action) return;
  event.preventDefault();
  action();
}

async function startInspections() {
  const { plans } = await getJson("/api/plans");
  inspection.plans = plans;
  $("#inspection").hidden = plans.length === 0;
  $("#plan-select").replaceChildren(...plans.map((p) => element("option", { value: p.name, text: `${p.name}${p.product ? " · " + p.product : ""}` })));
  $("#inspection-start").addEventListener("submit", startInspection);
  $("#action-measure").addEventListener("click", measureSelected);
  $("#action-remeasure").addEventListener("click", remeasure);
  $("#action-skip").addEventListener("click", skipSelected);
  $("#action-next").addEventListener("click", selectNext);
  document.addEventListener("keydown", onKey);
  const opened = /^#inspection-(\d+)$/.exec(location.hash);  // a reload goes on with the inspection it showed
  if (opened) {
    inspection.current = await getJson(`/api/inspections/${opened[1]}`);
    renderInspection();
    await loadSpc();
  }
}

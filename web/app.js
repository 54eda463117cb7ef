// The station page: a panel per module, trend charts, the results table;
// kept up to date from the server's event stream (/api/events).
"use strict";

const state = { modules: [], history: {}, token: sessionStorage.getItem("monosl-token") || "" };
const $ = (selector, root = document) => root.querySelector(selector);

function element(tag, attributes = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attributes)) {
    if (k === "class") e.className = v; else if (k === "text") e.textContent = v; else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
}

function showMessage(text) {
  const box = $("#message");
  box.textContent = text;
  box.hidden = false;
  clearTimeout(showMessage.timer);
  showMessage.timer = setTimeout(() => (box.hidden = true), 8000);
}

async function getJson(url) {
  const response = await fetch(url);
  const body = await response.json();
  if (!response.ok) throw new Error(body.error || response.statusText);
  return body;
}

function format(v) { return typeof v === "number" ? v.toFixed(4) : "–"; }

function verdictBadge(result) {
  if (!result) return element("span", { class: "badge none", text: "no result yet" });
  const kind = result.status !== "ok" ? "other" : result.verdict;
  const text = result.status !== "ok" ? result.status : result.verdict === "none" ? "ok" : result.verdict;
  return element("span", { class: `badge ${kind}`, text });
}

function renderPanel(module) {
  const result = module.last_result;
  const panel = element("article", { class: "panel", id: `panel-${module.name}`, "data-last-id": result ? result.id : "" });
  const button = element("button", { class: "measure", "data-module": module.name, text: "Measure" });
  button.addEventListener("click", () => measure(module.name, button));
  panel.append(element("h3", {}, element("span", { text: `${module.name} · ${module.measure}` }), verdictBadge(result)));
  panel.append(element("div", { class: "meta", text: `trigger ${module.trigger} · ${module.state} · sensor ${module.sensor.image_width}×${module.sensor.image_height}, ${module.sensor.laser_lines} line(s), calibrated ${module.sensor.calibrated}` }));
  // Only an overlay the station still keeps is shown: never a broken image.
  panel.append(result && result.overlay ? element("img", { alt: `last frame of ${module.name}`, src: result.overlay })
    : element("div", { class: "no-overlay", text: result ? "no overlay kept" : "no result yet" }));
  const table = element("table", { class: "values" });
  for (const name of module.values) {
    const band = module.tolerances[name];
    const cap = module.capability[name];
    const value = result && result.values ? result.values[name] : undefined;
    const tolerance = band ? `${band.nominal} ± ${band.tolerance}` : "";
    const capability = cap && cap.cp != null ? `Cp ${cap.cp.toFixed(2)} · Cpk ${cap.cpk.toFixed(2)} (n ${cap.count})` : "";
    table.append(element("tr", { "data-value": name }, element("td", { text: name }), element("td", { class: "value", text: format(value) }),
      element("td", { text: tolerance }), element("td", { class: "capability", text: capability })));
  }
  panel.append(table);
  panel.append(element("div", { class: "meta", text: result ? `#${result.id} ${result.time} · ${result.frame_name}` : "" }));
  panel.append(button);
  return panel;
}

function renderModules() {
  const box = $("#modules");
  box.replaceChildren(...state.modules.map(renderPanel));
  const select = $("#filter-module");
  if (select.options.length === 1) for (const m of state.modules) select.append(element("option", { text: m.name }));
}

function renderTrends() {
  const box = $("#trends");
  box.replaceChildren();
  for (const module of state.modules) {
    const results = (state.history[module.name] || []).filter((r) => r.status === "ok").slice(-module.capability_window);
    for (const name of module.values) {
      const band = module.tolerances[name];
      const canvas = element("canvas", { id: `trend-${module.name}-${name}`, width: 420, height: 140 });
      const cap = module.capability[name];
      const caption = `${module.name} · ${name}` + (cap && cap.cp != null ? ` · Cp ${cap.cp.toFixed(2)}, Cpk ${cap.cpk.toFixed(2)}` : "");
      box.append(element("div", { class: "trend" }, element("div", { class: "caption", text: caption }), canvas));
      TrendChart.draw(canvas, results.map((r) => r.values[name]).filter((v) => typeof v === "number"), band);
    }
  }
}

function filterQuery() {
  const q = new URLSearchParams();
  if ($("#filter-module").value) q.set("module", $("#filter-module").value);
  if ($("#filter-since").value) q.set("since", new Date($("#filter-since").value).toISOString().replace(/\.\d+Z$/, "Z"));
  q.set("limit", $("#filter-limit").value || "50");
  return q;
}

async function renderTable() {
  const q = filterQuery();
  $("#export-csv").href = `/api/results.csv?${q}`;
  const { results } = await getJson(`/api/results?${q}`);
  const status = $("#filter-status").value, verdict = $("#filter-verdict").value;
  const rows = results
    .filter((r) => !status || (status === "ok") === (r.status === "ok"))
    .filter((r) => !verdict || r.verdict === verdict)
    .map((r) => element("tr", { "data-id": r.id },
      element("td", {}, element("a", { href: `/api/results/${r.id}`, text: r.id })), element("td", { text: r.time }),
      element("td", { text: r.module }), element("td", { text: r.status }), element("td", { text: r.verdict }),
      element("td", { text: Object.entries(r.values).map(([k, v]) => `${k} ${format(v)}`).join(", ") }),
      element("td", {}, r.overlay ? element("a", { href: r.overlay, text: r.frame_name }) : r.frame_name)));
  $("#results-table tbody").replaceChildren(...rows);
}

async function loadHistory() {
  for (const m of state.modules) {
    const { results } = await getJson(`/api/results?module=${m.name}&limit=${m.capability_window}`);
    state.history[m.name] = results.reverse();
  }
}

async function refresh() {
  state.modules = await getJson("/api/modules");
  renderModules();
  renderTrends();
  await renderTable();
}

async function measure(name, button) {
  button.disabled = true;
  try {
    const headers = state.token ? { Authorization: `Bearer ${state.token}` } : {};
    let response = await fetch(`/api/modules/${name}/measure`, { method: "POST", headers });
    if (response.status === 401) {
      state.token = prompt("This station asks for its token to measure:") || "";
      sessionStorage.setItem("monosl-token", state.token);
      response = await fetch(`/api/modules/${name}/measure`, { method: "POST", headers: { Authorization: `Bearer ${state.token}` } });
    }
    const body = await response.json();
    if (!response.ok) showMessage(`${name}: ${body.error}`);
  } catch (e) {
    showMessage(`${name}: ${e.message}`);
  } finally {
    button.disabled = false;
  }
}

// New results arrive as events: the history grows and the page is redrawn.
function listen() {
  const events = new EventSource("/api/events");
  let pending = null;
  events.onopen = () => { $("#connection").className = "connection live"; $("#connection").textContent = "live"; };
  events.onerror = () => { $("#connection").className = "connection offline"; $("#connection").textContent = "offline"; };
  const redraw = () => { clearTimeout(pending); pending = setTimeout(() => refresh().catch((e) => showMessage(e.message)), 150); };
  events.addEventListener("result", (e) => {
    const r = JSON.parse(e.data);
    (state.history[r.module] = state.history[r.module] || []).push(r);
    redraw();
  });
  events.addEventListener("status", redraw);
}

async function start() {
  const station = await getJson("/api/station");
  $("#station-name").textContent = station.station;
  $("#store").textContent = `${station.store} · monosl ${station.version}`;
  document.title = `monosl · ${station.station}`;
  state.modules = await getJson("/api/modules");
  await loadHistory();
  renderModules();
  renderTrends();
  await renderTable();
  for (const id of ["#filter-module", "#filter-status", "#filter-verdict", "#filter-since", "#filter-limit"]) {
    $(id).addEventListener("change", () => renderTable().catch((e) => showMessage(e.message)));
  }
  listen();
}

start().catch((e) => showMessage(`cannot load the station: ${e.message}`));

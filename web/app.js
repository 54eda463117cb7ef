// The station page: a panel per module, trend charts, the results table;
// kept up to date from the server's event stream (/api/events). Everything
// is built once and then updated in place, so a button keeps its state and
// a press is never lost to a redraw.
"use strict";

const state = { modules: [], history: {}, panels: {}, busy: {}, token: sessionStorage.getItem("monosl-token") || "" };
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

// Calls `f` at most once per `ms`, the last call always honoured.
function throttle(f, ms) {
  let timer = null, again = false;
  const run = () => {
    timer = setTimeout(() => { timer = null; if (again) { again = false; run(); } }, ms);
    Promise.resolve(f()).catch((e) => showMessage(e.message));
  };
  return () => { if (timer) again = true; else run(); };
}

function badgeOf(result) {
  if (!result) return { kind: "none", text: "no result yet" };
  if (result.status !== "ok") return { kind: "other", text: result.status };
  return { kind: result.verdict, text: result.verdict === "none" ? "ok" : result.verdict };
}

// A module's panel, made once; updatePanel fills it.
function buildPanel(module) {
  const p = {};
  p.root = element("article", { class: "panel", id: `panel-${module.name}`, "data-last-id": "" });
  p.badge = element("span", { class: "badge none" });
  p.meta = element("div", { class: "meta" });
  p.image = element("img", { alt: `last frame of ${module.name}`, hidden: "" });
  p.placeholder = element("div", { class: "no-overlay", text: "no result yet" });
  // An overlay can be removed after the page asked for it: then the placeholder, never a broken image.
  p.image.addEventListener("error", () => { p.image.hidden = true; p.placeholder.hidden = false; p.placeholder.textContent = "overlay no longer kept"; });
  p.image.addEventListener("load", () => { p.image.hidden = false; p.placeholder.hidden = true; });
  p.values = {};
  const table = element("table", { class: "values" });
  for (const name of module.values) {
    const row = { value: element("td", { class: "value", text: "–" }), tolerance: element("td"), capability: element("td", { class: "capability" }) };
    table.append(element("tr", { "data-value": name }, element("td", { text: name }), row.value, row.tolerance, row.capability));
    p.values[name] = row;
  }
  p.last = element("div", { class: "meta" });
  p.button = element("button", { class: "measure", "data-module": module.name, text: "Measure" });
  p.button.addEventListener("click", () => measure(module.name));
  p.root.append(element("h3", {}, element("span", { text: `${module.name} · ${module.measure}` }), p.badge), p.meta, p.image, p.placeholder,
    table, p.last, p.button);
  return p;
}

function updatePanel(module) {
  const p = state.panels[module.name];
  const result = module.last_result;
  const badge = badgeOf(result);
  p.badge.className = `badge ${badge.kind}`;
  p.badge.textContent = badge.text;
  p.meta.textContent = `trigger ${module.trigger} · ${module.state} · sensor ${module.sensor.image_width}×${module.sensor.image_height}, ` +
    `${module.sensor.laser_lines} line(s), calibrated ${module.sensor.calibrated}`;
  p.root.dataset.lastId = result ? result.id : "";
  if (result && result.overlay) {
    if (p.image.getAttribute("src") !== result.overlay) p.image.src = result.overlay;  // shown once loaded
  } else {
    p.image.removeAttribute("src");
    p.image.hidden = true;
    p.placeholder.hidden = false;
    p.placeholder.textContent = result ? "no overlay kept" : "no result yet";
  }
  for (const [name, row] of Object.entries(p.values)) {
    const band = module.tolerances[name], cap = module.capability[name];
    row.value.textContent = format(result && result.values ? result.values[name] : undefined);
    row.tolerance.textContent = band ? `${band.nominal} ± ${band.tolerance}` : "";
    row.capability.textContent = cap && cap.cp != null ? `Cp ${cap.cp.toFixed(2)} · Cpk ${cap.cpk.toFixed(2)} (n ${cap.count})` : "";
  }
  p.last.textContent = result ? `#${result.id} ${result.time} · ${result.frame_name}` : "";
  p.button.disabled = !!state.busy[module.name];
}

function buildModules() {
  const box = $("#modules");
  for (const module of state.modules) {
    state.panels[module.name] = buildPanel(module);
    box.append(state.panels[module.name].root);
    $("#filter-module").append(element("option", { text: module.name }));
  }
  state.modules.forEach(updatePanel);
}

// The modules' state, tolerances and capability afresh (after new results).
async function refreshModules() {
  const modules = await getJson("/api/modules");
  for (const fresh of modules) {
    const module = state.modules.find((m) => m.name === fresh.name);
    if (!module) continue;
    // A result announced after this answer was made stays the last one.
    const keep = module.last_result && (!fresh.last_result || fresh.last_result.id < module.last_result.id) ? module.last_result : fresh.last_result;
    Object.assign(module, fresh, { last_result: keep });
    updatePanel(module);
  }
  drawTrends();
}

function buildTrends() {
  const box = $("#trends");
  for (const module of state.modules) {
    for (const name of module.values) {
      const canvas = element("canvas", { id: `trend-${module.name}-${name}`, width: 420, height: 140 });
      box.append(element("div", { class: "trend" }, element("div", { class: "caption", id: `caption-${module.name}-${name}` }), canvas));
    }
  }
}

function drawTrends() {
  for (const module of state.modules) {
    const results = (state.history[module.name] || []).filter((r) => r.status === "ok").slice(-module.capability_window);
    for (const name of module.values) {
      const cap = module.capability[name];
      $(`#caption-${module.name}-${name}`).textContent =
        `${module.name} · ${name}` + (cap && cap.cp != null ? ` · Cp ${cap.cp.toFixed(2)}, Cpk ${cap.cpk.toFixed(2)}` : "");
      TrendChart.draw($(`#trend-${module.name}-${name}`), results.map((r) => r.values[name]).filter((v) => typeof v === "number"),
        module.tolerances[name]);
    }
  }
}

// The filters as the API takes them; the table and the CSV export use the same.
function filterQuery() {
  const q = new URLSearchParams();
  if ($("#filter-module").value) q.set("module", $("#filter-module").value);
  if ($("#filter-status").value) q.set("status", $("#filter-status").value);
  if ($("#filter-verdict").value) q.set("verdict", $("#filter-verdict").value);
  if ($("#filter-since").value) q.set("since", new Date($("#filter-since").value).toISOString());
  return q;
}

function rowLimit() { return Math.min(10000, Math.max(1, parseInt($("#filter-limit").value, 10) || 50)); }

function matchesFilters(r) {
  const q = filterQuery();
  if (q.has("module") && r.module !== q.get("module")) return false;
  if (q.get("status") === "ok" && r.status !== "ok") return false;
  if (q.get("status") === "not-ok" && r.status === "ok") return false;
  if (q.has("verdict") && r.verdict !== q.get("verdict")) return false;
  if (q.has("since") && r.time_ms < Date.parse(q.get("since"))) return false;
  return true;
}

function tableRow(r) {
  return element("tr", { "data-id": r.id },
    element("td", {}, element("a", { href: `/api/results/${r.id}`, text: r.id })), element("td", { text: r.time }),
    element("td", { text: r.module }), element("td", { text: r.status }), element("td", { text: r.verdict }),
    element("td", { text: Object.entries(r.values).map(([k, v]) => `${k} ${format(v)}`).join(", ") }),
    element("td", {}, r.overlay ? element("a", { href: r.overlay, text: r.frame_name }) : r.frame_name));
}

let tableRequests = 0;
async function renderTable() {
  const q = filterQuery();
  const exportAll = `/api/results.csv?${q}`;  // every result the filters select, not only the rows shown
  q.set("limit", String(rowLimit()));
  const request = ++tableRequests;
  const { results } = await getJson(`/api/results?${q}`);
  if (request !== tableRequests) return;  // the rows of a newer choice of filters are on their way
  $("#results-table tbody").replaceChildren(...results.map(tableRow));
  $("#export-csv").href = exportAll;  // with the rows: the link exports what the table shows
}

function addToTable(r) {
  if (!matchesFilters(r)) return;
  const body = $("#results-table tbody");
  if (body.querySelector(`tr[data-id="${r.id}"]`)) return;
  body.prepend(tableRow(r));
  while (body.rows.length > rowLimit()) body.deleteRow(-1);
}

async function loadHistory() {
  for (const m of state.modules) {
    const { results } = await getJson(`/api/results?module=${m.name}&limit=${m.capability_window}`);
    state.history[m.name] = results.reverse();
  }
}

// Everything afresh: after the station restarted, or the page fell behind.
async function reloadAll() {
  await loadHistory();
  await refreshModules();
  await renderTable();
}

const refreshSoon = throttle(refreshModules, 1000);
const drawSoon = throttle(drawTrends, 500);

function onResult(r) {
  const module = state.modules.find((m) => m.name === r.module);
  if (!module) return;
  const history = (state.history[r.module] = state.history[r.module] || []);
  if (history.length && history[history.length - 1].id >= r.id) return;  // already seen
  history.push(r);
  if (history.length > 2 * module.capability_window) history.splice(0, history.length - module.capability_window);
  module.last_result = r;
  updatePanel(module);
  addToTable(r);
  drawSoon();
  refreshSoon();  // Cp/Cpk over the new window
}

function onStatus(s) {
  const module = state.modules.find((m) => m.name === s.module);
  if (!module) return;
  module.state = s.state;
  updatePanel(module);
}

async function measure(name) {
  if (state.busy[name]) return;  // one measurement at a time per module
  state.busy[name] = true;
  state.panels[name].button.disabled = true;
  try {
    const headers = state.token ? { Authorization: `Bearer ${state.token}` } : {};
    let response = await fetch(`/api/modules/${name}/measure`, { method: "POST", headers });
    if (response.status === 401) {
      state.token = prompt("This station asks for its token to measure:") || "";
      sessionStorage.setItem("monosl-token", state.token);
      response = await fetch(`/api/modules/${name}/measure`, { method: "POST", headers: { Authorization: `Bearer ${state.token}` } });
    }
    const body = await response.json();
    if (!response.ok) showMessage(`${name}: ${body.error}`); else onResult(body);
  } catch (e) {
    showMessage(`${name}: ${e.message}`);
  } finally {
    state.busy[name] = false;
    state.panels[name].button.disabled = false;
  }
}

// The connection badge: live, reconnecting, or stalled (a stream that
// stopped delivering even its pings). Never "live" on a stream that is not.
function showConnection(kind, text) {
  const badge = $("#connection");
  badge.className = `connection ${kind}`;
  badge.textContent = text;
}

// Each connection to the event stream begins with the station run's epoch:
// a page that reconnects (the station restarted, or it was away) or is told
// to resync (it fell behind) loads everything afresh.
function listen() {
  // heard: when the stream last spoke; live: it said hello and has not failed since.
  let events = null, heard = 0, live = false, interval = 5, epoch = null;
  const spoke = () => { heard = Date.now(); };
  const reload = () => reloadAll().catch((e) => showMessage(e.message));
  const open = () => {
    if (events) events.close();
    events = new EventSource("/api/events");
    events.addEventListener("hello", (e) => {
      spoke();
      live = true;
      const hello = JSON.parse(e.data);
      interval = hello.interval_s || interval;
      if (epoch !== null) reload();  // a new connection may have missed events
      epoch = hello.epoch;
      showConnection("live", "live");
    });
    events.addEventListener("resync", reload);
    events.addEventListener("ping", spoke);
    events.addEventListener("result", (e) => { spoke(); onResult(JSON.parse(e.data)); });
    events.addEventListener("status", (e) => { spoke(); onStatus(JSON.parse(e.data)); });
    events.addEventListener("inspection", (e) => { spoke(); onInspectionEvent(JSON.parse(e.data)); });
    events.addEventListener("spc", (e) => { spoke(); onSpcEvent(JSON.parse(e.data)); });
    events.onerror = () => {
      live = false;
      showConnection("offline", "offline · reconnecting");
      if (events.readyState === EventSource.CLOSED) setTimeout(open, 3000);  // the browser gave up: try again ourselves
    };
  };
  // A stream that is open but silent past its pings is broken (a stalled
  // server, a proxy holding it): say so, and open a new one.
  setInterval(() => {
    if (live && Date.now() - heard > 2.5 * interval * 1000) {
      live = false;
      showConnection("stalled", `stalled · no updates since ${new Date(heard).toLocaleTimeString()}`);
      open();
    }
  }, 1000);
  open();
}

async function start() {
  const station = await getJson("/api/station");
  $("#station-name").textContent = station.station;
  $("#store").textContent = `${station.store} · monosl ${station.version}`;
  document.title = `monosl · ${station.station}`;
  const inspecting = startInspections();  // the operator's view first, beside the modules' loading
  state.modules = await getJson("/api/modules");
  await loadHistory();
  buildModules();
  buildTrends();
  drawTrends();
  await renderTable();
  await inspecting;
  for (const id of ["#filter-module", "#filter-status", "#filter-verdict", "#filter-since", "#filter-limit"]) {
    $(id).addEventListener("change", () => renderTable().catch((e) => showMessage(e.message)));
  }
  listen();
}

start().catch((e) => showMessage(`cannot load the station: ${e.message}`));

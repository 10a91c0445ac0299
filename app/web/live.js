// The live page's logic: polls /status twice a second and each camera's preview at the rate the
// daemon encodes them, one request at a time per kind (a slow browser or link asks less often; it
// never queues requests). Plain DOM, no framework.
"use strict";

const STATUS_PERIOD_MS = 500;
const body = document.body;
const cameras = new Map(); // id -> {img, caption, frame, url, started}
let previewPeriodMs = 250;
let maxLagMs = 0;

function bump(name) { body.dataset[name] = String(Number(body.dataset[name] || 0) + 1); }
function fixed(x, digits) {
  return x === null || x === undefined || Number.isNaN(Number(x)) ? "–" : Number(x).toFixed(digits);
}
function cell(row, text, cls) {
  const td = row.insertCell();
  td.textContent = text;
  if (cls) td.className = cls;
  return td;
}

function setState(state, reasons) {
  const el = document.getElementById("state");
  el.textContent = state;
  el.className = "state state-" + state;
  const box = document.getElementById("reasons");
  box.replaceChildren();
  if (reasons.length > 0) {
    const ul = document.createElement("ul");
    for (const r of reasons) {
      const li = document.createElement("li");
      li.textContent = r;
      ul.appendChild(li);
    }
    box.appendChild(ul);
  }
}

function renderRun(s) {
  const what = s.live_source ? "live camera" : (s.speed > 0 ? "replay ×" + s.speed : "replay, as fast as possible");
  document.getElementById("run").textContent = (s.sequence || "") + " · " + what + " · " + (s.source || "");
  const v = s.view || {};
  document.getElementById("clock").textContent =
    v.frame_index >= 0 ? "frame " + v.frame_index + " · " + v.utc : "no frame yet";
  body.dataset.lastFrame = String(v.frame_index ?? -1);
}

function renderTracks(tracks) {
  const tbody = document.querySelector("#tracks tbody");
  tbody.replaceChildren();
  const sorted = [...tracks].sort((a, b) => (b.valid - a.valid) || (a.id - b.id));
  for (const t of sorted) {
    const row = tbody.insertRow();
    if (t.valid) row.className = "valid";
    cell(row, String(t.id));
    cell(row, t.status + (t.rejection ? " (rejected: " + t.rejection.reason + ")" : ""));
    cell(row, t.camera);
    cell(row, fixed(t.azimuth_deg, 2));
    cell(row, fixed(t.elevation_deg, 2));
    const rate = t.azimuth_rate_dps === null ? null :
      Math.hypot(t.azimuth_rate_dps * Math.cos(t.elevation_deg * Math.PI / 180), t.elevation_rate_dps);
    cell(row, fixed(rate, 2));
    cell(row, t.range_m === null || t.range_m === undefined ? "–" :
      fixed(t.range_m, 0) + " ±" + fixed(t.range_sigma_m, 0));
    cell(row, t.ttc_s === null || t.ttc_s === undefined ? "–" :
      fixed(t.ttc_s, 1) + " ±" + fixed(t.ttc_sigma_s, 1));
    cell(row, fixed(t.age_s, 1));
    cell(row, String(t.hits));
    cell(row, (t.detectors || []).map(d => d === "morphological" ? "M" : d === "differencing" ? "D" : d).join("+"));
  }
  body.dataset.trackRows = String(tracks.length);
  const valid = tracks.filter(t => t.valid).length;
  document.getElementById("track-count").textContent = valid + " valid of " + tracks.length;
  const image = tracks.some(t => t.attitude_source === "image");
  document.getElementById("tracks-note").textContent =
    (tracks.length === 0 ? "No track. " : "") +
    (image ? "No attitude: bearings are relative to the camera at the first frame, not to north and the horizon. " : "") +
    "Range from the apparent size and a size prior (a light aircraft, 11 m ±30 %); time to " +
    "collision from its growth, once significant. No alert levels yet.";
}

function renderFrames(s) {
  const f = s.frames, e = s.end_to_end;
  const rows = [
    ["completed", f.completed], ["late (dropped at a deadline)", f.dropped_late],
    ["failed", f.failed], ["dropped at the input", f.dropped_input],
    ["refused (pipeline full)", f.refused_admission], ["in flight", f.in_flight],
    ["end to end p50 / p99 / max [ms]", fixed(e.p50_ms, 1) + " / " + fixed(e.p99_ms, 1) + " / " + fixed(e.max_ms, 1)],
  ];
  const tbody = document.querySelector("#frames tbody");
  tbody.replaceChildren();
  for (const [k, v] of rows) {
    const row = tbody.insertRow();
    cell(row, k);
    cell(row, String(v));
  }
}

function renderStages(stages) {
  const tbody = document.querySelector("#stages tbody");
  tbody.replaceChildren();
  for (const [name, st] of Object.entries(stages)) {
    const row = tbody.insertRow();
    if (st.deadline_misses > 0) row.className = "late";
    cell(row, name);
    cell(row, fixed(st.latency.p50_ms, 1));
    cell(row, fixed(st.latency.p99_ms, 1));
    cell(row, fixed(st.latency.max_ms, 1));
    cell(row, String(st.deadline_misses));
    cell(row, String(st.errors));
    cell(row, String(st.queue_depth));
  }
}

function ensureCamera(id) {
  if (cameras.has(id)) return cameras.get(id);
  document.getElementById("no-preview")?.remove();
  const fig = document.createElement("figure");
  const img = document.createElement("img");
  img.alt = "camera " + id + ": annotated preview";
  img.id = "preview-" + id;
  const caption = document.createElement("figcaption");
  caption.textContent = "camera " + id + ": waiting for the first preview";
  fig.append(img, caption);
  document.getElementById("cameras").appendChild(fig);
  const cam = { id, img, caption, frame: -1, url: null };
  cameras.set(id, cam);
  pollPreview(cam);
  return cam;
}

async function pollPreview(cam) {
  const t0 = performance.now();
  try {
    const r = await fetch("/preview/" + encodeURIComponent(cam.id) + ".jpg", { cache: "no-store" });
    if (r.ok) {
      const frame = Number(r.headers.get("X-Frame-Index"));
      const blob = await r.blob();
      if (frame !== cam.frame) {
        const url = URL.createObjectURL(blob);
        await new Promise((ok, fail) => { cam.img.onload = ok; cam.img.onerror = fail; cam.img.src = url; });
        if (cam.url) URL.revokeObjectURL(cam.url);
        cam.url = url;
        cam.frame = frame;
        cam.img.dataset.frame = String(frame);
        cam.caption.textContent = "camera " + cam.id + " · frame " + frame;
        bump("previewUpdates");
      }
    }
  } catch (e) {
    cam.caption.textContent = "camera " + cam.id + ": preview unavailable (" + e.message + ")";
  }
  setTimeout(() => pollPreview(cam), Math.max(50, previewPeriodMs - (performance.now() - t0)));
}

async function pollStatus() {
  const t0 = performance.now();
  try {
    const r = await fetch("/status", { cache: "no-store" });
    if (!r.ok) throw new Error("HTTP " + r.status);
    const s = await r.json();
    setState(s.state, s.faults || []);
    renderRun(s);
    renderTracks((s.view && s.view.tracks) || []);
    renderFrames(s);
    renderStages(s.stages || {});
    const v = s.view || {};
    if (v.preview && v.preview.fps > 0) {
      previewPeriodMs = 1000 / v.preview.fps;
      for (const c of v.cameras || []) ensureCamera(c.id);
    }
    body.dataset.connected = "true";
    bump("statusUpdates");
  } catch (e) {
    body.dataset.connected = "false";
    setState("unreachable", ["The daemon is not answering (" + e.message + "): stopped, or the network is down."]);
  }
  setTimeout(pollStatus, Math.max(50, STATUS_PERIOD_MS - (performance.now() - t0)));
}

// Responsiveness: how late the page's own timer fires (long tasks would show here).
let expected = performance.now() + 100;
setInterval(() => {
  const now = performance.now();
  maxLagMs = Math.max(maxLagMs, now - expected);
  expected = now + 100;
  body.dataset.maxLagMs = String(Math.round(maxLagMs));
}, 100);

pollStatus();

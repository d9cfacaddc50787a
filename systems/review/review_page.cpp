#include "systems/review/review_page.hpp"

namespace freehoi {

const std::string& review_page_html() {
  static const std::string kPage = R"HTML(<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>freehoi review</title>
<style>
 body { font: 14px sans-serif; margin: 0; background: #f4f4f4; color: #222; }
 header { position: sticky; top: 0; background: #263238; color: #fff; padding: 8px 12px;
          display: flex; gap: 12px; align-items: center; z-index: 2; }
 header input { flex: 1; font: 14px monospace; padding: 4px; }
 #grid { display: grid; grid-template-columns: repeat(auto-fill, minmax(400px, 1fr));
         gap: 10px; padding: 10px; }
 .card { background: #fff; border: 3px solid #ddd; border-radius: 6px; padding: 6px; cursor: pointer; }
 .card.sel { border-color: #1e88e5; }
 .card img, #detail img { width: 100%; display: block; background: #eee; min-height: 60px; }
 .v-accepted { background: #c8e6c9; } .v-rejected { background: #ffcdd2; }
 .badge { display: inline-block; padding: 1px 6px; border-radius: 4px; font-size: 12px; }
 .meta { font-size: 12px; color: #555; margin-top: 4px; white-space: pre-wrap; }
 #detail { display: none; padding: 12px; background: #fff; }
 #detail pre { font-size: 12px; max-height: 50vh; overflow: auto; background: #fafafa; }
 #note { width: 100%; font: 14px sans-serif; }
 .err { color: #b71c1c; }
</style></head>
<body>
<header><b>freehoi review</b>
 <input id="where" placeholder="filter: a query, e.g. status=failed or has:Captions  (press /)">
 <span id="count"></span></header>
<div id="msg" class="err"></div>
<div id="grid"></div>
<div id="detail">
 <div><button id="back">&larr; grid (Esc)</button>
  <button id="accept">accept (a)</button> <button id="reject">reject (r)</button>
  <button id="clear">clear (u)</button> <span id="dverdict" class="badge"></span></div>
 <h3 id="dtitle"></h3>
 <img id="dimg" alt="render">
 <p><textarea id="note" rows="2" placeholder="note (n), Enter saves"></textarea></p>
 <pre id="djson"></pre>
</div>
<script>
"use strict";
const token = new URLSearchParams(location.search).get("token") || "";
const q = (s) => document.querySelector(s);
let samples = [], sel = 0, open = null;

function api(path) { return path + (path.includes("?") ? "&" : "?") + "token=" + encodeURIComponent(token); }
function show(msg) { q("#msg").textContent = msg || ""; }

function summary(j) {
  const c = j.components || {}, lines = [];
  if (c.ClipMeta && c.ClipMeta.label) lines.push("label: " + c.ClipMeta.label);
  if (c.Split) lines.push("split: " + JSON.stringify(c.Split));
  if (c.Captions) lines.push("SSC: " + (c.Captions.ssc || ""), "DSC: " + (c.Captions.dsc_physical || ""));
  if (c.Quality) lines.push("quality: " + JSON.stringify(c.Quality).slice(0, 200));
  const r = c.ReconstructionQuality;
  if (r) lines.push("camera soft IoU " + r.camera_soft_iou + ", hand gap " + r.hand_object_gap_m + " m, keypoints " + r.hand_keypoint_relative);
  if (c.Failure) lines.push("failed: " + JSON.stringify(c.Failure).slice(0, 200));
  return lines.join("\n");
}

function card(s, i) {
  const d = document.createElement("div");
  d.className = "card" + (i === sel ? " sel" : "") + " v-" + s.review;
  d.dataset.id = s.id;
  const img = document.createElement("img");
  img.alt = "sample " + s.id;
  img.onload = () => { img.dataset.loaded = "1"; };
  img.onerror = () => { img.dataset.loaded = "error"; img.alt = "no render (no mesh or hand)"; };
  img.src = api("/api/render/" + s.id + ".png");
  const t = document.createElement("div");
  t.innerHTML = "<b></b> <span class='badge'></span>";
  t.querySelector("b").textContent = s.key + "  #" + s.id + "  " + s.status;
  t.querySelector(".badge").textContent = s.review + (s.note ? " — " + s.note : "");
  const m = document.createElement("div");
  m.className = "meta";
  fetch(api("/api/sample/" + s.id)).then(r => r.json()).then(j => { m.textContent = summary(j); });
  d.append(img, t, m);
  d.onclick = () => { sel = i; openSample(); };
  return d;
}

function drawGrid() {
  const g = q("#grid");
  g.replaceChildren(...samples.map(card));
  q("#count").textContent = samples.length + " samples";
}

function select(i) {
  if (!samples.length) return;
  sel = Math.max(0, Math.min(samples.length - 1, i));
  document.querySelectorAll(".card").forEach((c, k) => c.classList.toggle("sel", k === sel));
  const c = document.querySelectorAll(".card")[sel];
  if (c) c.scrollIntoView({block: "nearest"});
}

async function load() {
  const where = q("#where").value.trim();
  const r = await fetch(api("/api/samples" + (where ? "?where=" + encodeURIComponent(where) : "")));
  const j = await r.json();
  if (!r.ok) { show(j.error); return; }
  show("");
  samples = j; sel = 0; drawGrid();
  document.body.dataset.ready = "1";
}

async function openSample() {
  const s = samples[sel];
  if (!s) return;
  open = s;
  q("#grid").style.display = "none"; q("#detail").style.display = "block";
  q("#dtitle").textContent = s.key + "  #" + s.id;
  q("#dimg").src = api("/api/render/" + s.id + ".png");
  const j = await (await fetch(api("/api/sample/" + s.id))).json();
  q("#djson").textContent = JSON.stringify(j.components, null, 1);
  q("#note").value = j.note || "";
  q("#dverdict").textContent = j.review;
}

function closeSample() {
  open = null;
  q("#detail").style.display = "none"; q("#grid").style.display = "grid";
  drawGrid(); select(sel);
}

async function decide(verdict) {
  const s = open || samples[sel];
  if (!s) return;
  if (verdict === null) verdict = s.review;
  const note = open ? q("#note").value : s.note;
  const r = await fetch(api("/api/decide"), {method: "POST",
    headers: {"Content-Type": "application/json", "X-Freehoi-Token": token},
    body: JSON.stringify({id: s.id, verdict: verdict, note: note})});
  const j = await r.json();
  if (!r.ok) { show(j.error); return; }
  show("");
  s.review = j.review; s.note = j.note;
  document.body.dataset.decisions = String(Number(document.body.dataset.decisions || 0) + 1);
  if (open) q("#dverdict").textContent = j.review; else drawGrid(), select(sel);
}

document.addEventListener("keydown", (e) => {
  const typing = e.target === q("#where") || e.target === q("#note");
  if (typing) {
    if (e.key === "Enter" && !e.shiftKey) {
      e.preventDefault();
      if (e.target === q("#where")) { e.target.blur(); load(); } else { e.target.blur(); decide(null); }
    } else if (e.key === "Escape") e.target.blur();
    return;
  }
  const cols = Math.max(1, Math.round(q("#grid").clientWidth / 410));
  const k = e.key;
  if (k === "/") { e.preventDefault(); q("#where").focus(); }
  else if (k === "a") decide("accepted");
  else if (k === "r") decide("rejected");
  else if (k === "u") decide("none");
  else if (k === "n") { e.preventDefault(); if (!open) openSample(); setTimeout(() => q("#note").focus(), 50); }
  else if (k === "Escape") { if (open) closeSample(); }
  else if (open) return;
  else if (k === "Enter" || k === "o") openSample();
  else if (k === "ArrowRight" || k === "l") select(sel + 1);
  else if (k === "ArrowLeft" || k === "h") select(sel - 1);
  else if (k === "ArrowDown" || k === "j") select(sel + cols);
  else if (k === "ArrowUp" || k === "k") select(sel - cols);
});
q("#back").onclick = closeSample;
q("#accept").onclick = () => decide("accepted");
q("#reject").onclick = () => decide("rejected");
q("#clear").onclick = () => decide("none");
load();
</script></body></html>
)HTML";
  return kPage;
}

}  // namespace freehoi

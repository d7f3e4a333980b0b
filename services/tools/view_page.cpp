// The page `binn view` serves: plain HTML, a canvas and JavaScript, nothing loaded from a
// network (it works offline). It polls /state at 10 Hz and /landscape?robot=ID at 2 Hz.
// window.binnView is its hook for tests and scripts: polls, tick, robots (id, colour, px: the
// page pixel of its base point as last drawn), freeze (true: stop redrawing), barDecades, and
// replaying a recording: replay {t, duration, playing, speed} and seek(t).
#include "view_command.hpp"

namespace binn::tools {

const std::string& view_page() {
  static const std::string page = R"PAGE(<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>binn view</title>
<style>
body { font: 13px sans-serif; margin: 0; display: flex; height: 100vh; overflow: hidden; }
#map { flex: 1; display: block; }
#side { width: 380px; padding: 8px 10px; border-left: 1px solid #ccc; overflow: auto; box-sizing: border-box; }
h3 { margin: 4px 0 8px; font-size: 15px; }
table { border-collapse: collapse; margin-top: 6px; }
td, th { padding: 1px 5px; text-align: left; }
td.n { text-align: right; font-variant-numeric: tabular-nums; }
.sw { display: inline-block; width: 10px; height: 10px; border-radius: 5px; }
#clock { font-size: 14px; margin-bottom: 6px; }
#summary { margin-top: 8px; }
</style></head>
<body>
<canvas id="map"></canvas>
<div id="side">
  <h3 id="title">binn view</h3>
  <div id="clock">waiting for the world …</div>
  <div id="replay" style="display:none; margin-bottom: 6px">
    <button id="play">▶ play</button>
    <select id="speed"><option>0.25</option><option>0.5</option><option selected>1</option><option>2</option><option>4</option><option>8</option></select>×
    <span id="rtime"></span><br>
    <input id="slider" type="range" min="0" max="1" step="0.01" value="0" style="width: 100%">
  </div>
  <div>landscape: <select id="land"><option value="">none</option></select></div>
  <canvas id="bar" width="350" height="46"></canvas>
  <table id="robots"><thead><tr><th></th><th>robot</th><th>kind</th><th>status</th><th>x</th><th>y</th><th>θ°</th></tr></thead><tbody></tbody></table>
  <div id="coll"></div>
  <div id="summary"></div>
</div>
<script>
"use strict";
const palette = [[31,119,180],[214,39,40],[44,160,44],[148,103,189],[255,127,14],[23,190,207],[227,119,194],[140,86,75],[188,189,34],[90,90,90]];
const view = window.binnView = { polls: 0, tick: null, robots: [], freeze: false, ready: false, state: null, barDecades: [] };
const cv = document.getElementById('map'), ctx = cv.getContext('2d');
const landSelect = document.getElementById('land');
let land = null;
const colourOf = i => palette[i % palette.length];
const rgb = (c, a) => a === undefined ? `rgb(${c[0]},${c[1]},${c[2]})` : `rgba(${c[0]},${c[1]},${c[2]},${a})`;
function fit() { cv.width = Math.max(200, window.innerWidth - 380); cv.height = Math.max(200, window.innerHeight); }
window.addEventListener('resize', () => { fit(); draw(); });
fit();
function transform(w) {
  const m = 20, s = Math.min((cv.width - 2 * m) / w.width, (cv.height - 2 * m) / w.height);
  return { s, X: x => m + x * s, Y: y => m + (w.height - y) * s };
}
// A shape in world coordinates, or in a robot's frame placed at its pose.
function shapePath(t, sh, pose) {
  const at = (x, y) => {
    if (!pose) return [x, y];
    const c = Math.cos(pose.theta), s = Math.sin(pose.theta);
    return [pose.x + c * x - s * y, pose.y + s * x + c * y];
  };
  ctx.beginPath();
  if (sh.kind === 'circle') {
    const [x, y] = at(sh.center.x, sh.center.y);
    ctx.arc(t.X(x), t.Y(y), Math.max(2, sh.radius * t.s), 0, 2 * Math.PI);
    return;
  }
  sh.vertices.forEach((v, i) => { const [x, y] = at(v.x, v.y); i ? ctx.lineTo(t.X(x), t.Y(y)) : ctx.moveTo(t.X(x), t.Y(y)); });
  ctx.closePath();
}
// The log colour scale of binn render's landscape pictures: u = 0 smallest positive, 1 largest.
const actColour = u => [Math.round(255 * (0.15 + 0.85 * u)), Math.round(255 * (0.25 + 0.65 * u * u)), Math.round(255 * (0.55 * (1 - u) + 0.1))];
function range(a) {
  let lo = Infinity, hi = 0;
  for (const v of a) if (v > 0) { if (v < lo) lo = v; if (v > hi) hi = v; }
  return hi > 0 ? [Math.log10(lo), Math.log10(hi)] : null;
}
// Decades from 10^lo to 10^hi, thinned to at most eight (as binn render's colour bar).
function decades(lo, hi) {
  const first = Math.ceil(lo - 1e-9), last = Math.floor(hi + 1e-9), out = [];
  if (last < first) return out;
  const step = Math.ceil((last - first + 1) / 8);
  for (let d = first; d <= last; ++d) if (((d % step) + step) % step === 0) out.push(d);
  return out;
}
function drawLandscape(t, l) {
  const r = range(l.activity), img = new ImageData(l.width, l.height);
  for (let j = 0; j < l.height; ++j)
    for (let i = 0; i < l.width; ++i) {
      const v = l.activity[j * l.width + i], k = 4 * ((l.height - 1 - j) * l.width + i);
      let c = [237, 237, 237];  // zero: not reached
      if (v < 0) c = [31, 31, 38];  // inhibited: obstacles and peers in its lattice
      else if (v > 0 && r) c = actColour(r[1] > r[0] ? (Math.log10(v) - r[0]) / (r[1] - r[0]) : 1);
      img.data[k] = c[0]; img.data[k + 1] = c[1]; img.data[k + 2] = c[2]; img.data[k + 3] = 255;
    }
  const off = document.createElement('canvas');
  off.width = l.width; off.height = l.height;
  off.getContext('2d').putImageData(img, 0, 0);
  ctx.imageSmoothingEnabled = false;
  const res = l.resolution;
  ctx.drawImage(off, t.X(-0.5 * res), t.Y((l.height - 0.5) * res), l.width * res * t.s, l.height * res * t.s);
  drawBar(r);
}
function drawBar(r) {
  const b = document.getElementById('bar'), g = b.getContext('2d');
  g.clearRect(0, 0, b.width, b.height);
  view.barDecades = [];
  if (!r) return;
  const x0 = 4, x1 = b.width - 10, y0 = 4, y1 = 18;
  for (let x = x0; x < x1; ++x) { g.fillStyle = rgb(actColour((x - x0) / (x1 - x0))); g.fillRect(x, y0, 1, y1 - y0); }
  g.strokeStyle = '#000'; g.strokeRect(x0 - 0.5, y0 - 0.5, x1 - x0 + 1, y1 - y0 + 1);
  g.fillStyle = '#000'; g.font = '10px sans-serif'; g.textAlign = 'center';
  view.barDecades = r[1] > r[0] ? decades(r[0], r[1]) : [];
  for (const d of view.barDecades) {
    const x = x0 + (d - r[0]) / (r[1] - r[0]) * (x1 - x0);
    g.fillRect(x, y1, 1, 4);
    g.fillText(d === 0 ? '1' : '1e' + d, Math.min(Math.max(x, 12), b.width - 12), y1 + 14);
  }
  g.textAlign = 'left';
  g.fillText('activity, log scale', x0, b.height - 2);
}
function draw() {
  const st = view.state;
  if (!st) return;
  ctx.fillStyle = '#fff'; ctx.fillRect(0, 0, cv.width, cv.height);
  if (!st.world) {
    ctx.fillStyle = '#000'; ctx.font = '14px sans-serif';
    ctx.fillText(st.mode === 'replay' ? 'no map yet at this time of the recording' : 'waiting for binn/world/map on domain ' + st.domain + ' …', 20, 30);
    view.robots = [];
    return;
  }
  const w = st.world, t = transform(w);
  if (land && land.robot_id === landSelect.value && land.resolution) drawLandscape(t, land); else drawBar(null);
  ctx.strokeStyle = '#000'; ctx.lineWidth = 1; ctx.strokeRect(t.X(0), t.Y(w.height), w.width * t.s, w.height * t.s);
  ctx.fillStyle = '#333';
  for (const o of w.static_obstacles) { shapePath(t, o); ctx.fill(); }
  ctx.fillStyle = 'rgba(230,120,20,0.85)';
  for (const o of st.obstacles) if (o.present) { shapePath(t, o.shape); ctx.fill(); }
  for (const g of st.targets) {
    if (!g.present) continue;
    const x = t.X(g.pose.x), y = t.Y(g.pose.y), r = Math.max(6, 0.3 * t.s);
    ctx.fillStyle = '#1a9a1a'; ctx.beginPath(); ctx.moveTo(x, y - r); ctx.lineTo(x + 0.87 * r, y + 0.5 * r); ctx.lineTo(x - 0.87 * r, y + 0.5 * r); ctx.closePath(); ctx.fill();
  }
  st.robots.forEach((r, i) => {
    ctx.strokeStyle = rgb(colourOf(i), 0.55); ctx.lineWidth = 2; ctx.beginPath();
    r.trail.forEach((p, k) => k ? ctx.lineTo(t.X(p[0]), t.Y(p[1])) : ctx.moveTo(t.X(p[0]), t.Y(p[1])));
    ctx.stroke();
  });
  ctx.strokeStyle = '#e00'; ctx.lineWidth = 2;
  for (const c of st.collisions) {
    const x = t.X(c.point.x), y = t.Y(c.point.y);
    ctx.beginPath(); ctx.moveTo(x - 6, y - 6); ctx.lineTo(x + 6, y + 6); ctx.moveTo(x + 6, y - 6); ctx.lineTo(x - 6, y + 6); ctx.stroke();
  }
  const rect = cv.getBoundingClientRect(), robots = [];
  st.robots.forEach((r, i) => {
    if (!r.pose) return;
    const c = colourOf(i);
    if (r.footprint && r.footprint.kind) {
      shapePath(t, r.footprint, r.pose);
      ctx.fillStyle = rgb(c, 0.8); ctx.fill(); ctx.strokeStyle = '#000'; ctx.lineWidth = 1; ctx.stroke();
    }
    const x = t.X(r.pose.x), y = t.Y(r.pose.y), rr = Math.max(5, 0.1 * t.s);
    ctx.fillStyle = rgb(c); ctx.beginPath(); ctx.arc(x, y, rr, 0, 2 * Math.PI); ctx.fill();  // the base point, solid
    const hx = Math.cos(r.pose.theta), hy = -Math.sin(r.pose.theta);
    ctx.strokeStyle = '#000'; ctx.lineWidth = 2; ctx.beginPath();
    ctx.moveTo(x + hx * rr * 1.2, y + hy * rr * 1.2); ctx.lineTo(x + hx * rr * 2.8, y + hy * rr * 2.8); ctx.stroke();
    robots.push({ id: r.id, colour: c, px: [rect.left + x, rect.top + y], status: r.status });
  });
  view.robots = robots;
}
function side(st) {
  document.getElementById('title').textContent = 'binn view' + (st.world ? ' — ' + st.world.scenario : '') +
      (st.mode === 'replay' ? ' (replay)' : ' (domain ' + st.domain + ')');
  document.getElementById('clock').textContent = st.clock ? `tick ${st.clock.tick} · t = ${st.clock.time.toFixed(2)} s` : 'waiting for binn/clock …';
  const body = document.querySelector('#robots tbody');
  body.innerHTML = '';
  st.robots.forEach((r, i) => {
    const tr = document.createElement('tr');
    tr.dataset.robot = r.id;
    const p = r.pose || { x: NaN, y: NaN, theta: NaN };
    const cells = [`<span class="sw" style="background:${rgb(colourOf(i))}"></span>`, r.id, r.kind || '?', r.status,
                   p.x.toFixed(2), p.y.toFixed(2), (p.theta * 180 / Math.PI).toFixed(0)];
    cells.forEach((h, k) => { const td = document.createElement('td'); if (k >= 4) td.className = 'n'; if (k === 0) td.innerHTML = h; else td.textContent = h; tr.appendChild(td); });
    body.appendChild(tr);
  });
  document.getElementById('coll').textContent = st.collision_count ? `${st.collision_count} collision(s), the last: ${st.collisions.at(-1).robot_id} with ${st.collisions.at(-1).other_id} at t = ${st.collisions.at(-1).time.toFixed(2)} s` : 'no collisions';
  document.getElementById('summary').textContent = st.summary ? `run over: ${st.summary.success ? 'success' : 'FAILED'} — ${st.summary.detail}` : '';
  const have = new Set([...landSelect.options].map(o => o.value));
  for (const id of st.landscapes) if (!have.has(id)) { const o = document.createElement('option'); o.value = o.textContent = id; landSelect.appendChild(o); }
}
landSelect.addEventListener('change', () => { land = null; pollLand(); });
// Replaying a recording (binn view RUN_DIR): a clock of the run's simulated time (the
// recording's clock ticks map it to the recording's time, t), moved by play at the chosen speed
// or by the slider; each poll asks for the state at that t. seek(t) takes a recording time.
const replay = view.replay = { on: false, t: 0, sim: 0, duration: 0, playing: false, speed: 1, wall: 0, clock: [] };
const slider = document.getElementById('slider'), playButton = document.getElementById('play');
const simEnd = () => replay.clock.length ? replay.clock[replay.clock.length - 1][0] : replay.duration;
// Recording time of simulated time s: the last clock tick at or before s (the end: the recording's end).
function tOf(s) {
  const c = replay.clock;
  if (!c.length) return s;
  if (s >= c[c.length - 1][0]) return s > c[c.length - 1][0] ? replay.duration : c[c.length - 1][1];
  let lo = 0, hi = c.length - 1;
  while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (c[mid][0] <= s) lo = mid; else hi = mid - 1; }
  return c[lo][0] <= s ? c[lo][1] : c[0][1];
}
function simOf(t) {  // simulated time of the last clock tick recorded at or before t
  let s = replay.clock.length ? replay.clock[0][0] : t;
  for (const [cs, ct] of replay.clock) if (ct <= t) s = cs;
  return s;
}
function showReplayTime() {
  document.getElementById('rtime').textContent = `t = ${replay.sim.toFixed(2)} of ${simEnd().toFixed(2)} s simulated`;
  slider.value = replay.sim;
}
view.seek = t => { replay.t = Math.min(Math.max(0, t), replay.duration); replay.sim = simOf(replay.t); showReplayTime(); };
playButton.addEventListener('click', () => {
  if (!replay.playing && replay.sim >= simEnd()) { replay.sim = replay.clock.length ? replay.clock[0][0] : 0; replay.t = tOf(replay.sim); }
  replay.playing = !replay.playing;
  replay.wall = performance.now();
  playButton.textContent = replay.playing ? '⏸ pause' : '▶ play';
});
document.getElementById('speed').addEventListener('change', e => { replay.speed = Number(e.target.value); });
slider.addEventListener('input', () => { replay.sim = Number(slider.value); replay.t = tOf(replay.sim); showReplayTime(); });
const query = () => replay.on ? '?t=' + replay.t : '';
async function poll() {
  const t0 = performance.now();
  if (replay.on && replay.playing) {
    replay.sim += (t0 - replay.wall) / 1000 * replay.speed;
    if (replay.sim >= simEnd()) {
      replay.sim = simEnd();
      replay.t = replay.duration;
      replay.playing = false;
      playButton.textContent = '▶ play';
    } else {
      replay.t = tOf(replay.sim);
    }
    showReplayTime();
  }
  replay.wall = t0;
  try {
    const st = await (await fetch('/state' + query(), { cache: 'no-store' })).json();
    view.polls++;
    if (!view.freeze) { view.state = st; view.tick = st.clock ? st.clock.tick : null; side(st); draw(); view.ready = true; }
  } catch (e) {
    document.getElementById('clock').textContent = 'binn view is not answering (' + e + ')';
  }
  setTimeout(poll, Math.max(0, 100 - (performance.now() - t0)));  // 10 Hz
}
let landTimer = null;
async function pollLand() {
  clearTimeout(landTimer);
  const id = landSelect.value;
  if (id) {
    try {
      const r = await fetch('/landscape?robot=' + encodeURIComponent(id) + (replay.on ? '&t=' + replay.t : ''), { cache: 'no-store' });
      if (r.ok) land = await r.json();
    } catch (e) { /* the next poll retries */ }
  }
  landTimer = setTimeout(pollLand, 500);
}
fetch('/info').then(r => r.json()).then(info => {
  if (info.mode === 'replay') {
    replay.on = true;
    replay.duration = info.duration;
    replay.clock = info.clock || [];
    replay.t = info.start || 0;  // the first tick
    replay.sim = simOf(replay.t);
    slider.min = replay.clock.length ? replay.clock[0][0] : 0;
    slider.max = simEnd();
    document.getElementById('replay').style.display = '';
    showReplayTime();
  }
}).catch(() => {}).finally(() => { poll(); pollLand(); });
</script>
</body></html>
)PAGE";
  return page;
}

}  // namespace binn::tools

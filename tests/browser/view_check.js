// Loads binn view's page in Debian's headless Chromium (playwright-core drives it) and checks
// it as a person would see it: the robots named on the page, the tick advancing, and, in a
// screenshot, each robot's colour at the pixel where the page drew its base point.
// Usage: node view_check.js URL ROBOT_IDS(comma) SCREENSHOT.png [--advancing] [--landscape ID]
//        [--status S] (every robot's status S, once shown) [--summary TEXT] (the page says the run is over, with TEXT)
//        [--recording FILE --at-tick K] (a replay: seek to the recording's time of tick K; the page must show tick K
//        and each robot at its pose of tick K as the recording has it, read here from the file itself)
// Prints one JSON line of what it saw; exit 0 when every check held, 1 (and why) when not.
"use strict";
const { chromium } = require('playwright-core');
const fs = require('fs');
const zlib = require('zlib');

// A PNG's RGB pixels (8-bit RGB or RGBA, non-interlaced: what Chromium writes).
function decodePng(buf) {
  let pos = 8, width = 0, height = 0, bpp = 0;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos), type = buf.toString('ascii', pos + 4, pos + 8), data = buf.subarray(pos + 8, pos + 8 + len);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0); height = data.readUInt32BE(4);
      if (data[8] !== 8 || (data[9] !== 2 && data[9] !== 6) || data[12] !== 0) throw new Error('unexpected PNG format');
      bpp = data[9] === 6 ? 4 : 3;
    } else if (type === 'IDAT') idat.push(data);
    pos += 12 + len;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat)), stride = width * bpp, out = Buffer.alloc(height * stride);
  for (let y = 0; y < height; ++y) {
    const f = raw[y * (stride + 1)], src = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; ++x) {
      const a = x >= bpp ? out[y * stride + x - bpp] : 0, b = y ? out[(y - 1) * stride + x] : 0;
      const c = x >= bpp && y ? out[(y - 1) * stride + x - bpp] : 0;
      let v = src[x];
      if (f === 1) v += a; else if (f === 2) v += b; else if (f === 3) v += (a + b) >> 1;
      else if (f === 4) { const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c); v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c; }
      out[y * stride + x] = v & 255;
    }
  }
  return { width, height, at: (x, y) => { const k = y * stride + x * bpp; return [out[k], out[k + 1], out[k + 2]]; } };
}

(async () => {
  const [url, ids, shot] = process.argv.slice(2, 5);
  const advancing = process.argv.includes('--advancing');
  const li = process.argv.indexOf('--landscape'), landscape = li > 0 ? process.argv[li + 1] : '';
  const want = ids.split(',').sort();
  const si = process.argv.indexOf('--status'), status = si > 0 ? process.argv[si + 1] : '';
  const ui = process.argv.indexOf('--summary'), summary = ui > 0 ? process.argv[ui + 1] : '';
  const ri = process.argv.indexOf('--recording'), recording = ri > 0 ? process.argv[ri + 1] : '';
  const ki = process.argv.indexOf('--at-tick'), atTick = ki > 0 ? Number(process.argv[ki + 1]) : -1;
  let seekT = null;
  const posesAt = {};  // the recording's pose of each robot at tick atTick
  if (recording) {
    for (const line of fs.readFileSync(recording, 'utf8').split('\n').slice(1)) {
      if (!line) continue;
      const r = JSON.parse(line);
      if (r.topic === 'binn/clock' && r.sample.tick === atTick) seekT = r.t;
      if (r.topic === 'binn/world/robot_pose' && r.sample.tick === atTick) posesAt[r.sample.robot_id] = r.sample.pose;
    }
    if (seekT === null) { console.log(JSON.stringify({ ok: false, why: `no clock tick ${atTick} in ${recording}` })); process.exit(1); }
  }
  const fail = why => { console.log(JSON.stringify({ ok: false, why })); process.exit(1); };
  const browser = await chromium.launch({ executablePath: process.env.BINN_CHROMIUM || '/usr/bin/chromium', args: ['--no-sandbox'] });
  try {
    const page = await browser.newPage({ viewport: { width: 1100, height: 700 }, deviceScaleFactor: 1 });
    await page.goto(url);
    if (recording) {  // a replay: to the recording's time of tick atTick first
      await page.waitForFunction(() => window.binnView.replay && window.binnView.replay.on, null, { timeout: 30000 });
      await page.evaluate(t => window.binnView.seek(t), seekT);
      await page.waitForFunction(k => window.binnView.tick === k, atTick, { timeout: 30000 });
    }
    await page.waitForFunction(n => window.binnView && window.binnView.ready && window.binnView.robots.length === n && window.binnView.tick !== null,
                               want.length, { timeout: 60000 });
    const first = await page.evaluate(() => window.binnView.tick);
    if (advancing) await page.waitForFunction(t => window.binnView.tick >= t + 5, first, { timeout: 60000 });
    if (status) await page.waitForFunction(s => window.binnView.robots.every(r => r.status === s), status, { timeout: 60000 });
    if (summary) await page.waitForFunction(t => document.getElementById('summary').textContent.includes(t), summary, { timeout: 60000 });
    if (landscape) {
      await page.selectOption('#land', landscape);
      await page.waitForFunction(() => window.binnView.barDecades.length > 0, null, { timeout: 30000 });
    }
    await page.evaluate(() => { window.binnView.freeze = true; });
    await page.waitForTimeout(150);  // a poll in flight lands, not drawn
    const seen = await page.evaluate(() => ({ tick: window.binnView.tick, robots: window.binnView.robots, polls: window.binnView.polls,
                                               bar: window.binnView.barDecades, summary: document.getElementById('summary').textContent,
                                               poses: Object.fromEntries(window.binnView.state.robots.map(r => [r.id, r.pose])),
                                               rows: [...document.querySelectorAll('#robots tbody tr')].map(r => r.dataset.robot) }));
    await page.screenshot({ path: shot });
    const img = decodePng(fs.readFileSync(shot));
    const colours = {};
    for (const r of seen.robots) {
      const p = img.at(Math.round(r.px[0]), Math.round(r.px[1]));
      colours[r.id] = p;
      if (p.some((v, k) => Math.abs(v - r.colour[k]) > 3)) fail(`robot ${r.id}: pixel (${r.px.map(Math.round)}) is ${p}, its colour ${r.colour}`);
    }
    const got = seen.robots.map(r => r.id).sort();
    if (JSON.stringify(got) !== JSON.stringify(want)) fail(`robots drawn ${got}, expected ${want}`);
    if (JSON.stringify([...seen.rows].sort()) !== JSON.stringify(want)) fail(`robots listed ${seen.rows}, expected ${want}`);
    if (advancing && !(seen.tick >= first + 5)) fail(`tick ${first} -> ${seen.tick}: not advancing`);
    if (recording) {
      if (seen.tick !== atTick) fail(`replay shows tick ${seen.tick}, expected ${atTick}`);
      for (const id of want) {
        const a = seen.poses[id], b = posesAt[id];
        if (!a || !b || Math.abs(a.x - b.x) > 1e-9 || Math.abs(a.y - b.y) > 1e-9)
          fail(`robot ${id} at tick ${atTick}: the page has ${JSON.stringify(a)}, the recording ${JSON.stringify(b)}`);
      }
    }
    if (status && seen.robots.some(r => r.status !== status)) fail(`statuses ${seen.robots.map(r => r.status)}, expected ${status}`);
    console.log(JSON.stringify({ ok: true, first_tick: first, tick: seen.tick, polls: seen.polls, robots: got, colours, bar: seen.bar,
                                 summary: seen.summary }));
  } finally {
    await browser.close();
  }
})().catch(e => { console.log(JSON.stringify({ ok: false, why: String(e) })); process.exit(1); });

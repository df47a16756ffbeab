// The interactive report in a real browser (Debian's headless Chromium driven by puppeteer-core
// from bench/runner/web/package.json): node interactive_check.js REPORT_DIR EXPECTED_ROWS OUT_PNG
// Fails on a console error or page error, on any request that is not file://, when the page takes
// more than LOAD_LIMIT_MS to be ready, when the leaderboards do not have EXPECTED_ROWS rows (one
// per (instance, problem)), when sorting a column does not reorder it, when a filter does not
// hide rows, when hovering a chart point shows no tooltip with its value, or when the first
// screen (screenshot OUT_PNG) is blank or does not show a leaderboard, when a section chart of the
// data (data.sections[]) is not drawn or one of the kinds in AREABENCH_EXPECT_SECTION_CHARTS
// (default "cd") is missing, or when hovering the CD chart's best solver or a yoyo grid
// cell does not show the value the data file holds.
'use strict';
const puppeteer = require('puppeteer-core');
const fs = require('fs');
const path = require('path');

const [reportDir, expectedRowsText, outPng] = process.argv.slice(2);
const expectedRows = Number(expectedRowsText);
const LOAD_LIMIT_MS = Number(process.env.AREABENCH_REPORT_LOAD_LIMIT_MS || 15000);
const problems = [];
function fail(msg) { problems.push(msg); }

function browserPath() {
  for (const b of [process.env.AREABENCH_CHROMIUM, '/usr/bin/chromium-headless-shell', '/usr/bin/chromium'])
    if (b && fs.existsSync(b)) return b;
  throw new Error('no headless Chromium: apt-get install chromium-headless-shell (scripts/setup.sh installs it)');
}

(async () => {
  const browser = await puppeteer.launch({
    executablePath: browserPath(), headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
           '--disable-component-update', '--disable-sync', '--allow-file-access-from-files'],
  });
  try {
    const page = await browser.newPage();
    await page.setViewport({ width: 1280, height: 800 });
    page.on('console', (m) => { if (m.type() === 'error' || m.type() === 'warning') fail('console ' + m.type() + ': ' + m.text()); });
    page.on('pageerror', (e) => fail('page error: ' + e.message));
    page.on('request', (r) => { const u = r.url(); if (!u.startsWith('file://') && !u.startsWith('data:')) fail('network request: ' + u.slice(0, 200)); });
    page.on('requestfailed', (r) => fail('failed request: ' + r.url()));
    const url = 'file://' + path.resolve(reportDir, 'index.html');
    await page.goto(url, { waitUntil: 'load' });
    await page.waitForSelector('body[data-ready="1"]', { timeout: 30000 });
    // Since the navigation started, by the page's clock (report.js records it when ready).
    const loadMs = Math.round(await page.evaluate(() => window.areabenchReadyMs));
    console.log('ready after ' + loadMs + ' ms');
    if (loadMs > LOAD_LIMIT_MS) fail('page took ' + loadMs + ' ms to be ready (limit ' + LOAD_LIMIT_MS + ')');
    // The charts are drawn after the page is ready (report.js), all of them by body[data-charts].
    await page.waitForSelector('body[data-charts="1"]', { timeout: 60000 });
    console.log('every chart drawn after ' + Math.round(await page.evaluate(() => window.areabenchChartsMs)) + ' ms');

    // One leaderboard row per (instance, problem).
    const rows = await page.$$eval('table.leaderboard tbody tr', (r) => r.length);
    console.log('leaderboard rows ' + rows + ' (expected ' + expectedRows + ')');
    if (rows !== expectedRows) fail('leaderboard has ' + rows + ' rows, expected ' + expectedRows);

    // The first screen: a leaderboard starts within it, and the screenshot is not blank.
    const top = await page.$eval('table.leaderboard', (t) => t.getBoundingClientRect().top);
    if (!(top < 800)) fail('the first leaderboard starts at ' + top + ' px, below the first screen');
    const png = await page.screenshot({ path: outPng });
    const colours = await page.evaluate(async (b64) => {
      const img = new Image();
      img.src = 'data:image/png;base64,' + b64;
      await img.decode();
      const c = document.createElement('canvas');
      c.width = img.width; c.height = img.height;
      const g = c.getContext('2d');
      g.drawImage(img, 0, 0);
      const d = g.getImageData(0, 0, c.width, c.height).data;
      const seen = new Set();
      for (let i = 0; i < d.length; i += 4 * 97) seen.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
      return seen.size;
    }, Buffer.from(png).toString('base64'));
    console.log('first screen: ' + colours + ' distinct sampled colours');
    if (colours < 20) fail('the first screen looks blank (' + colours + ' colours)');

    // Sorting: the table with the most rows, by a column whose values differ.
    const sortResult = await page.evaluate(() => {
      const tables = [...document.querySelectorAll('table.leaderboard')].sort((a, b) => b.tBodies[0].rows.length - a.tBodies[0].rows.length);
      const t = tables[0];
      const ths = [...t.tHead.rows[0].cells];
      for (let col = 3; col < ths.length; ++col) {
        const vals = () => [...t.tBodies[0].rows].map((r) => r.cells[col].getAttribute('data-sort')).map((v) => (v === '' || v === null ? Infinity : Number(v)));
        const before = vals();
        if (new Set(before).size < 2) continue;
        ths[col].click();
        const asc = vals();
        ths[col].click();
        const desc = vals();
        const sortedAsc = asc.every((v, i) => i === 0 || asc[i - 1] <= v);
        const sortedDesc = desc.every((v, i) => i === 0 || desc[i - 1] >= v);
        return { col, sortedAsc, sortedDesc, changed: JSON.stringify(asc) !== JSON.stringify(desc) };
      }
      return null;
    });
    console.log('sort: ' + JSON.stringify(sortResult));
    if (!sortResult) fail('no leaderboard column with two different values to sort');
    else if (!sortResult.sortedAsc || !sortResult.sortedDesc || !sortResult.changed) fail('sorting did not reorder: ' + JSON.stringify(sortResult));

    // Filter: the first row's instance name hides the rows that do not contain it.
    const table = await page.$('table.leaderboard');
    const sec = await table.evaluateHandle((t) => t.closest('section'));
    const name = await table.$eval('tbody tr td', (td) => td.textContent.trim());
    const input = await sec.$('input[type=search]');
    await input.type(name);
    const vis = await table.$$eval('tbody tr', (rs) => rs.map((r) => [!r.classList.contains('hidden'), r.textContent]));
    const shown = vis.filter((v) => v[0]);
    console.log('filter "' + name + '": ' + shown.length + ' of ' + vis.length + ' rows shown');
    if (shown.length === 0 || shown.some((v) => !v[1].toLowerCase().includes(name.toLowerCase()))) fail('filter shows a wrong row set');
    if (vis.length > 1 && shown.length === vis.length && vis.some((v) => !v[1].includes(name))) fail('filter hid nothing');
    await input.click({ clickCount: 3 });
    await input.press('Backspace');

    // Hover: a point of the first profile chart shows a tooltip with the series name.
    const target = await page.evaluate(() => {
      for (const c of window.areabenchCharts) {
        const dom = c.getDom();
        if (!dom.closest('#charts')) continue;
        const o = c.getOption();
        for (let si = 0; si < o.series.length; ++si) {
          const d = o.series[si].data;
          if (!d || !d.length) continue;
          const k = Math.floor(d.length / 2);
          const px = c.convertToPixel({ seriesIndex: si }, d[k]);
          if (!px || !isFinite(px[0]) || !isFinite(px[1])) continue;
          dom.scrollIntoView();
          const r = dom.getBoundingClientRect();
          return { x: r.left + px[0], y: r.top + px[1], name: o.series[si].name, index: window.areabenchCharts.indexOf(c) };
        }
      }
      return null;
    });
    if (!target) fail('no chart point to hover');
    else {
      await page.mouse.move(target.x, target.y);
      await new Promise((r) => setTimeout(r, 600));
      const tip = await page.evaluate((i) => {
        const dom = window.areabenchCharts[i].getDom();
        const divs = [...dom.querySelectorAll('div')].filter((d) => getComputedStyle(d).display !== 'none' && d.style.position === 'absolute' && d.textContent.trim());
        return divs.map((d) => d.textContent.trim()).join(' | ');
      }, target.index);
      console.log('hover "' + target.name + '": ' + tip);
      if (!tip.includes(target.name)) fail('hovering a point of "' + target.name + '" showed no tooltip with its value');
    }

    // Section charts (issue 21: the significance, yoyo and scaling sections are charts drawn from
    // data.sections[], not images): each chart of the data is drawn, and hovering shows its values.
    const sections = await page.evaluate(() => (window.AREABENCH_REPORT.sections || []).map((s) => ({ id: s.id, kinds: s.charts.map((c) => c.kind) })));
    console.log('section charts: ' + JSON.stringify(sections));
    const drawn = await page.$$eval('.section-charts .section-chart', (ds) => ds.map((d) => d.getAttribute('data-kind') + ':' + (d.querySelector('canvas') ? 1 : 0)));
    const wanted = sections.reduce((n, s) => n + s.kinds.length, 0);
    if (drawn.length !== wanted || drawn.some((d) => !d.endsWith(':1'))) fail('section charts drawn ' + JSON.stringify(drawn) + ', expected ' + wanted);
    const expectKinds = (process.env.AREABENCH_EXPECT_SECTION_CHARTS || 'cd').split(',');
    for (const k of expectKinds) if (!drawn.some((d) => d.startsWith(k + ':'))) fail('no section chart of kind ' + k);
    // Hover a point of chart index i at data coordinates xy; returns the tooltip text.
    async function hoverAt(i, seriesIndex, xy) {
      const pos = await page.evaluate((i, si, xy) => {
        const c = window.areabenchCharts[i];
        c.getDom().scrollIntoView({ block: 'center' });
        const px = c.convertToPixel({ seriesIndex: si }, xy);
        const r = c.getDom().getBoundingClientRect();
        return { x: r.left + px[0], y: r.top + px[1] };
      }, i, seriesIndex, xy);
      await page.mouse.move(pos.x, pos.y);
      await new Promise((r) => setTimeout(r, 600));
      return page.evaluate((i) => [...window.areabenchCharts[i].getDom().querySelectorAll('div')]
        .filter((d) => getComputedStyle(d).display !== 'none' && d.style.position === 'absolute' && d.textContent.trim())
        .map((d) => d.textContent.trim()).join(' | '), i);
    }
    // The CD chart: hovering the best-ranked solver's point shows its mean rank.
    const cd = await page.evaluate(() => {
      for (const S of window.AREABENCH_REPORT.sections || [])
        for (const C of S.charts) if (C.kind === 'cd') {
          const i = window.areabenchCharts.findIndex((c) => c.getDom().closest('.section-charts') && c.getDom().getAttribute('data-kind') === 'cd');
          return { i, solver: C.ranks[0].solver, rank: C.ranks[0].rank };
        }
      return null;
    });
    if (cd && cd.i >= 0) {
      const tip = await hoverAt(cd.i, 0, [cd.rank, 0]);
      console.log('hover CD "' + cd.solver + '": ' + tip);
      const want = cd.solver + ': mean rank ' + String(Number(cd.rank.toPrecision(4)));
      if (!tip.includes(want)) fail('hovering the CD point of ' + cd.solver + ' showed "' + tip + '", expected "' + want + '"');
    } else if (expectKinds.includes('cd')) fail('no CD chart to hover');
    // A plane chart with cells (the yoyo grid): hovering a cell shows its f and se.
    const cell = await page.evaluate(() => {
      const dom = [...document.querySelectorAll('.section-charts .section-chart[data-kind=plane]')];
      let k = 0;
      for (const S of window.AREABENCH_REPORT.sections || [])
        for (const C of S.charts) {
          if (C.kind !== 'plane') continue;
          const d = dom[k++];
          if (!C.cells || !C.cells.length || !C.cell_info) continue;
          // A cell with no marker over it (the markers' own tooltips would answer), lowest f first.
          const marks = (C.series || []).flatMap((S) => S.points);
          const free = C.cells.map((c, j) => j).filter((j) => !marks.some((m) => {
            const c = C.cells[j];
            return m[0] >= c[0] && m[0] <= c[1] && m[1] >= c[2] && m[1] <= c[3];
          }));
          if (!free.length) continue;
          let best = free[0];
          for (const j of free) if (C.cells[j][4] < C.cells[best][4]) best = j;
          const b = C.cells[best];
          return { i: window.areabenchCharts.findIndex((c) => c.getDom() === d), xy: [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2], f: b[4], se: C.cell_info[best][2] };
        }
      return null;
    });
    if (cell && cell.i >= 0) {
      const tip = await hoverAt(cell.i, 0, cell.xy);
      console.log('hover grid cell: ' + tip);
      const f = String(Number(cell.f.toPrecision(5))), se = cell.se === null ? null : String(Number(cell.se.toPrecision(4)));
      if (!tip.includes('f = ' + f) || (se !== null && !tip.includes('se = ' + se))) fail('hovering a grid cell showed "' + tip + '", expected f = ' + f + ', se = ' + se);
    } else if (expectKinds.includes('plane')) fail('no plane chart with cells to hover');
  } finally {
    await browser.close();
  }
  if (problems.length) {
    console.log('FAIL\n' + problems.join('\n'));
    process.exit(1);
  }
  console.log('OK');
})().catch((e) => { console.log('FAIL ' + (e && e.stack || e)); process.exit(1); });

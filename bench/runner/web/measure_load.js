// Load time of a report page in headless Chromium (Debian chromium-headless-shell, puppeteer-core
// from web/package.json): NODE_PATH=build/web/node_modules node bench/runner/web/measure_load.js
// REPORT_DIR [N]. N cold loads in fresh pages, by the page's clock since navigation start: the
// first contentful paint, ready (leaderboards, tables, navigation: body[data-ready]) and every
// chart drawn (body[data-charts]); report.js records the last two.
const puppeteer = require('puppeteer-core');
(async () => {
  const [dir, n] = process.argv.slice(2);
  const b = await puppeteer.launch({ executablePath: '/usr/bin/chromium-headless-shell', headless: true, args: ['--no-sandbox', '--allow-file-access-from-files'] });
  const rows = [];
  for (let i = 0; i < Number(n || 5); ++i) {
    const p = await b.newPage();
    await p.setViewport({ width: 1280, height: 800 });
    await p.goto('file://' + dir + '/index.html', { waitUntil: 'domcontentloaded' });
    await p.waitForSelector('body[data-charts="1"]', { timeout: 60000 });
    rows.push(await p.evaluate(() => {
      const fcp = performance.getEntriesByType('paint').find((e) => e.name === 'first-contentful-paint');
      return [fcp ? fcp.startTime : NaN, window.areabenchReadyMs, window.areabenchChartsMs].map((v) => Math.round(v));
    }));
    await p.close();
  }
  console.log('fcp / ready / every chart (ms): ' + rows.map((r) => r.join('/')).join('  '));
  await b.close();
})();

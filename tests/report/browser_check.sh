#!/usr/bin/env bash
# Usage: browser_check.sh AREABENCH INSTANCES_DIR WORK_DIR [SUITE [SECTION_ID_PREFIX [MIN_CHARTS]]]
# Runs a small suite (both path problems, so the σ and var(TLr) maps are drawn; or SUITE), writes
# the report, loads WORK_DIR/report/index.html in headless Chromium through check.html (an iframe
# page that inspects the report's DOM) and saves WORK_DIR/report-screenshot.png. With
# SECTION_ID_PREFIX the report must also have a section whose id starts with it and whose
# figures all loaded and whose charts all drew, at least MIN_CHARTS of them (e.g. "routing-" 4: the
# adaptive-routing section's bars, candidate tree, per-truth choices and "where adaptivity pays").
set -euo pipefail
cli=$1 instances=$2 work=$3 suite=${4:-} section=${5:-} min_charts=${6:-0}
browser=""
for b in "${AREABENCH_CHROMIUM:-}" chromium-headless-shell chromium chromium-browser; do
  if [ -n "$b" ] && command -v "$b" > /dev/null; then browser=$(command -v "$b"); break; fi
done
if [ -z "$browser" ]; then
  echo "no headless Chromium found: apt-get install chromium-headless-shell (scripts/setup.sh installs it)" >&2
  exit 1
fi
rm -rf "$work" && mkdir -p "$work"
if [ -n "$suite" ]; then
  cp "$suite" "$work/suite.json"
  # Instance paths of a suite file are relative to it: point them at INSTANCES_DIR.
  sed -i "s#\"\.\./#\"$instances/#g" "$work/suite.json"
else
cat > "$work/suite.json" << JSON
{"name": "browser-check", "seed": 3, "repetitions": 3, "budget": {"time_s": 5},
 "instances": ["$instances/fig7-10.json", "$instances/small.json"],
 "problems": ["svp_path", "linear_tl_path"],
 "solvers": [{"spec": "exhaustive", "repetitions": 1}, "yoyo", "greedy", "lookback"]}
JSON
fi
"$cli" run "$work/suite.json" --db "$work/db.sqlite" --jobs 2 > "$work/run.log" 2>&1 || { cat "$work/run.log"; exit 1; }
"$cli" report --db "$work/db.sqlite" --out "$work/report" > "$work/report.log" 2>&1 || { cat "$work/report.log"; exit 1; }

# check.html: loads the report in a 1280-px wide iframe and writes its findings into #result.
cat > "$work/check.html" << 'HTML'
<!DOCTYPE html><html><head><meta charset="utf-8"></head><body>
<pre id="result">NOT CHECKED (the report did not load)</pre>
<iframe id="f" src="report/index.html" style="width:1280px;height:900px;border:0"></iframe>
<script>
const frame = document.getElementById('f');
// The report draws its charts after the page is ready (body[data-charts="1"] once all are drawn).
function whenDrawn(d, fn, waited) {
  if ((d.body && d.body.getAttribute('data-charts') === '1') || waited > 15000) fn();
  else setTimeout(() => whenDrawn(d, fn, waited + 100), 100);
}
frame.addEventListener('load', () => {
  const d0 = frame.contentDocument;
  if (!d0 || !d0.body) { document.getElementById('result').textContent = 'FAIL cannot read the report DOM'; return; }
  whenDrawn(d0, () => inspect(d0), 0);
});
function inspect(d) {
  const problems = [];
  let images = 0, links = 0, anchors = 0, tables = 0;
  for (const img of d.images) {
    ++images;
    if (!img.complete || img.naturalWidth === 0) problems.push('broken image ' + img.getAttribute('src'));
  }
  for (const a of d.querySelectorAll('a[href]')) {
    const href = a.getAttribute('href');
    if (href.startsWith('#')) {
      ++anchors;
      if (!d.getElementById(decodeURIComponent(href.slice(1)))) problems.push('broken anchor ' + href);
      continue;
    }
    ++links;
    try {
      const x = new XMLHttpRequest();
      x.open('GET', new URL(href, d.baseURI).href, false);
      x.send();
      if (!x.responseText || x.responseText.length === 0) problems.push('broken link ' + href);
    } catch (e) { problems.push('broken link ' + href + ' (' + e + ')'); }
  }
  const width = d.documentElement.clientWidth;
  for (const t of d.querySelectorAll('table')) {
    ++tables;
    // A wide table inside its own horizontal scroll box (the report's sections) is fine: the
    // page itself must not scroll sideways (checked below).
    let p = t.parentElement;
    while (p && p !== d.body) {
      const ox = frame.contentWindow.getComputedStyle(p).overflowX;
      if (ox === 'auto' || ox === 'scroll') break;
      p = p.parentElement;
    }
    if (p && p !== d.body) continue;
    const r = t.getBoundingClientRect();
    if (r.right > width + 1) problems.push('table wider than the page: ' + Math.round(r.width) + ' px of ' + width);
  }
  if (d.documentElement.scrollWidth > width + 1) problems.push('page scrolls horizontally: ' + d.documentElement.scrollWidth + ' px');
  if (images === 0) problems.push('no image in the report');
  const want = 'SECTION_PREFIX';
  if (want) {
    const secs = [...d.querySelectorAll('[id^="' + want + '"]')].filter(e => /^H[1-4]$/.test(e.tagName));
    if (secs.length === 0) problems.push('no section with an id starting ' + want);
    // A charted section (data.sections[].charts) shows charts, each drawn into a canvas; a
    // section without charts shows its SVG figures.
    const charts = [...d.querySelectorAll('.section-charts[data-section^="' + want + '"] .section-chart')];
    const figs = [...d.querySelectorAll('figure[id^="fig-' + want + '"] img')];
    if (secs.length && figs.length === 0 && charts.length === 0) problems.push('section ' + want + '* has no figure or chart');
    for (const img of figs) if (!img.complete || img.naturalWidth === 0) problems.push('section figure not drawn ' + img.getAttribute('src'));
    for (const c of charts) if (!c.querySelector('canvas')) problems.push('section chart not drawn: ' + c.getAttribute('data-kind'));
    if (charts.length < MIN_CHARTS) problems.push('section ' + want + '* has ' + charts.length + ' charts, fewer than MIN_CHARTS');
    window.sectionCharts = charts.length;
  }
  const head = 'images ' + images + ', links ' + links + ', anchors ' + anchors + ', tables ' + tables +
               (want ? ', section charts ' + window.sectionCharts : '');
  document.getElementById('result').textContent = (problems.length ? 'FAIL ' : 'OK ') + head + '\n' + problems.join('\n');
}
</script></body></html>
HTML
sed -i "s#SECTION_PREFIX#$section#; s#MIN_CHARTS#$min_charts#g" "$work/check.html"

flags=(--no-sandbox --disable-gpu --allow-file-access-from-files --enable-logging=stderr --v=0 --virtual-time-budget=20000)
timeout 120 "$browser" "${flags[@]}" --window-size=1300,1000 --dump-dom "file://$work/check.html" > "$work/dom.html" 2> "$work/browser.log" || true
timeout 120 "$browser" --no-sandbox --disable-gpu --hide-scrollbars --window-size=1280,2400 \
  --screenshot="$work/report-screenshot.png" "file://$work/report/index.html" > /dev/null 2>> "$work/browser.log" || true

result=$(sed -n '/<pre id="result">/,/<\/pre>/p' "$work/dom.html" | sed 's/<[^>]*>//g')
echo "$result"
status=0
case "$result" in OK*) ;; *) status=1 ;; esac
# Any console message of the report page (it has no scripts: a message means an error).
if grep -E "CONSOLE.*report/index.html" "$work/browser.log"; then
  echo "console messages from the report page (above)" >&2
  status=1
fi
if [ ! -s "$work/report-screenshot.png" ]; then
  echo "no screenshot written ($work/report-screenshot.png); browser log: $work/browser.log" >&2
  status=1
else
  echo "screenshot: $work/report-screenshot.png"
fi
exit $status

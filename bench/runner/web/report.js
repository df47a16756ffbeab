// areabench report page: draws data/report-data.js (window.AREABENCH_REPORT, written by
// `areabench report`, schema in bench/runner/README.md) with ECharts (assets/echarts.min.js, copied
// into the report folder; nothing is loaded from the network). Every number shown comes from the
// data file; this code only formats, sorts, filters and draws. Names are inserted as text, never
// as HTML.
(function () {
  'use strict';
  const D = window.AREABENCH_REPORT;
  if (!D) {
    document.getElementById('leaderboards').textContent = 'data/report-data.js did not load.';
    return;
  }
  const DASH = ['solid', 'dashed', 'dotted'];
  const MARKERS = ['circle', 'rect', 'triangle', 'diamond', 'pin', 'arrow', 'roundRect'];
  const GLYPHS = ['●', '■', '▲', '◆', '⬟', '➤', '▢'];
  const GAP_FLOOR_PCT = 1e-4;  // a gap of 0 on a log axis
  const style = {};
  D.solvers.forEach((s) => { style[s.name] = s; });
  const charts = [];  // every ECharts instance, for resizing and for tests (window.areabenchCharts)
  window.areabenchCharts = charts;

  // --- small helpers ------------------------------------------------------------------------
  function el(tag, attrs, ...children) {
    const e = document.createElement(tag);
    if (attrs) for (const [k, v] of Object.entries(attrs)) {
      if (v === undefined || v === null) continue;
      if (k === 'class') e.className = v;
      else if (k === 'text') e.textContent = v;
      else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
      else e.setAttribute(k, v);
    }
    for (const c of children) if (c !== null && c !== undefined) e.append(c instanceof Node ? c : String(c));
    return e;
  }
  function num(v, digits) {
    if (v === null || v === undefined || !isFinite(v)) return '–';
    const d = digits || 4;
    const a = Math.abs(v);
    if (a !== 0 && (a >= 1e6 || a < 1e-3)) return v.toExponential(d - 1);
    return String(Number(v.toPrecision(d)));
  }
  function pct(f) {
    if (f === null || f === undefined || !isFinite(f)) return '–';
    if (f === 0) return '0 %';
    return num(100 * f, 3) + ' %';
  }
  function unit(u) {
    return String(u || '').replace(/\^-1/g, '⁻¹').replace(/\^2/g, '²').replace(/\^3/g, '³').replace(/(\S)\*(\S)/g, '$1·$2');
  }
  // Cell colour of a gap (fraction): green at 0, yellow near 1e-3, red at >= 10 %; log scale.
  function gapColor(g) {
    if (g === null || g === undefined || !isFinite(g)) return '#e9e9e9';
    const x = g <= 1e-9 ? 0 : Math.min(1, Math.max(0, (Math.log10(g) + 7) / 6));  // 1e-7 .. 1e-1
    const hue = 120 * (1 - x);
    return 'hsl(' + hue.toFixed(0) + ',70%,' + (88 - 10 * x).toFixed(0) + '%)';
  }
  function swatch(name) {
    const s = style[name] || { color: '#000', marker: 0 };
    return el('span', { class: 'swatch', style: 'color:' + s.color, title: name }, GLYPHS[s.marker % GLYPHS.length]);
  }
  function seriesStyle(name) {
    const s = style[name] || { color: '#000', dash: 0, marker: 0 };
    return { color: s.color, lineStyle: { type: DASH[s.dash], width: 2, color: s.color },
             symbol: MARKERS[s.marker % MARKERS.length], itemStyle: { color: s.color } };
  }
  function makeChart(container, option) {
    const c = echarts.init(container, null, { renderer: 'canvas' });
    c.setOption(option);
    charts.push(c);
    return c;
  }
  window.addEventListener('resize', () => charts.forEach((c) => c.resize()));
  const deferred = [];  // chart drawing, run after the page is ready (see the end)
  function later(fn) { deferred.push(fn); }

  function cellGap(c) {
    if (!c) return null;
    if (c.gap_median !== undefined && c.gap_median !== null) return c.gap_median;
    return c.gap_mean === undefined ? null : c.gap_mean;
  }
  function statusText(c) {
    const parts = [];
    for (const [k, n] of Object.entries(c.statuses || {}))
      if (k !== 'feasible' && k !== 'optimal') parts.push(n + ' ' + k);
    return parts.join(', ');
  }

  // --- navigation -----------------------------------------------------------------------------
  const nav = document.getElementById('nav-dynamic');
  function navList(title, items) {
    const ul = el('ul');
    for (const [href, text] of items) ul.append(el('li', null, el('a', { href: '#' + href, text: text })));
    nav.append(el('b', { text: title }), ul);
  }
  const navButton = document.getElementById('nav-toggle');
  navButton.addEventListener('click', () => {
    const n = document.getElementById('nav');
    n.classList.toggle('collapsed');
    document.body.classList.toggle('nav-collapsed');
    setTimeout(() => charts.forEach((c) => c.resize()), 200);
  });

  // --- sortable, filterable tables -----------------------------------------------------------
  function sortKey(td) {
    const v = td.getAttribute('data-sort');
    if (v === null) return td.textContent.trim().toLowerCase();
    if (v === '') return Infinity;
    const x = Number(v);
    return isNaN(x) ? v.toLowerCase() : x;
  }
  function makeSortable(table) {
    table.classList.add('sortable');
    const ths = table.tHead ? table.tHead.rows[0].cells : [];
    Array.from(ths).forEach((th, col) => {
      th.addEventListener('click', () => {
        const asc = th.getAttribute('aria-sort') !== 'ascending';
        Array.from(ths).forEach((t) => t.removeAttribute('aria-sort'));
        th.setAttribute('aria-sort', asc ? 'ascending' : 'descending');
        const body = table.tBodies[0];
        const rows = Array.from(body.rows);
        rows.sort((a, b) => {
          const x = sortKey(a.cells[col]), y = sortKey(b.cells[col]);
          if (x === y) return 0;
          if (typeof x === 'number' && typeof y === 'number') return asc ? x - y : y - x;
          return (asc ? 1 : -1) * String(x).localeCompare(String(y));
        });
        rows.forEach((r) => body.append(r));
      });
    });
  }
  function filterBox(table, placeholder) {
    const input = el('input', { type: 'search', placeholder: placeholder || 'filter rows', 'aria-label': 'filter rows' });
    input.addEventListener('input', () => {
      const q = input.value.trim().toLowerCase();
      for (const r of table.tBodies[0].rows) r.classList.toggle('hidden', q !== '' && !r.textContent.toLowerCase().includes(q));
    });
    return el('label', null, 'Filter: ', input);
  }

  // --- leaderboards ---------------------------------------------------------------------------
  const lbRoot = document.getElementById('leaderboards');
  const navLb = [], navCharts = [];
  D.problems.forEach((P) => {
    const sec = el('section', { id: 'lb-' + P.name, class: 'leaderboard-section' });
    navLb.push(['lb-' + P.name, P.name]);
    sec.append(el('h2', { text: 'Leaderboard: ' + P.name }));
    sec.append(el('p', { class: 'summary', text: P.summary || '' }));
    const table = el('table', { class: 'leaderboard', 'data-problem': P.name });
    const head = el('tr', null, el('th', { text: 'instance' }), el('th', { text: 'family' }), el('th', { text: 'problem' }),
                    el('th', { class: 'num', text: 'reference' }));
    P.solvers.forEach((s) => head.append(el('th', { class: 'num solver-col', 'data-solver': s }, swatch(s), ' ', s)));
    table.append(el('thead', null, head));
    const body = el('tbody');
    P.rows.forEach((id) => {
      const G = D.groups[id];
      const tr = el('tr', { 'data-group': id });
      const ref = G.reference === null ? '–' : num(G.reference, 6) + ' ' + unit(G.unit);
      tr.append(el('td', null, el('a', { href: '#explorer', 'data-pick': id, text: G.instance })),
                el('td', { text: G.family }), el('td', { text: G.problem }),
                el('td', { class: 'num', 'data-sort': G.reference === null ? '' : G.reference,
                           title: (G.proven_optimal ? 'proven optimum' : 'reference: ' + G.reference_source) +
                                  (G.bound !== null ? '; proven bound ' + num(G.bound, 8) + ' (' + G.bound_source + ')' : '') },
                   G.proven_optimal ? el('span', { class: 'star', text: '★ ' }) : null, ref,
                   el('span', { class: 'st', text: G.proven_optimal ? 'proven optimum' :
                       (G.reference_gap_to_bound !== null ? 'within ' + pct(G.reference_gap_to_bound) + ' of optimum'
                                                          : G.reference_source) })));
      P.solvers.forEach((s) => {
        const c = G.cells[s];
        const g = cellGap(c);
        const td = el('td', { class: 'cell' + (c && c.best ? ' best' : ''), 'data-solver': s,
                              'data-sort': g === null ? '' : g, style: 'background:' + gapColor(g) });
        if (!c) {
          td.textContent = '';
          td.setAttribute('title', s + ': not run');
        } else {
          if (c.optimal) td.append(el('span', { class: 'star', title: 'status optimal (proven)', text: '★' }));
          td.append(c.with_value ? pct(g) : 'no value');
          if (c.gap_ci && c.gap_ci[0] !== null && c.runs > 1 && !c.deterministic)
            td.append(el('span', { class: 'ci', text: '[' + pct(c.gap_ci[0]) + ', ' + pct(c.gap_ci[1]) + ']' }));
          const st = statusText(c);
          if (st) td.append(el('span', { class: 'st', text: st }));
          td.setAttribute('title', s + ' on ' + G.instance + ': ' + (c.value_mean !== undefined ? 'mean ' + num(c.value_mean, 6) +
                          ' ± ' + num(c.value_sd, 3) + ' ' + unit(G.unit) : 'no value') + '; median gap ' + pct(g) +
                          '; ' + c.runs + ' run(s), ' + Object.entries(c.statuses).map((e) => e[1] + ' ' + e[0]).join(', ') +
                          '; wall ' + num(c.wall_mean_s, 3) + ' s; ' + num(c.evaluations_mean, 4) + ' evaluations');
        }
        tr.append(td);
      });
      body.append(tr);
    });
    table.append(body);
    if (P.ranks.length) {
      const foot = el('tfoot');
      P.ranks.forEach((R) => {
        const tr = el('tr');
        tr.append(el('td', { colspan: 4, text: 'mean rank, family ' + R.family + ' (' + R.problem + ', ' + R.instances +
                             ' instances): Friedman p = ' + num(R.friedman_p, 3) + ', Nemenyi CD = ' + num(R.nemenyi_cd, 3) +
                             (R.friedman_p < R.alpha ? '' : ' (not significant)') }));
        let bestRank = Infinity;
        for (const v of Object.values(R.mean_ranks)) if (v !== null && v < bestRank) bestRank = v;
        P.solvers.forEach((s) => {
          const v = R.mean_ranks[s];
          tr.append(el('td', { class: 'num' + (v === bestRank ? ' rankbest' : ''), 'data-solver': s,
                               text: v === undefined ? '' : num(v, 3) }));
        });
        foot.append(tr);
      });
      table.append(foot);
    }
    const solverPick = el('span');
    P.solvers.forEach((s) => {
      const cb = el('input', { type: 'checkbox', checked: 'checked' });
      cb.addEventListener('change', () => {
        for (const cell of table.querySelectorAll('[data-solver="' + CSS.escape(s) + '"]')) cell.classList.toggle('hidden', !cb.checked);
      });
      solverPick.append(el('label', { class: 'legend-item' }, cb, swatch(s), s));
    });
    sec.append(el('div', { class: 'controls' }, filterBox(table, 'instance, family or problem'),
                  el('span', { text: 'Cells: median gap to the reference, [95 % bootstrap CI], statuses other than feasible; ★ proven optimum; bold: best of the row. Click a header to sort.' })));
    sec.append(el('div', { class: 'controls' }, el('span', { text: 'Solvers: ' }), solverPick));
    sec.append(el('div', { style: 'overflow-x:auto' }, table));
    makeSortable(table);
    lbRoot.append(sec);
  });

  // --- per-problem curves ----------------------------------------------------------------------
  function stepSeries(curves, xfloor) {
    return curves.map((c) => Object.assign({
      name: c.solver, type: 'line', step: 'end', showSymbol: true, symbolSize: 5,
      data: c.points.map((p) => [Math.max(xfloor || 0, p[0]), p[1]]),
    }, seriesStyle(c.solver)));
  }
  function curveOption(title, xname, xlog, yname, series) {
    return {
      title: { text: title, left: 'center', textStyle: { fontSize: 13 } },
      tooltip: { trigger: 'item', formatter: (p) => p.seriesName + '<br>' + xname + ': ' + num(p.value[0], 4) + '<br>' + yname + ': ' + num(p.value[1], 3) },
      legend: { type: 'scroll', bottom: 0, textStyle: { fontSize: 10 } },
      grid: { left: 55, right: 20, top: 34, bottom: 60 },
      xAxis: { type: xlog ? 'log' : 'value', name: xname, nameLocation: 'middle', nameGap: 22, scale: true },
      yAxis: { type: 'value', name: yname, min: 0, max: 1 },
      dataZoom: [{ type: 'inside', xAxisIndex: 0 }],
      series: series,
    };
  }
  const chartRoot = document.getElementById('charts');
  D.problems.forEach((P) => {
    const sec = el('section', { id: 'charts-' + P.name });
    navCharts.push(['charts-' + P.name, P.name]);
    sec.append(el('h2', { text: 'Profiles and ECDFs: ' + P.name + ' (this problem only)' }));
    const select = el('select', { 'aria-label': 'family' });
    P.curves.forEach((c, i) => select.append(el('option', { value: i, text: c.family === 'all' ? 'all ' + P.name + ' groups (' + c.groups + ')' : 'family ' + c.family + ' (' + c.groups + ' groups)' })));
    sec.append(el('div', { class: 'controls' }, el('label', null, 'Set: ', select)));
    const grid = el('div', { class: 'chart-grid' });
    const boxes = [0, 1, 2, 3, 4].map(() => el('div', { class: 'chart' }));
    boxes.forEach((b) => grid.append(b));
    sec.append(grid);
    chartRoot.append(sec);
    const made = [];
    function draw() {
      const c = P.curves[Number(select.value)];
      const opts = [
        curveOption('Performance profile: quality', 'τ (ratio to best mean)', false, 'share of groups ρ(τ)', stepSeries(c.quality_profile, 1)),
        curveOption('Performance profile: wall time (solved: gap ≤ ' + pct(c.solved_gap) + ')', 'τ (ratio to fastest)', true, 'share of groups ρ(τ)', stepSeries(c.time_profile, 1)),
        curveOption('Fixed target: ECDF over evaluations (' + c.evaluation_targets + ' targets)', 'objective evaluations', true, 'share of (run, target)', stepSeries(c.ecdf_evaluations, 1)),
        curveOption('Fixed target: ECDF over time (' + c.time_targets + ' targets)', 'wall time (s)', true, 'share of (run, target)', stepSeries(c.ecdf_time, 1e-6)),
        curveOption('Fixed budget: ECDF of the final gap', 'final gap to the reference (%)', true, 'share of runs',
                    c.final_gap.map((f) => Object.assign({ name: f.solver, type: 'line', step: 'end', showSymbol: true, symbolSize: 5,
                                                            data: f.points.map((p) => [Math.max(GAP_FLOOR_PCT, 100 * p[0]), p[1]]) }, seriesStyle(f.solver)))),
      ];
      opts.forEach((o, i) => {
        if (made[i]) made[i].setOption(o, true);
        else made[i] = makeChart(boxes[i], o);
      });
    }
    select.addEventListener('change', draw);
    later(draw);
  });

  // --- explorer: one (instance, problem) group ---------------------------------------------------
  const ex = document.getElementById('explorer');
  const groupIds = Object.keys(D.groups);
  const pick = el('select', { id: 'group-pick', 'aria-label': 'instance and problem' });
  groupIds.forEach((id) => pick.append(el('option', { value: id, text: D.groups[id].instance + ' / ' + D.groups[id].problem })));
  const exBody = el('div');
  ex.append(el('h2', { text: 'Explorer: one instance and problem' }),
            el('div', { class: 'controls' }, el('label', null, 'Instance / problem: ', pick)), exBody);
  let exCharts = [];
  let explorerDrawn = false;
  function drawExplorer(id) {
    explorerDrawn = true;
    exCharts.forEach((c) => { const k = charts.indexOf(c); if (k >= 0) charts.splice(k, 1); c.dispose(); });
    exCharts = [];
    exBody.replaceChildren();
    const G = D.groups[id];
    exBody.append(el('p', { class: 'summary', text: G.instance + ' (' + G.family + '), ' + G.problem + ': objective ' + G.objective +
      ' (' + unit(G.unit) + ', ' + (G.sense === 'max' ? 'maximised' : 'minimised') + '); reference ' + num(G.reference, 8) + ' (' +
      (G.proven_optimal ? 'proven optimum' : G.reference_source) + ')' + (G.bound !== null ? '; proven bound ' + num(G.bound, 8) + ' (' + G.bound_source + ')' : '') +
      '; graph ' + G.nodes + ' nodes, ' + G.stages + ' stages, ' + G.paths + ' paths.' }));
    // The group's table.
    const t = el('table');
    t.append(el('thead', null, el('tr', null, ...['solver', 'runs', 'statuses', 'mean ' + unit(G.unit), 'sd', 'median gap', 'gap 95 % CI', 'best-run gap', 'wall (s)', 'evaluations'].map((h) => el('th', { text: h })))));
    const tb = el('tbody');
    for (const [s, c] of Object.entries(G.cells)) {
      const g = cellGap(c);
      tb.append(el('tr', null, el('td', null, swatch(s), s), el('td', { class: 'num', text: c.runs }),
        el('td', { text: Object.entries(c.statuses).map((e) => e[1] + ' ' + e[0]).join(', ') }),
        el('td', { class: 'num', 'data-sort': c.value_mean === undefined ? '' : c.value_mean, text: num(c.value_mean, 8) }),
        el('td', { class: 'num', 'data-sort': c.value_sd === undefined ? '' : c.value_sd, text: num(c.value_sd, 3) }),
        el('td', { class: 'num', 'data-sort': g === null ? '' : g, text: pct(g), style: 'background:' + gapColor(g) }),
        el('td', { class: 'num', text: c.gap_ci ? '[' + pct(c.gap_ci[0]) + ', ' + pct(c.gap_ci[1]) + ']' : '–' }),
        el('td', { class: 'num', 'data-sort': c.gap_best === null ? '' : c.gap_best, text: pct(c.gap_best) }),
        el('td', { class: 'num', 'data-sort': c.wall_mean_s, text: num(c.wall_mean_s, 3) }),
        el('td', { class: 'num', 'data-sort': c.evaluations_mean, text: num(c.evaluations_mean, 4) })));
    }
    t.append(tb);
    makeSortable(t);
    exBody.append(t);
    const grid = el('div', { class: 'chart-grid' });
    exBody.append(grid);
    if (G.anytime && Object.keys(G.anytime).length) {
      const box = el('div', { class: 'chart', style: 'height:340px' });
      grid.append(box);
      const series = [];
      for (const [s, a] of Object.entries(G.anytime)) {
        const data = a.t_s.map((t, i) => [t, a.median_pct[i] === null ? null : Math.max(GAP_FLOOR_PCT, a.median_pct[i])]).filter((p) => p[1] !== null);
        series.push(Object.assign({ name: s + ' (' + a.runs + ' runs)', type: 'line', showSymbol: false, data: data }, seriesStyle(s)));
        for (const q of ['q1_pct', 'q3_pct']) {
          const qd = a.t_s.map((t, i) => [t, a[q][i] === null ? null : Math.max(GAP_FLOOR_PCT, a[q][i])]).filter((p) => p[1] !== null);
          series.push({ name: s + ' (' + a.runs + ' runs)', type: 'line', showSymbol: false, data: qd,
                        lineStyle: { width: 1, opacity: 0.35, color: (style[s] || {}).color }, itemStyle: { color: (style[s] || {}).color }, tooltip: { show: false } });
        }
      }
      exCharts.push(makeChart(box, {
        title: { text: 'Anytime gap: median (thick) and quartiles (thin) over repetitions', left: 'center', textStyle: { fontSize: 13 } },
        tooltip: { trigger: 'item', formatter: (p) => p.seriesName + '<br>t = ' + num(p.value[0], 3) + ' s<br>gap ' + num(p.value[1], 3) + ' %' },
        legend: { type: 'scroll', bottom: 0, textStyle: { fontSize: 10 } }, grid: { left: 60, right: 20, top: 34, bottom: 70 },
        xAxis: { type: 'log', name: 'time since the solve started (s)', nameLocation: 'middle', nameGap: 22 },
        yAxis: { type: 'log', name: 'best-so-far gap (%)' },
        dataZoom: [{ type: 'inside', xAxisIndex: 0 }, { type: 'slider', xAxisIndex: 0, height: 14, bottom: 26 }],
        series: series }));
    }
    if (G.run_gaps && Object.keys(G.run_gaps).length) {
      const box = el('div', { class: 'chart', style: 'height:340px' });
      grid.append(box);
      const solvers = Object.keys(G.run_gaps);
      exCharts.push(makeChart(box, {
        title: { text: 'Final gap of every run', left: 'center', textStyle: { fontSize: 13 } },
        tooltip: { trigger: 'item', formatter: (p) => p.seriesName + ': gap ' + num(p.value[1], 3) + ' %' },
        grid: { left: 60, right: 20, top: 34, bottom: 90 },
        xAxis: { type: 'category', data: solvers, axisLabel: { rotate: 30, fontSize: 10 } },
        yAxis: { type: 'log', name: 'gap to the reference (%)' },
        series: solvers.map((s) => Object.assign({ name: s, type: 'scatter', symbolSize: 8,
          data: G.run_gaps[s].map((g) => [s, Math.max(GAP_FLOOR_PCT, 100 * g)]) }, seriesStyle(s))) }));
    }
    if (G.maps) for (const key of ['sigma', 'var_tl']) {
      const M = G.maps[key];
      if (!M) continue;
      exBody.append(el('h3', { text: M.title + ', ' + unit(M.unit) + ': prior and the posterior after each solver\'s best path (one colour scale for every panel)' }));
      const mg = el('div', { class: 'map-grid' });
      exBody.append(mg);
      const panels = [['prior', M.prior, null]];
      for (const [s, v] of Object.entries(M.posterior)) panels.push(['posterior after ' + s, v, s]);
      const zmax = Math.max(...M.boxes.map((b) => b[3]));
      panels.forEach(([title, values, solver]) => {
        const box = el('div', { class: 'map' });
        mg.append(box);
        const data = M.boxes.map((b, i) => [b[0], b[1], b[2], b[3], values[i]]);
        const series = [{ type: 'custom', name: title, data: data, encode: { x: [0, 1], y: [2, 3], tooltip: 4 },
          renderItem: (params, api) => {
            const p0 = api.coord([api.value(0), api.value(2)]), p1 = api.coord([api.value(1), api.value(3)]);
            return { type: 'rect', shape: { x: p0[0], y: p0[1], width: p1[0] - p0[0], height: p1[1] - p0[1] },
                     style: { fill: api.visual('color') } };
          } }];
        series.push({ type: 'line', name: 'seabed', data: G.maps.seabed_m, showSymbol: false, lineStyle: { color: '#000', width: 2 }, itemStyle: { color: '#000' }, tooltip: { show: false }, z: 3 });
        const paths = solver ? [[solver, G.maps.paths[solver]]] : Object.entries(G.maps.paths);
        for (const [s, p] of paths) if (p) series.push(Object.assign({ type: 'line', name: s, data: p.path_m, symbolSize: 4, z: 4 }, seriesStyle(s)));
        exCharts.push(makeChart(box, {
          title: { text: title, left: 'center', textStyle: { fontSize: 12 } },
          tooltip: { trigger: 'item', formatter: (p) => p.seriesType === 'custom'
            ? 'r ' + num((p.value[0] + p.value[1]) / 2, 5) + ' m, z ' + num((p.value[2] + p.value[3]) / 2, 4) + ' m<br>' + num(p.value[4], 4) + ' ' + unit(M.unit)
            : p.seriesName + ': r ' + num(p.value[0], 5) + ' m, z ' + num(p.value[1], 4) + ' m' },
          grid: { left: 50, right: 70, top: 26, bottom: 30 },
          xAxis: { type: 'value', min: 0, max: G.maps.max_range_m, name: 'r (m)', nameGap: 18, nameLocation: 'middle' },
          yAxis: { type: 'value', inverse: true, min: 0, max: Math.ceil(zmax), name: 'z (m)' },
          visualMap: { type: 'continuous', min: M.scale[0], max: M.scale[1] || 1, dimension: 4, seriesIndex: 0, right: 0, top: 'middle',
                       itemHeight: 120, itemWidth: 10, precision: 2, calculable: false, textStyle: { fontSize: 9 },
                       inRange: { color: ['#30123b', '#4686fb', '#1be5b5', '#a4fc3c', '#fbb938', '#e4460a', '#7a0403'] } },
          series: series }));
      });
    }
    if (G.figures && G.figures.length) {
      exBody.append(el('h3', { text: 'Print figures (SVG, gnuplot)' }));
      for (const f of G.figures)
        exBody.append(el('figure', null, el('img', { src: f.file, alt: f.title, loading: 'lazy' }),
                         el('figcaption', null, el('b', { text: f.title + '. ' }), f.caption + ' ', el('a', { href: f.file, text: '(SVG)' }))));
    }
    if (!G.drawn) exBody.append(el('p', { class: 'summary', text: 'Maps and anytime curves of this family member were not drawn (report --family-figures N); its numbers are in the leaderboard and the tables.' }));
  }
  pick.addEventListener('change', () => drawExplorer(pick.value));
  document.addEventListener('click', (e) => {
    const a = e.target.closest && e.target.closest('a[data-pick]');
    if (a) { pick.value = a.getAttribute('data-pick'); drawExplorer(pick.value); }
  });
  if (groupIds.length) later(() => { if (!explorerDrawn) drawExplorer(groupIds[0]); });

  // --- section charts (data.sections[]: significance, yoyo, scaling, ...; schema in the README) ---
  const PALETTE = ['#30123b', '#4686fb', '#1be5b5', '#a4fc3c', '#fbb938', '#e4460a', '#7a0403'];
  function axisOf(a, flip) {
    const o = { type: a && a.log ? 'log' : 'value', name: (a && a.name) || '', nameLocation: 'middle', nameGap: flip ? 40 : 24, scale: true };
    if (a && a.min !== undefined && a.min !== null) o.min = a.min;
    if (a && a.max !== undefined && a.max !== null) o.max = a.max;
    if (a && a.inverse) o.inverse = true;
    if (a && a.interval) o.interval = a.interval;
    return o;
  }
  // Vertical error bars: rows [x, y, e] drawn from y - e to y + e (rows whose e is null are left
  // out), hover "name: y ± e".
  function errorBars(name, color, rows, xn, yn, ename) {
    return { type: 'custom', name: name, z: 5, clip: true, data: rows.filter((r) => r[2] !== null && isFinite(r[2])).map((r) => [r[0], r[1] - r[2], r[1] + r[2], r[1], r[2]]),
      encode: { x: 0, y: [1, 2] },
      tooltip: { formatter: (p) => name + '<br>' + (xn ? xn + ': ' + (typeof p.value[0] === 'number' ? num(p.value[0], 5) : p.value[0]) + '<br>' : '') +
                 (yn || 'value') + ': ' + num(p.value[3], 5) + ' ± ' + num(p.value[4], 4) + (ename ? ' (' + ename + ')' : '') },
      renderItem: (params, api) => {
        const lo = api.coord([api.value(0), api.value(1)]), hi = api.coord([api.value(0), api.value(2)]);
        const w = 5, st = { stroke: color, lineWidth: 1.5 };
        return { type: 'group', children: [
          { type: 'line', shape: { x1: lo[0], y1: lo[1], x2: hi[0], y2: hi[1] }, style: st },
          { type: 'line', shape: { x1: lo[0] - w, y1: lo[1], x2: lo[0] + w, y2: lo[1] }, style: st },
          { type: 'line', shape: { x1: hi[0] - w, y1: hi[1], x2: hi[0] + w, y2: hi[1] }, style: st }] };
      } };
  }
  // "bars": one bar per entry {name, solver or color, value, error}, ± error whiskers; hover shows
  // value ± error with the unit.
  function barsOption(C) {
    const names = C.bars.map((b) => b.name), u = unit((C.y && C.y.unit) || '');
    const ename = C.error_name || '± 1 SE';
    const data = C.bars.map((b) => ({ value: b.value, itemStyle: { color: b.solver ? seriesStyle(b.solver).color : (b.color || '#4686fb') } }));
    const err = errorBars(ename, '#000', C.bars.map((b, i) => [i, b.value, b.error]), null, (C.y && C.y.name) || '', null);
    err.tooltip = { formatter: (p) => names[p.value[0]] + '<br>' + num(p.value[3], 5) + ' ± ' + num(p.value[4], 4) + ' ' + u + ' (' + ename + ')' };
    return {
      title: { text: C.title, left: 'center', textStyle: { fontSize: 13 } },
      tooltip: { trigger: 'item' },
      grid: { left: 80, right: 20, top: 34, bottom: C.label_space || 110 },
      xAxis: { type: 'category', data: names, axisLabel: { rotate: 25, fontSize: 10, interval: 0 } },
      yAxis: Object.assign(axisOf(C.y, true), { min: 0 }),
      series: [{ name: (C.y && C.y.name) || 'value', type: 'bar', data: data, barWidth: '60%',
                 tooltip: { formatter: (p) => p.name + '<br>' + num(p.value, 5) + ' ' + u +
                   (C.bars[p.dataIndex].error !== null && isFinite(C.bars[p.dataIndex].error) ? ' ± ' + num(C.bars[p.dataIndex].error, 4) + ' (' + ename + ')' : '') } },
               err],
    };
  }
  // "plane": boxes coloured by a value (a heat map on value axes) under points and lines.
  function planeOption(C) {
    const series = [];
    const xn = (C.x && C.x.name) || 'x', yn = (C.y && C.y.name) || 'y';
    const fields = C.cell_fields || [];
    if (C.cells && C.cells.length) {
      series.push({ type: 'custom', name: (C.value && C.value.name) || 'value', clip: true, data: C.cells.map((c, i) => c.concat([i])),
        encode: { x: [0, 1], y: [2, 3], tooltip: 4 },
        tooltip: { formatter: (p) => {
          const info = C.cell_info ? C.cell_info[p.value[5]] : null;
          let t = (C.value && C.value.name ? C.value.name + ' = ' : '') + num(p.value[4], 5) + ' ' + unit((C.value && C.value.unit) || '');
          if (info) fields.forEach((f, k) => { if (info[k] !== null && info[k] !== undefined) t += '<br>' + f + ' = ' + num(info[k], 4); });
          return t; } },
        renderItem: (params, api) => {
          const p0 = api.coord([api.value(0), api.value(2)]), p1 = api.coord([api.value(1), api.value(3)]);
          return { type: 'rect', shape: { x: Math.min(p0[0], p1[0]), y: Math.min(p0[1], p1[1]), width: Math.abs(p1[0] - p0[0]), height: Math.abs(p1[1] - p0[1]) },
                   style: { fill: api.visual('color') } };
        } });
    }
    for (const S of C.series || []) {
      const st = S.solver ? seriesStyle(S.solver) : { color: S.color || '#000', lineStyle: { color: S.color || '#000', width: S.width || 2 }, itemStyle: { color: S.color || '#000' } };
      const line = S.type === 'line';
      if (S.errors) series.push(errorBars(S.name, st.color, S.points.map((q, i) => [q[0], q[1], S.errors[i]]), xn, yn, S.error_name));
      series.push(Object.assign({ name: S.name, type: line ? 'line' : 'scatter', data: S.points.map((q, i) => S.labels ? q.concat([S.labels[i]]) : q),
        symbolSize: S.size || (line ? 3 : 10), showSymbol: !line || !!S.symbols, z: 4 }, st,
        S.symbol ? { symbol: S.symbol } : {}, line && S.width ? { lineStyle: Object.assign({}, st.lineStyle, { width: S.width }) } : {}));
    }
    const o = {
      title: { text: C.title, left: 'center', textStyle: { fontSize: 13 } },
      tooltip: { trigger: 'item', formatter: (p) => p.seriesName + (p.value.length > 2 && typeof p.value[2] === 'string' ? ' (' + p.value[2] + ')' : '') +
                 '<br>' + xn + ': ' + num(p.value[0], 5) + '<br>' + yn + ': ' + num(p.value[1], 5) },
      legend: { type: 'scroll', bottom: 0, textStyle: { fontSize: 10 }, data: (C.series || []).map((s) => s.name) },
      grid: { left: 70, right: C.cells && C.cells.length ? 90 : 20, top: 34, bottom: 64 },
      xAxis: axisOf(C.x, false), yAxis: axisOf(C.y, true),
      dataZoom: [{ type: 'inside', xAxisIndex: 0 }],
      series: series,
    };
    if (C.cells && C.cells.length) {
      let lo = Infinity, hi = -Infinity;
      for (const c of C.cells) if (c[4] !== null && isFinite(c[4])) { lo = Math.min(lo, c[4]); hi = Math.max(hi, c[4]); }
      if (C.value && C.value.scale) { lo = C.value.scale[0]; hi = C.value.scale[1]; }
      o.visualMap = { type: 'continuous', min: lo, max: hi > lo ? hi : lo + 1, dimension: 4, seriesIndex: 0, right: 0, top: 'middle',
                      text: [num(hi, 4), num(lo, 4)],
                      itemHeight: 160, itemWidth: 10, precision: 3, calculable: false, textStyle: { fontSize: 9 }, inRange: { color: PALETTE } };
    }
    return o;
  }
  // "cd": critical-difference diagram (Demšar 2006): mean ranks on an axis, the CD bar, bars
  // joining solvers whose mean ranks are within the CD, each solver's label on its side.
  function cdOption(C) {
    const k = C.ranks.length, half = Math.ceil(k / 2), series = [];
    const xl = 1 - (0.35 * k + 1.2), xr = k + 0.35 * k + 1.2;
    const y0 = -0.6 - 0.25 * C.cliques.length;
    C.ranks.forEach((R, i) => {
      const left = i < half, y = y0 - (left ? i : k - 1 - i), xe = left ? 0.8 : k + 0.2;
      const st = seriesStyle(R.solver);
      const text = R.solver + ' (' + num(R.rank, 3) + ')';
      series.push(Object.assign({}, st, { name: R.solver, type: 'line', z: 3,
        lineStyle: Object.assign({}, st.lineStyle, { width: 1.5 }),
        data: [{ value: [R.rank, 0], symbolSize: 9 }, { value: [R.rank, y], symbol: 'none' }, { value: [xe, y], symbol: 'none' }],
        endLabel: Object.assign({ show: true, formatter: text, color: '#222', fontSize: 11, distance: 6 }, left ? { align: 'right', offset: [-12, 0] } : {}),
        tooltip: { formatter: () => R.solver + ': mean rank ' + num(R.rank, 4) + ' over ' + C.instances + ' instances' } }));
    });
    C.cliques.forEach((q, c) => {
      const y = -0.35 - 0.25 * c;
      series.push({ name: 'not significantly different', type: 'line', symbol: 'none', silent: true, z: 2,
        lineStyle: { color: '#222', width: 5 }, itemStyle: { color: '#222' },
        data: [[C.ranks[q[0]].rank - 0.03, y], [C.ranks[q[1]].rank + 0.03, y]], tooltip: { show: false } });
    });
    series.push({ name: 'rank', type: 'scatter', silent: true, symbol: 'rect', symbolSize: [1, 8], itemStyle: { color: '#222' },
      data: Array.from({ length: k }, (_, i) => [i + 1, 0]), tooltip: { show: false },
      label: { show: true, position: 'top', formatter: (p) => String(p.value[0]), color: '#222', fontSize: 11 } });
    if (C.cd > 0 && isFinite(C.cd)) {
      const cd = Math.min(C.cd, k - 1);
      series.push({ name: 'CD', type: 'line', symbol: 'none', z: 2, lineStyle: { color: '#222', width: 2 }, itemStyle: { color: '#222' },
        data: [[1, 1.3], [1 + cd, 1.3]], label: { show: false },
        endLabel: { show: true, formatter: 'CD = ' + num(C.cd, 3), fontSize: 11 },
        tooltip: { formatter: () => 'Nemenyi critical difference ' + num(C.cd, 4) + ' (alpha ' + C.alpha + ')' } });
    }
    return {
      title: { text: C.title, left: 'center', textStyle: { fontSize: 13 } },
      tooltip: { trigger: 'item' },
      grid: { left: 10, right: 10, top: 36, bottom: 10, containLabel: false },
      xAxis: { type: 'value', min: xl, max: xr, axisLine: { onZero: true }, splitLine: { show: false }, interval: 1,
               axisTick: { show: false }, axisLabel: { show: false } },
      yAxis: { type: 'value', min: y0 - half - 0.6, max: 2, show: false },
      series: series,
    };
  }
  const sectionCharts = { plane: planeOption, cd: cdOption, bars: barsOption };
  for (const S of D.sections || []) {
    const box = document.querySelector('.section-charts[data-section="' + CSS.escape(S.id) + '"]');
    if (!box) continue;
    for (const C of S.charts) {
      const make = sectionCharts[C.kind];
      if (!make) continue;
      const div = el('div', { class: 'chart section-chart', 'data-kind': C.kind, style: 'height:' + (C.height || 380) + 'px' });
      box.append(el('figure', null, div, C.caption ? el('figcaption', null, el('b', { text: C.title + '. ' }), C.caption) : null));
      later(() => makeChart(div, make(C)));
    }
  }

  // Static tables (compare's tables, the significance section) sort too.
  document.querySelectorAll('table.static').forEach(makeSortable);

  navList('Leaderboards', navLb);
  navList('Profiles and ECDFs', navCharts);
  navList('Explore', [['explorer', 'one instance and problem']]);
  // The page is ready (leaderboards, tables, navigation) before its charts: they are drawn after
  // it in document order, about 50 ms of work per task, so that the first screen does not wait
  // for every chart. body[data-charts="1"] once all are drawn.
  window.areabenchReadyMs = performance.now();  // since navigation start (the tests' load time)
  document.body.setAttribute('data-ready', '1');
  function step() {
    const t = performance.now();
    while (deferred.length && performance.now() - t < 50) deferred.shift()();
    if (deferred.length) setTimeout(step, 0);
    else {
      window.areabenchChartsMs = performance.now();
      document.body.setAttribute('data-charts', '1');
    }
  }
  setTimeout(step, 0);
})();

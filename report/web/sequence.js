// A sequence's page: RD plots per error metric, per-frame errors, chunk
// shares, timings and rate-control accuracy. Every value a chart shows is a
// figure of the results file as data/report.js holds it (the test
// tests/report/test_report_browser.py compares them one by one).
'use strict';

// The charts, by name, for tests and the console.
window.famcCharts = {};

const METRICS = [
  { key: 'kg', title: 'KG error (%)', per: null },
  { key: 'da_vertex', title: 'Da vertex (RMSE / diag0)', per: null },
  { key: 'da_surface', title: 'Da surface (RMS distance / diag0)', per: null },
];

// The rate of a point on `axis`; for a point without a known frame-0 share
// the axes without frame 0 are null, and the page switches every curve to
// the figure with frame 0 (as compare does).
function rateOf(p, axis) { return p.rate[axis]; }

function withFrame0(axis) { return axis.endsWith('_with_frame0') ? axis : axis + '_with_frame0'; }

function tooltipHtml(ref) {
  const run = FAMC.data.runs[ref.run];
  const p = run.results.points[ref.index];
  const chunks = Object.entries(p.rate.bytes_by_chunk).filter(([, n]) => n > 0)
    .map(([k, n]) => `<tr><td>${esc(k)}</td><td class="num">${fmtBytes(n)}</td><td class="num">${(100 * n / p.rate.bytes).toFixed(1)} %</td></tr>`).join('');
  const t = p.timings;
  const stages = Object.entries(t.stages || {}).map(([k, s]) => `${esc(k)} ${fmt(s.median, 3)} s`).join(', ');
  const viewer = viewerOf(ref.run, ref.index);
  return `<div><b>${esc(curveOf(ref.run, p.label))}</b>${p.swept ? ' ' + esc(p.swept.key) + ' = ' + esc(fmt(p.swept.value)) : ''}</div>` +
    `<div class="desc"><code>${esc(p.descriptor)}</code></div>` +
    `<table><tr><td>rate</td><td class="num">${fmt(p.rate.kbps)} kbps</td><td class="num">${fmtBytes(p.rate.bytes)} in all</td></tr>` +
    `<tr><td>KG</td><td class="num">${fmt(p.distortion.kg)} %</td><td>Da vertex ${fmt(p.distortion.da_vertex)}${p.distortion.da_surface !== null ? ', surface ' + fmt(p.distortion.da_surface) : ''}</td></tr></table>` +
    `<b>Bytes by chunk</b><table>${chunks}</table>` +
    `<div><b>Timings</b> (median of ${t.repetitions}): encode ${fmt(t.encode_seconds.median, 3)} s, decode ${fmt(t.decode_seconds.median, 3)} s, metrics ${fmt(t.metrics_seconds.median, 3)} s</div>` +
    (stages ? `<div class="note">stages: ${stages}</div>` : '') +
    `<div class="note">${viewer ? 'click: open its 3D player' : 'no 3D player: famcbench report … --viewer \'' + esc(pointName(ref.run, p)) + '\''}</div>`;
}

function externalTooltip(context) {
  const el = document.getElementById('tooltip');
  const tt = context.tooltip;
  if (tt.opacity === 0 || !tt.dataPoints || !tt.dataPoints.length) { el.style.display = 'none'; return; }
  const dp = tt.dataPoints[0];
  const ref = dp.raw && dp.raw.ref;
  if (!ref) { el.style.display = 'none'; return; }
  el.innerHTML = tooltipHtml(ref);
  const box = context.chart.canvas.getBoundingClientRect();
  el.style.display = 'block';
  const x = box.left + tt.caretX + 14;
  const y = box.top + tt.caretY + 14;
  el.style.left = Math.min(x, window.innerWidth - el.offsetWidth - 8) + 'px';
  el.style.top = Math.min(y, window.innerHeight - el.offsetHeight - 8) + 'px';
}

function openViewerOnClick(evt, elements, chart) {
  if (!elements.length) return;
  const raw = chart.data.datasets[elements[0].datasetIndex].data[elements[0].index];
  const v = raw && raw.ref ? viewerOf(raw.ref.run, raw.ref.index) : null;
  if (v) window.location.href = 'viewer.html?v=' + encodeURIComponent(v.id);
}

// Points grouped into curves (config order), each sorted by x.
function curves(points, xOf, yOf) {
  const byCurve = new Map();
  for (const q of points) {
    const x = xOf(q), y = yOf(q);
    if (x === null || y === null || x === undefined || y === undefined || !(x > 0) || !(y > 0)) continue;
    if (!byCurve.has(q.curve)) byCurve.set(q.curve, { run: q.run, data: [] });
    byCurve.get(q.curve).data.push({ x, y, ref: { run: q.run, index: q.index } });
  }
  return [...byCurve.entries()].map(([curve, c]) => ({
    label: curve,
    data: c.data.sort((a, b) => a.x - b.x),
    showLine: true,
    borderColor: colorOf(curve),
    backgroundColor: colorOf(curve),
    borderDash: dashOf(c.run),
    borderWidth: 1.8,
    pointRadius: 3.5,
    pointHoverRadius: 6,
  }));
}

// Log-axis labels at 1, 2 and 5 of each decade, in short form (1e-6, not 0.000001).
function logTick(value) {
  const r = Math.round(value / Math.pow(10, Math.floor(Math.log10(value) + 1e-9)));
  return r === 1 || r === 2 || r === 5 ? fmt(value, 2) : '';
}

function makeChart(canvasId, name, datasets, xTitle, yTitle, opts = {}) {
  const old = window.famcCharts[name];
  if (old) old.destroy();
  const chart = new Chart(document.getElementById(canvasId), {
    type: 'scatter',
    data: { datasets },
    options: {
      responsive: true,
      maintainAspectRatio: false,
      animation: false,
      interaction: { mode: 'nearest', intersect: true },
      scales: {
        x: { type: opts.xLinear ? 'linear' : 'logarithmic', title: { display: true, text: xTitle },
          ticks: opts.xLinear ? {} : { callback: logTick, autoSkip: false, maxRotation: 0 } },
        y: { type: opts.yLinear ? 'linear' : 'logarithmic', title: { display: true, text: yTitle },
          ticks: opts.yLinear ? {} : { callback: logTick }, ...(opts.y || {}) },
      },
      plugins: {
        legend: { position: 'bottom', labels: { boxWidth: 14 } },
        tooltip: opts.plainTooltip ? {} : { enabled: false, external: externalTooltip },
        title: opts.title ? { display: true, text: opts.title } : { display: false },
      },
      onClick: opts.plainTooltip ? undefined : openViewerOnClick,
    },
  });
  window.famcCharts[name] = chart;
  return chart;
}

function drawRd(sequence, axis) {
  const all = pointsOf(sequence);
  const points = all.filter((q) => q.point.coder !== 'none');
  const unknown = points.some((q) => q.point.rate.frame0_known === false);
  const used = unknown ? withFrame0(axis) : axis;
  document.getElementById('rate-note').textContent = unknown && used !== axis
    ? `Every curve is on ${used}: the frame-0 share of some external coder is unknown.` : '';
  const none = all.filter((q) => q.point.coder === 'none');
  document.getElementById('none-note').textContent = none.length
    ? `The uncompressed reference (coder none) is left out of the error axes: ${none.map((q) => fmt(rateOf(q.point, used)) + ' ' + used).join(', ')}, error 0.` : '';
  const rd = document.getElementById('rd');
  rd.innerHTML = '';
  for (const m of METRICS) {
    if (!points.some((q) => q.point.distortion[m.key] !== null)) continue;
    const box = document.createElement('div');
    box.className = 'chartbox';
    box.innerHTML = `<canvas id="chart-rd-${m.key}"></canvas>`;
    rd.appendChild(box);
    makeChart('chart-rd-' + m.key, 'rd_' + m.key, curves(points, (q) => rateOf(q.point, used), (q) => q.point.distortion[m.key]),
      used, m.title, { title: `${sequence}: ${m.key} against ${used}` });
  }
  return used;
}

function drawPerFrame(sequence) {
  const sel = document.getElementById('frame-point');
  const q = pointsOf(sequence)[Number(sel.value)];
  if (!q) return;
  const seq = sequences().find((s) => s.name === sequence);
  const datasets = [{
    label: 'vertex RMSE / diag0', data: q.perFrame.per_frame_rmse.map((v, f) => ({ x: f, y: v / seq.diag0 })),
    showLine: true, pointRadius: 0, borderColor: colorOf(q.curve), borderWidth: 1.5,
  }];
  if (q.perFrame.per_frame_surface_rms) {
    datasets.push({ label: 'surface RMS / diag0', data: q.perFrame.per_frame_surface_rms.map((v, f) => ({ x: f, y: v / seq.diag0 })),
      showLine: true, pointRadius: 0, borderColor: colorOf(q.curve), borderDash: [5, 3], borderWidth: 1.5 });
  }
  makeChart('chart-per-frame', 'per_frame', datasets, 'frame', 'error / diag0', { xLinear: true, plainTooltip: true, title: q.point.descriptor });
}

function drawOthers(sequence, axis) {
  const points = pointsOf(sequence).filter((q) => q.point.coder !== 'none');
  const r = (q) => rateOf(q.point, axis);
  const side = (q) => {
    const b = q.point.rate.bytes_by_chunk;
    const s = SIDE_CHUNKS.reduce((a, k) => a + (b[k] || 0), 0);
    const total = q.point.rate.bytes - (q.point.rate.frame0_known === false ? 0 : b.frame0);
    return s > 0 ? 100 * s / total : null;
  };
  makeChart('chart-chunks', 'chunks', curves(points, r, side), axis, 'side information, % of the stream', { yLinear: true, y: { min: 0, max: 100 } });
  makeChart('chart-encode', 'encode', curves(points, r, (q) => q.point.timings.encode_seconds.median), axis, 'encode, s (median)');
  makeChart('chart-decode', 'decode', curves(points, r, (q) => q.point.timings.decode_seconds.median), axis, 'decode, s (median)');
  const targeted = points.filter((q) => q.point.swept && q.point.swept.key === 'target_kbps');
  document.getElementById('rate-control-section').style.display = targeted.length ? '' : 'none';
  if (targeted.length) {
    const ds = curves(targeted, (q) => q.point.swept.value, (q) => q.point.rate.kbps);
    const xs = targeted.map((q) => q.point.swept.value);
    ds.push({ label: 'reached = target', data: [{ x: Math.min(...xs), y: Math.min(...xs) }, { x: Math.max(...xs), y: Math.max(...xs) }],
      showLine: true, pointRadius: 0, borderColor: '#999', borderDash: [4, 4], borderWidth: 1 });
    makeChart('chart-rate-control', 'rate_control', ds, 'target_kbps', 'kbps reached (frame 0 excluded)');
  }
}

document.addEventListener('DOMContentLoaded', () => {
  if (!FAMC.data) { pageError('data/report.js did not load: the report folder is incomplete'); return; }
  const name = pageArg('s') || (sequences()[0] && sequences()[0].name);
  const seq = sequences().find((s) => s.name === name);
  navBar('seq:' + name);
  if (!seq) { pageError(`no sequence '${name}' in this report`); return; }
  document.title = 'famcbench report: ' + name;
  document.getElementById('title').textContent = name;
  document.getElementById('facts').textContent =
    `${seq.num_vertices} vertices, ${seq.num_triangles} triangles, ${seq.num_frames} frames at ${seq.fps} fps; diag0 ${fmt(seq.diag0)}; read from ${seq.source}`;
  const sel = document.getElementById('frame-point');
  pointsOf(name).forEach((q, k) => {
    const o = document.createElement('option');
    o.value = k;
    o.textContent = pointName(q.run, q.point);
    sel.appendChild(o);
  });
  const viewer = FAMC.data.viewers.find((v) => v.sequence === name);
  if (viewer) {
    const k = pointsOf(name).findIndex((q) => FAMC.data.runs[q.run].name === viewer.run && q.index === viewer.point);
    if (k >= 0) sel.value = k;
  }
  sel.addEventListener('change', () => drawPerFrame(name));
  const axisSel = document.getElementById('rate-axis');
  const redraw = () => { const used = drawRd(name, axisSel.value); drawOthers(name, used); };
  axisSel.addEventListener('change', redraw);
  redraw();
  drawPerFrame(name);
});

// famcbench report: what every page shares. The data comes from
// data/report.js (written by `famcbench report`), which calls
// famcReportLoaded(); a page opened from file:// may not fetch() files, so
// every data file is a script that calls a function of the page.
'use strict';

const FAMC = { data: null, nav: null };

function famcReportLoaded(data) { FAMC.data = data; }
// data/nav.js: the sequences' names and the players (what a player's page
// loads instead of the whole data/report.js).
function famcNavLoaded(nav) { FAMC.nav = nav; }

// Escapes text for HTML.
function esc(text) {
  return String(text).replace(/[&<>"']/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' }[c]));
}

// A page argument of the address (?s=chicken).
function pageArg(name) { return new URLSearchParams(window.location.search).get(name); }

// The curve name of a point: its label, "NAME/label" with several files.
function curveOf(runIndex, label) {
  return FAMC.data.runs.length > 1 ? FAMC.data.runs[runIndex].name + '/' + label : label;
}
function colorOf(curve) { return FAMC.data.colors[curve] || '#444444'; }
// Files after the first are drawn dashed (their namesakes share a colour).
function dashOf(runIndex) { return [[], [6, 3], [2, 2], [8, 3, 2, 3]][runIndex % 4]; }

// Every point of a sequence, as {run, index, curve, point, perFrame}.
function pointsOf(sequence) {
  const out = [];
  FAMC.data.runs.forEach((run, r) => {
    run.results.points.forEach((p, i) => {
      if (p.sequence === sequence) out.push({ run: r, index: i, curve: curveOf(r, p.label), point: p, perFrame: run.results.per_frame[i] });
    });
  });
  return out;
}

// The sequences of every file, in order of first appearance.
function sequences() {
  const seen = new Map();
  FAMC.data.runs.forEach((run) => run.results.sequences.forEach((s) => { if (!seen.has(s.name)) seen.set(s.name, s); }));
  return [...seen.values()];
}

// The player of a point, or null.
function viewerOf(runIndex, pointIndex) {
  return FAMC.data.viewers.find((v) => FAMC.data.runs[runIndex].name === v.run && v.point === pointIndex) || null;
}

// The point's name as --viewer takes it: SEQ/CURVE[:key=value].
function pointName(runIndex, p) {
  let name = p.sequence + '/' + curveOf(runIndex, p.label);
  if (p.swept) name += ':' + p.swept.key + '=' + p.swept.value;
  return name;
}

// The side-information chunks of the FAMC motion model (docs/metrics.md).
const SIDE_CHUNKS = ['global_motion', 'partition', 'affine', 'weights'];

function fmt(x, digits = 4) {
  if (x === null || x === undefined || Number.isNaN(x)) return 'n/a';
  if (x === 0) return '0';
  const a = Math.abs(x);
  if (a >= 1e5 || a < 1e-3) return x.toExponential(digits - 1);
  return Number(x.toPrecision(digits)).toString();
}
function fmtBytes(n) { return n.toLocaleString('en-US') + ' B'; }

// The navigation bar of every page (from data/report.js, or data/nav.js).
function navBar(here) {
  const names = FAMC.data ? sequences().map((s) => s.name) : FAMC.nav.sequences;
  const viewers = FAMC.data ? FAMC.data.viewers : FAMC.nav.viewers;
  const parts = ['<span class="brand">famcbench report</span>', `<a href="index.html" class="${here === 'index' ? 'here' : ''}">Index</a>`];
  for (const name of names) {
    parts.push(`<a href="sequence.html?s=${encodeURIComponent(name)}" class="${here === 'seq:' + name ? 'here' : ''}">${esc(name)}</a>`);
  }
  if (viewers.length) parts.push(`<span class="note">${viewers.length} 3D player(s): see the index</span>`);
  const h = document.createElement('header');
  h.className = 'top';
  h.innerHTML = parts.join('');
  document.body.prepend(h);
}

// Loads a data script (viewers/*.js) and resolves once it ran.
function loadScript(src) {
  return new Promise((resolve, reject) => {
    const s = document.createElement('script');
    s.src = src;
    s.onload = () => resolve();
    s.onerror = () => reject(new Error(src + ': cannot be loaded (is the report folder complete?)'));
    document.head.appendChild(s);
  });
}

// Shows an error on the page (and in the console, where tests look).
function pageError(message) {
  console.error(message);
  const p = document.createElement('p');
  p.className = 'error';
  p.textContent = message;
  (document.querySelector('main') || document.body).prepend(p);
}

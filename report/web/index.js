// The index: provenance, sequences, coders (full descriptors) and the
// BD-rate tables that `famcbench compare` computes.
'use strict';

function provenanceTable(run) {
  const p = run.results.provenance;
  const m = p.machine || {};
  const v = p.versions || {};
  const rows = [
    ['results file', `<code>${esc(run.path)}</code>`],
    ['config', `<code>${esc(p.config_path)}</code> (sha256 <code>${esc(p.config_sha256)}</code>)`],
    ['git commit', `<code>${esc(p.git_commit)}</code>${p.git_dirty ? ' <span class="error">(uncommitted changes)</span>' : ''}`],
    ['date', esc(p.date)],
    ['build', `${esc(p.build_type)}, ${esc(p.compiler)}, <code>${esc(p.flags)}</code>`],
    ['machine', `${esc(m.cpu_model || 'unknown')}, ${m.logical_cores || '?'} cores, ${m.memory_total_bytes ? (m.memory_total_bytes / 2 ** 30).toFixed(1) + ' GiB' : '?'}, ${esc(m.os || '')} ${esc(m.kernel || '')}`],
    ['threads per point', esc(p.threads)],
    ['shard', esc(p.shard)],
    ['versions', Object.entries(v).map(([k, x]) => `${esc(k)} ${esc(x)}`).join(', ')],
  ];
  return '<table>' + rows.map(([k, x]) => `<tr><th>${k}</th><td>${x}</td></tr>`).join('') + '</table>';
}

function sequencesTable() {
  const rows = sequences().map((s) => {
    const n = pointsOf(s.name).length;
    return `<tr><td><a href="sequence.html?s=${encodeURIComponent(s.name)}">${esc(s.name)}</a></td>` +
      `<td class="num">${s.num_vertices}</td><td class="num">${s.num_frames}</td><td class="num">${s.num_triangles}</td>` +
      `<td class="num">${fmt(s.fps)}</td><td class="num">${fmt(s.diag0)}</td><td class="num">${n}</td>` +
      `<td><code>${esc(s.source)}</code></td><td class="desc">${esc(s.input_sha256)}</td></tr>`;
  });
  return '<table><tr><th>sequence</th><th>V</th><th>F</th><th>triangles</th><th>fps</th><th>diag0</th><th>points</th><th>read from</th><th>input sha256</th></tr>' +
    rows.join('') + '</table>';
}

// Every curve: colour, coder, its descriptor without the swept parameter,
// the swept values.
function codersTable() {
  const curves = new Map();
  FAMC.data.runs.forEach((run, r) => run.results.points.forEach((p) => {
    const c = curveOf(r, p.label);
    if (!curves.has(c)) curves.set(c, { run: r, coder: p.coder, descriptors: new Set(), key: p.swept ? p.swept.key : null, values: new Set(), n: 0 });
    const e = curves.get(c);
    e.n += 1;
    let d = p.descriptor;
    if (p.swept) {
      d = d.replace(new RegExp('([:,])' + p.swept.key.replace(/[.*+?^${}()|[\]\\]/g, '\\$&') + '=[^,]*'), '$1' + p.swept.key + '=*');
      e.values.add(p.swept.value);
    }
    e.descriptors.add(d);
  }));
  const rows = [...curves.entries()].map(([c, e]) =>
    `<tr><td><span class="swatch" style="background:${colorOf(c)}"></span>${esc(c)}</td><td>${esc(e.coder)}</td>` +
    `<td class="desc">${[...e.descriptors].map(esc).join('<br>')}</td>` +
    `<td>${e.key ? esc(e.key) + ' = ' + [...e.values].map((x) => esc(fmt(x))).join(', ') : '(no ladder)'}</td><td class="num">${e.n}</td></tr>`);
  return '<table><tr><th>curve</th><th>coder</th><th>descriptor (* = the swept parameter)</th><th>ladder</th><th>points</th></tr>' + rows.join('') + '</table>';
}

// One `compare` table (ToJson(CompareReport)).
function bdTable(t) {
  if (t.unavailable) return `<p class="note">Not computed: ${esc(t.unavailable)}</p>`;
  const seqs = t.sequences.map((s) => s.sequence);
  const curves = t.curves.map((c) => c.label);
  const cell = (x) => {
    if (!x) return '<td class="na">-</td>';
    if (x.unavailable) return `<td class="na" title="${esc(x.reason || '')}">n/a (${esc(x.unavailable)})</td>`;
    const ov = x.overlap_fraction !== undefined && x.overlap_fraction !== null ? ` (${Math.round(100 * x.overlap_fraction)} %)` : '';
    return `<td class="num">${x.bd_rate_percent >= 0 ? '+' : '\u2212'}${Math.abs(x.bd_rate_percent).toFixed(1)} %${ov}</td>`;
  };
  let html = `<table><tr><th>curve</th><th>against</th>${seqs.map((s) => `<th>${esc(s)}</th>`).join('')}<th>average</th></tr>`;
  curves.forEach((c, k) => {
    html += `<tr><td><span class="swatch" style="background:${colorOf(c)}"></span>${esc(c)}</td><td>${esc(t.curves[k].anchor)}</td>`;
    for (const s of t.sequences) html += cell(s.results.find((x) => x.label === c));
    const avg = t.averages.find((a) => a.label === c);
    html += avg && !avg.unavailable ? `<td class="num">${avg.bd_rate_percent >= 0 ? '+' : '\u2212'}${Math.abs(avg.bd_rate_percent).toFixed(1)} %</td>` : '<td class="na">n/a</td>';
    html += '</tr>';
  });
  html += '</table>';
  html += `<p class="note">BD-rate (${esc(t.method)}) of ${esc(t.metric)} against ${esc(t.rate)}${t.rate_note ? ' (' + esc(t.rate_note) + ')' : ''}; negative = fewer bits for the same error; in brackets the overlap of the two curves' quality ranges.</p>`;
  return html;
}

function bdSection() {
  let html = '';
  const labels = { kg: 'KG error', da_vertex: 'Da (vertex)', da_surface: 'Da (surface)' };
  for (const b of FAMC.data.bdrate) {
    for (const [metric, t] of Object.entries(b.tables)) {
      if (t.unavailable && metric === 'da_surface') continue;
      html += `<h3>${esc(labels[metric])}${FAMC.data.runs.length > 1 ? ' — ' + esc(b.run) : ''}, against the anchor ${esc(t.anchor || '')}</h3>` + bdTable(t);
    }
  }
  if (FAMC.data.against) {
    for (const [metric, t] of Object.entries(FAMC.data.against)) {
      if (t.unavailable && metric === 'da_surface') continue;
      html += `<h3>${esc(labels[metric])}: every curve against its namesake in ${esc(t.against || FAMC.data.runs[0].name)}</h3>` + bdTable(t);
    }
  }
  return html;
}

function viewersList() {
  if (!FAMC.data.viewers.length) return '<p class="note">No 3D players in this report (famcbench report … --viewer SEQ/LABEL:key=value adds one).</p>';
  return '<ul>' + FAMC.data.viewers.map((v) => `<li><a href="viewer.html?v=${encodeURIComponent(v.id)}">${esc(v.name)}</a>${v.default ? ' <span class="note">(default)</span>' : ''}</li>`).join('') + '</ul>';
}

function failedList() {
  const items = [];
  FAMC.data.runs.forEach((run, r) => (run.results.failed_points || []).forEach((f) =>
    items.push(`<li><code>${esc(f.sequence)}/${esc(curveOf(r, f.label))}</code> ${esc(f.descriptor)}: ${esc(f.message)}</li>`)));
  return items.length ? `<h2>Failed points (in no plot or table)</h2><ul>${items.join('')}</ul>` : '';
}

document.addEventListener('DOMContentLoaded', () => {
  if (!FAMC.data) { pageError('data/report.js did not load: the report folder is incomplete'); return; }
  navBar('index');
  const main = document.getElementById('main');
  const runs = FAMC.data.runs;
  let html = `<h1>${esc(runs.map((r) => r.results.config.name).join(' + '))}</h1>`;
  if (runs[0].results.config.description) html += `<p>${esc(runs[0].results.config.description)}</p>`;
  html += '<h2>Sequences</h2>' + sequencesTable();
  html += '<h2>Coders</h2>' + codersTable();
  html += '<h2>3D players</h2>' + viewersList();
  html += '<h2>BD-rate</h2>' + bdSection();
  html += failedList();
  html += '<h2>Provenance</h2>' + runs.map((r) => (runs.length > 1 ? `<h3>${esc(r.name)}</h3>` : '') + provenanceTable(r)).join('');
  main.innerHTML = html;
});

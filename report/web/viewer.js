// The 3D player: the original animation and the decoder's real output of
// one point (viewers/vN.js, written by `famcbench report` after running the
// point again and checking its figures against the results file), the same
// camera for both, play / pause / frame slider / speed, orbit controls and
// a per-vertex error heat map on the decoded mesh.
'use strict';

let ORIGINAL = null;
let DECODED = null;
function famcOriginalLoaded(d) { ORIGINAL = d; }
function famcViewerLoaded(d) { DECODED = d; }

// The heat map's colour scale (viridis, 5 stops, linear in between):
// error / scale_max in [0, 1]; larger errors take the top colour.
const STOPS = [
  [0.0, [0x44, 0x01, 0x54]],
  [0.25, [0x3b, 0x52, 0x8b]],
  [0.5, [0x21, 0x91, 0x8c]],
  [0.75, [0x5e, 0xc9, 0x62]],
  [1.0, [0xfd, 0xe7, 0x25]],
];
function heatColor(t, out, o) {
  const u = Math.min(1, Math.max(0, t));
  let k = 0;
  while (k < STOPS.length - 2 && u > STOPS[k + 1][0]) k++;
  const [t0, c0] = STOPS[k];
  const [t1, c1] = STOPS[k + 1];
  const w = (u - t0) / (t1 - t0);
  for (let j = 0; j < 3; j++) out[o + j] = (c0[j] + w * (c1[j] - c0[j])) / 255;
}

// The bytes of a data array: base64 strings of whole 3-byte groups (the
// report splits long arrays: short string literals parse faster), each
// decoded into its place.
function bytesOf(chunks) {
  const parts = chunks.map((c) => (Uint8Array.fromBase64 ? Uint8Array.fromBase64(c) : legacyBase64(c)));
  const out = new Uint8Array(parts.reduce((n, p) => n + p.length, 0));
  let at = 0;
  for (const p of parts) {
    out.set(p, at);
    at += p.length;
  }
  return out;
}

// base64 without Uint8Array.fromBase64 (browsers before 2025).
function legacyBase64(b64) {
  const s = atob(b64);
  const out = new Uint8Array(s.length);
  for (let i = 0; i < s.length; i++) out[i] = s.charCodeAt(i);
  return out;
}

// The bytes of a zlib-compressed data array (base64 chunks; DecompressionStream "deflate").
async function inflate(b64) {
  const ds = new DecompressionStream('deflate');
  const writer = ds.writable.getWriter();
  writer.write(bytesOf(b64));
  writer.close();
  return new Uint8Array(await new Response(ds.readable).arrayBuffer());
}

// Adds frame f of a position array as the report wrote it
// (bench/runner/report.cc EncodePositions) to `base`, into `out` (which may
// be `base`): per frame, 8-, 16- or 24-bit integers q (enc.bits[f]) at `at` of
// `q` on the grid (min, step) of the difference, with the report's own
// double-precision operations: base + (min + q * step). Returns where the
// next frame's integers start.
function addFrame(out, base, enc, f, q, at, n) {
  const m = enc.min[f], s = enc.step[f];
  if (enc.bits[f] === 8) {
    for (let i = 0; i < n; i += 3, at += 3) {
      out[i] = base[i] + (m[0] + q[at] * s[0]);
      out[i + 1] = base[i + 1] + (m[1] + q[at + 1] * s[1]);
      out[i + 2] = base[i + 2] + (m[2] + q[at + 2] * s[2]);
    }
  } else if (enc.bits[f] === 16) {
    for (let i = 0; i < n; i++, at += 2) out[i] = base[i] + (m[i % 3] + (q[at] | (q[at + 1] << 8)) * s[i % 3]);
  } else {
    for (let i = 0; i < n; i++, at += 3) out[i] = base[i] + (m[i % 3] + (q[at] | (q[at + 1] << 8) | (q[at + 2] << 16)) * s[i % 3]);
  }
  return at;
}

// Both animations as the page shows them, in one pass over the frames: the
// original ("from-previous-frame": frame 0 exact in float64, then each
// frame from the one before) and the decoded ("from-original": each frame
// from the original's same frame), kept in double precision one frame at a
// time (closed loop, as the report computed them) and stored as float32
// relative to the original's first vertex (float32 keeps the detail of a
// mesh far from the origin). Also each frame's centroid of the original,
// and the largest |x - centroid| and distance to it over all frames.
async function animationsOf(origEnc, decEnc, V, F) {
  const n = 3 * V;
  const qo = bytesOf(origEnc.data), qd = bytesOf(decEnc.data);
  const o64 = new Float64Array((await inflate(origEnc.frame0)).buffer).slice(0, n);
  const d64 = new Float64Array(n);
  const orig = new Float32Array(F * n), dec = new Float32Array(F * n);
  const centre = [o64[0], o64[1], o64[2]];
  const centroids = [];
  let ao = 0, ad = 0, extent = 0, radius = 0;
  for (let f = 0; f < F; f++) {
    if (f > 0) ao = addFrame(o64, o64, origEnc, f, qo, ao, n);
    ad = addFrame(d64, o64, decEnc, f, qd, ad, n);
    const o = f * n;
    let cx = 0, cy = 0, cz = 0;
    for (let i = 0; i < n; i += 3) {
      const x = o64[i] - centre[0], y = o64[i + 1] - centre[1], z = o64[i + 2] - centre[2];
      orig[o + i] = x;
      orig[o + i + 1] = y;
      orig[o + i + 2] = z;
      dec[o + i] = d64[i] - centre[0];
      dec[o + i + 1] = d64[i + 1] - centre[1];
      dec[o + i + 2] = d64[i + 2] - centre[2];
      cx += x;
      cy += y;
      cz += z;
    }
    const c = [cx / V, cy / V, cz / V];
    centroids.push(c);
    for (let i = 0; i < n; i += 3) {
      const dx = orig[o + i] - c[0], dy = orig[o + i + 1] - c[1], dz = orig[o + i + 2] - c[2];
      extent = Math.max(extent, Math.abs(dx));
      radius = Math.max(radius, Math.sqrt(dx * dx + dy * dy + dz * dz));
    }
  }
  return { orig, dec, centroids, extent, radius };
}

const state = {
  F: 0, V: 0, fps: 25, frame: 0, playing: true, speed: 1, t0: 0, f0: 0,
  orig: null, dec: null, err: null, scaleMax: 1, centroids: null, offset: 0,
  meshes: {}, renderer: null, scene: null, camera: null, controls: null,
  framesShown: 0, renders: 0, curve: null,
};

// The error level of vertex v at frame f on the colour scale, 0..1 (the
// report sends 255 levels of [0, scale_max]; 1 = scale_max and above).
function errorLevel(f, v) { return state.err[f * state.V + v] / 255; }

function showFrame(f) {
  const { V } = state;
  state.frame = f;
  const follow = document.getElementById('follow').checked;
  const c = follow ? state.centroids[f] : [0, 0, 0];
  const side = document.getElementById('layout').value === 'side';
  for (const [which, pos] of [['orig', state.orig], ['dec', state.dec]]) {
    const mesh = state.meshes[which];
    const attr = mesh.geometry.attributes.position;
    attr.array.set(pos.subarray(f * V * 3, (f + 1) * V * 3));
    attr.needsUpdate = true;
    mesh.geometry.computeVertexNormals();
    mesh.position.set(-c[0] + (side ? (which === 'orig' ? -state.offset : state.offset) : 0), -c[1], -c[2]);
  }
  const heat = document.getElementById('heat').checked;
  const col = state.meshes.dec.geometry.attributes.color;
  for (let v = 0; v < V; v++) {
    if (heat) heatColor(errorLevel(f, v), col.array, 3 * v);
    else { col.array[3 * v] = 0.75; col.array[3 * v + 1] = 0.75; col.array[3 * v + 2] = 0.78; }
  }
  col.needsUpdate = true;
  document.getElementById('frame').value = f;
  document.getElementById('frame-text').textContent = `${f + 1} / ${state.F}`;
  document.getElementById('cur-frame').textContent = f + 1;
  document.getElementById('cur-mean').textContent = fmt(DECODED.error.frame_mean[f]);
  document.getElementById('cur-max').textContent = fmt(DECODED.error.frame_max[f]);
  if (state.curve && document.getElementById('show-curve').checked) {
    const marker = state.curve.data.datasets[1];
    marker.data = [{ x: f, y: marker.yMin }, { x: f, y: marker.yMax }];
    state.curve.update('none');
  }
  state.framesShown++;
  state.dirty = true;
}

function render() {
  state.controls.update();
  state.renderer.render(state.scene, state.camera);
  state.renders++;
}

// Each display frame: the animation's frame from the clock (so playback
// keeps the animation's fps whatever the display's rate), and a render only
// when something changed (software WebGL spends its time there).
function tick(now) {
  if (state.playing) {
    const ahead = Math.max(0, Math.floor((now - state.t0) / 1000 * state.fps * state.speed));
    const f = (state.f0 + ahead) % state.F;
    if (f !== state.frame) showFrame(f);
  }
  if (state.dirty) {
    state.dirty = false;
    render();
  }
  requestAnimationFrame(tick);
}

function setPlaying(on) {
  state.playing = on;
  state.t0 = performance.now();
  state.f0 = state.frame;
  document.getElementById('play').textContent = on ? 'Pause' : 'Play';
}

function makeMaterial(which) {
  const shading = document.getElementById('shading').checked;
  const opts = which === 'dec' ? { vertexColors: THREE.VertexColors, side: THREE.DoubleSide } : { color: 0xbfc4cc, side: THREE.DoubleSide };
  if (which === 'orig' && document.getElementById('layout').value === 'overlay') {
    Object.assign(opts, { wireframe: true, color: 0x333333, transparent: true, opacity: 0.35 });
  }
  return shading ? new THREE.MeshLambertMaterial(opts) : new THREE.MeshBasicMaterial(opts);
}

function refreshMaterials() {
  for (const which of ['orig', 'dec']) {
    state.meshes[which].material.dispose();
    state.meshes[which].material = makeMaterial(which);
  }
  const side = document.getElementById('layout').value === 'side';
  document.getElementById('label-left').textContent = side ? 'original' : 'decoded (original as wireframe)';
  document.getElementById('label-left').style.left = '8px';
  document.getElementById('label-right').textContent = side ? 'decoded' : '';
  document.getElementById('label-right').style.right = '8px';
  document.getElementById('label-right').style.display = side ? '' : 'none';
  showFrame(state.frame);
}

function buildCurve(perFrame, diag0) {
  const ys = perFrame.map((v) => v / diag0);
  const yMin = Math.min(...ys.filter((y) => y > 0), 1e-12), yMax = Math.max(...ys, 1e-12);
  state.curve = new Chart(document.getElementById('chart-frame-error'), {
    type: 'scatter',
    data: { datasets: [
      { label: 'vertex RMSE / diag0', data: ys.map((y, f) => ({ x: f, y })), showLine: true, pointRadius: 0, borderColor: DECODED.color, borderWidth: 1.5 },
      { label: 'current frame', data: [], showLine: true, pointRadius: 0, borderColor: '#d62728', borderWidth: 1.5, yMin, yMax },
    ] },
    options: { responsive: true, maintainAspectRatio: false, animation: false,
      scales: { x: { type: 'linear', title: { display: true, text: 'frame' } }, y: { type: 'logarithmic', title: { display: true, text: 'error / diag0' } } },
      plugins: { legend: { position: 'bottom' } } },
  });
}

function factsTable(point) {
  const r = point.rate, d = point.distortion;
  const rows = [
    ['curve', `<span class="swatch" style="background:${DECODED.color}"></span>${esc(DECODED.label)}`],
    ['descriptor', `<code>${esc(point.descriptor)}</code>`],
    ['rate', `${fmt(r.kbps)} kbps (frame 0 excluded), ${fmtBytes(r.bytes)} in all`],
    ['KG', fmt(d.kg) + ' %'],
    ['Da vertex', fmt(d.da_vertex)],
    ['RMSE', fmt(d.rmse) + ' (input units)'],
    ['max error', fmt(d.max_err) + ' (input units)'],
  ];
  return rows.map(([k, v]) => `<tr><th>${k}</th><td>${v}</td></tr>`).join('');
}

function precisionNote() {
  const say = (what, e, from) => `${what}: 8-, 16- or 24-bit integers per coordinate, on each frame's grid over its difference to ${from} (closed loop); ` +
    `RMS rounding error at most ${fmt(e.rms_error)} input units, ${fmt(100 * e.rms_error / DECODED.rmse, 2)} % of the point's RMSE ${fmt(DECODED.rmse)}` +
    (e.rms_error < 0.1 * DECODED.rmse ? '' : ' (NOT below a tenth of it: the coder is nearly lossless here)');
  return `${say('Original', ORIGINAL.positions, 'the previous frame')}, frame 0 exact (float64). ${say('Decoded', DECODED.decoded, 'the original as shown')}. ` +
    'The decoded positions are the decoder\'s output from the stream\'s bytes: famcbench report ran the point again, and its bytes and errors equal the results file\'s. ' +
    `Heat map: ${DECODED.error.definition}, computed from full-precision positions, sent as 255 levels of the colour scale.`;
}

// Load stages, ms since the page's start (famcViewer.marks).
function mark(name) { window.famcViewer.marks.push([name, performance.now()]); }

async function start() {
  mark('start');
  if (!FAMC.nav) throw new Error('data/nav.js did not load: the report folder is incomplete');
  const id = pageArg('v');
  const entry = FAMC.nav.viewers.find((v) => v.id === id);
  navBar('viewer');
  if (!entry) throw new Error(`no player '${id}' in this report (players: ${FAMC.nav.viewers.map((v) => v.id + ' = ' + v.name).join(', ') || 'none'})`);
  document.title = 'famcbench report: ' + entry.name;
  document.getElementById('title').textContent = entry.name;
  await Promise.all([loadScript(entry.original), loadScript(entry.file)]);
  mark('scripts');
  const point = DECODED.point_json;
  const perFrame = DECODED.per_frame_rmse;
  const F = ORIGINAL.frames, V = ORIGINAL.vertices;
  Object.assign(state, { F, V, fps: DECODED.fps });
  document.getElementById('subtitle').textContent = `${ORIGINAL.sequence}: ${V} vertices, ${ORIGINAL.triangles_count} triangles, ${F} frames at ${DECODED.fps} fps`;

  const anim = await animationsOf(ORIGINAL.positions, DECODED.decoded, V, F);
  mark('positions');
  Object.assign(state, { orig: anim.orig, dec: anim.dec, centroids: anim.centroids });
  const extent = anim.extent, radius = anim.radius;
  state.err = await inflate(DECODED.error.data);
  state.scaleMax = DECODED.error.scale_max;
  state.offset = extent * 1.1;
  mark('errors');

  const stage = document.getElementById('stage');
  const renderer = new THREE.WebGLRenderer({ antialias: false });
  renderer.setPixelRatio(1);
  renderer.setSize(stage.clientWidth, stage.clientHeight);
  stage.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xeef0f3);
  scene.add(new THREE.AmbientLight(0xffffff, 0.55));
  const light = new THREE.DirectionalLight(0xffffff, 0.6);
  light.position.set(1, 2, 3);
  scene.add(light);
  const camera = new THREE.PerspectiveCamera(35, stage.clientWidth / stage.clientHeight, radius / 100, radius * 100);
  camera.position.set(0, radius * 0.6, radius * 5.2);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.set(0, 0, 0);
  controls.addEventListener('change', () => { state.dirty = true; });
  Object.assign(state, { renderer, scene, camera, controls });

  const tri = await inflate(ORIGINAL.triangles);
  const index = new Uint32Array(tri.buffer, 0, tri.length / 4);
  for (const which of ['orig', 'dec']) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(V * 3), 3));
    if (which === 'dec') g.setAttribute('color', new THREE.BufferAttribute(new Float32Array(V * 3), 3));
    g.setIndex(new THREE.BufferAttribute(index, 1));
    const mesh = new THREE.Mesh(g, new THREE.MeshBasicMaterial());
    mesh.frustumCulled = false;
    scene.add(mesh);
    state.meshes[which] = mesh;
  }

  // The colour scale and what the page shows.
  document.getElementById('scale').style.background = 'linear-gradient(to right, ' +
    STOPS.map(([t, c]) => `rgb(${c.join(',')}) ${100 * t}%`).join(', ') + ')';
  document.getElementById('scale-max').textContent = fmt(state.scaleMax) + ' ‰ of diag0';
  document.getElementById('scale-note').textContent =
    `Per-vertex error |a − a'| / diag0 in per mille (‰) of the original frame 0's bounding-box diagonal (${fmt(ORIGINAL.diag0)}). ` +
    `The scale runs from 0 to the 99th percentile over every vertex and frame, ${fmt(DECODED.error.p99)} ‰; the largest error, ${fmt(DECODED.error.max)} ‰, and every error above the 99th percentile take the top colour.`;
  document.getElementById('facts').innerHTML = factsTable(point);
  document.getElementById('precision').textContent = precisionNote();
  mark('page');

  const slider = document.getElementById('frame');
  slider.max = F - 1;
  slider.addEventListener('input', () => { setPlaying(false); showFrame(Number(slider.value)); });
  document.getElementById('play').addEventListener('click', () => setPlaying(!state.playing));
  document.getElementById('speed').addEventListener('change', (e) => { state.speed = Number(e.target.value); setPlaying(state.playing); });
  for (const id2 of ['layout', 'shading']) document.getElementById(id2).addEventListener('change', refreshMaterials);
  for (const id2 of ['heat', 'follow']) document.getElementById(id2).addEventListener('change', () => showFrame(state.frame));
  // Chart.js is loaded with the curve, not before: a player opens faster.
  document.getElementById('show-curve').addEventListener('change', async (e) => {
    document.getElementById('curve-box').style.display = e.target.checked ? '' : 'none';
    if (e.target.checked && !state.curve) {
      if (!window.Chart) await loadScript('lib/chart.min.js');
      buildCurve(perFrame, ORIGINAL.diag0);
    }
    showFrame(state.frame);
  });
  window.addEventListener('keydown', (e) => {
    if (e.target.tagName === 'INPUT' || e.target.tagName === 'SELECT') return;
    if (e.key === ' ') { setPlaying(!state.playing); e.preventDefault(); }
    if (e.key === 'ArrowRight' || e.key === 'ArrowLeft') {
      setPlaying(false);
      showFrame((state.frame + (e.key === 'ArrowRight' ? 1 : F - 1)) % F);
    }
  });
  new ResizeObserver(() => {
    renderer.setSize(stage.clientWidth, stage.clientHeight);
    camera.aspect = stage.clientWidth / stage.clientHeight;
    camera.updateProjectionMatrix();
    state.dirty = true;
  }).observe(stage);

  refreshMaterials();
  setPlaying(true);
  render();
  window.famcViewer.loadMs = performance.now();
  window.famcViewer.ready = true;
  requestAnimationFrame(tick);
}

// What tests (and a console) use: the state, a frame setter, the colour and
// error of a vertex, and where a vertex is on the canvas.
window.famcViewer = {
  ready: false,
  loadMs: null,
  marks: [],
  stops: STOPS,
  frames: () => state.F,
  fps: () => state.fps,
  frame: () => state.frame,
  framesShown: () => state.framesShown,
  renders: () => state.renders,
  scaleMax: () => state.scaleMax,
  setPlaying,
  setFrame: (f) => { setPlaying(false); showFrame(f); render(); },
  errorLevel: (v) => errorLevel(state.frame, v),
  // The per-frame error curve as drawn ([frame, value] pairs), once shown.
  curveData: () => (state.curve ? state.curve.data.datasets[0].data.map((p) => [p.x, p.y]) : null),
  curveMarker: () => (state.curve ? state.curve.data.datasets[1].data.map((p) => p.x) : null),
  vertexColor: (v) => Array.from(state.meshes.dec.geometry.attributes.color.array.slice(3 * v, 3 * v + 3)),
  // Renders and reads the canvas at once (the drawing buffer is not kept
  // after compositing): how many pixels differ from the background, and a
  // digest of them all.
  readCanvas: () => {
    render();
    const gl = state.renderer.getContext();
    const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    const px = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    const bg = [0xee, 0xf0, 0xf3];
    let painted = 0, digest = 0;
    for (let i = 0; i < px.length; i += 4) {
      if (Math.abs(px[i] - bg[0]) + Math.abs(px[i + 1] - bg[1]) + Math.abs(px[i + 2] - bg[2]) > 6) painted++;
      digest = (digest * 31 + px[i] * 65536 + px[i + 1] * 256 + px[i + 2]) >>> 0;
    }
    return { width: w, height: h, painted, digest };
  },
  // The RGB (0..255) at CSS pixel (x, y) from the canvas's top-left, rendered now.
  pixelAt: (x, y) => {
    render();
    const gl = state.renderer.getContext();
    const px = new Uint8Array(4);
    gl.readPixels(Math.round(x), gl.drawingBufferHeight - 1 - Math.round(y), 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
    return [px[0], px[1], px[2]];
  },
  // CSS pixels from the canvas's top-left, and NDC depth, of vertex v of the decoded mesh.
  projectVertex: (v) => {
    const m = state.meshes.dec;
    m.updateMatrixWorld();
    const a = m.geometry.attributes.position.array;
    const p = new THREE.Vector3(a[3 * v], a[3 * v + 1], a[3 * v + 2]).applyMatrix4(m.matrixWorld).project(state.camera);
    const c = state.renderer.domElement;
    return { x: (p.x + 1) / 2 * c.clientWidth, y: (1 - p.y) / 2 * c.clientHeight, z: p.z };
  },
};

document.addEventListener('DOMContentLoaded', () => { start().catch((e) => pageError(e.message)); });

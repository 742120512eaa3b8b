// The console page: loads the served folder's missions (or world), shows every layer, colours
// the ITMs by any per-face attribute, answers a click on a cell with the planner's own cost
// terms (from the backend), follows a live mission, and on a world takes the operator's goal.
import * as THREE from 'three';
import { getJson, postJson, getMesh, decodeMesh } from './api.js';
import { ramp, valueRange, drawLegend, NO_VALUE, LABELS } from './colours.js';
import { View } from './scene.js';

const $ = (id) => document.getElementById(id);
const LAYERS = [
  ['itms', 'ITMs (one per leg)', true],
  ['terrain', 'true terrain (faded)', true],
  ['world', 'world mesh (true surface)', true],
  ['dem', 'global DEM', false],
  ['global_path', 'global path', true],
  ['local_plans', 'local plans', true],
  ['splines', 'splines', true],
  ['true_track', 'true track', true],
  ['odometry_track', 'odometry track', true],
  ['scan_origins', 'scan origins', true],
  ['waypoints', 'way-points', true],
  ['start_goal', 'start and goal', true],
  ['scan', 'the selected leg\'s scan', true],
  ['filtered', 'its filtered-out triangles', false],
];
const REMOVED_BY = { 1: [0.85, 0.1, 0.1], 2: [1.0, 0.6, 0.0], 3: [0.6, 0.2, 0.8] };
const COLOURS = { global_path: 0x1b9e3e, local_plans: 0x2f6fff, splines: 0x00b7d4, true_track: 0xd62728, odometry_track: 0x111111 };

const state = {
  folder: null, origin: new THREE.Vector3(), mission: null, legs: [], meshes: [], colour: 'slope_deg', selectedLeg: -1,
  mode: 'none', start: null, goal: null, plan: null, errors: [], loaded: false, lastCell: null, polling: null, loadedAt: 0,
};
const view = new View($('view'));
const groups = {};
for (const [name] of LAYERS) {
  groups[name] = new THREE.Group();
  groups[name].name = name;
  view.scene.add(groups[name]);
}
const highlight = new THREE.Group();
view.scene.add(highlight);

function status(text, error) {
  $('status').textContent = text;
  $('status').className = error ? 'error' : '';
  if (error) state.errors.push(text);
}

// ---- geometry helpers ------------------------------------------------------------------
const local = (p) => new THREE.Vector3(p[0] - state.origin.x, p[1] - state.origin.y, (Number.isFinite(p[2]) ? p[2] : 0) - state.origin.z);

function clear(group) {
  for (const o of [...group.children]) {
    group.remove(o);
    o.geometry?.dispose();
    if (o.material && !o.material.shared) o.material.dispose?.();
  }
}

function polyline(points, colour, lift = 0.08) {
  const pos = new Float32Array(points.length * 3);
  points.forEach((p, i) => { const v = local(p); pos.set([v.x, v.y, v.z + lift], 3 * i); });
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  const line = new THREE.Line(g, new THREE.LineBasicMaterial({ color: colour, depthTest: false, transparent: true }));
  line.renderOrder = 10;
  return line;
}

const sphere = new THREE.SphereGeometry(1, 12, 8);
function marker(p, colour, radius) {
  const m = new THREE.Mesh(sphere, new THREE.MeshBasicMaterial({ color: colour, depthTest: false }));
  m.geometry.shared = true;
  m.position.copy(local(p));
  m.position.z += radius;
  m.scale.setScalar(radius);
  m.renderOrder = 11;
  return m;
}

/// Large meshes (the world's 1.4 M triangles) stay indexed, each vertex coloured by the mean of
/// its faces' values: a third of the vertices to shade per frame.
const INDEXED_ABOVE = 400000;

/// One face per triangle (non-indexed), so each face carries its own colour.
function faceMesh(decoded, material, file) {
  if (decoded.faces > INDEXED_ABOVE) return indexedMesh(decoded, material, file);
  const n = decoded.faces, pos = new Float32Array(n * 9), src = decoded.positions, idx = decoded.indices;
  for (let f = 0; f < n; ++f)
    for (let k = 0; k < 3; ++k) {
      const v = idx[3 * f + k] * 3, o = 9 * f + 3 * k;
      pos[o] = src[v]; pos[o + 1] = src[v + 1]; pos[o + 2] = src[v + 2];
    }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  g.setAttribute('color', new THREE.BufferAttribute(new Float32Array(n * 9), 3));
  g.computeVertexNormals();
  const mesh = new THREE.Mesh(g, material);
  mesh.position.set(decoded.origin[0] - state.origin.x, decoded.origin[1] - state.origin.y, decoded.origin[2] - state.origin.z);
  mesh.userData = { file, faces: n, attributes: decoded.attributes };
  return mesh;
}

function indexedMesh(decoded, material, file) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(decoded.positions, 3));
  g.setIndex(new THREE.BufferAttribute(decoded.indices, 1));
  g.setAttribute('color', new THREE.BufferAttribute(new Float32Array(decoded.vertices * 3), 3));
  g.computeVertexNormals();
  const mesh = new THREE.Mesh(g, material);
  mesh.position.set(decoded.origin[0] - state.origin.x, decoded.origin[1] - state.origin.y, decoded.origin[2] - state.origin.z);
  mesh.userData = { file, faces: decoded.faces, attributes: decoded.attributes, indexed: true, sum: new Float32Array(decoded.vertices), count: new Uint16Array(decoded.vertices) };
  return mesh;
}

function colourIndexed(mesh, name, range) {
  const values = mesh.userData.attributes[name], idx = mesh.geometry.index.array, col = mesh.geometry.getAttribute('color').array;
  const { sum, count } = mesh.userData;
  sum.fill(0);
  count.fill(0);
  for (let f = 0; f < mesh.userData.faces; ++f) {
    const v = values ? values[f] : NaN;
    if (!Number.isFinite(v)) continue;
    for (let k = 0; k < 3; ++k) { sum[idx[3 * f + k]] += v; count[idx[3 * f + k]]++; }
  }
  const c = [0, 0, 0];
  for (let i = 0; i < count.length; ++i) {
    if (count[i]) ramp((sum[i] / count[i] - range[0]) / (range[1] - range[0]), c, 0);
    else c[0] = NO_VALUE[0], c[1] = NO_VALUE[1], c[2] = NO_VALUE[2];
    col[3 * i] = c[0]; col[3 * i + 1] = c[1]; col[3 * i + 2] = c[2];
  }
  mesh.geometry.getAttribute('color').needsUpdate = true;
}

function colourMesh(mesh, name, range) {
  if (mesh.userData.indexed) colourIndexed(mesh, name, range);
  else colourFaces(mesh, name, range);
  const coarse = mesh.userData.coarse;
  if (coarse) {
    // The coarse copy's faces take the values of the faces they came from.
    const fine = mesh.userData.attributes[name], src = coarse.userData.attributes.source_face;
    if (fine) coarse.userData.attributes[name] = Float32Array.from(src, (f) => fine[f]);
    colourFaces(coarse, name, range);
  }
}

function colourFaces(mesh, name, range) {
  const values = mesh.userData.attributes[name], col = mesh.geometry.getAttribute('color').array;
  const c = [0, 0, 0];
  for (let f = 0; f < mesh.userData.faces; ++f) {
    const v = values ? values[f] : NaN;
    if (Number.isFinite(v)) ramp((v - range[0]) / (range[1] - range[0]), c, 0);
    else c[0] = NO_VALUE[0], c[1] = NO_VALUE[1], c[2] = NO_VALUE[2];
    for (let k = 0; k < 3; ++k) col.set(c, 9 * f + 3 * k);
  }
  mesh.geometry.getAttribute('color').needsUpdate = true;
}

// ---- level of detail: a coarse copy of the big meshes drawn while the view moves ------------
const LOD_ABOVE = 500000;  // triangles in view
const LOD_BUDGET = 150000;
const coarseGroup = new THREE.Group();
view.scene.add(coarseGroup);
let moving = null;

async function loadCoarse() {
  const meshes = [...groups.itms.children, ...groups.world.children, ...groups.terrain.children].filter((m) => !m.userData.coarse);
  const total = meshes.reduce((n, m) => n + m.userData.faces, 0);
  if (total < LOD_ABOVE) return;
  for (const m of meshes) {
    const budget = Math.max(2000, Math.ceil((m.userData.faces * LOD_BUDGET) / total));
    const res = await fetch(`api/mesh?file=${encodeURIComponent(m.userData.file)}&max_faces=${budget}`);
    if (!res.ok) continue;
    const coarse = faceMesh(decodeMesh(await res.arrayBuffer()), m.material, m.userData.file);
    coarse.position.copy(m.position);
    coarse.visible = false;
    coarse.renderOrder = m.renderOrder;
    m.userData.coarse = coarse;
    coarseGroup.add(coarse);
    if (m.parent === groups.terrain) coarse.geometry.getAttribute('color').array.fill(0.8);
    else colourMesh(m, state.colour, state.range || [0, 40]);
  }
}

function startMoving() {
  const fine = [...groups.itms.children, ...groups.world.children, ...groups.terrain.children].filter((m) => m.userData.coarse);
  if (!fine.length || moving) return;
  moving = fine.map((m) => [m, m.visible]);
  for (const [m, visible] of moving) {
    m.userData.coarse.visible = visible && m.parent.visible;
    m.visible = false;
  }
  view.renderer.setPixelRatio(0.5 * (window.devicePixelRatio || 1));
}

function stopMoving() {
  if (!moving) return;
  for (const [m, visible] of moving) {
    m.visible = visible;
    m.userData.coarse.visible = false;
  }
  moving = null;
  view.renderer.setPixelRatio(window.devicePixelRatio || 1);
  view.invalidate();
}
for (const c of [view.controls, view.topControls]) {
  c.addEventListener('start', startMoving);
  c.addEventListener('end', stopMoving);
}

// ---- colouring --------------------------------------------------------------------------
function colourables() { return [...groups.itms.children, ...groups.world.children]; }

async function setColour(name) {
  const meshes = colourables();
  if (name === 'cost_per_m') {
    status('asking the planner\'s cost model for every cell...');
    await Promise.all(meshes.filter((m) => !m.userData.attributes.cost_per_m && m.parent === groups.itms).map(async (m) => {
      const res = await fetch(`api/attribute?file=${encodeURIComponent(m.userData.file)}&name=cost_per_m`);
      if (!res.ok) throw new Error((await res.json()).error);
      m.userData.attributes.cost_per_m = new Float32Array(await res.arrayBuffer());
    }));
    status('');
  }
  const arrays = meshes.map((m) => m.userData.attributes[name]).filter(Boolean);
  const range = valueRange(name, arrays);
  for (const m of meshes) colourMesh(m, name, range);
  state.range = range;
  drawLegend($('legend'), name, range, true);
  $('legend').title = LABELS[name] || name;
  $('colour').value = name;
  state.colour = name;
  view.invalidate();
}

function refreshColourChoices() {
  const names = new Set(['slope_deg', 'cost_per_m']);
  for (const m of colourables()) for (const k of Object.keys(m.userData.attributes)) names.add(k);
  const sel = $('colour');
  const have = [...sel.options].map((o) => o.value);
  for (const n of names) if (!have.includes(n)) sel.add(new Option(LABELS[n] || n, n));
}

// ---- layers -----------------------------------------------------------------------------
function buildLayerToggles() {
  const box = $('layers');
  for (const [name, label, on] of LAYERS) {
    const l = document.createElement('label');
    const cb = document.createElement('input');
    cb.type = 'checkbox';
    cb.checked = on;
    cb.dataset.layer = name;
    cb.onchange = () => {
      groups[name].visible = cb.checked;
      if (name === 'filtered' && cb.checked) loadLegScan().catch((e) => status(e.message, true));
      view.invalidate();
    };
    groups[name].visible = on;
    l.append(cb, ` ${label} `);
    const count = document.createElement('span');
    count.id = `count-${name}`;
    count.style.color = '#888';
    l.append(count);
    box.append(l);
  }
}

function updateCounts() {
  for (const [name] of LAYERS) $(`count-${name}`).textContent = groups[name].children.length ? `(${groups[name].children.length})` : '';
}

// ---- mission ----------------------------------------------------------------------------
const itmMaterial = new THREE.MeshLambertMaterial({ vertexColors: true, side: THREE.DoubleSide });
itmMaterial.shared = true;

async function loadSurface(group, file, material, colourIt) {
  const decoded = await getMesh(file);
  const mesh = faceMesh(decoded, material, file);
  if (!colourIt) {
    const col = mesh.geometry.getAttribute('color').array;
    col.fill(0.8);
  }
  group.add(mesh);
  return mesh;
}

function legFile(name) { return state.mission.path ? `${state.mission.path}/${name}` : name; }

async function addLegs(legs) {
  for (const leg of legs) {
    state.legs.push(leg);
    const b = document.createElement('button');
    b.textContent = leg.index;
    b.title = `${leg.outcome}; ${leg.itm_triangles} triangles; plan ${leg.plan_status}`;
    b.onclick = () => selectLeg(leg.index);
    b.dataset.leg = leg.index;
    $('legs').append(b);
    if (leg.local_path?.length > 1) groups.local_plans.add(Object.assign(polyline(leg.local_path, COLOURS.local_plans), { userData: { leg: leg.index } }));
    if (leg.spline?.length > 1) groups.splines.add(Object.assign(polyline(leg.spline, COLOURS.splines, 0.12), { userData: { leg: leg.index } }));
    groups.scan_origins.add(Object.assign(marker(leg.start_estimate, 0x222222, 0.18), { userData: { leg: leg.index } }));
    if (leg.plan_status === 'ok') groups.waypoints.add(Object.assign(marker(leg.waypoint, 0x2f6fff, 0.15), { userData: { leg: leg.index } }));
  }
  // Tracks while live: the true positions and the estimates at each scan.
  if (!state.mission.summary) {
    clear(groups.true_track);
    clear(groups.odometry_track);
    const start = state.mission.planner?.from;
    const truth = [start ? [start[0], start[1], NaN] : null, ...state.legs.map((l) => l.true_position)].filter(Boolean);
    const est = state.legs.map((l) => l.located_estimate || l.start_estimate);
    if (truth.length > 1) groups.true_track.add(polyline(truth, COLOURS.true_track, 0.1));
    if (est.length > 1) groups.odometry_track.add(polyline(est, COLOURS.odometry_track, 0.1));
  }
  const loads = legs.filter((l) => l.itm_file).map(async (leg) => {
    const mesh = await loadSurface(groups.itms, legFile(leg.itm_file), itmMaterial, true);
    mesh.userData.leg = leg.index;
  });
  await Promise.all(loads);
  refreshColourChoices();
  await setColour(state.colour);
  updateCounts();
}

function showSummary(summary) {
  clear(groups.global_path);
  clear(groups.true_track);
  clear(groups.odometry_track);
  if (summary.global_path?.length > 1) groups.global_path.add(polyline(summary.global_path, COLOURS.global_path, 0.15));
  if (summary.travelled_true?.length > 1) groups.true_track.add(polyline(summary.travelled_true, COLOURS.true_track, 0.1));
  if (summary.odometry_track?.length > 1) groups.odometry_track.add(polyline(summary.odometry_track, COLOURS.odometry_track, 0.1));
  const rows = [
    ['outcome', summary.outcome], ['reached', String(summary.reached)], ['final error', `${summary.final_error_m?.toFixed(2)} m`],
    ['scans', summary.n_scans], ['travelled', `${summary.distance_travelled_m?.toFixed(1)} m`],
  ];
  $('summary').innerHTML = `<table>${rows.map(([k, v]) => `<tr><td>${k}</td><td>${v}</td></tr>`).join('')}</table>`;
}

function showStartGoal(from, to) {
  clear(groups.start_goal);
  if (from) groups.start_goal.add(marker([from[0], from[1], surfaceZ(from)], 0xffffff, 0.35));
  if (to) groups.start_goal.add(marker([to[0], to[1], surfaceZ(to)], 0xffc107, 0.4));
}

/// The height of the shown surfaces under (x, y) (for markers placed by x, y only).
function surfaceZ(p) {
  const ray = new THREE.Raycaster(new THREE.Vector3(p[0] - state.origin.x, p[1] - state.origin.y, 1000), new THREE.Vector3(0, 0, -1));
  const hits = ray.intersectObjects([...groups.terrain.children, ...groups.world.children, ...groups.itms.children], false);
  return hits.length ? hits[0].point.z + state.origin.z : 0;
}

async function loadMission(path) {
  stopPolling();
  for (const g of ['itms', 'terrain', 'global_path', 'local_plans', 'splines', 'true_track', 'odometry_track', 'scan_origins', 'waypoints'])
    clear(groups[g]);
  $('legs').innerHTML = '';
  $('summary').innerHTML = '';
  state.legs = [];
  state.selectedLeg = -1;
  const t0 = performance.now();
  status(`loading ${path || 'the mission'}...`);
  const m = await getJson(`api/mission?path=${encodeURIComponent(path)}`);
  state.mission = m;
  if (state.folder.kind !== 'world') {
    const from = m.planner?.from || m.summary?.from;
    state.origin.set(from ? from[0] : 0, from ? from[1] : 0, 0);
  }
  const dir = path ? `${path}/` : '';
  const background = [];
  if (m.files.terrain) {
    const faded = new THREE.MeshLambertMaterial({ vertexColors: true, transparent: true, opacity: 0.45, depthWrite: false, side: THREE.DoubleSide });
    background.push(loadSurface(groups.terrain, dir + m.files.terrain, faded, false).then((mesh) => { mesh.renderOrder = -1; mesh.position.z -= 0.03; }));
  }
  if (m.files.global_dem && !groups.dem.children.length) background.push(loadDem(dir + m.files.global_dem));
  await Promise.all(background);
  await addLegs(m.legs);
  if (m.summary) showSummary(m.summary);
  showStartGoal(m.planner?.from || m.summary?.from, m.planner?.to || m.summary?.to);
  updateCounts();
  if (state.folder.kind !== 'world' || !state.fitted) fitAll();
  state.loadedAt = performance.now() - t0;
  loadCoarse().catch((e) => status(e.message, true));
  status(m.done ? `${m.legs_total} legs loaded in ${(state.loadedAt / 1000).toFixed(2)} s` : `live: ${m.legs_total} legs so far`);
  if (!m.done) startPolling();
  state.loaded = true;
}

async function loadDem(file) {
  const wire = new THREE.MeshBasicMaterial({ color: 0x6d4c41, wireframe: true, transparent: true, opacity: 0.35 });
  const mesh = await loadSurface(groups.dem, file, wire, false);
  mesh.position.z += 0.02;
}

function startPolling() {
  state.polling = setInterval(async () => {
    try {
      const m = await getJson(`api/mission?path=${encodeURIComponent(state.mission.path)}&since=${state.legs.length}`);
      if (m.legs.length) await addLegs(m.legs);
      if (m.done) {
        stopPolling();
        state.mission.summary = m.summary;
        if (m.summary) showSummary(m.summary);
        updateCounts();
        status(`mission done: ${m.summary?.outcome ?? ''}`);
      } else {
        status(`live: ${state.legs.length} legs so far`);
      }
    } catch (e) {
      status(e.message, true);
    }
  }, 1000);
}
function stopPolling() { if (state.polling) clearInterval(state.polling); state.polling = null; }

/// The selected leg's scan, and on demand the triangles its filters removed (from the backend,
/// which re-runs the triangulation and the filters on the stored scan).
async function loadLegScan() {
  const leg = state.legs.find((l) => l.index === state.selectedLeg);
  const want = leg && leg.scan_file ? legFile(leg.scan_file) : null;
  if (groups.scan.userData.file !== want) {
    clear(groups.scan);
    clear(groups.filtered);
    groups.scan.userData.file = want;
    groups.filtered.userData.file = null;
    if (want) {
      const d = await getMesh(`${want}`, false, 'scan');
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(d.positions, 3));
      const pts = new THREE.Points(g, new THREE.PointsMaterial({ color: 0x222222, size: 1.5, sizeAttenuation: false }));
      pts.position.set(d.origin[0] - state.origin.x, d.origin[1] - state.origin.y, d.origin[2] - state.origin.z + 0.01);
      groups.scan.add(pts);
    }
  }
  if (want && groups.filtered.visible && groups.filtered.userData.file !== want) {
    groups.filtered.userData.file = want;
    const d = await getMesh(want, false, 'filtered');
    const mesh = faceMesh(d, new THREE.MeshBasicMaterial({ vertexColors: true, side: THREE.DoubleSide, transparent: true, opacity: 0.85 }), want);
    const col = mesh.geometry.getAttribute('color').array, by = d.attributes.removed_by;
    for (let f = 0; f < d.faces; ++f) for (let k = 0; k < 3; ++k) col.set(REMOVED_BY[by[f]] || NO_VALUE, 9 * f + 3 * k);
    mesh.position.z += 0.015;
    groups.filtered.add(mesh);
    const n = [1, 2, 3].map((v) => by.filter((x) => x === v).length);
    status(`leg ${leg.index}: ${d.faces} triangles filtered out: ${n[0]} shadow (range ratio, red), ${n[1]} frontier (perimeter, orange), ${n[2]} edge-on (incidence, purple)`);
  }
  updateCounts();
  view.invalidate();
}

function selectLeg(index) {
  state.selectedLeg = state.selectedLeg === index ? -1 : index;
  loadLegScan().catch((e) => status(e.message, true));
  const all = state.selectedLeg < 0;
  for (const g of ['itms', 'local_plans', 'splines', 'scan_origins', 'waypoints'])
    for (const o of groups[g].children) o.visible = all || o.userData.leg === state.selectedLeg;
  for (const b of $('legs').children) b.className = Number(b.dataset.leg) === state.selectedLeg ? 'on' : '';
  const leg = state.legs.find((l) => l.index === state.selectedLeg);
  if (leg) status(`leg ${leg.index}: ${leg.scan_returns} returns, ${leg.itm_triangles} triangles; ${leg.outcome}`);
  view.invalidate();
}

function fitAll() {
  const box = new THREE.Box3();
  for (const g of ['itms', 'world', 'terrain']) for (const o of groups[g].children) box.expandByObject(o);
  if (box.isEmpty()) for (const o of groups.dem.children) box.expandByObject(o);
  view.fit(box);
  state.fitted = true;
}

// ---- picking ----------------------------------------------------------------------------
const fmt = (v, d = 3) => (v === null || v === undefined ? '∞' : typeof v === 'number' ? v.toFixed(d) : String(v));

async function showCell(file, face) {
  const c = await getJson(`api/cell?file=${encodeURIComponent(file)}&face=${face}`);
  state.lastCell = c;
  const rows = [['file', c.file], ['cell id', c.id], ['area', `${fmt(c.area_m2, 4)} m²`], ['slope', `${fmt(c.slope_deg, 2)}°`],
    ['traversable', String(c.traversable)], ['cost model', `${c.cost_model.cost}, area term ${c.cost_model.area_term}`]];
  let html = `<table id="cellinfo">${rows.map(([k, v]) => `<tr><td>${k}</td><td data-key="${k}">${v}</td></tr>`).join('')}</table>`;
  const head = '<tr><td>from</td><td>θ°</td><td>φ°</td><td>rough m</td><td>α</td><td>β</td><td>γ</td><td>area</td><td>cost</td></tr>';
  const row = (t) => `<tr><td>${t.from}</td><td>${fmt(t.theta_deg, 1)}</td><td>${fmt(t.phi_deg, 1)}</td><td>${fmt(t.roughness_m, 3)}</td>` +
    `<td>${fmt(t.alpha, 2)}</td><td>${fmt(t.beta, 0)}</td><td>${fmt(t.gamma, 0)}</td><td>${fmt(t.area_term, 3)}</td><td>${fmt(t.cost, 4)}${t.cleared ? '' : ' (no clearance)'}</td></tr>`;
  html += `<h2>Moves into the cell</h2><table id="movesin">${head}${c.moves_in.map(row).join('')}</table>`;
  if (c.on_plans.length) {
    html += '<h2>On the local plans</h2><table id="onplans"><tr><td>leg</td><td>step</td><td>from</td><td>planner\'s cost</td><td>cost model now</td></tr>' +
      c.on_plans.map((p) => `<tr><td>${p.leg}</td><td>${p.step}</td><td>${p.from}</td><td class="planner">${fmt(p.planner_edge_cost, 6)}</td><td class="model">${fmt(p.terms.cost, 6)}</td></tr>`).join('') + '</table>';
  }
  $('cell').innerHTML = html;
  // Outline the cell.
  clear(highlight);
  const mesh = groups.itms.children.find((m) => m.userData.file === file);
  if (mesh) {
    const pos = mesh.geometry.getAttribute('position').array, o = 9 * face;
    const pts = [0, 1, 2, 0].map((k) => new THREE.Vector3(pos[o + 3 * k], pos[o + 3 * k + 1], pos[o + 3 * k + 2] + 0.02).add(mesh.position));
    const line = new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts), new THREE.LineBasicMaterial({ color: 0xff00ff, depthTest: false }));
    line.renderOrder = 12;
    highlight.add(line);
  }
  view.invalidate();
  return c;
}

function pick(event) {
  const ray = view.rayAt(event.clientX, event.clientY);
  if (state.mode === 'goal' || state.mode === 'start') {
    const hits = ray.intersectObjects([...groups.world.children, ...groups.dem.children, ...groups.terrain.children], false);
    if (!hits.length) return status('that is not on the map: click the terrain', true);
    const p = [hits[0].point.x + state.origin.x, hits[0].point.y + state.origin.y];
    if (state.mode === 'goal') setGoal(p);
    else setStart(p);
    return;
  }
  const hits = ray.intersectObjects(groups.itms.children.filter((m) => m.visible), false);
  if (!hits.length) return;
  showCell(hits[0].object.userData.file, hits[0].faceIndex).catch((e) => status(e.message, true));
}

let down = null;
view.renderer.domElement.addEventListener('pointerdown', (e) => { down = [e.clientX, e.clientY]; });
view.renderer.domElement.addEventListener('pointerup', (e) => {
  if (down && Math.hypot(e.clientX - down[0], e.clientY - down[1]) < 4) pick(e);
  down = null;
});

// ---- the operator (world folders) -------------------------------------------------------
function setMode(mode) {
  state.mode = state.mode === mode ? 'none' : mode;
  $('pickgoal').className = state.mode === 'goal' ? 'on' : '';
  $('pickstart').className = state.mode === 'start' ? 'on' : '';
  $('hint').textContent = state.mode === 'goal' ? 'Click the terrain to set the destination' : state.mode === 'start' ? 'Click the terrain to set the start' : '';
}

async function setGoal(p) {
  state.goal = p;
  showStartGoal(state.start, state.goal);
  setMode('none');
  status('planning the global path...');
  try {
    const plan = await postJson('api/plan', { from: state.start, to: p });
    state.plan = plan;
    clear(groups.global_path);
    groups.global_path.add(polyline(plan.waypoints, COLOURS.global_path, 0.2));
    $('goalinfo').textContent = `global path ${plan.length_m.toFixed(1)} m (${plan.time_ms.toFixed(0)} ms); confirm to run the mission`;
    $('run').disabled = false;
    status('global path planned');
  } catch (e) {
    $('run').disabled = true;
    clear(groups.global_path);
    status(e.message, true);
  }
  updateCounts();
  view.invalidate();
}

function setStart(p) {
  state.start = p;
  showStartGoal(state.start, state.goal);
  setMode('none');
  if (state.goal) setGoal(state.goal);
  view.invalidate();
}

async function runMission() {
  $('run').disabled = true;
  try {
    const r = await postJson('api/missions', { from: state.start, to: state.goal });
    status(`mission ${r.mission} started`);
    const sel = $('missions');
    sel.add(new Option(r.mission, r.mission));
    sel.value = r.mission;
    await waitForMission(r.mission);
    await loadMission(r.mission);
  } catch (e) {
    status(e.message, true);
  }
}

/// A mission the console started appears once its folder holds its first files.
async function waitForMission(path) {
  for (let k = 0; k < 1200; ++k) {
    const m = await getJson(`api/mission?path=${encodeURIComponent(path)}`);
    if (!m.pending) return m;
    await new Promise((r) => setTimeout(r, 250));
  }
  throw new Error(`${path} did not start`);
}

// ---- start ------------------------------------------------------------------------------
async function main() {
  buildLayerToggles();
  $('colour').onchange = (e) => setColour(e.target.value).catch((err) => status(err.message, true));
  $('orbit').onclick = () => { view.setTopDown(false); $('orbit').className = 'on'; $('topdown').className = ''; };
  $('topdown').onclick = () => { view.setTopDown(true); $('topdown').className = 'on'; $('orbit').className = ''; };
  $('fit').onclick = fitAll;
  $('pickgoal').onclick = () => setMode('goal');
  $('pickstart').onclick = () => setMode('start');
  $('run').onclick = runMission;
  refreshColourChoices();
  const folder = await getJson('api/folder');
  state.folder = folder;
  $('folder').textContent = `${folder.root} (${folder.kind})`;
  if (folder.kind === 'world') {
    const d = folder.world.description;
    state.origin.set((d.width_m || 0) / 2, (d.depth_m || 0) / 2, 0);
    $('goalbox').hidden = false;
    state.start = folder.world.default_start;
    status('loading the world...');
    await Promise.all([loadSurface(groups.world, folder.world.mesh, itmMaterial, true), loadDem(folder.world.global_dem)]);
    refreshColourChoices();
    await setColour(state.colour);
    fitAll();
    showStartGoal(state.start, null);
    status('pick a goal on the map');
    loadCoarse().catch((e) => status(e.message, true));
  }
  const sel = $('missions');
  for (const m of folder.missions) sel.add(new Option(m.path || '(this folder)', m.path));
  sel.onchange = () => loadMission(sel.value).catch((e) => status(e.message, true));
  if (folder.missions.length && folder.kind !== 'world') await loadMission(folder.missions[0].path);
  updateCounts();
  state.loaded = true;
}

// What the end-to-end test and a user's script can read off the page.
window.itmnavConsole = {
  state,
  layerCounts: () => Object.fromEntries(LAYERS.map(([n]) => [n, groups[n].children.length])),
  setColour,
  colourOf: (file, face) => {
    const m = groups.itms.children.find((x) => x.userData.file === file);
    return m ? Array.from(m.geometry.getAttribute('color').array.slice(9 * face, 9 * face + 3)) : null;
  },
  topDown: () => $('topdown').click(),
  /// Only this ITM shown (and picked), or all of them again (no file). Maps registered by scan
  /// matching coincide where they overlap, and a click there may hit either.
  soloItm: (file) => {
    for (const m of groups.itms.children) m.visible = !file || m.userData.file === file;
  },
  /// Page coordinates of a cell's centroid (for a click), null when not shown.
  cellScreenPosition: (file, face) => {
    const m = groups.itms.children.find((x) => x.userData.file === file);
    if (!m) return null;
    const p = m.geometry.getAttribute('position').array, o = 9 * face;
    const c = new THREE.Vector3((p[o] + p[o + 3] + p[o + 6]) / 3, (p[o + 1] + p[o + 4] + p[o + 7]) / 3, (p[o + 2] + p[o + 5] + p[o + 8]) / 3).add(m.position);
    return view.toScreen(c);
  },
  worldScreenPosition: (x, y) => view.toScreen(new THREE.Vector3(x - state.origin.x, y - state.origin.y, surfaceZ([x, y]) - state.origin.z)),
  measureFps: (ms) => view.measureFps(ms),
  /// The frame rate while the view moves (coarse copies, half resolution), once they are loaded.
  measureMovingFps: async (ms) => {
    for (let k = 0; k < 200 && !coarseGroup.children.length; ++k) await new Promise((r) => setTimeout(r, 100));
    startMoving();
    const fps = await view.measureFps(ms);
    stopMoving();
    return { fps, coarse_triangles: coarseGroup.children.reduce((n, m) => n + m.userData.faces, 0) };
  },
  /// Top-down, centred on a cell, `across` metres wide (a click then hits it).
  focusCell: (file, face, across = 0.5) => {
    const m = groups.itms.children.find((x) => x.userData.file === file);
    if (!m) return false;
    const p = m.geometry.getAttribute('position').array, o = 9 * face;
    const c = new THREE.Vector3((p[o] + p[o + 3] + p[o + 6]) / 3, (p[o + 1] + p[o + 4] + p[o + 7]) / 3, (p[o + 2] + p[o + 5] + p[o + 8]) / 3).add(m.position);
    const box = new THREE.Box3(c.clone().addScalar(-across / 2), c.clone().addScalar(across / 2));
    view.fit(box);
    $('topdown').click();
    return true;
  },
  /// Pixels of the 3D view, or of a PNG (base64) such as a saved screenshot: its width, the
  /// distinct colours (up to 4096 counted) and the share unlike the view's background and the panel.
  pixelStats: async (pngBase64) => {
    let src = view.renderer.domElement;
    if (pngBase64) {
      src = new Image();
      src.src = `data:image/png;base64,${pngBase64}`;
      await src.decode();
    }
    const c = document.createElement('canvas');
    c.width = src.width; c.height = src.height;
    const g = c.getContext('2d');
    g.drawImage(src, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data, colours = new Set();
    let other = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (colours.size < 4096) colours.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
      if (Math.abs(d[i] - 0xdf) + Math.abs(d[i + 1] - 0xe3) + Math.abs(d[i + 2] - 0xe6) > 12 && Math.abs(d[i] - 0xfb) > 6) other++;
    }
    return { width: c.width, distinct: colours.size, not_background: other / (d.length / 4) };
  },
  triangles: () => colourables().reduce((s, m) => s + m.userData.faces, 0) + groups.terrain.children.reduce((s, m) => s + m.userData.faces, 0),
  fitAll,
  visibleItms: () => groups.itms.children.filter((m) => m.visible).length,
  filteredFaces: () => groups.filtered.children.reduce((n, m) => n + m.userData.faces, 0),
};

main().catch((e) => status(e.message, true));

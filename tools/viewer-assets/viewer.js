// The hexapose viewer page: sends the form as a plan request, draws the plan it gets back.
// World frame as in hexapose: x right, y forward, z up; metres, degrees in the form.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/OrbitControls.js';
import { drawPlot, blankPlot } from './plots.js';

const COLORS = { support: 0x2e9d4f, follower: 0xe08a1e, air: 0x7d8ea8, refused: 0xd62828 };
const JOINT_COLORS = ['#d62828', '#2e6fd6', '#2e9d4f'];
const JOINT_NAMES = ['θ1 coxa', 'θ2 femur', 'θ3 tibia'];
const DEBOUNCE_MS = 250;

const $ = (id) => document.getElementById(id);

// What the tests (and a curious user in the console) can read.
const state = {
  presets: [],
  legCount: 0,
  plan: null,
  refusal: null,
  planCount: 0,
  requestCount: 0,
  playing: true,
  time: 0,
  legsInScene: 0,
  sceneRoles: [],
  lastRequest: null,
  robotFile: null,
  webgl: false,
};
window.viewerState = state;

// ---------------------------------------------------------------------------------------------
// The scene.
const canvas = $('scene');
let renderer = null;
try {
  renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  state.webgl = true;
} catch (e) {
  $('status').textContent = `this browser cannot draw WebGL: ${e.message}`;
}
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xe9edf2);
const camera = new THREE.PerspectiveCamera(40, 1, 0.005, 50);
camera.up.set(0, 0, 1);
camera.position.set(0.38, -0.52, 0.30);
const controls = renderer ? new OrbitControls(camera, canvas) : null;
if (controls) { controls.target.set(0, 0, -0.08); controls.update(); }
scene.add(new THREE.HemisphereLight(0xffffff, 0x8899aa, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.4);
sun.position.set(0.5, -0.6, 1.5);
scene.add(sun);

const grid = new THREE.GridHelper(1.2, 24, 0x9aa5b1, 0xc8d0d8);
grid.rotation.x = Math.PI / 2; // the helper lies in x-z; hexapose's ground is x-y (until a plan)
scene.add(grid);
const axes = new THREE.AxesHelper(0.05);
scene.add(axes);

const dynamic = new THREE.Group(); // rebuilt on every plan
scene.add(dynamic);

const material = (color, opts = {}) => new THREE.MeshStandardMaterial({ color, roughness: 0.6, ...opts });
const unitCylinder = new THREE.CylinderGeometry(1, 1, 1, 12);
const unitSphere = new THREE.SphereGeometry(1, 14, 10);
const Y = new THREE.Vector3(0, 1, 0);

function placeSegment(mesh, a, b, radius) {
  const d = new THREE.Vector3().subVectors(b, a);
  const len = d.length();
  mesh.position.copy(a).addScaledVector(d, 0.5);
  mesh.scale.set(radius, Math.max(len, 1e-6), radius);
  if (len > 1e-9) mesh.quaternion.setFromUnitVectors(Y, d.normalize());
}

const vec = (p) => new THREE.Vector3(p[0], p[1], p[2]);

let legMeshes = []; // per leg: { segments: [3 meshes], joints: [4 spheres], material }
let bodyMesh = null;
let copMarker = null;
let bodyOrder = [];

function clearDynamic() {
  for (const child of [...dynamic.children]) {
    dynamic.remove(child);
    child.traverse?.((o) => { if (o.geometry && o.geometry !== unitCylinder && o.geometry !== unitSphere) o.geometry.dispose(); });
  }
  legMeshes = [];
  bodyMesh = null;
  copMarker = null;
}

function polyline(points, color, z = 0, dashed = false) {
  const geom = new THREE.BufferGeometry().setFromPoints(points.map((p) => new THREE.Vector3(p[0], p[1], p[2] + z)));
  const mat = dashed
    ? new THREE.LineDashedMaterial({ color, dashSize: 0.01, gapSize: 0.006 })
    : new THREE.LineBasicMaterial({ color });
  const line = new THREE.Line(geom, mat);
  if (dashed) line.computeLineDistances();
  return line;
}

// Builds the robot's meshes, coloured by `roles` (names); the legs in `refusedLegs` (1-based)
// are drawn as refused.
function buildRobot(points, roles, refusedLegs) {
  const n = points.length;
  // The body: the heels' polygon, ordered by angle around their centre in the first pose.
  const heels = points.map((leg) => leg[0]);
  const cx = heels.reduce((s, p) => s + p[0], 0) / n;
  const cy = heels.reduce((s, p) => s + p[1], 0) / n;
  bodyOrder = heels.map((p, i) => [Math.atan2(p[1] - cy, p[0] - cx), i]).sort((a, b) => a[0] - b[0]).map((x) => x[1]);
  const bodyGeom = new THREE.BufferGeometry();
  bodyGeom.setAttribute('position', new THREE.BufferAttribute(new Float32Array((n + 1) * 3), 3));
  const index = [];
  for (let k = 0; k < n; k++) index.push(n, k, (k + 1) % n);
  bodyGeom.setIndex(index);
  bodyMesh = new THREE.Mesh(bodyGeom, material(0x3b4552, { side: THREE.DoubleSide, transparent: true, opacity: 0.85 }));
  dynamic.add(bodyMesh);
  for (let i = 0; i < n; i++) {
    const role = refusedLegs.includes(i + 1) ? 'refused' : roles[i] || 'air';
    const mat = material(COLORS[role]);
    const segments = [0, 1, 2].map(() => new THREE.Mesh(unitCylinder, mat));
    const joints = [0, 1, 2, 3].map(() => new THREE.Mesh(unitSphere, mat));
    const group = new THREE.Group();
    group.name = `leg ${i + 1}`;
    group.userData = { leg: i + 1, role };
    segments.forEach((m) => group.add(m));
    joints.forEach((m) => group.add(m));
    dynamic.add(group);
    legMeshes.push({ segments, joints, group });
  }
  state.legsInScene = legMeshes.length;
  state.sceneRoles = legMeshes.map((m) => m.group.userData.role);
}

function poseRobot(points) {
  if (!bodyMesh) return;
  const pos = bodyMesh.geometry.attributes.position;
  let cx = 0, cy = 0, cz = 0;
  bodyOrder.forEach((legIdx, k) => {
    const p = points[legIdx][0];
    pos.setXYZ(k, p[0], p[1], p[2]);
    cx += p[0]; cy += p[1]; cz += p[2];
  });
  const n = bodyOrder.length;
  pos.setXYZ(n, cx / n, cy / n, cz / n);
  pos.needsUpdate = true;
  bodyMesh.geometry.computeVertexNormals();
  bodyMesh.geometry.computeBoundingSphere();
  points.forEach((leg, i) => {
    const m = legMeshes[i];
    if (!m) return;
    const p = leg.map(vec);
    for (let s = 0; s < 3; s++) placeSegment(m.segments[s], p[s], p[s + 1], 0.006);
    p.forEach((q, j) => { m.joints[j].position.copy(q); m.joints[j].scale.setScalar(j === 3 ? 0.008 : 0.009); });
  });
}

function buildPlanOverlays(plan) {
  const poly = plan.support_polygon_m;
  if (poly.length >= 3) {
    const loop = polyline([...poly, poly[0]], 0x2e6fd6, 0.001);
    loop.name = 'support polygon';
    dynamic.add(loop);
    const shape = new THREE.BufferGeometry();
    const verts = [];
    for (let k = 1; k + 1 < poly.length; k++) verts.push(...poly[0], ...poly[k], ...poly[k + 1]);
    shape.setAttribute('position', new THREE.Float32BufferAttribute(verts, 3));
    const fill = new THREE.Mesh(shape, new THREE.MeshBasicMaterial({ color: 0x2e6fd6, transparent: true, opacity: 0.15, side: THREE.DoubleSide }));
    dynamic.add(fill);
  }
  const cops = plan.samples.map((s) => s.cop_m).filter(Boolean);
  if (cops.length > 1) {
    const track = polyline(cops, 0x7b3fbf, 0.002);
    track.name = 'CoP track';
    dynamic.add(track);
  }
  copMarker = new THREE.Mesh(unitSphere, material(0x7b3fbf));
  copMarker.scale.setScalar(0.006);
  dynamic.add(copMarker);
  plan.swings_m.forEach((path, i) => {
    if (!path) return;
    const line = polyline(path, COLORS.follower, 0, true);
    line.name = `swing of leg ${i + 1}`;
    dynamic.add(line);
  });
  plan.footholds_m.forEach((p) => {
    if (!p) return;
    const ring = new THREE.Mesh(new THREE.TorusGeometry(0.012, 0.002, 8, 24), material(COLORS.follower));
    ring.position.copy(vec(p));
    dynamic.add(ring);
  });
  // The ground grid in the plan's ground plane (the helper's own normal is +y), under the body.
  const normal = vec(plan.ground.normal).normalize();
  grid.quaternion.setFromUnitVectors(Y, normal);
  const p0 = vec(plan.ground.point_m);
  // The point of the plane below the body centre.
  const below = new THREE.Vector3(0, 0, p0.z + (normal.x * p0.x + normal.y * p0.y) / normal.z);
  grid.position.copy(below).addScaledVector(normal, -0.0005);
}

function resize() {
  if (!renderer) return;
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== w || canvas.height !== h) {
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(h, 1);
    camera.updateProjectionMatrix();
  }
}

// ---------------------------------------------------------------------------------------------
// Playback.
let lastFrame = performance.now();

function sampleIndexAt(t) {
  const s = state.plan.samples;
  let lo = 0, hi = s.length - 1;
  while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (s[mid].t <= t) lo = mid; else hi = mid - 1; }
  return lo;
}

function showTime(t) {
  const plan = state.plan;
  if (!plan) return;
  state.time = Math.min(Math.max(t, 0), plan.period_s);
  const k = sampleIndexAt(state.time);
  const s = plan.samples[k];
  poseRobot(s.points_m);
  if (copMarker && s.cop_m) copMarker.position.copy(vec(s.cop_m)).add(new THREE.Vector3(0, 0, 0.002));
  $('time').textContent = `t = ${state.time.toFixed(3)} s`;
  $('scrub').value = String(Math.round((state.time / plan.period_s) * 1000));
  drawPlots();
}

function frame(now) {
  const dt = (now - lastFrame) / 1000;
  lastFrame = now;
  if (state.plan && state.playing) {
    let t = state.time + dt;
    if (t > state.plan.period_s + 0.6) t = 0; // hold the end pose briefly, then loop
    showTime(t);
  }
  if (renderer) {
    resize();
    renderer.render(scene, camera);
  }
  requestAnimationFrame(frame);
}

$('play').addEventListener('click', () => {
  state.playing = !state.playing;
  $('play').textContent = state.playing ? 'pause' : 'play';
});
$('scrub').addEventListener('input', () => {
  if (!state.plan) return;
  state.playing = false;
  $('play').textContent = 'play';
  showTime((Number($('scrub').value) / 1000) * state.plan.period_s);
});

// ---------------------------------------------------------------------------------------------
// Plots.
function drawPlots() {
  const plan = state.plan;
  const ids = ['plot-joints', 'plot-rates', 'plot-margin'];
  if (!plan) { ids.forEach((id) => blankPlot($(id), state.refusal ? 'refused: no plan' : 'no plan yet')); return; }
  const leg = Number($('plot-leg').value || 0);
  const lim = plan.limits[leg];
  const t = plan.samples.map((s) => s.t);
  const series = (key) => [0, 1, 2].map((j) => ({
    label: JOINT_NAMES[j], color: JOINT_COLORS[j], points: plan.samples.map((s, k) => [t[k], s[key][leg][j]]),
  }));
  drawPlot($('plot-joints'), {
    title: `leg ${leg + 1} (${plan.roles[leg]}) joint angles`, unit: '°', series: series('joints_deg'), tEnd: plan.period_s, tNow: state.time,
    lines: lim.flatMap((l, j) => [{ value: l.min_deg, color: JOINT_COLORS[j] }, { value: l.max_deg, color: JOINT_COLORS[j] }]),
  });
  drawPlot($('plot-rates'), {
    title: `leg ${leg + 1} joint rates`, unit: '°/s', series: series('rates_deg_s'), tEnd: plan.period_s, tNow: state.time,
    lines: lim.flatMap((l, j) => [{ value: l.max_rate_deg_s, color: JOINT_COLORS[j] }, { value: -l.max_rate_deg_s, color: JOINT_COLORS[j] }]),
  });
  drawPlot($('plot-margin'), {
    title: 'stability margin', unit: 'cm',
    series: [{ label: 'margin', color: '#7b3fbf', points: plan.samples.map((s, k) => [t[k], s.margin_m * 100]) }],
    lines: [{ value: plan.threshold_m * 100, color: '#d62828' }], tEnd: plan.period_s, tNow: state.time,
  });
}
$('plot-leg').addEventListener('change', drawPlots);

// ---------------------------------------------------------------------------------------------
// The form.
function currentPreset() {
  return state.presets.find((p) => p.name === $('robot').value) || state.presets[0];
}

function buildLegRows(n, request) {
  const body = $('legs-table').querySelector('tbody');
  body.innerHTML = '';
  const plotLeg = $('plot-leg');
  const keep = Number(plotLeg.value || 0);
  plotLeg.innerHTML = '';
  for (let i = 0; i < n; i++) {
    const q = request?.stance?.joints_deg?.[i] || [0, 20, -100];
    const g = request?.grounded?.[i] ?? true;
    const tr = document.createElement('tr');
    tr.dataset.leg = String(i + 1);
    tr.innerHTML = `<td>${i + 1}</td><td><input type="checkbox" data-grounded-leg="${i + 1}" ${g ? 'checked' : ''}></td>` +
      q.map((v, j) => `<td><input type="number" step="0.5" data-joint-leg="${i + 1}" data-joint="${j}" value="${Number(v.toFixed(3))}"></td>`).join('');
    body.appendChild(tr);
    const opt = document.createElement('option');
    opt.value = String(i); opt.textContent = `leg ${i + 1}`;
    plotLeg.appendChild(opt);
  }
  plotLeg.value = String(Math.min(keep, n - 1));
  state.legCount = n;
}

function setAttitudeFields(prefix, deg, sliders) {
  ['yaw', 'pitch', 'roll'].forEach((name, k) => {
    const el = $(`${prefix}-${name}`);
    el.value = String(Number(deg[k].toFixed(3)));
    if (sliders) $(`${prefix}-${name}-value`).textContent = el.value;
  });
}

function loadPresetIntoForm() {
  const preset = currentPreset();
  state.robotFile = null;
  $('robot-file').value = '';
  $('robot-file-name').textContent = '';
  const r = preset.request;
  buildLegRows(preset.legs, r);
  setAttitudeFields('from', r.from_deg, false);
  setAttitudeFields('to', r.to_deg, true);
  $('stance-measured').checked = true;
  $('standing-fields').hidden = true;
}

function readNumber(el, what) {
  const v = Number(el.value);
  if (el.value.trim() === '' || !Number.isFinite(v)) throw new Error(`${what} is not a number`);
  return v;
}

function formRequest() {
  const n = state.legCount;
  const joints = [];
  const grounded = [];
  for (let i = 1; i <= n; i++) {
    grounded.push(document.querySelector(`[data-grounded-leg="${i}"]`).checked);
    joints.push([0, 1, 2].map((j) => readNumber(document.querySelector(`[data-joint-leg="${i}"][data-joint="${j}"]`), `leg ${i} θ${j + 1}`)));
  }
  const triple = (prefix) => ['yaw', 'pitch', 'roll'].map((name) => readNumber($(`${prefix}-${name}`), `${prefix === 'from' ? 'start' : 'target'} ${name}`));
  const stance = $('stance-standing').checked
    ? { standing: { height_m: readNumber($('stand-height'), 'standing height'), spread_m: readNumber($('stand-spread'), 'standing spread') } }
    : { joints_deg: joints };
  const choice = $('period-choice').value;
  const period = choice === 'fixed' ? { fixed: readNumber($('period-fixed'), 'period') } : choice;
  return {
    robot: state.robotFile ? { file: state.robotFile } : { preset: currentPreset().name },
    stance, grounded, from_deg: triple('from'), to_deg: triple('to'),
    translate_cm: ['x', 'y', 'z'].map((a) => readNumber($(`move-${a}`), `body translation ${a}`)),
    method: $('method').value, period,
  };
}

// ---------------------------------------------------------------------------------------------
// Planning.
let timer = null;
let inflight = null;
let seq = 0;

function schedulePlan() {
  clearTimeout(timer);
  document.body.dataset.planState = 'pending';
  timer = setTimeout(requestPlan, DEBOUNCE_MS);
}

async function requestPlan() {
  let request;
  try {
    request = formRequest();
  } catch (e) {
    showRefusal({ kind: 'bad_request', message: e.message }, null);
    return;
  }
  const mine = ++seq;
  if (inflight) inflight.abort();
  inflight = new AbortController();
  state.requestCount += 1;
  state.lastRequest = request;
  document.body.dataset.planState = 'planning';
  $('status').textContent = 'planning';
  let reply, body;
  try {
    reply = await fetch('/api/plan', {
      method: 'POST', headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify(request), signal: inflight.signal,
    });
    body = await reply.json();
  } catch (e) {
    if (e.name === 'AbortError') return;
    if (mine !== seq) return;
    showRefusal({ kind: 'network', message: `the viewer's server did not answer: ${e.message}` }, request);
    return;
  }
  if (mine !== seq) return; // a newer request is on its way
  if (reply.ok) showPlan(body, request);
  else showRefusal(body.error || { kind: 'unknown', message: `HTTP ${reply.status}` }, request);
}

function showPlan(plan, request) {
  state.plan = plan;
  state.refusal = null;
  state.planCount += 1;
  $('refusal').hidden = true;
  document.querySelectorAll('#legs-table tr.refused').forEach((tr) => tr.classList.remove('refused'));
  clearDynamic();
  buildRobot(plan.samples[0].points_m, plan.roles, []);
  buildPlanOverlays(plan);
  $('period').textContent = plan.period_s.toFixed(5);
  $('period').dataset.periodS = String(plan.period_s);
  $('min-margin').textContent = (plan.report.min_margin_m * 100).toFixed(2);
  const roles = $('roles');
  roles.innerHTML = '';
  plan.roles.forEach((role, i) => {
    const li = document.createElement('li');
    li.dataset.leg = String(i + 1);
    li.dataset.legRole = role;
    li.textContent = `leg ${i + 1}: ${role}${plan.footholds_m[i] ? ' (steps)' : ''}`;
    roles.appendChild(li);
  });
  $('report').textContent = plan.report.text;
  $('status').textContent = `planned: ${plan.samples.length} samples at ${plan.rate_hz.toFixed(1)} Hz`;
  document.body.dataset.planState = 'planned';
  document.body.dataset.planCount = String(state.planCount);
  state.time = 0;
  showTime(0);
}

// A refusal in words: which leg, what stops it, where on the path.
function refusalWords(err) {
  const leg = err.leg ? `Leg ${err.leg}` : null;
  const joint = err.joint ? `its ${err.joint} joint` : null;
  const where = Number.isFinite(err.at_s) ? ` ${(err.at_s * 100).toFixed(0)}% of the way to the target` :
    Number.isFinite(err.time_s) ? ` at t = ${err.time_s.toFixed(3)} s` : '';
  if (err.kind === 'bad_request') return `The request cannot be planned as it stands: ${err.message}`;
  if (err.kind === 'invalid_robot') return 'The robot file does not describe a valid robot.';
  if (err.blocked && err.blocked.length) {
    const parts = err.blocked.map((b) => `leg ${b.leg} cannot keep its foot fixed from ${(b.at_s * 100).toFixed(0)}% of the way (${b.cause})`);
    return `Too few legs can hold the body through this change: ${parts.join('; ')}.`;
  }
  if (leg && joint) return `${leg} would push ${joint} past its ${err.reason || 'limit'}${where}.`;
  if (leg) return `${leg}: ${err.reason || 'refused'}${where}.`;
  if (err.reason) return `Refused: ${err.reason}${where}.`;
  return 'The planner refused this request.';
}

function showRefusal(err, request) {
  // Every leg the refusal names: those that cannot support (with their reasons), or its one leg.
  const refused = err.blocked && err.blocked.length ? err.blocked.map((b) => b.leg) : err.leg ? [err.leg] : [];
  state.refusedLegs = refused;
  state.plan = null;
  state.refusal = err;
  document.body.dataset.planState = 'refused';
  $('refusal').hidden = false;
  $('refusal').dataset.leg = err.leg ? String(err.leg) : '';
  $('refusal').dataset.kind = err.kind || '';
  $('refusal-title').textContent = refused.length > 1 ? `Refused: legs ${refused.join(', ')} cannot hold` : err.leg ? `Refused at leg ${err.leg}` : 'Refused';
  $('refusal-words').textContent = refusalWords(err);
  $('refusal-message').textContent = err.message;
  $('status').textContent = 'refused';
  $('period').textContent = '–';
  delete $('period').dataset.periodS;
  $('min-margin').textContent = '–';
  $('roles').innerHTML = '';
  $('report').textContent = err.message;
  document.querySelectorAll('#legs-table tr').forEach((tr) => tr.classList.toggle('refused', refused.includes(Number(tr.dataset.leg))));
  clearDynamic();
  if (err.preview) {
    const roles = (request?.grounded || []).map((g) => (g ? 'support' : 'air'));
    buildRobot(err.preview.points_m, roles, refused);
    poseRobot(err.preview.points_m);
  } else {
    state.legsInScene = 0;
    state.sceneRoles = [];
  }
  drawPlots();
}

// ---------------------------------------------------------------------------------------------
// Wiring.
function onFormChange() { schedulePlan(); }

['to-yaw', 'to-pitch', 'to-roll', 'move-x', 'move-y', 'move-z'].forEach((id) => $(id).addEventListener('input', () => {
  $(`${id}-value`).textContent = $(id).value;
  onFormChange();
}));
$('controls').addEventListener('change', (e) => {
  if (e.target.id === 'robot') { loadPresetIntoForm(); schedulePlan(); return; }
  if (e.target.id === 'robot-file') return;
  if (e.target.name === 'stance') $('standing-fields').hidden = !$('stance-standing').checked;
  if (e.target.id === 'period-choice') $('period-fixed-label').hidden = $('period-choice').value !== 'fixed';
  onFormChange();
});
$('controls').addEventListener('input', (e) => {
  if (e.target.type === 'number') onFormChange();
});
$('robot-file').addEventListener('change', async () => {
  const file = $('robot-file').files[0];
  if (!file) return;
  try {
    const text = await file.text();
    const robot = JSON.parse(text);
    const n = Array.isArray(robot.legs) ? robot.legs.length : 0;
    state.robotFile = robot;
    $('robot-file-name').textContent = `${file.name}: ${n} legs (the start is standing; edit it below)`;
    buildLegRows(n, null);
    $('stance-standing').checked = true;
    $('standing-fields').hidden = false;
    schedulePlan();
  } catch (e) {
    showRefusal({ kind: 'bad_request', message: `${file.name} is not JSON: ${e.message}` }, null);
  }
});

async function start() {
  requestAnimationFrame(frame);
  try {
    const reply = await fetch('/api/presets');
    const body = await reply.json();
    state.presets = body.presets;
  } catch (e) {
    $('status').textContent = `cannot load the presets: ${e.message}`;
    return;
  }
  const select = $('robot');
  for (const p of state.presets) {
    const opt = document.createElement('option');
    opt.value = p.name; opt.textContent = p.label;
    select.appendChild(opt);
  }
  loadPresetIntoForm();
  requestPlan();
}
start();

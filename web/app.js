// The configurator page: load a GLB, resize it live with three sliders.
// window.sarApp exposes the state for tests and the benchmark (web/tools/browser.mjs, bench.mjs).

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { RoomEnvironment } from 'three/addons/environments/RoomEnvironment.js';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';

import { prepare } from './sar-three.js';
import { createResizer, mapCoordinate, resizePositions, sizeNames } from './sar-runtime.js';

const NAMES = ['width', 'depth', 'height'];
const AXIS_COLORS = [0xe5484d, 0x30a46c, 0x3e63dd];
const $ = (id) => document.getElementById(id);

const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
renderer.setSize(window.innerWidth, window.innerHeight);
$('view').appendChild(renderer.domElement);

const scene = new THREE.Scene();
scene.background = new THREE.Color(0xeef0f3);
// soft studio light: an environment for the PBR materials, a sky light and a sun
scene.environment = new THREE.PMREMGenerator(renderer).fromScene(new RoomEnvironment(), 0.04).texture;
scene.add(new THREE.HemisphereLight(0xffffff, 0x8d8d8d, 1.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.8);
sun.position.set(3, 5, 4);
scene.add(sun);
const camera = new THREE.PerspectiveCamera(40, window.innerWidth / window.innerHeight, 0.01, 1e6);
const controls = new OrbitControls(camera, renderer.domElement);
controls.addEventListener('change', render);

const state = {
  name: null, root: null, display: null, controller: null, recipe: null, up: 'y',
  extents: [1, 1, 1], min: [0, 0, 0], max: [1, 1, 1], size: [null, null, null],
  mode: 'sar', anchor: 'center', showSlabs: 'off', slabs: null, grid: null, error: null,
  renders: 0, unit: '',
};

function render() {
  renderer.render(scene, camera);
  state.renders += 1;
}

// keep the model clear of the panel: shift the picture right by half the panel's width
function placeView() {
  const w = window.innerWidth;
  const h = window.innerHeight;
  camera.aspect = w / h;
  const shift = w > 720 ? ($('panel').offsetWidth + 24) / 2 : 0;
  camera.setViewOffset(w, h, -shift, 0, w, h);
  camera.updateProjectionMatrix();
}

window.addEventListener('resize', () => {
  placeView();
  renderer.setSize(window.innerWidth, window.innerHeight);
  render();
});

function show(id, text) {
  $(id).textContent = text || '';
  $(id).classList.toggle('show', Boolean(text));
}

function fmt(value) {
  return `${Number(value.toPrecision(4))}${state.unit ? ` ${state.unit}` : ''}`;
}

// which slider drives each axis x, y, z: width is x, height is the up axis
function sliderOf(axis) {
  return sizeNames(state.up)[axis];
}

function setup(root, name) {
  if (state.display) scene.remove(state.display);
  if (state.grid) scene.remove(state.grid);
  state.name = name;
  state.root = root;
  state.controller = prepare(root);
  const c = state.controller;
  state.recipe = c.recipe;
  state.up = c.recipe ? c.recipe.up : 'y';
  state.unit = c.recipe?.unit ? ({ centimeters: 'cm', millimeters: 'mm', meters: 'm' }[c.recipe.unit] ?? c.recipe.unit) : '';
  state.mode = c.recipe ? state.mode : 'naive';
  state.error = null;
  const display = new THREE.Group();
  if (state.up === 'z') display.rotation.x = -Math.PI / 2; // Z-up files stand upright
  display.add(root);
  state.display = display;
  scene.add(display);
  state.slabs = new THREE.Group();
  state.slabs.matrixAutoUpdate = false;
  if (c.recipe?.frame) {
    const f = c.recipe.frame; // file = F^T frame: the columns of the matrix are F's rows
    state.slabs.matrix.set(f[0][0], f[1][0], f[2][0], 0, f[0][1], f[1][1], f[2][1], 0, f[0][2], f[1][2], f[2][2], 0, 0, 0, 0, 1);
  }
  display.add(state.slabs);

  for (let i = 0; i < 3; i++) {
    const axis = c.recipe?.axes[i];
    const extent = axis ? axis.extent : c.bounds.hi[i] - c.bounds.lo[i];
    state.extents[i] = extent;
    const step = extent / 1000 || 1;
    // strictly above the minimum: a size at the minimum is refused
    const low = axis ? axis.minExtent + step : 0.25 * extent;
    const high = axis ? Math.min(3 * extent, axis.maxExtent - step) : 3 * extent;
    const fixed = axis ? axis.activeLength === 0 || !(high > low) : !(extent > 0);
    state.min[i] = fixed ? extent : Math.min(low, extent);
    state.max[i] = fixed ? extent : Math.max(high, extent);
    const slider = $(sliderOf(i));
    slider.min = state.min[i];
    slider.max = state.max[i];
    slider.step = 'any'; // a stepped range would snap the file's own size off the grid
    slider.value = extent;
    slider.disabled = fixed;
    slider.dataset.axis = String(i);
    $(`${sliderOf(i)}-row`).classList.toggle('fixed', fixed);
    $(`${sliderOf(i)}-min`).textContent = fixed ? 'fixed: nothing stretches' : `min ${fmt(state.min[i])}${axis ? '' : ' (naive)'}`;
    $(`${sliderOf(i)}-max`).textContent = fixed ? '' : `max ${fmt(state.max[i])}`;
  }
  // the slider order on the page is width, depth, height whatever the up axis
  state.size = [null, null, null];
  $('mode-sar').disabled = !c.recipe;
  $('mode-sar').checked = state.mode === 'sar';
  $('mode-naive').checked = state.mode === 'naive';
  show('notice', c.notice);
  show('error', '');
  const vertices = c.meshes.reduce((n, m) => n + m.geometry.attributes.position.count, 0);
  $('model-name').textContent = `${name}: ${c.meshes.length} part(s), ${vertices.toLocaleString('en')} vertices` +
    (c.recipe ? `, ${c.recipe.axes.reduce((n, a) => n + a.slabs.length, 0)} active slabs` : '');
  fitCamera();
  apply();
}

function fitCamera() {
  const box = new THREE.Box3().setFromObject(state.display);
  const size = box.getSize(new THREE.Vector3());
  const center = box.getCenter(new THREE.Vector3());
  const radius = 0.5 * size.length() || 1; // of the bounding sphere
  // some room for the sliders to grow the model
  const distance = 1.45 * radius / Math.tan(THREE.MathUtils.degToRad(camera.fov / 2));
  placeView();
  camera.position.copy(center).add(new THREE.Vector3(0.55, 0.42, 1).normalize().multiplyScalar(distance));
  camera.near = distance / 100;
  camera.far = distance * 100;
  camera.updateProjectionMatrix();
  controls.target.copy(center);
  controls.update();
  if (state.grid) scene.remove(state.grid);
  state.grid = new THREE.GridHelper(radius * 12, 24, 0xb8bec8, 0xd3d7de);
  state.grid.position.set(center.x, box.min.y, center.z);
  scene.add(state.grid);
}

function readSliders() {
  for (let i = 0; i < 3; i++) {
    const value = Number($(sliderOf(i)).value);
    state.size[i] = Math.abs(value - state.extents[i]) <= 1e-9 * state.extents[i] ? null : value;
  }
}

function apply() {
  const c = state.controller;
  if (!c) return;
  readSliders();
  const mode = state.mode === 'sar' && c.recipe ? 'sar' : 'naive';
  const started = performance.now();
  try {
    c.resize(state.size, { anchor: state.anchor, mode });
    state.error = null;
    show('error', '');
  } catch (error) {
    state.error = error.message;
    show('error', error.message);
  }
  const took = performance.now() - started;
  for (let i = 0; i < 3; i++) {
    const value = state.size[i] ?? state.extents[i];
    $(`${sliderOf(i)}-value`).textContent = fmt(value);
  }
  drawSlabs(mode);
  $('stats').textContent = `last step ${took.toFixed(2)} ms (${mode === 'sar' ? 'structure-aware' : 'naive scaling'})`;
  render();
}

// where a coordinate of axis i goes under the current map
function mapper(mode) {
  const c = state.controller;
  if (mode === 'sar') return (i, x) => mapCoordinate(c.recipe, i, x, state.size, { anchor: state.anchor });
  const { lo, hi } = c.bounds;
  return (i, x) => {
    if (state.size[i] == null) return x;
    const pivot = state.anchor === 'min' ? lo[i] : state.anchor === 'max' ? hi[i] : 0.5 * (lo[i] + hi[i]);
    return pivot + (x - pivot) * (state.size[i] / (hi[i] - lo[i]));
  };
}

function drawSlabs(mode) {
  const group = state.slabs;
  while (group.children.length) {
    const child = group.children.pop();
    child.geometry.dispose();
  }
  const recipe = state.recipe;
  if (state.showSlabs === 'off' || !recipe) return;
  const f = mapper(mode);
  const ranges = recipe.axes.map((a, i) => [f(i, a.lo), f(i, a.hi)]);
  recipe.axes.forEach((axis, i) => {
    if (state.showSlabs !== 'all' && state.showSlabs !== sliderOf(i)) return;
    for (const [lo, hi] of axis.slabs) {
      const a = f(i, lo);
      const b = f(i, hi);
      const lengths = ranges.map(([p, q]) => (q - p) * 1.02);
      const centre = ranges.map(([p, q]) => 0.5 * (p + q));
      lengths[i] = Math.max(b - a, 1e-6 * state.extents[i]);
      centre[i] = 0.5 * (a + b);
      const geometry = new THREE.BoxGeometry(...lengths);
      const box = new THREE.Mesh(geometry, new THREE.MeshBasicMaterial({ color: AXIS_COLORS[i], transparent: true,
        opacity: 0.22, depthWrite: false, side: THREE.DoubleSide }));
      box.position.set(...centre);
      box.renderOrder = 2;
      const edges = new THREE.LineSegments(new THREE.EdgesGeometry(geometry), new THREE.LineBasicMaterial({
        color: AXIS_COLORS[i], transparent: true, opacity: 0.7 }));
      edges.position.copy(box.position);
      group.add(box, edges);
    }
  });
}

const loader = new GLTFLoader();

// Load a GLB from bytes; whatever goes wrong is shown on the page and rejects the promise.
function loadBuffer(buffer, name) {
  return new Promise((resolve, reject) => {
    const fail = (what, error) => {
      const message = `${what} ${name}: ${error?.message ?? error}`;
      show('error', message);
      reject(new Error(message));
    };
    const loaded = (gltf) => {
      try {
        setup(gltf.scene, name);
        resolve(window.sarApp.state());
      } catch (error) {
        fail('cannot use', error);
      }
    };
    try {
      loader.parse(buffer, '', loaded, (error) => fail('cannot read as GLB', error));
    } catch (error) { // three throws some parse errors instead of calling back
      fail('cannot read as GLB', error);
    }
  });
}

async function loadURL(url) {
  const response = await fetch(url);
  if (!response.ok) {
    const message = `cannot load ${url}: HTTP ${response.status}`;
    show('error', message);
    throw new Error(message);
  }
  return loadBuffer(await response.arrayBuffer(), decodeURIComponent(url.split('/').pop()));
}

// ---- controls
for (const name of NAMES) $(name).addEventListener('input', apply);
for (const id of ['mode-sar', 'mode-naive']) {
  $(id).addEventListener('change', () => { state.mode = $('mode-sar').checked ? 'sar' : 'naive'; apply(); });
}
$('slabs').addEventListener('change', () => { state.showSlabs = $('slabs').value; apply(); });
$('anchor').addEventListener('change', () => { state.anchor = $('anchor').value; apply(); });
$('reset').addEventListener('click', () => {
  for (let i = 0; i < 3; i++) $(sliderOf(i)).value = state.extents[i];
  apply();
});
$('open').addEventListener('click', () => $('file').click());
$('file').addEventListener('change', async () => {
  const file = $('file').files[0];
  if (file) await loadBuffer(await file.arrayBuffer(), file.name).catch(() => {});
});
$('examples').addEventListener('change', () => loadURL($('examples').value).catch(() => {}));
let dragDepth = 0;
window.addEventListener('dragenter', (e) => { e.preventDefault(); dragDepth += 1; $('drop').classList.add('show'); });
window.addEventListener('dragleave', () => { dragDepth -= 1; if (dragDepth <= 0) $('drop').classList.remove('show'); });
window.addEventListener('dragover', (e) => e.preventDefault());
window.addEventListener('drop', async (e) => {
  e.preventDefault();
  dragDepth = 0;
  $('drop').classList.remove('show');
  const file = [...(e.dataTransfer?.files ?? [])].find((f) => f.name.toLowerCase().endsWith('.glb')) ?? e.dataTransfer?.files?.[0];
  if (file) await loadBuffer(await file.arrayBuffer(), file.name).catch(() => {});
});

// ---- the benchmark: one slider step against copying the position arrays
function benchmark({ steps = 200, rounds = 5 } = {}) {
  const c = state.controller;
  if (!c?.recipe) throw new Error('the benchmark needs a model with a SAR recipe');
  const meshes = c.meshes;
  const arrays = meshes.map((m) => m.geometry.attributes.position.array);
  const copies = arrays.map((a) => new Float32Array(a.length));
  const vertices = arrays.reduce((n, a) => n + a.length / 3, 0);
  const axis = c.recipe.axes.findIndex((a) => a.slabs.length > 0);
  const extent = c.recipe.axes[axis].extent;
  const sizeAt = (k) => {
    const size = [null, null, null];
    size[axis] = extent * (1.1 + 0.4 * ((k % 50) / 50));
    return size;
  };
  const resizers = meshes.map((m) => {
    const a = m.geometry.attributes;
    return createResizer(a.position.array, c.recipe, { sample: c.recipe.sample ? a[c.recipe.sample.toLowerCase()].array : null });
  });
  const sample = (m) => (c.recipe.sample ? m.geometry.attributes[c.recipe.sample.toLowerCase()].array : null);
  const time = (fn) => {
    const per = [];
    for (let r = 0; r < rounds; r++) {
      const t0 = performance.now();
      for (let k = 0; k < steps; k++) fn(k);
      per.push((performance.now() - t0) / steps);
    }
    per.sort((p, q) => p - q);
    return { median: per[Math.floor(per.length / 2)], best: per[0] };
  };
  const copy = time(() => { for (let j = 0; j < arrays.length; j++) copies[j].set(arrays[j]); });
  const step = time((k) => { for (let j = 0; j < resizers.length; j++) resizers[j].resize(sizeAt(k), { anchor: 'center', positions: copies[j] }); });
  const full = time((k) => c.resize(sizeAt(k), { anchor: 'center', mode: 'sar' }));
  const oneShot = time((k) => {
    for (let j = 0; j < meshes.length; j++) {
      resizePositions(arrays[j], c.recipe, sizeAt(k), { anchor: 'center', sample: sample(meshes[j]), out: copies[j] });
    }
  });
  const naive = time((k) => c.resize(sizeAt(k), { anchor: 'center', mode: 'naive' }));
  c.reset();
  apply();
  const figures = { copy, step, full_step: full, one_shot: oneShot, naive_full_step: naive };
  const out = { vertices, steps, rounds, cross_origin_isolated: self.crossOriginIsolated };
  for (const [name, t] of Object.entries(figures)) {
    out[`${name}_ms`] = t.median;
    out[`${name}_best_ms`] = t.best;
  }
  return out;
}

// ---- hooks for tests and the benchmark
function boundingBox() {
  const box = new THREE.Box3();
  for (const mesh of state.controller?.meshes ?? []) {
    mesh.geometry.computeBoundingBox();
    box.union(mesh.geometry.boundingBox); // the file's space: every node is the identity
  }
  return { min: box.min.toArray(), max: box.max.toArray(), size: box.getSize(new THREE.Vector3()).toArray() };
}

let resolveReady;
const ready = new Promise((resolve) => { resolveReady = resolve; });

window.sarApp = {
  ready,
  loadURL,
  loadBuffer,
  boundingBox,
  benchmark,
  render,
  state: () => ({
    name: state.name, up: state.up, mode: state.mode, anchor: state.anchor, hasRecipe: Boolean(state.recipe),
    notice: state.controller?.notice ?? null, error: state.error, extents: state.extents.slice(),
    min: state.min.slice(), max: state.max.slice(), size: state.size.slice(), renders: state.renders,
    slabBoxes: state.slabs ? state.slabs.children.filter((c) => c.isMesh).length : 0,
    sliders: Object.fromEntries(NAMES.map((n) => [n, { axis: Number($(n).dataset.axis), value: Number($(n).value),
      min: Number($(n).min), max: Number($(n).max), disabled: $(n).disabled }])),
  }),
};

async function start() {
  const params = new URLSearchParams(location.search);
  if (params.get('anchor')) $('anchor').value = params.get('anchor');
  state.anchor = $('anchor').value;
  if (params.get('slabs')) $('slabs').value = params.get('slabs');
  state.showSlabs = $('slabs').value;
  let examples = [];
  try {
    const response = await fetch('./examples/index.json');
    if (response.ok) examples = (await response.json()).filter((e) => typeof e?.file === 'string');
  } catch { /* no examples: the page still takes a dropped GLB */ }
  for (const example of examples) {
    const option = document.createElement('option');
    option.value = `./examples/${example.file}`;
    option.textContent = example.name;
    $('examples').appendChild(option);
  }
  $('examples').hidden = examples.length === 0;
  const model = params.get('model') ?? (examples[0] ? `./examples/${examples[0].file}` : null);
  if (!model) {
    $('model-name').textContent = 'no built-in example here (make web builds them): drop a GLB on the page';
    render();
    resolveReady(window.sarApp.state());
    return;
  }
  if ([...$('examples').options].some((o) => o.value === model)) $('examples').value = model;
  try {
    await loadURL(model);
  } catch { /* shown on the page */ }
  resolveReady(window.sarApp.state());
}

start();

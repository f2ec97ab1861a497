// The configurator page: load a GLB, resize it live with three sliders and one per named
// dimension the recipe carries (seat height, arm width...), download the size made.
// window.sarApp exposes the state for tests and the benchmark (web/tools/browser.mjs, bench.mjs).

performance.mark('sar:module');

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';

import { resizedGLB } from './sar-glb.js';
import { benchmark as stepBenchmark } from './sar-bench.js';
import { createFraming } from './sar-framing.js';
import { drawOverlay } from './sar-overlay.js';
import { dimensionLabel, number, unitLabel } from './sar-text.js';
import { prepare } from './sar-three.js';
import { dimensionMaps, mapCoordinate, sizeNames } from './sar-runtime.js';

const NAMES = ['width', 'depth', 'height'];
const $ = (id) => document.getElementById(id);

// A model without a material (an STL through sar export-runtime) would get glTF's default, a
// white metal, which draws as a flat silhouette under plain lights: a matt warm grey instead.
const DEFAULT_MATERIAL = new THREE.MeshStandardMaterial({ color: 0xb9b2a7, roughness: 0.6, metalness: 0, name: 'sar-default' });

const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
renderer.setSize(window.innerWidth, window.innerHeight);
$('view').appendChild(renderer.domElement);

const scene = new THREE.Scene();
scene.background = new THREE.Color(0xeef0f3);
// Plain lights: a sky/ground light, a key light and a fill from the other side. A PBR
// environment (three's PMREM of a room) looks a little richer but costs 3.8 s of software
// rendering in headless Chromium before the first frame (docs/web.md, "time to ready").
scene.add(new THREE.HemisphereLight(0xffffff, 0x9a948a, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 2.0);
sun.position.set(3, 5, 4);
scene.add(sun);
const fill = new THREE.DirectionalLight(0xffffff, 0.7);
fill.position.set(-4, 2, -3);
scene.add(fill);
const camera = new THREE.PerspectiveCamera(40, window.innerWidth / window.innerHeight, 0.01, 1e6);
const controls = new OrbitControls(camera, renderer.domElement);
controls.addEventListener('change', render);

const state = {
  name: null, title: null, root: null, display: null, controller: null, recipe: null, up: 'y',
  extents: [1, 1, 1], min: [0, 0, 0], max: [1, 1, 1], size: [null, null, null],
  mode: 'sar', chosenMode: 'sar', anchor: 'center', showSlabs: 'off', slabs: null, grid: null, error: null,
  renders: 0, unit: '', unitStated: false, source: null, parser: null, refits: 0, tween: null,
  downloads: 0, dimensions: [], dims: {}, activeDimension: null, made: [1, 1, 1], sizeSet: [false, false, false], dimSet: {},
};

function render() {
  renderer.render(scene, camera);
  state.renders += 1;
}

const { isPhone, placeView, modelBox, frame, framing } = createFraming({ camera, controls, scene, state, render, panel: $('panel') });

window.addEventListener('resize', () => {
  renderer.setSize(window.innerWidth, window.innerHeight);
  placeView();
  frame({ force: true, animate: false });
});

// ---- text

function show(id, text) {
  $(id).textContent = text || '';
  $(id).classList.toggle('show', Boolean(text));
}

function fmt(value) {
  return `${number(value)}${state.unit ? ` ${state.unit}` : ''}`;
}

// which slider drives each axis x, y, z: width is x, height is the up axis
function sliderOf(axis) {
  return sizeNames(state.up)[axis];
}

function currentSliders() {
  return [0, 1, 2].map((i) => state.size[i] ?? state.extents[i]);
}

function currentSize() {
  return state.made.slice();
}

function summary() {
  const size = currentSize();
  const byName = Object.fromEntries([0, 1, 2].map((i) => [sliderOf(i), size[i]]));
  const text = NAMES.map((n) => number(byName[n])).join(' × ');
  $('summary-name').textContent = state.title ?? state.name ?? '';
  $('summary-size').textContent = `${text}${state.unit ? ` ${state.unit}` : ''}`;
  $('download').disabled = !state.controller || Boolean(state.error) || !state.source;
  return byName;
}

// ---- a model

// glTF primitives without a material get the default lit one
function defaultMaterials(root, parser) {
  let count = 0;
  root.traverse((o) => {
    if (!o.isMesh) return;
    const where = parser?.associations.get(o);
    const primitive = where ? parser.json.meshes?.[where.meshes]?.primitives?.[where.primitives] : null;
    if (primitive && primitive.material === undefined) {
      o.material = DEFAULT_MATERIAL.clone();
      o.material.flatShading = !o.geometry.attributes.normal; // faces then shade by their own normal
      count += 1;
    }
  });
  return count;
}

function setup(root, name, { source = null, parser = null, title = null } = {}) {
  if (state.display) scene.remove(state.display);
  state.tween = null;
  state.name = name;
  state.title = title ?? name;
  state.root = root;
  state.source = source;
  state.parser = parser;
  state.defaultMaterials = defaultMaterials(root, parser);
  state.controller = prepare(root);
  const c = state.controller;
  state.recipe = c.recipe;
  state.up = c.recipe ? c.recipe.up : 'y';
  state.unit = unitLabel(c.recipe?.unit);
  state.unitStated = Boolean(state.unit);
  state.mode = c.recipe ? state.chosenMode : 'naive'; // a model without a recipe does not change the choice
  state.error = null;
  const display = new THREE.Group();
  if (state.up === 'z') display.rotation.x = -Math.PI / 2; // Z-up files stand upright (three is Y up)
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
  state.made = state.extents.slice();
  state.sizeSet = [false, false, false];
  dimensionSliders(c.recipe);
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
  $('units').textContent = state.unitStated ? `Sizes in ${state.unit}, as the file states; ${state.up.toUpperCase()} up.`
    : `The file states no unit: sizes are its own numbers; ${state.up.toUpperCase()} up.`;
  selectModel(name);
  placeView();
  apply({ refit: false });
  frame({ force: true });
  render();
}

// A slider per named dimension of the recipe, bounded strictly inside its limits (a length at
// a limit is refused) and, where it has no upper limit, at three times its length as the
// sizes are.
function dimensionSliders(recipe) {
  const holder = $('dims-sliders');
  holder.replaceChildren();
  state.dimensions = recipe ? recipe.dimensions.slice() : [];
  state.dims = {};
  state.dimSet = {};
  state.activeDimension = null;
  for (const dim of state.dimensions) {
    const id = `dim-${dim.name}`;
    const step = dim.length / 1000 || 1;
    const low = Math.min(dim.minLength + step, dim.length);
    const high = Math.max(Math.min(dim.maxLength - step, 3 * dim.length), dim.length);
    const row = document.createElement('div');
    row.className = 'row slider';
    row.id = `${id}-row`;
    const label = document.createElement('label');
    label.htmlFor = id;
    label.append(`${dimensionLabel(dim.name)} `);
    const value = document.createElement('span');
    value.id = `${id}-value`;
    label.append(value);
    const input = document.createElement('input');
    Object.assign(input, { type: 'range', id, min: String(low), max: String(high), step: 'any', value: String(dim.length) });
    input.dataset.dimension = dim.name;
    input.dataset.axis = String(dim.index);
    input.title = `${dimensionLabel(dim.name)}: along the ${sliderOf(dim.index)}, ${dim.ranges.length > 1 ? `${dim.ranges.length} ranges (mirrored)` : 'one range'}`;
    input.addEventListener('input', () => {
      state.activeDimension = dim.name;
      state.dimSet[dim.name] = true;
      apply();
    });
    const range = document.createElement('div');
    range.className = 'range';
    const min = document.createElement('span');
    min.id = `${id}-min`;
    min.textContent = `min ${fmt(low)}`;
    const max = document.createElement('span');
    max.id = `${id}-max`;
    max.textContent = `max ${fmt(high)}`;
    range.append(min, max);
    row.append(label, input, range);
    holder.append(row);
  }
  $('dims').hidden = state.dimensions.length === 0;
}

// the model menu names what is shown: an example, or the file opened or dropped
function selectModel(name) {
  const menu = $('examples');
  menu.querySelector('option[data-opened]')?.remove();
  const example = [...menu.options].find((o) => o.value.split('/').pop() === name);
  if (example) {
    menu.value = example.value;
  } else {
    const option = new Option(`${name} (your file)`, '', true, true);
    option.dataset.opened = 'true';
    menu.prepend(option);
    menu.value = '';
  }
  menu.hidden = false;
}

function readSliders() {
  // a size slider the user has not moved follows the size the dimensions make (it sets none)
  for (let i = 0; i < 3; i++) {
    const value = Number($(sliderOf(i)).value);
    state.size[i] = !state.sizeSet[i] || Math.abs(value - state.extents[i]) <= 1e-9 * state.extents[i] ? null : value;
  }
  // only the dimensions the user moved off the file's length are set (as `sar resize --dim`
  // would be); the others follow the shape (the arms' height rises with the seat's)
  state.dims = {};
  for (const dim of state.dimensions) {
    if (!state.dimSet[dim.name]) continue;
    const value = Number($(`dim-${dim.name}`).value);
    if (Math.abs(value - dim.length) > 1e-9 * dim.length) state.dims[dim.name] = value;
  }
}

// the overall size a resize makes: a dimension set alone changes its axis' extent too
function madeSize(mode) {
  const c = state.controller;
  if (!c?.recipe || !Object.keys(state.dims).length) return currentSliders();
  try {
    const maps = dimensionMaps(c.recipe, state.size, state.dims, { anchor: state.anchor });
    return [0, 1, 2].map((i) => state.size[i] ?? (maps.dimensioned[i] ? state.extents[i] + maps.deltas[i] : state.extents[i]));
  } catch {
    return mode === 'sar' ? state.made.slice() : currentSliders(); // refused: the shape stays as it was
  }
}

function apply({ refit = true } = {}) {
  const c = state.controller;
  if (!c) return;
  readSliders();
  const mode = state.mode === 'sar' && c.recipe ? 'sar' : 'naive';
  const started = performance.now();
  try {
    c.resize(state.size, { anchor: state.anchor, mode, dims: state.dims });
    state.error = null;
    show('error', '');
    state.made = madeSize(mode);
  } catch (error) {
    state.error = error.message;
    show('error', error.message);
  }
  const took = performance.now() - started;
  for (let i = 0; i < 3; i++) {
    $(`${sliderOf(i)}-value`).textContent = fmt(state.made[i]);
    if (!state.sizeSet[i]) $(sliderOf(i)).value = state.made[i];
  }
  const f = state.error ? null : mapper(mode);
  for (const dim of state.dimensions) {
    const input = $(`dim-${dim.name}`);
    if (!state.dimSet[dim.name] && f) {
      // its length in the shape made: the mean of its ranges' (mirrored arms are alike)
      const i = dim.index;
      input.value = dim.ranges.reduce((sum, [lo, hi]) => sum + f(i, hi) - f(i, lo), 0) / dim.ranges.length;
    }
    $(`dim-${dim.name}-value`).textContent = fmt(Number(input.value));
    $(`dim-${dim.name}-row`).classList.toggle('active', dim.name === state.activeDimension);
  }
  drawSlabs(mode);
  summary();
  $('stats').textContent = `last step ${took.toFixed(2)} ms (${mode === 'sar' ? 'structure-aware' : 'naive scaling'})`;
  if (refit) frame();
  render();
}

// where a coordinate of axis i goes under the current map
function mapper(mode) {
  const c = state.controller;
  if (mode === 'sar') return (i, x) => mapCoordinate(c.recipe, i, x, state.size, { anchor: state.anchor, dims: state.dims });
  const { lo, hi } = c.bounds;
  return (i, x) => {
    const pivot = state.anchor === 'min' ? lo[i] : state.anchor === 'max' ? hi[i] : 0.5 * (lo[i] + hi[i]);
    return pivot + (x - pivot) * (state.made[i] / (hi[i] - lo[i]));
  };
}

function drawSlabs(mode) {
  const active = state.dimensions.find((d) => d.name === state.activeDimension);
  drawOverlay(state.slabs, state.error ? null : state.recipe, mapper(mode), {
    extents: state.extents, dimension: mode === 'sar' ? active : null,
    axes: state.showSlabs === 'off' ? [] : [0, 1, 2].filter((i) => state.showSlabs === 'all' || state.showSlabs === sliderOf(i)),
  });
}

// ---- download: the GLB of this size, made here from the file and the resized arrays

function resizedBytes() {
  const c = state.controller;
  if (!c || !state.source) throw new Error('no model loaded from a file');
  if (state.error) throw new Error(`this size cannot be made: ${state.error}`);
  const primitives = c.meshes.map((mesh) => {
    const where = state.parser?.associations.get(mesh);
    if (!where || where.primitives === undefined) throw new Error(`mesh ${JSON.stringify(mesh.name)} is not a glTF primitive of the file`);
    const a = mesh.geometry.attributes;
    return { mesh: where.meshes, primitive: where.primitives, position: a.position.array,
      uv: a.uv ? a.uv.array : null, normal: a.normal ? a.normal.array : null };
  });
  const mode = state.mode === 'sar' && c.recipe ? 'sar' : 'naive';
  const size = summary();
  return resizedGLB(state.source, primitives, {
    source: state.name, size, unit: state.unit || null, up: state.up, anchor: state.anchor, mode,
    ...(mode === 'sar' && Object.keys(state.dims).length ? { dimensions: { ...state.dims } } : {}),
    method: mode === 'sar' ? 'structure-aware resizing (SARWorkbench)' : 'naive scaling',
  });
}

function downloadName() {
  const stem = (state.name ?? 'model').replace(/\.glb$/i, '');
  const size = currentSize();
  const order = [0, 1, 2].sort((a, b) => NAMES.indexOf(sliderOf(a)) - NAMES.indexOf(sliderOf(b)));
  return `${stem}-${order.map((i) => number(size[i])).join('x')}${state.unit}.glb`;
}

function download() {
  let bytes;
  try {
    bytes = resizedBytes();
  } catch (error) {
    show('error', `cannot download: ${error.message}`);
    return;
  }
  const url = URL.createObjectURL(new Blob([bytes], { type: 'model/gltf-binary' }));
  const link = document.createElement('a');
  link.href = url;
  link.download = downloadName();
  document.body.appendChild(link);
  link.click();
  link.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
  state.downloads += 1;
}

// ---- loading

const loader = new GLTFLoader();

// Load a GLB from bytes; whatever goes wrong is shown on the page and rejects the promise.
function loadBuffer(buffer, name, title = null) {
  return new Promise((resolve, reject) => {
    const fail = (what, error) => {
      const message = `${what} ${name}: ${error?.message ?? error}`;
      show('error', message);
      reject(new Error(message));
    };
    const loaded = (gltf) => {
      try {
        performance.mark('sar:parsed');
        setup(gltf.scene, name, { source: buffer, parser: gltf.parser, title });
        performance.mark('sar:setup');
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

async function loadURL(url, title = null) {
  const response = await fetch(url);
  if (!response.ok) {
    const message = `cannot load ${url}: HTTP ${response.status}`;
    show('error', message);
    throw new Error(message);
  }
  const bytes = await response.arrayBuffer();
  performance.mark('sar:fetched');
  const option = [...$('examples').options].find((o) => o.value === url);
  return loadBuffer(bytes, decodeURIComponent(url.split('/').pop()), title ?? (option && !option.dataset.opened ? option.textContent : null));
}

// ---- controls
for (const name of NAMES) {
  $(name).addEventListener('input', () => {
    state.sizeSet[Number($(name).dataset.axis)] = true;
    apply();
  });
}
for (const id of ['mode-sar', 'mode-naive']) {
  $(id).addEventListener('change', () => {
    state.mode = $('mode-sar').checked ? 'sar' : 'naive';
    state.chosenMode = state.mode;
    apply();
  });
}
$('slabs').addEventListener('change', () => { state.showSlabs = $('slabs').value; apply(); });
$('anchor').addEventListener('change', () => { state.anchor = $('anchor').value; apply(); });
$('reset').addEventListener('click', () => {
  for (let i = 0; i < 3; i++) $(sliderOf(i)).value = state.extents[i];
  for (const dim of state.dimensions) $(`dim-${dim.name}`).value = dim.length;
  state.activeDimension = null;
  state.sizeSet = [false, false, false];
  state.dimSet = {};
  apply();
});
$('download').addEventListener('click', download);
$('toggle').addEventListener('click', () => {
  const collapsed = $('panel').classList.toggle('collapsed');
  $('toggle').setAttribute('aria-expanded', String(!collapsed));
  placeView();
  frame({ force: true, animate: false });
  render();
});
$('open').addEventListener('click', () => $('file').click());
$('file').addEventListener('change', async () => {
  const file = $('file').files[0];
  if (file) await loadBuffer(await file.arrayBuffer(), file.name).catch(() => {});
});
$('examples').addEventListener('change', () => {
  if ($('examples').value) loadURL($('examples').value).catch(() => {});
});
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

// ---- hooks for tests and the benchmark
function boundingBox() {
  const box = new THREE.Box3();
  for (const mesh of state.controller?.meshes ?? []) {
    mesh.geometry.computeBoundingBox();
    box.union(mesh.geometry.boundingBox); // the file's space: every node is the identity
  }
  return { min: box.min.toArray(), max: box.max.toArray(), size: box.getSize(new THREE.Vector3()).toArray() };
}

// milliseconds since the page began loading, per stage (performance marks "sar:...")
function timings() {
  return Object.fromEntries(performance.getEntriesByType('mark').filter((m) => m.name.startsWith('sar:'))
    .map((m) => [m.name.slice(4), m.startTime]));
}

let resolveReady;
const ready = new Promise((resolve) => { resolveReady = resolve; });

// every mesh's positions as they are now, in the file's space (for tests)
function positions() {
  return (state.controller?.meshes ?? []).map((m) => Array.from(m.geometry.attributes.position.array));
}

window.sarApp = {
  ready,
  positions,
  loadURL,
  loadBuffer,
  boundingBox,
  benchmark: (options) => { const out = stepBenchmark(state.controller, options); apply(); return out; },
  render,
  framing,
  timings,
  resizedBytes: () => Array.from(resizedBytes()),
  state: () => ({
    name: state.name, title: state.title, up: state.up, unit: state.unit, unitStated: state.unitStated,
    mode: state.mode, anchor: state.anchor, hasRecipe: Boolean(state.recipe),
    notice: state.controller?.notice ?? null, error: state.error, extents: state.extents.slice(),
    min: state.min.slice(), max: state.max.slice(), size: state.size.slice(), renders: state.renders,
    slabBoxes: state.slabs ? state.slabs.children.filter((c) => c.isMesh && !c.userData.dimension).length : 0,
    dimensionBands: state.slabs ? state.slabs.children.filter((c) => c.isMesh && c.userData.dimension).length : 0,
    defaultMaterials: state.defaultMaterials ?? 0, downloads: state.downloads,
    worldSize: state.display ? modelBox().getSize(new THREE.Vector3()).toArray() : null,
    menu: { value: $('examples').value, text: $('examples').selectedOptions[0]?.textContent ?? null },
    summary: { name: $('summary-name').textContent, size: $('summary-size').textContent, canDownload: !$('download').disabled },
    panel: { collapsed: $('panel').classList.contains('collapsed'), rect: $('panel').getBoundingClientRect().toJSON() },
    sliders: Object.fromEntries(NAMES.map((n) => [n, { axis: Number($(n).dataset.axis), value: Number($(n).value),
      min: Number($(n).min), max: Number($(n).max), disabled: $(n).disabled, text: $(`${n}-value`).textContent,
      range: [$(`${n}-min`).textContent, $(`${n}-max`).textContent] }])),
    made: state.made.slice(), dims: { ...state.dims }, activeDimension: state.activeDimension,
    dimensions: state.dimensions.map((d) => {
      const input = $(`dim-${d.name}`);
      return { name: d.name, axis: d.index, length: d.length, minLength: d.minLength, maxLength: d.maxLength,
        value: Number(input.value), min: Number(input.min), max: Number(input.max), text: $(`dim-${d.name}-value`).textContent,
        label: input.labels[0]?.firstChild?.textContent.trim() ?? null,
        range: [$(`dim-${d.name}-min`).textContent, $(`dim-${d.name}-max`).textContent] };
    }),
  }),
};

async function start() {
  const params = new URLSearchParams(location.search);
  if (params.get('anchor')) $('anchor').value = params.get('anchor');
  state.anchor = $('anchor').value;
  if (params.get('slabs')) $('slabs').value = params.get('slabs');
  state.showSlabs = $('slabs').value;
  // a phone starts with the sheet folded to its summary: the model first
  if (isPhone() && params.get('panel') !== 'open') {
    $('panel').classList.add('collapsed');
    $('toggle').setAttribute('aria-expanded', 'false');
  }
  let examples = [];
  try {
    const response = await fetch('./examples/index.json');
    if (response.ok) examples = (await response.json()).filter((e) => typeof e?.file === 'string');
  } catch { /* no examples: the page still takes a dropped GLB */ }
  performance.mark('sar:index');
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
    placeView();
    render();
    performance.mark('sar:ready');
    resolveReady(window.sarApp.state());
    return;
  }
  try {
    await loadURL(model);
  } catch { /* shown on the page */ }
  performance.mark('sar:ready');
  resolveReady(window.sarApp.state());
}

start();

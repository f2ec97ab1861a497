// A small GLB reader (glTF 2.0 binary) for Node and browsers, without three.js: enough to
// resize a file written by `sar export-runtime` in a build step, a server or a test.

import { parseRecipe } from './sar-runtime.js';

const MAGIC = 0x46546c67; // "glTF"
const JSON_CHUNK = 0x4e4f534a;
const BIN_CHUNK = 0x004e4942;
const COMPONENTS = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };
const ARRAYS = { 5120: Int8Array, 5121: Uint8Array, 5122: Int16Array, 5123: Uint16Array, 5125: Uint32Array, 5126: Float32Array };

/**
 * Read a GLB.
 *
 * @param {ArrayBuffer|Uint8Array} data
 * @returns {{json: object, bin: Uint8Array, recipe: object|null, recipeError: Error|null,
 *   primitives: Array<{name: string, mesh: number, primitive: number, attributes: object,
 *   indices: Uint32Array|Uint16Array|null}>}}
 *   `attributes` maps glTF names (POSITION, TEXCOORD_0, _SAR_UVSHARE_X_GROW...) to flat typed arrays
 *   (copies). `recipe` is the parsed `scenes[0].extras.sar` (null when the file has none;
 *   `recipeError` says why when it is malformed).
 */
export function readGLB(data) {
  const bytes = data instanceof Uint8Array ? data : new Uint8Array(data);
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (bytes.byteLength < 20 || view.getUint32(0, true) !== MAGIC) throw new Error('not a GLB: no glTF header');
  if (view.getUint32(4, true) !== 2) throw new Error(`GLB version ${view.getUint32(4, true)} is not supported (only 2)`);
  const length = Math.min(view.getUint32(8, true), bytes.byteLength);
  let json = null;
  let bin = new Uint8Array(0);
  for (let offset = 12; offset + 8 <= length;) {
    const chunkLength = view.getUint32(offset, true);
    const type = view.getUint32(offset + 4, true);
    const body = bytes.subarray(offset + 8, offset + 8 + chunkLength);
    if (type === JSON_CHUNK && json === null) json = JSON.parse(new TextDecoder().decode(body));
    else if (type === BIN_CHUNK && bin.byteLength === 0) bin = body;
    offset += 8 + chunkLength;
  }
  if (json === null) throw new Error('not a GLB: no JSON chunk');
  const raw = json.scenes?.[json.scene ?? 0]?.extras?.sar;
  let recipe = null;
  let recipeError = null;
  if (raw !== undefined) {
    try {
      recipe = parseRecipe(raw);
    } catch (error) {
      recipeError = error;
    }
  }
  const primitives = [];
  (json.meshes ?? []).forEach((mesh, m) => {
    mesh.primitives.forEach((primitive, p) => {
      const attributes = {};
      for (const [name, index] of Object.entries(primitive.attributes)) attributes[name] = readAccessor(json, bin, index);
      const indices = primitive.indices === undefined ? null : readAccessor(json, bin, primitive.indices);
      primitives.push({ name: mesh.name ?? `mesh${m}`, mesh: m, primitive: p, attributes, indices });
    });
  });
  return { json, bin, recipe, recipeError, primitives };
}

/** One accessor as a flat typed array (a copy; byteStride honoured; no sparse accessors). */
export function readAccessor(json, bin, index) {
  const accessor = json.accessors[index];
  const Type = ARRAYS[accessor.componentType];
  const width = COMPONENTS[accessor.type];
  const out = new Type(accessor.count * width);
  if (accessor.bufferView === undefined) return out;
  if (accessor.sparse) throw new Error(`accessor ${index} is sparse, which this reader does not support`);
  const bufferView = json.bufferViews[accessor.bufferView];
  const start = bin.byteOffset + (bufferView.byteOffset ?? 0) + (accessor.byteOffset ?? 0);
  const size = Type.BYTES_PER_ELEMENT;
  const stride = bufferView.byteStride ?? size * width;
  const view = new DataView(bin.buffer);
  const getters = { 5120: 'getInt8', 5121: 'getUint8', 5122: 'getInt16', 5123: 'getUint16', 5125: 'getUint32', 5126: 'getFloat32' };
  const get = view[getters[accessor.componentType]].bind(view);
  for (let k = 0; k < accessor.count; k++) {
    for (let c = 0; c < width; c++) out[k * width + c] = get(start + k * stride + c * size, true);
  }
  return out;
}

/** GLB bytes of a glTF JSON tree and its binary chunk (each chunk padded to 4 bytes). */
export function writeGLB(json, bin) {
  const text = new TextEncoder().encode(JSON.stringify(json));
  const jsonLength = text.length + (-text.length & 3);
  const binLength = bin && bin.byteLength ? bin.byteLength + (-bin.byteLength & 3) : 0;
  const total = 12 + 8 + jsonLength + (binLength ? 8 + binLength : 0);
  const out = new Uint8Array(total);
  const view = new DataView(out.buffer);
  view.setUint32(0, MAGIC, true);
  view.setUint32(4, 2, true);
  view.setUint32(8, total, true);
  view.setUint32(12, jsonLength, true);
  view.setUint32(16, JSON_CHUNK, true);
  out.set(text, 20);
  out.fill(0x20, 20 + text.length, 20 + jsonLength); // the JSON chunk pads with spaces
  if (binLength) {
    view.setUint32(20 + jsonLength, binLength, true);
    view.setUint32(24 + jsonLength, BIN_CHUNK, true);
    out.set(bin, 28 + jsonLength);
  }
  return out;
}

// Every place a glTF tree names an accessor, as [holder, key] pairs.
function accessorUses(json) {
  const uses = [];
  for (const mesh of json.meshes ?? []) {
    for (const primitive of mesh.primitives ?? []) {
      for (const name of Object.keys(primitive.attributes ?? {})) uses.push([primitive.attributes, name]);
      if (primitive.indices !== undefined) uses.push([primitive, 'indices']);
      for (const target of primitive.targets ?? []) for (const name of Object.keys(target)) uses.push([target, name]);
    }
  }
  for (const skin of json.skins ?? []) if (skin.inverseBindMatrices !== undefined) uses.push([skin, 'inverseBindMatrices']);
  for (const animation of json.animations ?? []) {
    for (const sampler of animation.samplers ?? []) uses.push([sampler, 'input'], [sampler, 'output']);
  }
  return uses;
}

// Keep only the accessors still named and the buffer views they (or images) use, packed anew.
function repack(json, bin) {
  const uses = accessorUses(json);
  const accessorMap = new Map();
  const accessors = [];
  for (const [holder, key] of uses) {
    const old = holder[key];
    if (!accessorMap.has(old)) {
      accessorMap.set(old, accessors.length);
      accessors.push(json.accessors[old]);
    }
    holder[key] = accessorMap.get(old);
  }
  const viewUses = [];
  for (const accessor of accessors) {
    if (accessor.bufferView !== undefined) viewUses.push([accessor, 'bufferView']);
    if (accessor.sparse) viewUses.push([accessor.sparse.indices, 'bufferView'], [accessor.sparse.values, 'bufferView']);
  }
  for (const image of json.images ?? []) if (image.bufferView !== undefined) viewUses.push([image, 'bufferView']);
  const viewMap = new Map();
  const views = [];
  const parts = [];
  let length = 0;
  for (const [holder, key] of viewUses) {
    const old = holder[key];
    if (!viewMap.has(old)) {
      const view = { ...json.bufferViews[old] };
      const data = bin.subarray(view.byteOffset ?? 0, (view.byteOffset ?? 0) + view.byteLength);
      length += -length & 3; // every view starts 4-byte aligned, as float accessors need
      parts.push([length, data]);
      view.byteOffset = length;
      view.buffer = 0;
      length += data.byteLength;
      viewMap.set(old, views.length);
      views.push(view);
    }
    holder[key] = viewMap.get(old);
  }
  const out = new Uint8Array(length + (-length & 3));
  for (const [offset, data] of parts) out.set(data, offset);
  json.accessors = accessors;
  json.bufferViews = views;
  json.buffers = [{ byteLength: out.byteLength }];
  return out;
}

// Write a flat array into an accessor's place in bin (float accessors only), honouring byteStride.
function writeAccessor(json, bin, index, values) {
  const accessor = json.accessors[index];
  const width = COMPONENTS[accessor.type];
  if (accessor.componentType !== 5126 || accessor.sparse || accessor.bufferView === undefined) {
    throw new Error(`accessor ${index} is not a plain float accessor; it cannot be rewritten`);
  }
  if (values.length !== accessor.count * width) {
    throw new Error(`accessor ${index} holds ${accessor.count * width} numbers, got ${values.length}`);
  }
  const view = json.bufferViews[accessor.bufferView];
  const start = bin.byteOffset + (view.byteOffset ?? 0) + (accessor.byteOffset ?? 0);
  const stride = view.byteStride ?? 4 * width;
  const data = new DataView(bin.buffer);
  for (let k = 0; k < accessor.count; k++) {
    for (let c = 0; c < width; c++) data.setFloat32(start + k * stride + 4 * c, values[k * width + c], true);
  }
  if (accessor.min !== undefined || accessor.max !== undefined) { // POSITION must have them
    const lo = new Array(width).fill(Infinity);
    const hi = new Array(width).fill(-Infinity);
    for (let k = 0; k < values.length; k++) {
      const v = Math.fround(values[k]);
      lo[k % width] = Math.min(lo[k % width], v);
      hi[k % width] = Math.max(hi[k % width], v);
    }
    accessor.min = lo;
    accessor.max = hi;
  }
}

/**
 * The GLB of a model at a new size, made in the browser from the file it was loaded from.
 *
 * The positions (and UVs, normals) the run time computed replace the file's; everything
 * else (materials, textures, names, nodes) is kept. The SAR recipe and its vertex attributes
 * (`_SAR_*`) describe the file's own size, so they are left out, and `extras.sarResized`
 * in the scene says what was made instead: a plain GLB of this size.
 *
 * @param {ArrayBuffer|Uint8Array} source  the GLB as loaded.
 * @param {Array<{mesh: number, primitive: number, position: Float32Array, uv?: Float32Array,
 *   normal?: Float32Array}>} primitives  the new vertex data, per glTF mesh and primitive.
 * @param {object} extras  what to record in `scenes[scene].extras.sarResized` (size, unit...).
 * @returns {Uint8Array} the new GLB.
 */
export function resizedGLB(source, primitives, extras = {}) {
  const { json: original, bin: originalBin } = readGLB(source);
  const json = JSON.parse(JSON.stringify(original));
  const bin = Uint8Array.from(originalBin); // a copy: the loaded file stays as it was
  const written = new Set();
  for (const p of primitives) {
    const primitive = json.meshes?.[p.mesh]?.primitives?.[p.primitive];
    if (!primitive) throw new Error(`the GLB has no mesh ${p.mesh} primitive ${p.primitive}`);
    for (const [name, values] of [['POSITION', p.position], ['TEXCOORD_0', p.uv], ['NORMAL', p.normal]]) {
      const index = primitive.attributes[name];
      if (!values || index === undefined) continue;
      // `sar export-runtime` gives every part its own accessors; one shared by two parts
      // would take two different resizes
      if (written.has(index)) throw new Error(`accessor ${index} is shared by two primitives; cannot write both`);
      written.add(index);
      writeAccessor(json, bin, index, values);
    }
  }
  for (const mesh of json.meshes ?? []) {
    for (const primitive of mesh.primitives ?? []) {
      for (const name of Object.keys(primitive.attributes)) if (name.startsWith('_SAR_')) delete primitive.attributes[name];
    }
  }
  const scene = json.scenes?.[json.scene ?? 0];
  if (scene) {
    scene.extras = { ...(scene.extras ?? {}) };
    delete scene.extras.sar;
    scene.extras.sarResized = extras;
  }
  const packed = repack(json, bin);
  json.asset = { ...(json.asset ?? { version: '2.0' }), generator: 'SARWorkbench configurator (sar-glb.js)' };
  return writeGLB(json, packed);
}

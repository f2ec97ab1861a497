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
 *   `attributes` maps glTF names (POSITION, TEXCOORD_0, _SAR_UVRATE_X...) to flat typed arrays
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

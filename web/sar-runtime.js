// SAR run time: structure-aware resizing of a mesh exported by `sar export-runtime`.
//
// An ES module without dependencies, for browsers and Node. The recipe is the GLB's
// `scenes[0].extras.sar`; per axis the map is piecewise linear: slope 1 outside the active
// slabs, slope s = 1 + delta / (sum of active lengths) inside them, delta = target - extent,
// and an anchor (min, center or max of the extent) stays put. It agrees with the Python
// engine's `resize` (SARWorkbench.core.resize) within float32 precision:
//
//   f(x) = x + (s - 1) * (u(x) - u_anchor),   u(x) = sum over active slabs of clip(x, lo, hi) - lo
//
// with u_anchor = 0, half or all of the active length for the anchor min, center or max.
//
// Where the analysis moves small separate parts rigidly, the file carries `_SAR_SAMPLE`: the
// coordinate at which each vertex evaluates u (a rigid part's anchor point), passed as
// `{sample}`. Where it analysed in a rotated "natural" frame, the recipe carries `frame` (rows
// are the frame's axes): u is evaluated on frame coordinates and the displacement turned back.

export const RECIPE_VERSION = 1;
export const AXES = Object.freeze(['x', 'y', 'z']);
export const ANCHORS = Object.freeze(['min', 'center', 'max']);

// "The target equals the current size" (the resize is then the identity), relative to the
// extent: the Python engine's tol.SAME_SIZE.
const SAME_SIZE = 1e-12;

/** A recipe that is not what `sar export-runtime` writes. */
export class RecipeError extends Error {
  constructor(message) {
    super(message);
    this.name = 'RecipeError';
  }
}

/** A size the model cannot take; `axis` (0, 1, 2) and `minimum` or `maximum` say why. */
export class ResizeError extends Error {
  constructor(message, { axis = null, minimum = null, maximum = null } = {}) {
    super(message);
    this.name = 'ResizeError';
    this.axis = axis;
    this.minimum = minimum;
    this.maximum = maximum;
  }
}

/** Names of the x, y, z extents for an up axis: width is x; height is the up axis. */
export function sizeNames(up) {
  return up === 'y' ? ['width', 'height', 'depth'] : ['width', 'depth', 'height'];
}

function isNumber(value) {
  return typeof value === 'number' && Number.isFinite(value);
}

function fmt(value) {
  return String(Number(value.toPrecision(6)));
}

/**
 * Check a recipe and return it in the form the functions here use.
 *
 * @param {object} recipe  `scenes[0].extras.sar` of a GLB (or three's `gltf.scene.userData.sar`).
 * @returns {object} frozen: {version, up, axes: [{name, lo, hi, extent, minExtent, maxExtent,
 *   slabs: [[lo, hi, ratio]], activeLength}], frame (3x3 rows or null), sample (attribute name
 *   or null), uv, unit}
 * @throws {RecipeError} naming the first field that is missing or wrong.
 */
export function parseRecipe(recipe) {
  if (recipe && recipe.parsed === true && Array.isArray(recipe.axes)) return recipe;
  const where = 'SAR recipe';
  if (recipe === null || typeof recipe !== 'object' || Array.isArray(recipe)) {
    throw new RecipeError(`${where} must be an object, got ${recipe === null ? 'null' : typeof recipe}`);
  }
  if (recipe.version !== RECIPE_VERSION) {
    throw new RecipeError(`${where}: version ${JSON.stringify(recipe.version)} is not supported ` +
      `(this run time reads version ${RECIPE_VERSION}; re-export with sar export-runtime)`);
  }
  const up = recipe.up === undefined ? 'z' : recipe.up;
  if (up !== 'y' && up !== 'z') {
    throw new RecipeError(`${where}: up must be "y" or "z", got ${JSON.stringify(recipe.up)}`);
  }
  if (recipe.axes === null || typeof recipe.axes !== 'object') {
    throw new RecipeError(`${where}: axes must be an object with x, y and z`);
  }
  const axes = AXES.map((name, i) => {
    const axis = recipe.axes[name];
    const at = `${where}: axes.${name}`;
    if (axis === null || typeof axis !== 'object') throw new RecipeError(`${at} is missing`);
    for (const key of ['lo', 'hi', 'min_extent']) {
      if (!isNumber(axis[key])) {
        throw new RecipeError(`${at}.${key} must be a finite number, got ${JSON.stringify(axis[key])}`);
      }
    }
    if (!(axis.lo <= axis.hi)) throw new RecipeError(`${at}: lo ${axis.lo} is above hi ${axis.hi}`);
    if (!Array.isArray(axis.slabs)) throw new RecipeError(`${at}.slabs must be a list of [lo, hi, ratio]`);
    let activeLength = 0;
    let previous = -Infinity;
    const slabs = axis.slabs.map((slab, k) => {
      if (!Array.isArray(slab) || slab.length < 2 || !slab.slice(0, 3).every(isNumber)) {
        throw new RecipeError(`${at}.slabs[${k}] must be [lo, hi, ratio] numbers, got ${JSON.stringify(slab)}`);
      }
      const [lo, hi] = slab;
      if (!(hi > lo)) throw new RecipeError(`${at}.slabs[${k}]: hi ${hi} must be above lo ${lo}`);
      if (lo < previous) throw new RecipeError(`${at}.slabs[${k}] overlaps the slab before it (slabs must be sorted and disjoint)`);
      previous = hi;
      activeLength += hi - lo;
      return Object.freeze([lo, hi, slab.length > 2 ? slab[2] : NaN]);
    });
    // lo, hi and their float32 roundings, flat, for the hot loop
    const ends = new Float64Array(4 * slabs.length);
    slabs.forEach(([lo, hi], k) => ends.set([lo, hi, Math.fround(lo), Math.fround(hi)], 4 * k));
    const extent = axis.hi - axis.lo;
    let maxExtent = Infinity;
    if (axis.max_extent !== undefined && axis.max_extent !== null) {
      if (!isNumber(axis.max_extent)) {
        throw new RecipeError(`${at}.max_extent must be a finite number, got ${JSON.stringify(axis.max_extent)}`);
      }
      maxExtent = axis.max_extent;
    }
    if (activeLength === 0) maxExtent = extent;
    if (axis.min_extent > extent + 1e-9 * Math.max(extent, 1) || axis.min_extent < 0) {
      throw new RecipeError(`${at}.min_extent ${axis.min_extent} must lie between 0 and the extent ${extent}`);
    }
    return Object.freeze({ name, index: i, lo: axis.lo, hi: axis.hi, extent, minExtent: axis.min_extent,
      maxExtent, slabs: Object.freeze(slabs), ends, activeLength, strategy: axis.strategy ?? null });
  });
  let frame = null;
  if (recipe.frame !== undefined && recipe.frame !== null) {
    const f = recipe.frame;
    if (!Array.isArray(f) || f.length !== 3 || !f.every((r) => Array.isArray(r) && r.length === 3 && r.every(isNumber))) {
      throw new RecipeError(`${where}: frame must be a 3x3 list of numbers (rows are the frame's axes)`);
    }
    for (let i = 0; i < 3; i++) {
      for (let j = 0; j < 3; j++) {
        const dot = f[i][0] * f[j][0] + f[i][1] * f[j][1] + f[i][2] * f[j][2];
        if (Math.abs(dot - (i === j ? 1 : 0)) > 1e-6) {
          throw new RecipeError(`${where}: frame must be a rotation (orthonormal rows)`);
        }
      }
    }
    frame = Object.freeze(f.map((r) => Object.freeze(r.slice())));
  }
  if (recipe.sample !== undefined && recipe.sample !== null && typeof recipe.sample !== 'string') {
    throw new RecipeError(`${where}: sample must name a vertex attribute, got ${JSON.stringify(recipe.sample)}`);
  }
  return Object.freeze({ parsed: true, version: recipe.version, up, names: Object.freeze(sizeNames(up)),
    axes: Object.freeze(axes), frame, sample: recipe.sample ?? null, uv: recipe.uv ?? null,
    unit: recipe.unit ?? null });
}

function anchorsOf(anchor) {
  const anchors = typeof anchor === 'string' ? [anchor, anchor, anchor] : Array.from(anchor ?? []);
  if (anchors.length !== 3 || !anchors.every((a) => ANCHORS.includes(a))) {
    throw new ResizeError(`anchor must be one of ${ANCHORS.join(', ')} (or three of them), got ${JSON.stringify(anchor)}`);
  }
  return anchors;
}

function sizesOf(size) {
  if (!size || typeof size[Symbol.iterator] !== 'function') {
    throw new ResizeError(`size must be three numbers or null [x, y, z], got ${JSON.stringify(size)}`);
  }
  const sizes = Array.from(size);
  if (sizes.length !== 3) throw new ResizeError(`size must have 3 entries [x, y, z], got ${sizes.length}`);
  return sizes.map((value, i) => {
    if (value === null || value === undefined) return null;
    if (typeof value !== 'number' || !Number.isFinite(value) || value <= 0) {
      throw new ResizeError(`size ${AXES[i]} must be a positive number, got ${JSON.stringify(value)}`);
    }
    return value;
  });
}

/**
 * Slope-minus-one and offset of each axis' map for a target size (Python's `axis_maps`).
 *
 * @param {object} recipe
 * @param {Array<number|null>} size  target extents [x, y, z]; null keeps an axis.
 * @param {{anchor?: string|string[]}} options  "min" (default), "center" or "max", or three.
 * @returns {{stretch: number[], anchorStretch: number[], offset: number[]}}  the map is
 *   f(x) = x + stretch * (u(x) - anchorStretch), i.e. x + stretch * u(x) + offset.
 * @throws {ResizeError} at or below an axis' minimum (or at or above its maximum).
 */
export function axisMaps(recipe, size, { anchor = 'min' } = {}) {
  const r = parseRecipe(recipe);
  const sizes = sizesOf(size);
  const anchors = anchorsOf(anchor);
  const stretch = [0, 0, 0];
  const anchorStretch = [0, 0, 0];
  const offset = [0, 0, 0];
  r.axes.forEach((axis, i) => {
    const target = sizes[i];
    if (target === null) return;
    const delta = target - axis.extent;
    if (Math.abs(delta) <= SAME_SIZE * Math.max(axis.extent, 1)) return;
    const label = `${r.names[i]} (${axis.name})`;
    if (!(axis.activeLength > 0)) {
      throw new ResizeError(`cannot resize ${label} from ${fmt(axis.extent)} to ${fmt(target)}: ` +
        `nothing along ${axis.name} can stretch`, { axis: i, minimum: axis.extent, maximum: axis.extent });
    }
    if (target <= axis.minExtent) {
      throw new ResizeError(`cannot make ${label} ${fmt(target)}: it must stay above ` +
        `${fmt(axis.minExtent)} (the minimum; protected features take that much)`, { axis: i, minimum: axis.minExtent });
    }
    if (target >= axis.maxExtent) {
      throw new ResizeError(`cannot make ${label} ${fmt(target)}: it must stay below ` +
        `${fmt(axis.maxExtent)} (the maximum; beyond it a stretched triangle would fold over)`,
      { axis: i, maximum: axis.maxExtent });
    }
    stretch[i] = delta / axis.activeLength;
    // the anchor's own stretch coordinate (the Python engine's `anchored_stretch`)
    anchorStretch[i] = (anchors[i] === 'min' ? 0 : anchors[i] === 'center' ? 0.5 : 1) * axis.activeLength;
    offset[i] = -stretch[i] * anchorStretch[i];
  });
  return { stretch, anchorStretch, offset };
}

/**
 * u(x) of one axis: the active slab length below the coordinate x.
 *
 * Slab ends are vertex coordinates of the analysed (float64) mesh, the file holds float32: a
 * coordinate that is the float32 rounding of a slab end is taken as that end. Without this, a
 * vertex on the end of a thin slab could land an ulp inside it, and the slope there (thousands
 * for a slab of a few hundredths) would magnify the ulp into a visible step.
 */
export function stretchCoordinate(axis, x) {
  let u = 0;
  const ends = axis.ends;
  for (let k = 0; k < ends.length; k += 4) {
    const lo = ends[k];
    const hi = ends[k + 1];
    const v = x === ends[k + 2] ? lo : x === ends[k + 3] ? hi : x;
    u += (v < lo ? lo : v > hi ? hi : v) - lo;
  }
  return u;
}

function checkArray(name, array, width, count) {
  if (!array || typeof array.length !== 'number') {
    throw new ResizeError(`${name} must be a flat array of numbers (${width} per vertex)`);
  }
  if (array.length % width !== 0 || (count !== undefined && array.length !== count * width)) {
    const expected = count === undefined ? `a multiple of ${width}` : `${count * width} (${width} per vertex)`;
    throw new ResizeError(`${name} has ${array.length} numbers, expected ${expected}`);
  }
  return array.length / width;
}

/**
 * Per vertex and axis, the active slab length below the vertex: u, a (3 n) Float64Array.
 *
 * @param {Float32Array|number[]} positions  x, y, z per vertex (the file's space).
 * @param {object} recipe
 * @param {{sample?: Float32Array}} options  `_SAR_SAMPLE` when the recipe names it.
 */
export function stretchCoordinates(positions, recipe, { sample = null } = {}) {
  const r = parseRecipe(recipe);
  const n = checkArray('positions', positions, 3);
  if (r.sample && !sample) {
    throw new ResizeError(`this model moves small parts rigidly: pass its ${r.sample} vertex attribute as {sample}`);
  }
  if (sample) checkArray('sample', sample, 3, n);
  const u = new Float64Array(3 * n);
  const f = r.frame;
  const [ax, ay, az] = r.axes;
  for (let k = 0; k < n; k++) {
    const o = 3 * k;
    let x;
    let y;
    let z;
    if (sample) {
      x = sample[o]; y = sample[o + 1]; z = sample[o + 2];
    } else if (f) {
      const px = positions[o]; const py = positions[o + 1]; const pz = positions[o + 2];
      x = f[0][0] * px + f[0][1] * py + f[0][2] * pz;
      y = f[1][0] * px + f[1][1] * py + f[1][2] * pz;
      z = f[2][0] * px + f[2][1] * py + f[2][2] * pz;
    } else {
      x = positions[o]; y = positions[o + 1]; z = positions[o + 2];
    }
    u[o] = stretchCoordinate(ax, x);
    u[o + 1] = stretchCoordinate(ay, y);
    u[o + 2] = stretchCoordinate(az, z);
  }
  return u;
}

/**
 * A resizer for repeated sizes of one vertex array (a slider): the slab lookup runs once
 * here, every `resize` afterwards is one multiply-add per coordinate.
 *
 * `resize(size, {anchor, positions, uvs, normals})` writes into the given arrays (or new ones)
 * and returns {positions, uvs, normals, bounds: {lo, hi}, stretch, offset}; it throws a
 * ResizeError, before writing anything, for a size the model cannot take.
 *
 * @param {Float32Array} positions  x, y, z per vertex; copied.
 * @param {object} recipe
 * @param {{sample?: Float32Array, uvs?: Float32Array, rates?: Array<Float32Array|null>,
 *          normals?: Float32Array}} options
 *   `uvs` and `rates` ([_SAR_UVRATE_X, _Y, _Z], two numbers per vertex each) make `resize`
 *   correct the texture coordinates; `normals` makes it turn the vertex normals.
 */
export function createResizer(positions, recipe, { sample = null, uvs = null, rates = null, normals = null } = {}) {
  const r = parseRecipe(recipe);
  const n = checkArray('positions', positions, 3);
  const base = Float32Array.from(positions);
  // the stretch coordinate u of every vertex, one float32 array per axis: a slider step reads
  // only its own axis' column, and float32 costs nothing in precision: u is at most the active
  // length A and the slope minus one is delta / A, so rounding u moves a vertex by at most
  // delta * 2^-24
  const u = stretchCoordinates(base, r, { sample });
  const columns = [0, 1, 2].map((i) => {
    const column = new Float32Array(n);
    for (let k = 0; k < n; k++) column[k] = u[3 * k + i];
    return column;
  });
  let baseUVs = null;
  let rx = null; let ry = null; let rz = null;
  if (uvs) {
    checkArray('uvs', uvs, 2, n);
    baseUVs = Float32Array.from(uvs);
    [rx, ry, rz] = ratesOf(rates, n);
  }
  let baseNormals = null;
  let inside = null;
  if (normals) {
    checkArray('normals', normals, 3, n);
    baseNormals = Float32Array.from(normals);
    inside = insideFlags(base, r, sample);
  }
  const f = r.frame;
  const baseBounds = boundsOf(base);
  const simpleBounds = !f && !sample;

  // a step: positions and UVs in one pass each (reading only the moving axes), the bounding
  // box from the map where it can
  function resize(size, { anchor = 'min', positions: out = null, uvs: outUVs = null, normals: outNormals = null } = {}) {
    const { stretch, anchorStretch, offset } = axisMaps(r, size, { anchor });
    const [cx, cy, cz] = stretch;
    const [ax, ay, az] = anchorStretch;
    out = out ?? new Float32Array(3 * n);
    if (out.length !== 3 * n) throw new ResizeError(`positions output has ${out.length} numbers, expected ${3 * n}`);
    const withUVs = baseUVs !== null;
    if (withUVs) {
      outUVs = outUVs ?? new Float32Array(2 * n);
      if (outUVs.length !== 2 * n) throw new ResizeError(`uvs output has ${outUVs.length} numbers, expected ${2 * n}`);
    }
    const moving = [0, 1, 2].filter((i) => stretch[i] !== 0);
    if (f) movePositionsTurned(base, columns, out, stretch, anchorStretch, f);
    else if (moving.length === 1) movePositionsAlong(base, columns[moving[0]], out, moving[0], stretch[moving[0]], anchorStretch[moving[0]]);
    else movePositions(base, columns, out, stretch, anchorStretch);
    if (withUVs) {
      // only the axes that change move the texture: one rate array for a single slider
      if (moving.length === 1) {
        const i = moving[0];
        moveUVsAlong(baseUVs, columns[i], outUVs, [rx, ry, rz][i], stretch[i], anchorStretch[i]);
      } else {
        moveUVs(baseUVs, columns, outUVs, rx, ry, rz, stretch, anchorStretch);
      }
    }
    // the box of the result without another pass where the map is monotonic per file axis
    // (each vertex evaluates it at its own coordinate): the ends of the file's box map to it
    let bounds;
    if (simpleBounds) {
      const lo = [0, 1, 2].map((i) => Math.fround(baseBounds.lo[i] + stretch[i] * (stretchCoordinate(r.axes[i], baseBounds.lo[i]) - anchorStretch[i])));
      const hi = [0, 1, 2].map((i) => Math.fround(baseBounds.hi[i] + stretch[i] * (stretchCoordinate(r.axes[i], baseBounds.hi[i]) - anchorStretch[i])));
      bounds = { lo, hi };
    } else {
      bounds = boundsOf(out);
    }
    const result = { positions: out, uvs: withUVs ? outUVs : null, normals: null, bounds, stretch, offset };
    if (baseNormals) {
      outNormals = outNormals ?? new Float32Array(3 * n);
      turnNormals(baseNormals, inside, stretch.map((c) => 1 / (1 + c)), f, outNormals);
      result.normals = outNormals;
    }
    return result;
  }

  return Object.freeze({ recipe: r, numVertices: n, stretchColumns: columns, resize,
    mapCoordinate: (axis, x, size, options) => mapCoordinate(r, axis, x, size, options) });
}

// The hot loops, as plain functions of typed arrays (what the JIT compiles best).
function movePositions(base, [ux, uy, uz], out, [cx, cy, cz], [ax, ay, az]) {
  const n = ux.length;
  for (let k = 0, o = 0; k < n; k++, o += 3) {
    out[o] = base[o] + cx * (ux[k] - ax);
    out[o + 1] = base[o + 1] + cy * (uy[k] - ay);
    out[o + 2] = base[o + 2] + cz * (uz[k] - az);
  }
}

// one axis changes (a slider): the others are copied, only that axis' u is read
function movePositionsAlong(base, column, out, i, c, a) {
  if (out !== base) out.set(base);
  const n = column.length;
  for (let k = 0, o = i; k < n; k++, o += 3) out[o] = base[o] + c * (column[k] - a);
}

function movePositionsTurned(base, [ux, uy, uz], out, [cx, cy, cz], [ax, ay, az], [f0, f1, f2]) {
  const n = ux.length;
  for (let k = 0, o = 0; k < n; k++, o += 3) {
    const dx = cx * (ux[k] - ax);
    const dy = cy * (uy[k] - ay);
    const dz = cz * (uz[k] - az);
    out[o] = base[o] + (dx * f0[0] + dy * f1[0] + dz * f2[0]);
    out[o + 1] = base[o + 1] + (dx * f0[1] + dy * f1[1] + dz * f2[1]);
    out[o + 2] = base[o + 2] + (dx * f0[2] + dy * f1[2] + dz * f2[2]);
  }
}

function moveUVsAlong(uvs, column, out, rate, c, a) {
  const n = column.length;
  for (let k = 0, t = 0; k < n; k++, t += 2) {
    const d = c * (column[k] - a);
    out[t] = uvs[t] + rate[t] * d;
    out[t + 1] = uvs[t + 1] + rate[t + 1] * d;
  }
}

function moveUVs(uvs, [ux, uy, uz], out, rx, ry, rz, [cx, cy, cz], [ax, ay, az]) {
  const n = ux.length;
  for (let k = 0, t = 0; k < n; k++, t += 2) {
    const dx = cx * (ux[k] - ax);
    const dy = cy * (uy[k] - ay);
    const dz = cz * (uz[k] - az);
    out[t] = uvs[t] + (rx[t] * dx + ry[t] * dy + rz[t] * dz);
    out[t + 1] = uvs[t + 1] + (rx[t + 1] * dx + ry[t + 1] * dy + rz[t + 1] * dz);
  }
}

function ratesOf(rates, n) {
  const zero = new Float32Array(2 * n);
  if (!rates) return [zero, zero, zero];
  if (!Array.isArray(rates) || rates.length !== 3) {
    throw new ResizeError('rates must be [rateX, rateY, rateZ] (the _SAR_UVRATE_X/Y/Z attributes, null for none)');
  }
  return rates.map((rate, i) => {
    if (rate === null || rate === undefined) return zero;
    checkArray(`rates[${i}] (_SAR_UVRATE_${AXES[i].toUpperCase()})`, rate, 2, n);
    return rate;
  });
}

// Per vertex and axis: 1 where the vertex lies strictly inside an active slab (and evaluates
// the map at its own coordinate), so the map's slope there is s; 0 elsewhere (slope 1, or a
// slab end where the faces that meet are protected on one side and near-parallel on the other).
function insideFlags(positions, r, sample) {
  const n = positions.length / 3;
  const flags = new Uint8Array(3 * n);
  const f = r.frame;
  for (let k = 0; k < n; k++) {
    const o = 3 * k;
    const p = [positions[o], positions[o + 1], positions[o + 2]];
    const q = f ? f.map((row) => row[0] * p[0] + row[1] * p[1] + row[2] * p[2]) : p;
    for (let i = 0; i < 3; i++) {
      if (sample && Math.abs(sample[o + i] - q[i]) > 1e-6 * Math.max(r.axes[i].extent, 1)) continue;
      flags[o + i] = r.axes[i].slabs.some(([lo, hi]) => q[i] > lo && q[i] < hi) ? 1 : 0;
    }
  }
  return flags;
}

// n' ~ J^-T n with J = diag(slope) in the frame: divide each frame component by its slope.
function turnNormals(normals, inside, inverseSlope, f, out) {
  const n = normals.length / 3;
  for (let k = 0; k < n; k++) {
    const o = 3 * k;
    let a = normals[o]; let b = normals[o + 1]; let c = normals[o + 2];
    if (f) {
      const x = f[0][0] * a + f[0][1] * b + f[0][2] * c;
      const y = f[1][0] * a + f[1][1] * b + f[1][2] * c;
      const z = f[2][0] * a + f[2][1] * b + f[2][2] * c;
      a = x; b = y; c = z;
    }
    if (!inside || inside[o]) a *= inverseSlope[0];
    if (!inside || inside[o + 1]) b *= inverseSlope[1];
    if (!inside || inside[o + 2]) c *= inverseSlope[2];
    if (f) {
      const x = a * f[0][0] + b * f[1][0] + c * f[2][0];
      const y = a * f[0][1] + b * f[1][1] + c * f[2][1];
      const z = a * f[0][2] + b * f[1][2] + c * f[2][2];
      a = x; b = y; c = z;
    }
    const length = Math.hypot(a, b, c) || 1;
    out[o] = a / length; out[o + 1] = b / length; out[o + 2] = c / length;
  }
  return out;
}

/**
 * Resize positions to new extents, stretching only the active slabs.
 *
 * @param {Float32Array|number[]} positions  x, y, z per vertex, in the file's space.
 * @param {object} recipe  the GLB's `extras.sar`.
 * @param {Array<number|null>} size  target extents [x, y, z] (of the analysis frame); null keeps.
 * @param {{anchor?: string|string[], sample?: Float32Array, out?: Float32Array}} options
 * @returns {Float32Array} new positions (or `out`, filled).
 * @throws {ResizeError} for a size at or below an axis' minimum, naming the minimum.
 */
export function resizePositions(positions, recipe, size, { anchor = 'min', sample = null, out = null } = {}) {
  const r = parseRecipe(recipe);
  const { stretch, anchorStretch: a } = axisMaps(r, size, { anchor });
  const n = checkArray('positions', positions, 3);
  if (r.sample && !sample) {
    throw new ResizeError(`this model moves small parts rigidly: pass its ${r.sample} vertex attribute as {sample}`);
  }
  if (sample) checkArray('sample', sample, 3, n);
  out = out ?? new Float32Array(3 * n);
  const f = r.frame;
  const axes = r.axes;
  for (let k = 0; k < n; k++) {
    const o = 3 * k;
    const px = positions[o]; const py = positions[o + 1]; const pz = positions[o + 2];
    let x = px; let y = py; let z = pz;
    if (sample) {
      x = sample[o]; y = sample[o + 1]; z = sample[o + 2];
    } else if (f) {
      x = f[0][0] * px + f[0][1] * py + f[0][2] * pz;
      y = f[1][0] * px + f[1][1] * py + f[1][2] * pz;
      z = f[2][0] * px + f[2][1] * py + f[2][2] * pz;
    }
    const dx = stretch[0] * (stretchCoordinate(axes[0], x) - a[0]);
    const dy = stretch[1] * (stretchCoordinate(axes[1], y) - a[1]);
    const dz = stretch[2] * (stretchCoordinate(axes[2], z) - a[2]);
    if (f) {
      out[o] = px + (dx * f[0][0] + dy * f[1][0] + dz * f[2][0]);
      out[o + 1] = py + (dx * f[0][1] + dy * f[1][1] + dz * f[2][1]);
      out[o + 2] = pz + (dx * f[0][2] + dy * f[1][2] + dz * f[2][2]);
    } else {
      out[o] = px + dx; out[o + 1] = py + dy; out[o + 2] = pz + dz;
    }
  }
  return out;
}

/**
 * Correct texture coordinates for a resize: uv + sum over axes of rate * displacement, so a
 * stretched face lets its texture repeat instead of smearing.
 *
 * @param {Float32Array} uvs  u, v per vertex (glTF's convention, as in the file).
 * @param {Array<Float32Array|null>} rates  [_SAR_UVRATE_X, _Y, _Z], two numbers per vertex.
 * @param {Float32Array} before  positions before the resize.
 * @param {Float32Array} after  positions after it (from resizePositions).
 * @param {{frame?: number[][], out?: Float32Array}} options  the recipe's `frame` when it has one
 *   (pass the recipe as `{recipe}` instead to take it from there).
 * @returns {Float32Array}
 */
export function resizeUVs(uvs, rates, before, after, { frame = null, recipe = null, out = null } = {}) {
  const n = checkArray('uvs', uvs, 2);
  checkArray('before', before, 3, n);
  checkArray('after', after, 3, n);
  const [rx, ry, rz] = ratesOf(rates, n);
  const f = frame ?? (recipe ? parseRecipe(recipe).frame : null);
  out = out ?? new Float32Array(2 * n);
  for (let k = 0; k < n; k++) {
    const o = 3 * k;
    const t = 2 * k;
    let dx = after[o] - before[o];
    let dy = after[o + 1] - before[o + 1];
    let dz = after[o + 2] - before[o + 2];
    if (f) {
      const x = f[0][0] * dx + f[0][1] * dy + f[0][2] * dz;
      const y = f[1][0] * dx + f[1][1] * dy + f[1][2] * dz;
      const z = f[2][0] * dx + f[2][1] * dy + f[2][2] * dz;
      dx = x; dy = y; dz = z;
    }
    out[t] = uvs[t] + (rx[t] * dx + ry[t] * dy + rz[t] * dz);
    out[t + 1] = uvs[t + 1] + (rx[t + 1] * dx + ry[t + 1] * dy + rz[t + 1] * dz);
  }
  return out;
}

/**
 * Where the map sends a coordinate of one axis (of the analysis frame): f(x) for a size.
 * Used to draw the slabs after a resize.
 */
export function mapCoordinate(recipe, axis, x, size, { anchor = 'min' } = {}) {
  const r = parseRecipe(recipe);
  const i = typeof axis === 'string' ? AXES.indexOf(axis) : axis;
  const { stretch, anchorStretch } = axisMaps(r, size, { anchor });
  return x + stretch[i] * (stretchCoordinate(r.axes[i], x) - anchorStretch[i]);
}

/** Axis-aligned bounds {lo: [3], hi: [3]} of position arrays (one or several). */
export function boundsOf(...arrays) {
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (const positions of arrays) {
    for (let o = 0; o < positions.length; o += 3) {
      for (let i = 0; i < 3; i++) {
        const v = positions[o + i];
        if (v < lo[i]) lo[i] = v;
        if (v > hi[i]) hi[i] = v;
      }
    }
  }
  return { lo, hi };
}

/**
 * Naive scaling, the baseline: every axis scaled by target / extent about its anchor.
 *
 * @param {Float32Array} positions
 * @param {{lo: number[], hi: number[]}} bounds  the whole model's extent (e.g. from boundsOf).
 * @param {Array<number|null>} size
 * @param {{anchor?: string|string[], out?: Float32Array}} options
 */
export function scalePositions(positions, bounds, size, { anchor = 'min', out = null } = {}) {
  const sizes = sizesOf(size);
  const anchors = anchorsOf(anchor);
  const n = checkArray('positions', positions, 3);
  const scale = [1, 1, 1];
  const pivot = [0, 0, 0];
  for (let i = 0; i < 3; i++) {
    const extent = bounds.hi[i] - bounds.lo[i];
    if (sizes[i] === null || !(extent > 0)) continue;
    scale[i] = sizes[i] / extent;
    pivot[i] = anchors[i] === 'min' ? bounds.lo[i] : anchors[i] === 'max' ? bounds.hi[i] : 0.5 * (bounds.lo[i] + bounds.hi[i]);
  }
  out = out ?? new Float32Array(3 * n);
  for (let o = 0; o < 3 * n; o += 3) {
    out[o] = pivot[0] + (positions[o] - pivot[0]) * scale[0];
    out[o + 1] = pivot[1] + (positions[o + 1] - pivot[1]) * scale[1];
    out[o + 2] = pivot[2] + (positions[o + 2] - pivot[2]) * scale[2];
  }
  return out;
}

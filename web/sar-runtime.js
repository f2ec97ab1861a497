// SAR run time: structure-aware resizing of a mesh exported by `sar export-runtime`.
//
// An ES module without dependencies, for browsers and Node. The recipe is the GLB's
// `scenes[0].extras.sar`; per axis the map is piecewise linear. Each run [lo, hi, share] takes
// its share of the size change delta = target - extent, so inside it the slope is
// 1 + delta * share / (hi - lo), and slope 1 elsewhere; an anchor (min, center or max of the
// extent) stays put. It agrees with the Python engine's `resize` (SARWorkbench.core.resize)
// within float32 precision:
//
//   f(x) = x + delta * (w(x) - w_anchor),   w(x) = the share of the change below x,
//
// with w_anchor = 0, 0.5 or 1 for the anchor min, center or max. Growing uses the runs in
// `slabs`; shrinking those in `shrink` where the recipe has them (else `slabs`), and a shrink
// beyond `deep_from` goes on in `deep`: f(x) = x + deep_from * (w_shrink(x) - w_anchor) +
// (delta - deep_from) * (w_deep(x) - w_anchor). A version 1 recipe gives every slab a share in
// proportion to its length (one slope for all), as version 1 run times did.
//
// Where the analysis moves small parts rigidly, the file carries `_SAR_SAMPLE`: the
// coordinate at which each vertex evaluates w (its part's sample point), passed as `{sample}`.
// Where it analysed in a rotated "natural" frame, the recipe carries `frame` (rows are the
// frame's axes): w is evaluated on frame coordinates and the displacement turned back.

export {
  ANCHORS, AXES, DIRECTIONS, RECIPE_VERSION, RecipeError, ResizeError, dimensionsOf, parseRecipe, sizeNames,
} from './sar-recipe.js';
export { axisMaps, dimensionMaps, mapCoordinate, shareCoordinate, terms } from './sar-maps.js';

import { AXES, DIRECTIONS, ResizeError, parseRecipe } from './sar-recipe.js';
import { anchorsOf, axisMaps, densityAt, dimensionMaps, mapCoordinate, shareCoordinate, sizesOf, termsDisplacement } from './sar-maps.js';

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

// Where each vertex evaluates the maps: its sample point, or its frame coordinates.
function evaluationPoints(positions, r, sample) {
  const n = checkArray('positions', positions, 3);
  if (r.sample && !sample) {
    throw new ResizeError(`this model moves small parts rigidly: pass its ${r.sample} vertex attribute as {sample}`);
  }
  if (sample) {
    checkArray('sample', sample, 3, n);
    return sample;
  }
  return framePoints(positions, r);
}

// Each vertex' own coordinates in the analysis frame (the positions themselves without one).
function framePoints(positions, r) {
  const n = positions.length / 3;
  const f = r.frame;
  if (!f) return positions;
  const out = new Float64Array(3 * n);
  for (let o = 0; o < 3 * n; o += 3) {
    const px = positions[o]; const py = positions[o + 1]; const pz = positions[o + 2];
    out[o] = f[0][0] * px + f[0][1] * py + f[0][2] * pz;
    out[o + 1] = f[1][0] * px + f[1][1] * py + f[1][2] * pz;
    out[o + 2] = f[2][0] * px + f[2][1] * py + f[2][2] * pz;
  }
  return out;
}

/**
 * Per vertex and axis, w in one direction: a (3 n) Float64Array.
 *
 * @param {Float32Array|number[]} positions  x, y, z per vertex (the file's space).
 * @param {object} recipe
 * @param {{sample?: Float32Array, direction?: string}} options  `_SAR_SAMPLE` when the recipe
 *   names it; "grow" (default), "shrink" or "deep".
 */
export function shareCoordinates(positions, recipe, { sample = null, direction = 'grow' } = {}) {
  const r = parseRecipe(recipe);
  const points = evaluationPoints(positions, r, sample);
  const n = points.length / 3;
  const w = new Float64Array(3 * n);
  for (let o = 0; o < 3 * n; o += 3) {
    for (let i = 0; i < 3; i++) w[o + i] = shareCoordinate(r.axes[i], points[o + i], direction);
  }
  return w;
}

/**
 * A resizer for repeated sizes of one vertex array (a slider): the run lookup runs once here,
 * every `resize` afterwards is one multiply-add per coordinate and term.
 *
 * `resize(size, {anchor, dims, positions, uvs, normals})` writes into the given arrays (or new
 * ones) and returns {positions, uvs, normals, bounds: {lo, hi}, deltas}; it throws a
 * ResizeError, before writing anything, for a size or a dimension the model cannot take.
 * `dims` sets named dimensions as `resizeDimensions` does ({seat_height: 48}).
 *
 * @param {Float32Array} positions  x, y, z per vertex; copied.
 * @param {object} recipe
 * @param {{sample?: Float32Array, uvs?: Float32Array, uvShares?: Array<object|null>,
 *          normals?: Float32Array}} options
 *   `uvs` and `uvShares` (per axis {grow, shrink?, deep?}: the `_SAR_UVSHARE_*` attributes, two
 *   numbers per vertex each; see `uvSharesOf`) make `resize` correct the texture coordinates;
 *   `normals` makes it turn the vertex normals.
 */
export function createResizer(positions, recipe, { sample = null, uvs = null, uvShares = null, normals = null } = {}) {
  const r = parseRecipe(recipe);
  const n = checkArray('positions', positions, 3);
  const base = Float32Array.from(positions);
  const points = evaluationPoints(base, r, sample);
  const ownPoints = r.dimensions.length ? framePoints(base, r) : points;
  // w of every vertex, one column per axis, holder (the axis, a dimension, the runs outside the
  // dimensions set) and direction, built when first needed: a slider step reads only its own
  // axis' columns (float64, so a step gives the one-shot function's numbers exactly)
  const cache = new Map();
  function termColumn(i, term, density = false) {
    const key = `${i}:${term.key}:${term.direction}:${density}`;
    if (!cache.has(key)) {
      const out = new Float64Array(n);
      const from = term.own ? ownPoints : points;
      for (let k = 0; k < n; k++) {
        const x = from[3 * k + i];
        out[k] = density ? densityAt(term.holder, x, term.direction) : shareCoordinate(term.holder, x, term.direction);
      }
      cache.set(key, out);
    }
    return cache.get(key);
  }
  const column = (i, direction, density = false) => termColumn(i, { key: 'axis', holder: r.axes[i], direction, own: false }, density);
  let baseUVs = null;
  let shares = null;
  if (uvs) {
    checkArray('uvs', uvs, 2, n);
    baseUVs = Float32Array.from(uvs);
    shares = sharesOf(uvShares, r, n);
  }
  let baseNormals = null;
  let own = null;
  if (normals) {
    checkArray('normals', normals, 3, n);
    baseNormals = Float32Array.from(normals);
    own = ownCoordinate(base, r, sample);
  }
  const f = r.frame;
  const baseBounds = boundsOf(base);
  const simpleBounds = !f && !sample;
  const scratch = [null, null, null];

  function resize(size, { anchor = 'min', dims = null, positions: out = null, uvs: outUVs = null, normals: outNormals = null } = {}) {
    const maps = dimensionMaps(r, size, dims, { anchor });
    out = out ?? new Float32Array(3 * n);
    if (out.length !== 3 * n) throw new ResizeError(`positions output has ${out.length} numbers, expected ${3 * n}`);
    const withUVs = baseUVs !== null;
    if (withUVs) {
      outUVs = outUVs ?? new Float32Array(2 * n);
      if (outUVs.length !== 2 * n) throw new ResizeError(`uvs output has ${outUVs.length} numbers, expected ${2 * n}`);
    }
    const moving = [0, 1, 2].filter((i) => maps.terms[i].length > 0);
    // displacement of every vertex along each moving axis of the analysis frame
    const shift = moving.map((i) => {
      const d = scratch[i] ?? (scratch[i] = new Float64Array(n));
      d.fill(0);
      for (const term of maps.terms[i]) addTerm(d, termColumn(i, term), term.c, maps.anchorShare[i]);
      return d;
    });
    if (f) moveTurned(base, out, moving, shift, f);
    else moveAlong(base, out, moving, shift);
    if (withUVs) {
      outUVs.set(baseUVs);
      // along an axis a dimension is set on, textures keep their coordinates (as in Python)
      for (const i of moving) {
        if (maps.dimensioned[i]) continue;
        for (const { c, direction } of maps.terms[i]) addUVs(outUVs, shares[i][direction], c);
      }
    }
    // the box of the result without another pass where the map is monotonic per file axis
    // (each vertex evaluates it at its own coordinate): the ends of the file's box map to it
    let bounds;
    if (simpleBounds) {
      const ends = (x, i) => Math.fround(x + termsDisplacement(maps.terms[i], x, x, maps.anchorShare[i]));
      bounds = { lo: [0, 1, 2].map((i) => ends(baseBounds.lo[i], i)), hi: [0, 1, 2].map((i) => ends(baseBounds.hi[i], i)) };
    } else {
      bounds = boundsOf(out);
    }
    const result = { positions: out, uvs: withUVs ? outUVs : null, normals: null, bounds, deltas: maps.deltas };
    if (baseNormals) {
      outNormals = outNormals ?? new Float32Array(3 * n);
      // the slope at each vertex: 1 + sum over terms of c * the density of its run there
      const slopes = [0, 1, 2].map((i) => {
        if (!maps.terms[i].length) return null;
        const s = new Float32Array(n).fill(1);
        for (const term of maps.terms[i]) {
          const density = termColumn(i, term, true);
          // a rigid part turns with no slope, except under a dimension (which moves none rigidly)
          for (let k = 0; k < n; k++) if (term.own || own[3 * k + i]) s[k] += term.c * density[k];
        }
        return s;
      });
      turnNormals(baseNormals, slopes, f, outNormals);
      result.normals = outNormals;
    }
    return result;
  }

  return Object.freeze({ recipe: r, numVertices: n, shareColumn: column, resize,
    mapCoordinate: (axis, x, size, options) => mapCoordinate(r, axis, x, size, options) });
}

function displacement(axis, maps, i, x) {
  let d = 0;
  for (const [c, direction] of maps.terms[i]) d += c * (shareCoordinate(axis, x, direction) - maps.anchorShare[i]);
  return d;
}

// The hot loops, as plain functions of typed arrays (what the JIT compiles best).
function addTerm(out, column, c, a) {
  const n = column.length;
  for (let k = 0; k < n; k++) out[k] += c * (column[k] - a);
}

// the moving axes' displacements added to the base in one rounding each (as the one-shot does)
function moveAlong(base, out, moving, shift) {
  if (out !== base) out.set(base);
  moving.forEach((i, m) => {
    const d = shift[m];
    for (let k = 0, o = i; k < d.length; k++, o += 3) out[o] = base[o] + d[k];
  });
}

function moveTurned(base, out, moving, shift, f) {
  const n = base.length / 3;
  const zero = new Float64Array(0);
  const d = [0, 1, 2].map((i) => (moving.includes(i) ? shift[moving.indexOf(i)] : zero));
  const has = [0, 1, 2].map((i) => moving.includes(i));
  for (let k = 0, o = 0; k < n; k++, o += 3) {
    const dx = has[0] ? d[0][k] : 0;
    const dy = has[1] ? d[1][k] : 0;
    const dz = has[2] ? d[2][k] : 0;
    out[o] = base[o] + (dx * f[0][0] + dy * f[1][0] + dz * f[2][0]);
    out[o + 1] = base[o + 1] + (dx * f[0][1] + dy * f[1][1] + dz * f[2][1]);
    out[o + 2] = base[o + 2] + (dx * f[0][2] + dy * f[1][2] + dz * f[2][2]);
  }
}

function addUVs(out, share, c) {
  if (!share) return;
  for (let t = 0; t < out.length; t++) out[t] += c * share[t];
}

// Per axis {grow, shrink, deep} of UV share arrays, checked; a direction whose runs are the
// growth's (no shrink runs of its own) reads the growth's shares.
function sharesOf(uvShares, r, n) {
  const empty = { grow: null, shrink: null, deep: null };
  if (!uvShares) return [empty, empty, empty];
  if (!Array.isArray(uvShares) || uvShares.length !== 3) {
    throw new ResizeError('uvShares must be [x, y, z], each {grow, shrink, deep} of _SAR_UVSHARE_* arrays (null for none)');
  }
  return uvShares.map((axis, i) => {
    if (axis === null || axis === undefined) return empty;
    const out = {};
    for (const d of DIRECTIONS) {
      const share = axis[d] ?? (d === 'shrink' && r.axes[i].shrink === r.axes[i].grow ? axis.grow : null);
      if (share) checkArray(`uvShares[${i}].${d}`, share, 2, n);
      out[d] = share ?? null;
    }
    if (axis.grow && r.axes[i].deepFrom !== null && !out.deep) {
      throw new ResizeError(`the ${AXES[i]} axis shrinks in two stages: pass its deep UV shares (uvShares[${i}].deep)`);
    }
    return out;
  });
}

/**
 * The UV share arrays of a primitive, from its attributes by the recipe's names.
 *
 * @param {object} attributes  name -> flat array (glTF names, or three's lower-case ones).
 * @param {object} recipe
 * @returns {Array<object|null>|null}  per axis {grow, shrink, deep}, for `uvShares`; null when
 *   the recipe carries no texture correction.
 */
export function uvSharesOf(attributes, recipe) {
  const r = parseRecipe(recipe);
  const names = r.uv && r.uv.attributes;
  if (!names || Array.isArray(names)) return null;
  const get = (name) => attributes[name] ?? attributes[name.toLowerCase()] ?? null;
  return AXES.map((axis) => {
    const entry = names[axis];
    if (!entry) return null;
    const out = {};
    for (const d of DIRECTIONS) out[d] = entry[d] ? get(entry[d]) : null;
    return out.grow ? out : null;
  });
}

// Per vertex and axis: 1 where the vertex evaluates the map at its own coordinate (not at a
// rigid part's sample point), so its normal turns with the slope there; 0 for rigid parts.
function ownCoordinate(positions, r, sample) {
  const n = positions.length / 3;
  const flags = new Uint8Array(3 * n).fill(1);
  if (!sample) return flags;
  const f = r.frame;
  for (let k = 0; k < n; k++) {
    const o = 3 * k;
    const p = [positions[o], positions[o + 1], positions[o + 2]];
    const q = f ? f.map((row) => row[0] * p[0] + row[1] * p[1] + row[2] * p[2]) : p;
    for (let i = 0; i < 3; i++) {
      if (Math.abs(sample[o + i] - q[i]) > 1e-6 * Math.max(r.axes[i].extent, 1)) flags[o + i] = 0;
    }
  }
  return flags;
}

// n' ~ J^-T n with J = diag(slope) in the frame: divide each frame component by its slope.
function turnNormals(normals, slopes, f, out) {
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
    if (slopes[0]) a /= slopes[0][k];
    if (slopes[1]) b /= slopes[1][k];
    if (slopes[2]) c /= slopes[2][k];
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
 * Resize positions to new extents, stretching only the active runs.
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
  const maps = axisMaps(r, size, { anchor });
  const points = evaluationPoints(positions, r, sample);
  const n = points.length / 3;
  out = out ?? new Float32Array(3 * n);
  const f = r.frame;
  for (let k = 0; k < n; k++) {
    const o = 3 * k;
    const d = [0, 1, 2].map((i) => (maps.terms[i].length ? displacement(r.axes[i], maps, i, points[o + i]) : 0));
    moveVertex(positions, out, o, d, f);
  }
  return out;
}

// One vertex moved by a displacement d along the analysis frame's axes (rows of f, or the
// file's own axes when f is null).
function moveVertex(positions, out, o, d, f) {
  if (f) {
    out[o] = positions[o] + (d[0] * f[0][0] + d[1] * f[1][0] + d[2] * f[2][0]);
    out[o + 1] = positions[o + 1] + (d[0] * f[0][1] + d[1] * f[1][1] + d[2] * f[2][1]);
    out[o + 2] = positions[o + 2] + (d[0] * f[0][2] + d[1] * f[1][2] + d[2] * f[2][2]);
  } else {
    out[o] = positions[o] + d[0]; out[o + 1] = positions[o + 1] + d[1]; out[o + 2] = positions[o + 2] + d[2];
  }
}

/**
 * Correct texture coordinates for a resize: uv + sum over the axes' terms [c, d] of
 * c * share_d, so a stretched face lets its texture repeat instead of smearing.
 *
 * @param {Float32Array} uvs  u, v per vertex (glTF's convention, as in the file).
 * @param {Array<object|null>} uvShares  per axis {grow, shrink, deep} (see `uvSharesOf`).
 * @param {object} recipe
 * @param {Array<number|null>} size  target extents [x, y, z].
 * @param {{anchor?: string|string[], out?: Float32Array}} options
 * @returns {Float32Array}
 */
export function resizeUVs(uvs, uvShares, recipe, size, { anchor = 'min', out = null } = {}) {
  const r = parseRecipe(recipe);
  const n = checkArray('uvs', uvs, 2);
  const shares = sharesOf(uvShares, r, n);
  const maps = axisMaps(r, size, { anchor });
  out = out ?? new Float32Array(2 * n);
  out.set(uvs);
  for (let i = 0; i < 3; i++) {
    for (const [c, direction] of maps.terms[i]) addUVs(out, shares[i][direction], c);
  }
  return out;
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

/**
 * Resize positions by sizes and named dimensions (Python's `resize(..., dims=...)`).
 *
 * @param {Float32Array|number[]} positions  x, y, z per vertex, in the file's space.
 * @param {object} recipe  the GLB's `extras.sar`.
 * @param {Array<number|null>} size  target extents [x, y, z]; null keeps an axis.
 * @param {Object<string, number>} dims  e.g. {seat_height: 480}.
 * @param {{anchor?: string|string[], sample?: Float32Array, out?: Float32Array}} options
 * @returns {Float32Array}
 */
export function resizeDimensions(positions, recipe, size, dims, { anchor = 'min', sample = null, out = null } = {}) {
  const r = parseRecipe(recipe);
  const maps = dimensionMaps(r, size, dims, { anchor });
  const points = evaluationPoints(positions, r, sample);
  const own = framePoints(positions, r);
  const n = points.length / 3;
  out = out ?? new Float32Array(3 * n);
  const f = r.frame;
  for (let k = 0; k < n; k++) {
    const o = 3 * k;
    const d = [0, 1, 2].map((i) => termsDisplacement(maps.terms[i], points[o + i], own[o + i], maps.anchorShare[i]));
    moveVertex(positions, out, o, d, f);
  }
  return out;
}

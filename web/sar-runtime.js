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

export const RECIPE_VERSION = 2;
export const AXES = Object.freeze(['x', 'y', 'z']);
export const ANCHORS = Object.freeze(['min', 'center', 'max']);
export const DIRECTIONS = Object.freeze(['grow', 'shrink', 'deep']);

// "The target equals the current size" (the resize is then the identity), relative to the
// extent: the Python engine's tol.SAME_SIZE.
const SAME_SIZE = 1e-12;
const ANCHOR_SHARE = Object.freeze({ min: 0, center: 0.5, max: 1 });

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

// Runs [lo, hi, share] of one direction, checked, as the knots of w: x (float64), their
// float32 roundings, and w at each knot.
function parseRuns(list, at, key, lengthShares, lo, hi) {
  if (!Array.isArray(list)) throw new RecipeError(`${at}.${key} must be a list of [lo, hi, share]`);
  let previous = -Infinity;
  const runs = list.map((run, k) => {
    if (!Array.isArray(run) || run.length < 2 || !run.slice(0, 3).every(isNumber)) {
      throw new RecipeError(`${at}.${key}[${k}] must be [lo, hi, share] numbers, got ${JSON.stringify(run)}`);
    }
    const [a, b] = run;
    if (!(b > a)) throw new RecipeError(`${at}.${key}[${k}]: hi ${b} must be above lo ${a}`);
    if (a < previous) throw new RecipeError(`${at}.${key}[${k}] overlaps the run before it (runs must be sorted and disjoint)`);
    if (!lengthShares && !(run.length > 2 && run[2] >= 0)) {
      throw new RecipeError(`${at}.${key}[${k}] needs a share of at least 0, got ${JSON.stringify(run[2])}`);
    }
    previous = b;
    return [a, b, lengthShares ? b - a : run[2]];
  }).filter(([, , share]) => share > 0);
  const total = runs.reduce((sum, [, , share]) => sum + share, 0);
  const x = [lo];
  const w = [0];
  let below = 0;
  for (const [a, b, share] of runs) {
    if (a > x[x.length - 1]) { x.push(a); w.push(below); }
    below += share;
    x.push(b);
    w.push(below);
  }
  if (hi > x[x.length - 1]) { x.push(hi); w.push(below); }
  const knots = Float64Array.from(x);
  const shares = Float64Array.from(w, (v) => (total > 0 ? v / total : 0));
  if (total > 0) shares[shares.length - 1] = 1;
  const runsOut = Object.freeze(runs.map(([a, b, share]) => Object.freeze([a, b, total > 0 ? share / total : 0])));
  return Object.freeze({ runs: runsOut, knots, knots32: Float32Array.from(knots), shares, total,
    length: runs.reduce((sum, [a, b]) => sum + (b - a), 0) });
}

/**
 * Check a recipe and return it in the form the functions here use.
 *
 * @param {object} recipe  `scenes[0].extras.sar` of a GLB (or three's `gltf.scene.userData.sar`).
 * @returns {object} frozen: {version, up, axes: [{name, lo, hi, extent, minExtent, maxExtent,
 *   slabs: [[lo, hi, share]], activeLength, grow, shrink, deep, deepFrom}], frame (3x3 rows or
 *   null), sample (attribute name or null), uv, unit}
 * @throws {RecipeError} naming the first field that is missing or wrong.
 */
export function parseRecipe(recipe) {
  if (recipe && recipe.parsed === true && Array.isArray(recipe.axes)) return recipe;
  const where = 'SAR recipe';
  if (recipe === null || typeof recipe !== 'object' || Array.isArray(recipe)) {
    throw new RecipeError(`${where} must be an object, got ${recipe === null ? 'null' : typeof recipe}`);
  }
  if (recipe.version !== 1 && recipe.version !== RECIPE_VERSION) {
    throw new RecipeError(`${where}: version ${JSON.stringify(recipe.version)} is not supported ` +
      `(this run time reads versions 1 and ${RECIPE_VERSION}; re-export with sar export-runtime)`);
  }
  const lengthShares = recipe.version === 1;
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
    const grow = parseRuns(axis.slabs, at, 'slabs', lengthShares, axis.lo, axis.hi);
    const shrink = axis.shrink === undefined || axis.shrink === null ? grow
      : parseRuns(axis.shrink, at, 'shrink', lengthShares, axis.lo, axis.hi);
    let deep = null;
    let deepFrom = null;
    if (axis.deep_from !== undefined && axis.deep_from !== null) {
      if (!isNumber(axis.deep_from) || !(axis.deep_from < 0)) {
        throw new RecipeError(`${at}.deep_from must be a negative number, got ${JSON.stringify(axis.deep_from)}`);
      }
      deep = parseRuns(axis.deep ?? [], at, 'deep', lengthShares, axis.lo, axis.hi);
      if (deep.total > 0) deepFrom = axis.deep_from;
      else deep = null;
    }
    const extent = axis.hi - axis.lo;
    let maxExtent = Infinity;
    if (axis.max_extent !== undefined && axis.max_extent !== null) {
      if (!isNumber(axis.max_extent)) {
        throw new RecipeError(`${at}.max_extent must be a finite number, got ${JSON.stringify(axis.max_extent)}`);
      }
      maxExtent = axis.max_extent;
    }
    if (!(grow.total > 0)) maxExtent = extent;
    if (axis.min_extent > extent + 1e-9 * Math.max(extent, 1) || axis.min_extent < 0) {
      throw new RecipeError(`${at}.min_extent ${axis.min_extent} must lie between 0 and the extent ${extent}`);
    }
    return Object.freeze({ name, index: i, lo: axis.lo, hi: axis.hi, extent, minExtent: axis.min_extent,
      maxExtent, slabs: grow.runs, activeLength: grow.length, grow, shrink, deep, deepFrom,
      canGrow: grow.total > 0, canShrink: shrink.total > 0, strategy: axis.strategy ?? null });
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
  let dimensions = [];
  if (recipe.dimensions !== undefined && recipe.dimensions !== null) {
    if (!Array.isArray(recipe.dimensions)) throw new RecipeError(`${where}: dimensions must be a list`);
    dimensions = recipe.dimensions.map((entry, k) => parseDimension(entry, k, axes));
  }
  return Object.freeze({ parsed: true, version: recipe.version, up, names: Object.freeze(sizeNames(up)),
    axes: Object.freeze(axes), frame, sample: recipe.sample ?? null, uv: recipe.uv ?? null,
    unit: recipe.unit ?? null, dimensions: Object.freeze(dimensions) });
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

/** A size change of one axis as terms [coefficient, direction] (Python's `AxisAnalysis.terms`). */
export function terms(axis, delta) {
  if (delta > 0) return [[delta, 'grow']];
  if (delta === 0) return [];
  if (axis.deepFrom === null || delta >= axis.deepFrom) return [[delta, 'shrink']];
  return [[axis.deepFrom, 'shrink'], [delta - axis.deepFrom, 'deep']];
}

/**
 * Each axis' map for a target size (Python's `axis_maps`).
 *
 * @param {object} recipe
 * @param {Array<number|null>} size  target extents [x, y, z]; null keeps an axis.
 * @param {{anchor?: string|string[]}} options  "min" (default), "center" or "max", or three.
 * @returns {{deltas: number[], terms: Array<Array<[number, string]>>, anchorShare: number[]}}
 *   the map of axis i is f(x) = x + sum over its terms [c, d] of c * (w_d(x) - anchorShare[i]).
 * @throws {ResizeError} at or below an axis' minimum (or at or above its maximum).
 */
export function axisMaps(recipe, size, { anchor = 'min' } = {}) {
  const r = parseRecipe(recipe);
  const sizes = sizesOf(size);
  const anchors = anchorsOf(anchor);
  const deltas = [0, 0, 0];
  const all = [[], [], []];
  const anchorShare = anchors.map((a) => ANCHOR_SHARE[a]);
  r.axes.forEach((axis, i) => {
    const target = sizes[i];
    if (target === null) return;
    const delta = target - axis.extent;
    if (Math.abs(delta) <= SAME_SIZE * Math.max(axis.extent, 1)) return;
    const label = `${r.names[i]} (${axis.name})`;
    if (!(delta > 0 ? axis.canGrow : axis.canShrink)) {
      throw new ResizeError(`cannot resize ${label} from ${fmt(axis.extent)} to ${fmt(target)}: ` +
        `nothing along ${axis.name} can ${delta > 0 ? 'stretch' : 'give way'}`,
      { axis: i, minimum: axis.extent, maximum: axis.extent });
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
    deltas[i] = delta;
    all[i] = terms(axis, delta);
  });
  return { deltas, terms: all, anchorShare };
}

/**
 * w(x) of one axis in one direction: the share of a size change that lies below x.
 *
 * Run ends are vertex coordinates of the analysed (float64) mesh, the file holds float32: a
 * coordinate that is the float32 rounding of a run end is taken as that end. Without this, a
 * vertex on the end of a thin run could land an ulp inside it, and the slope there (thousands
 * for a run of a few hundredths) would magnify the ulp into a visible step.
 */
export function shareCoordinate(axis, x, direction = 'grow') {
  const d = axis[direction] ?? axis.grow;
  const knots = d.knots;
  const n = knots.length;
  if (x <= knots[0]) return 0;
  if (x >= knots[n - 1]) return d.shares[n - 1];
  // the last knot at or below x
  let a = 0;
  let b = n - 1;
  while (b - a > 1) {
    const m = (a + b) >> 1;
    if (knots[m] <= x) a = m; else b = m;
  }
  if (x === d.knots32[a]) return d.shares[a];
  if (x === d.knots32[b]) return d.shares[b];
  return d.shares[a] + (x - knots[a]) * (d.shares[b] - d.shares[a]) / (knots[b] - knots[a]);
}

// The stretch density (share per unit length) of the run holding x strictly inside, else 0.
function densityAt(axis, x, direction) {
  const d = axis[direction] ?? axis.grow;
  for (const [lo, hi, share] of d.runs) {
    if (x > lo && x < hi) return share / (hi - lo);
  }
  return 0;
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

/**
 * Where the map sends a coordinate of one axis (of the analysis frame): f(x) for a size.
 * Used to draw the runs after a resize.
 */
export function mapCoordinate(recipe, axis, x, size, { anchor = 'min', dims = null } = {}) {
  const r = parseRecipe(recipe);
  const i = typeof axis === 'string' ? AXES.indexOf(axis) : axis;
  const maps = dimensionMaps(r, size, dims, { anchor });
  return x + termsDisplacement(maps.terms[i], x, x, maps.anchorShare[i]);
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

// ---------------------------------------------------------------------------------------------
// Named dimensions (`extras.sar.dimensions`, Python's `core.dimensions`): a dimension's runs lie
// inside its ranges, so its change stays there; a size on the same axis takes the rest outside
// them. The map of an axis stays f(x) = x + sum over terms [c, w] of c * (w(x) - w(anchor)).

function parseDimension(entry, k, axes) {
  const at = `SAR recipe: dimensions[${k}]`;
  if (entry === null || typeof entry !== 'object') throw new RecipeError(`${at} must be an object`);
  const index = AXES.indexOf(entry.axis);
  if (index < 0) throw new RecipeError(`${at}.axis must be "x", "y" or "z", got ${JSON.stringify(entry.axis)}`);
  if (typeof entry.name !== 'string' || !entry.name) throw new RecipeError(`${at}.name must be a name, got ${JSON.stringify(entry.name)}`);
  for (const key of ['length', 'min_length']) {
    if (!isNumber(entry[key])) throw new RecipeError(`${at}.${key} must be a finite number, got ${JSON.stringify(entry[key])}`);
  }
  if (!Array.isArray(entry.ranges) || !entry.ranges.length ||
      !entry.ranges.every((q) => Array.isArray(q) && q.length === 2 && q.every(isNumber) && q[1] > q[0])) {
    throw new RecipeError(`${at}.ranges must be a list of [lo, hi] with lo < hi`);
  }
  const { lo, hi } = axes[index];
  const grow = parseRuns(entry.slabs, at, 'slabs', false, lo, hi);
  const shrink = entry.shrink === undefined || entry.shrink === null ? grow : parseRuns(entry.shrink, at, 'shrink', false, lo, hi);
  let deep = null;
  let deepFrom = null;
  if (entry.deep_from !== undefined && entry.deep_from !== null) {
    deep = parseRuns(entry.deep ?? [], at, 'deep', false, lo, hi);
    if (deep.total > 0 && isNumber(entry.deep_from) && entry.deep_from < 0) deepFrom = entry.deep_from;
    else deep = null;
  }
  return Object.freeze({ name: entry.name, index, ranges: Object.freeze(entry.ranges.map((q) => Object.freeze(q.slice()))),
    length: entry.length, minLength: entry.min_length, maxLength: isNumber(entry.max_length) ? entry.max_length : Infinity,
    grow, shrink, deep, deepFrom, canGrow: grow.total > 0, canShrink: shrink.total > 0 });
}

/**
 * The named dimensions a recipe carries (`sar export-runtime` writes them: seat_height, ...).
 *
 * @param {object} recipe  the GLB's `extras.sar` (as written or parsed).
 * @returns {Array<object>} frozen: {name, index (axis 0-2), ranges, length, minLength, maxLength}.
 */
export function dimensionsOf(recipe) {
  return parseRecipe(recipe).dimensions;
}

// The runs of one direction of an axis with ranges taken out (a run's density is even, so a
// piece of it keeps its share per length), renormalised: Python's `dimensions._outside`.
function outsideRuns(axis, direction, ranges) {
  const d = axis[direction] ?? axis.grow;
  const pieces = [];
  for (const [a, b, share] of d.runs) {
    let cuts = [[a, b]];
    for (const [lo, hi] of ranges) {
      cuts = cuts.flatMap(([p, q]) => (hi <= p || lo >= q ? [[p, q]]
        : [[p, Math.min(lo, q)], [Math.max(hi, p), q]].filter(([u, v]) => v > u)));
    }
    for (const [p, q] of cuts) pieces.push([p, q, share * (q - p) / (b - a)]);
  }
  pieces.sort((u, v) => u[0] - v[0]);
  return parseRuns(pieces, 'SAR recipe', 'rest', false, axis.lo, axis.hi);
}

/**
 * The maps of a resize by sizes and named dimensions: per axis the terms {c, holder, direction,
 * key, own}, the map being f(x) = x + sum of c * (w(x) - anchorShare) with w the holder's share
 * function in that direction. The holder is the axis, a dimension, or the axis' runs left
 * outside the dimensions set (a size on the same axis takes the rest there); `key` names it
 * (for caches); `own` says w is read at the vertex' own coordinate (a dimension moves no part
 * rigidly), else at its sample point.
 *
 * @param {object} recipe  with `dimensions` (as written or parsed).
 * @param {Array<number|null>} size  target extents [x, y, z]; null keeps an axis (or, where a
 *   dimension is set, lets it change by the dimension's change alone).
 * @param {Object<string, number>|null} dims  new lengths by name, e.g. {seat_height: 480}.
 * @param {{anchor?: string|string[]}} options
 * @returns {{terms: Array<Array<object>>, dimensioned: boolean[], deltas: number[], anchorShare: number[]}}
 *   `dimensioned`: the axes a dimension is set on (their textures keep their coordinates, as
 *   the Python engine's do); `deltas`: each axis' whole size change.
 * @throws {ResizeError} for an unknown dimension, or a length outside its limits (naming them).
 */
export function dimensionMaps(recipe, size, dims, { anchor = 'min' } = {}) {
  const r = parseRecipe(recipe);
  const known = r.dimensions;
  const sizes = sizesOf(size);
  const anchors = anchorsOf(anchor);
  const byAxis = [[], [], []];
  for (const [name, length] of Object.entries(dims ?? {})) {
    const dim = known.find((d) => d.name === name);
    if (!dim) {
      throw new ResizeError(`this model has no dimension ${JSON.stringify(name)} (it has: ${known.map((d) => d.name).join(', ') || 'none'})`);
    }
    if (typeof length !== 'number' || !Number.isFinite(length) || length <= 0) {
      throw new ResizeError(`${name} must be a positive length, got ${JSON.stringify(length)}`);
    }
    byAxis[dim.index].push([dim, length]);
  }
  const maps = axisMaps(r, sizes.map((s, i) => (byAxis[i].length ? null : s)), { anchor: anchors });
  const all = [0, 1, 2].map((i) => maps.terms[i].map(([c, direction]) => ({ c, holder: r.axes[i], direction, key: 'axis', own: false })));
  const deltas = maps.deltas.slice();
  for (let i = 0; i < 3; i++) {
    if (!byAxis[i].length) continue;
    const axis = r.axes[i];
    const here = [];
    const used = [];
    const changed = [];
    let total = 0;
    for (const [dim, length] of byAxis[i]) {
      const change = length - dim.length;
      if (Math.abs(change) <= SAME_SIZE * Math.max(axis.extent, 1)) continue;
      if (!(length > dim.minLength && length < dim.maxLength)) {
        const low = length <= dim.minLength;
        throw new ResizeError(`cannot make ${dim.name} ${fmt(length)} (now ${fmt(dim.length)}): it must stay ` +
          `${low ? `above ${fmt(dim.minLength)}` : `below ${fmt(dim.maxLength)}`}`,
        low ? { axis: i, minimum: dim.minLength } : { axis: i, maximum: dim.maxLength });
      }
      const amount = change * dim.ranges.length;
      for (const [c, direction] of terms(dim, amount)) here.push({ c, holder: dim, direction, key: `dim:${dim.name}`, own: true });
      used.push(...dim.ranges);
      changed.push(dim.name);
      total += amount;
    }
    refuseOverlap(byAxis[i], axis);
    const rest = sizes[i] === null ? 0 : sizes[i] - axis.extent - total;
    if (Math.abs(rest) > SAME_SIZE * Math.max(axis.extent, 1)) {
      for (const [c, direction] of terms(axis, rest)) {
        const runs = outsideRuns(axis, direction, used);
        if (!(runs.total > 0)) {
          throw new ResizeError(`cannot resize ${axis.name} and ${byAxis[i].map(([d]) => d.name).join(', ')} together: ` +
            `every run that takes a change of ${axis.name} lies inside them`, { axis: i });
        }
        here.push({ c, holder: { grow: runs }, direction: 'grow', key: `rest:${direction}:${changed.join(',')}`, own: false });
      }
    }
    all[i] = here;
    deltas[i] = total + (Math.abs(rest) > SAME_SIZE * Math.max(axis.extent, 1) ? rest : 0);
  }
  return { terms: all, dimensioned: byAxis.map((list) => list.length > 0), deltas, anchorShare: anchors.map((a) => ANCHOR_SHARE[a]) };
}

// Two dimensions set on one axis may not overlap (the seat's height lies inside the arms'):
// Python's `dimensions._refuse_overlap`.
function refuseOverlap(list, axis) {
  const spans = list.flatMap(([dim]) => dim.ranges.map(([a, b]) => [a, b, dim.name]));
  spans.sort((p, q) => p[0] - q[0] || p[1] - q[1]);
  for (let k = 1; k < spans.length; k++) {
    const [, b0, n0] = spans[k - 1];
    const [a1, , n1] = spans[k];
    if (a1 < b0 && n0 !== n1) throw new ResizeError(`${n0} and ${n1} overlap along ${axis.name}: set one of them`, { axis: axis.index });
  }
}

// How far x moves along axis i under one axis' terms; `sampled` and `own` are where a vertex
// reads w: its sample point and its own coordinate (the same number unless a part is rigid).
function termsDisplacement(list, sampled, own, anchorShare) {
  let d = 0;
  for (const t of list) d += t.c * (shareCoordinate(t.holder, t.own ? own : sampled, t.direction) - anchorShare);
  return d;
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

// The SAR recipe (`scenes[0].extras.sar` of a GLB from `sar export-runtime`), checked and frozen
// in the form the run time uses: its axes' runs, frame, sample attribute and named dimensions.
// Part of the run time (sar-runtime.js re-exports what is public); no dependencies.

export const RECIPE_VERSION = 2;
export const AXES = Object.freeze(['x', 'y', 'z']);
export const ANCHORS = Object.freeze(['min', 'center', 'max']);
export const DIRECTIONS = Object.freeze(['grow', 'shrink', 'deep']);

// "The target equals the current size" (the resize is then the identity), relative to the
// extent: the Python engine's tol.SAME_SIZE.
export const SAME_SIZE = 1e-12;
export const ANCHOR_SHARE = Object.freeze({ min: 0, center: 0.5, max: 1 });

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

export function isNumber(value) {
  return typeof value === 'number' && Number.isFinite(value);
}

export function fmt(value) {
  return String(Number(value.toPrecision(6)));
}

// Runs [lo, hi, share] of one direction, checked, as the knots of w: x (float64), their
// float32 roundings, and w at each knot.
export function parseRuns(list, at, key, lengthShares, lo, hi) {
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

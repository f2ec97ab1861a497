// The map of each axis for a target size (and named dimensions) on a parsed recipe:
// f(x) = x + sum over terms [c, d] of c * (w_d(x) - w_anchor). Part of the run time
// (sar-runtime.js re-exports what is public); no dependencies beyond the recipe.

import { ANCHORS, ANCHOR_SHARE, AXES, ResizeError, SAME_SIZE, fmt, parseRecipe, parseRuns } from './sar-recipe.js';

export function anchorsOf(anchor) {
  const anchors = typeof anchor === 'string' ? [anchor, anchor, anchor] : Array.from(anchor ?? []);
  if (anchors.length !== 3 || !anchors.every((a) => ANCHORS.includes(a))) {
    throw new ResizeError(`anchor must be one of ${ANCHORS.join(', ')} (or three of them), got ${JSON.stringify(anchor)}`);
  }
  return anchors;
}

export function sizesOf(size) {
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
export function densityAt(axis, x, direction) {
  const d = axis[direction] ?? axis.grow;
  for (const [lo, hi, share] of d.runs) {
    if (x > lo && x < hi) return share / (hi - lo);
  }
  return 0;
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

// ---------------------------------------------------------------------------------------------
// Named dimensions (`extras.sar.dimensions`, Python's `core.dimensions`): a dimension's runs lie
// inside its ranges, so its change stays there; a size on the same axis takes the rest outside
// them. The map of an axis stays f(x) = x + sum over terms [c, w] of c * (w(x) - w(anchor)).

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
export function termsDisplacement(list, sampled, own, anchorShare) {
  let d = 0;
  for (const t of list) d += t.c * (shareCoordinate(t.holder, t.own ? own : sampled, t.direction) - anchorShare);
  return d;
}

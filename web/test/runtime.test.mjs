// Unit tests of web/sar-runtime.js on hand-made recipes: the map, refusals, bad recipes.

import assert from 'node:assert/strict';
import { test } from 'node:test';

import {
  axisMaps, boundsOf, createResizer, mapCoordinate, parseRecipe, RecipeError, resizePositions,
  ResizeError, resizeUVs, scalePositions, shareCoordinates, sizeNames,
} from '../sar-runtime.js';

// a bar 0..100 along x with one active slab 20..80; y and z 0..10 without slabs
const recipe = {
  version: 1,
  up: 'z',
  axes: {
    x: { lo: 0, hi: 100, min_extent: 40, slabs: [[20, 80, 1]] },
    y: { lo: 0, hi: 10, min_extent: 10, slabs: [] },
    z: { lo: 0, hi: 10, min_extent: 4, slabs: [[2, 4, 0.25], [4.5, 10, 0.75]], max_extent: 30 },
  },
};
const positions = Float32Array.from([0, 0, 0, 10, 5, 2, 20, 0, 3, 50, 10, 4.25, 80, 0, 8, 100, 10, 10]);

function close(actual, expected, tol = 1e-6) {
  assert.equal(actual.length, expected.length);
  for (let k = 0; k < expected.length; k++) {
    assert.ok(Math.abs(actual[k] - expected[k]) <= tol, `index ${k}: ${actual[k]} vs ${expected[k]}`);
  }
}

test('the map stretches only the active slab, slope 1 outside', () => {
  const out = resizePositions(positions, recipe, [160, null, null]);
  assert.ok(out instanceof Float32Array);
  // s = 1 + 60 / 60 = 2 inside 20..80
  close([out[0], out[3], out[6], out[9], out[12], out[15]], [0, 10, 20, 80, 140, 160]);
  close([out[1], out[4], out[2], out[5]], [0, 5, 0, 2]); // other axes untouched
  assert.equal(positions[15], 100, 'the input is not modified');
});

test('anchors: min, center and max stay put', () => {
  const xs = (out) => [out[0], out[15]];
  close(xs(resizePositions(positions, recipe, [160, null, null], { anchor: 'min' })), [0, 160]);
  close(xs(resizePositions(positions, recipe, [160, null, null], { anchor: 'center' })), [-30, 130]);
  close(xs(resizePositions(positions, recipe, [160, null, null], { anchor: 'max' })), [-60, 100]);
  const out = resizePositions(positions, recipe, [160, null, 20], { anchor: ['max', 'min', 'center'] });
  close([out[0], out[15], out[2], out[17]], [-60, 100, -5, 15]);
});

test('null keeps an axis, the same size is the identity even where nothing stretches', () => {
  close(resizePositions(positions, recipe, [null, null, null]), positions, 0);
  close(resizePositions(positions, recipe, [100, 10, 10]), positions, 0);
});

test('sizes at or below the minimum are refused, naming the minimum', () => {
  for (const value of [40, 39.9, 10]) {
    assert.throws(() => resizePositions(positions, recipe, [value, null, null]), (error) => {
      assert.ok(error instanceof ResizeError);
      assert.equal(error.axis, 0);
      assert.equal(error.minimum, 40);
      assert.match(error.message, /width \(x\).*must stay above 40/);
      return true;
    });
  }
  assert.ok(resizePositions(positions, recipe, [40.001, null, null])[15] < 40.01);
});

test('sizes at or above a fold limit are refused, naming the maximum', () => {
  assert.throws(() => resizePositions(positions, recipe, [null, null, 30]), /height \(z\).*must stay below 30/);
  assert.doesNotThrow(() => resizePositions(positions, recipe, [null, null, 29.9]));
});

test('an axis without slabs refuses any other size', () => {
  assert.throws(() => resizePositions(positions, recipe, [null, 12, null]), /nothing along y can stretch/);
});

test('bad sizes and anchors are refused with what was expected', () => {
  assert.throws(() => resizePositions(positions, recipe, [0, null, null]), /size x must be a positive number/);
  assert.throws(() => resizePositions(positions, recipe, [NaN, null, null]), /positive number/);
  assert.throws(() => resizePositions(positions, recipe, ['120', null, null]), /positive number/);
  assert.throws(() => resizePositions(positions, recipe, [120, null]), /3 entries/);
  assert.throws(() => resizePositions(positions, recipe, 120), /three numbers/);
  assert.throws(() => resizePositions(positions, recipe, [120, null, null], { anchor: 'middle' }), /anchor must be one of/);
  assert.throws(() => resizePositions(positions.subarray(0, 4), recipe, [120, null, null]), /positions has 4 numbers/);
});

test('malformed recipes give a clear error naming the field', () => {
  const bad = (mutate) => {
    const copy = structuredClone(recipe);
    mutate(copy);
    return copy;
  };
  const cases = [
    [null, /must be an object/],
    [bad((r) => { r.version = 3; }), /version 3 is not supported/],
    [bad((r) => { delete r.version; }), /version undefined is not supported/],
    [bad((r) => { r.up = 'x'; }), /up must be "y" or "z"/],
    [bad((r) => { delete r.axes; }), /axes must be an object/],
    [bad((r) => { delete r.axes.y; }), /axes\.y is missing/],
    [bad((r) => { r.axes.x.lo = 'a'; }), /axes\.x\.lo must be a finite number/],
    [bad((r) => { r.axes.x.min_extent = null; }), /axes\.x\.min_extent must be a finite number/],
    [bad((r) => { r.axes.x.slabs = {}; }), /axes\.x\.slabs must be a list/],
    [bad((r) => { r.axes.x.slabs = [[20]]; }), /axes\.x\.slabs\[0\] must be \[lo, hi, share\]/],
    [bad((r) => { r.axes.x.slabs = [[80, 20, 1]]; }), /hi 20 must be above lo 80/],
    [bad((r) => { r.axes.z.slabs = [[4, 6, 0.5], [2, 5, 0.5]]; }), /overlaps/],
    [bad((r) => { r.axes.x.lo = 200; }), /lo 200 is above hi 100/],
    [bad((r) => { r.axes.x.min_extent = 150; }), /min_extent 150 must lie between 0 and the extent 100/],
    [bad((r) => { r.frame = [[1, 0, 0], [0, 1, 0]]; }), /frame must be a 3x3/],
    [bad((r) => { r.frame = [[1, 0, 0], [0, 1, 0], [0, 1, 0]]; }), /frame must be a rotation/],
    [bad((r) => { r.sample = 3; }), /sample must name a vertex attribute/],
  ];
  for (const [broken, message] of cases) {
    assert.throws(() => parseRecipe(broken), (error) => error instanceof RecipeError && message.test(error.message));
    assert.throws(() => resizePositions(positions, broken, [120, null, null]), RecipeError);
  }
});

test('size names follow the up axis', () => {
  assert.deepEqual(sizeNames('y'), ['width', 'height', 'depth']);
  assert.deepEqual(sizeNames('z'), ['width', 'depth', 'height']);
  assert.throws(() => resizePositions(positions, { ...recipe, up: 'y' }, [30, null, null]), /width \(x\)/);
  assert.throws(() => resizePositions(positions, { ...recipe, up: 'y' }, [null, 12, null]), /height \(y\)/);
});

test('rigid parts evaluate the map at their sample coordinate', () => {
  const withSample = { ...recipe, sample: '_SAR_SAMPLE' };
  assert.throws(() => resizePositions(positions, withSample, [160, null, null]), /pass its _SAR_SAMPLE/);
  // the first two vertices form a knob that moves with the point x = 50
  const sample = Float32Array.from(positions);
  sample[0] = 50;
  sample[3] = 50;
  const out = resizePositions(positions, withSample, [160, null, null], { sample });
  close([out[0], out[3], out[6]], [30, 40, 20]); // translated by (s - 1) * u(50) = 30
});

test('a natural frame: u on frame coordinates, the displacement turned back', () => {
  const c = Math.cos(0.1);
  const s = Math.sin(0.1);
  const frame = [[c, s, 0], [-s, c, 0], [0, 0, 1]];
  const turned = new Float32Array(positions.length);
  for (let o = 0; o < positions.length; o += 3) {
    const [x, y, z] = [positions[o], positions[o + 1], positions[o + 2]];
    // frame coordinates q = F p are the bar's own: p = F^T q
    turned.set([c * x - s * y, s * x + c * y, z], o);
  }
  const out = resizePositions(turned, { ...recipe, frame }, [160, null, null]);
  const plain = resizePositions(positions, recipe, [160, null, null]);
  for (let o = 0; o < out.length; o += 3) {
    const q = [c * out[o] + s * out[o + 1], -s * out[o] + c * out[o + 1], out[o + 2]];
    close(q, [plain[o], plain[o + 1], plain[o + 2]], 1e-4);
  }
});

test('the resizer matches the one-shot function and writes in place', () => {
  const uvs = Float32Array.from([0, 0, 0.1, 0.5, 0.2, 0.3, 0.5, 1, 0.8, 0, 1, 1]);
  // a UV share along x: u moves by 0.01 per unit of the change that lies below the vertex
  const grow = Float32Array.from([0, 0, 0, 0, 0, 0, 0.005, 0, 0.01, 0, 0.01, 0]);
  const uvShares = [{ grow }, null, null];
  const resizer = createResizer(positions, recipe, { uvs, uvShares });
  const out = new Float32Array(positions.length);
  const step = resizer.resize([160, null, 20], { anchor: 'center', positions: out });
  assert.equal(step.positions, out);
  close(out, resizePositions(positions, recipe, [160, null, 20], { anchor: 'center' }), 0);
  close(step.uvs, resizeUVs(uvs, uvShares, recipe, [160, null, 20], { anchor: 'center' }), 1e-7);
  // delta = 60 along x: the vertex at x = 50 (half the slab below it) moves u by 60 * 0.005
  close([step.uvs[6], step.uvs[0], step.uvs[8]], [0.5 + 0.3, 0, 0.8 + 0.6], 1e-6);
});

test('resizeUVs adds each term of the change times its share, per axis', () => {
  const uvs = Float32Array.from([0.5, 0.5, 0.25, 0.75]);
  const two = { version: 2, axes: {
    x: { lo: 0, hi: 10, min_extent: 1, slabs: [[0, 10, 1]], deep_from: -2, deep: [[0, 10, 1]] },
    y: { lo: 0, hi: 10, min_extent: 1, slabs: [[0, 10, 1]] },
    z: { lo: 0, hi: 0, min_extent: 0, slabs: [] } } };
  const x = { grow: Float32Array.from([0.1, 0, 0.1, 0]), deep: Float32Array.from([0, 1, 0, 1]) };
  const y = { grow: Float32Array.from([0, -0.2, 0, -0.2]) };
  close(resizeUVs(uvs, [x, y, null], two, [12, 11, null]), [0.7, 0.3, 0.45, 0.55]);
  // a shrink by 3: 2 in the first stage (x's growth shares serve it), 1 in the second
  close(resizeUVs(uvs, [x, y, null], two, [7, null, null]), [0.3, -0.5, 0.05, -0.25]);
  assert.throws(() => resizeUVs(uvs, [x], two, [12, null, null]), /uvShares must be \[x, y, z\]/);
  assert.throws(() => resizeUVs(uvs, [{ grow: y.grow }, null, null], two, [12, null, null]), /deep UV shares/);
});

test('share coordinates and mapped slab ends', () => {
  // version 1: every slab's share in proportion to its length, the stored ratio unused
  const w = shareCoordinates(positions, recipe);
  close([w[0], w[3], w[6], w[9], w[12], w[15]], [0, 0, 0, 0.5, 1, 1]);
  close([w[2], w[5], w[8], w[11], w[14], w[17]], [0, 0, 1, 2, 5.5, 7.5].map((v) => v / 7.5));
  assert.equal(mapCoordinate(recipe, 'x', 80, [160, null, null]), 140);
  assert.equal(mapCoordinate(recipe, 0, 80, [160, null, null], { anchor: 'max' }), 80);
});

test('a float32 copy of a slab end counts as that end', () => {
  // a thin slab ending at a coordinate float32 cannot hold: its float32 rounding must not
  // land inside the slab, where the slope is 1 + 1000 / 0.01
  const lo = 0.1;
  const hi = 0.11;
  const thin = { version: 1, axes: { x: { lo: 0, hi: 1, min_extent: 0.99, slabs: [[lo, hi, 1]] },
    y: { lo: 0, hi: 0, min_extent: 0, slabs: [] }, z: { lo: 0, hi: 0, min_extent: 0, slabs: [] } } };
  const points = Float32Array.from([lo, 0, 0, hi, 0, 0, 1, 0, 0]);
  assert.notEqual(points[3], hi);
  const out = resizePositions(points, thin, [1001, null, null]);
  close([out[0], out[3], out[6]], [0.1, 1000.11, 1001], 1e-4);
});

test('parseRecipe accepts what export writes, with added fields, and parsed recipes', () => {
  const parsed = parseRecipe({ ...recipe, unit: 'cm', generator: 'SARWorkbench 0.1.0', uv: { mode: 'gradient' } });
  assert.equal(parsed.axes[0].extent, 100);
  assert.equal(parsed.axes[0].activeLength, 60);
  assert.equal(parsed.axes[1].maxExtent, 10);
  assert.equal(parsed.axes[2].maxExtent, 30);
  assert.equal(parsed.unit, 'cm');
  assert.equal(parseRecipe(parsed), parsed);
  assert.deepEqual(axisMaps(parsed, [160, null, null], { anchor: 'center' }),
    { deltas: [60, 0, 0], terms: [[[60, 'grow']], [], []], anchorShare: [0.5, 0.5, 0.5] });
});

test('naive scaling scales every axis about its anchor', () => {
  const bounds = boundsOf(positions);
  assert.deepEqual(bounds, { lo: [0, 0, 0], hi: [100, 10, 10] });
  const out = scalePositions(positions, bounds, [200, null, 5], { anchor: 'max' });
  close([out[0], out[9], out[15], out[2], out[17]], [-100, 0, 100, 5, 10]);
});

test('version 2: each run takes its share, shrinking its own, a deep shrink in two stages', () => {
  const two = {
    version: 2,
    axes: {
      // grow: 20..40 takes a quarter, 60..80 three quarters; shrink: only 40..60, then 0..20
      x: { lo: 0, hi: 100, min_extent: 60, slabs: [[20, 40, 0.25], [60, 80, 0.75]],
        shrink: [[40, 60, 1]], deep_from: -15, deep: [[0, 20, 1]] },
      y: { lo: 0, hi: 10, min_extent: 10, slabs: [] },
      z: { lo: 0, hi: 10, min_extent: 10, slabs: [] },
    },
  };
  const xs = Float32Array.from([0, 0, 0, 20, 0, 0, 40, 0, 0, 60, 0, 0, 80, 0, 0, 100, 0, 0]);
  const grown = resizePositions(xs, two, [140, null, null]);
  close([0, 3, 6, 9, 12, 15].map((k) => grown[k]), [0, 20, 50, 70, 120, 140]);
  const shrunk = resizePositions(xs, two, [90, null, null]);
  close([0, 3, 6, 9, 12, 15].map((k) => shrunk[k]), [0, 20, 40, 50, 70, 90]);
  // 30 off: 15 from 40..60 (down to 5), then 15 from 0..20 (down to 5)
  const deep = resizePositions(xs, two, [70, null, null]);
  close([0, 3, 6, 9, 12, 15].map((k) => deep[k]), [0, 5, 25, 30, 50, 70]);
  assert.deepEqual(axisMaps(two, [70, null, null]).terms[0], [[-15, 'shrink'], [-15, 'deep']]);
  const resizer = createResizer(xs, two);
  close(resizer.resize([70, null, null]).positions, deep, 1e-5);
  close(resizer.resize([140, null, null]).positions, grown, 1e-5);
  assert.throws(() => resizePositions(xs, two, [60, null, null]), /must stay above 60/);
});

test('normals turn with the slope inside slabs only', () => {
  const normals = Float32Array.from([1, 0, 0, 0.6, 0.8, 0, 1, 0, 0, 0.6, 0, 0.8, 1, 0, 0, 1, 0, 0]);
  const resizer = createResizer(positions, recipe, { normals });
  const { normals: out } = resizer.resize([160, null, null]);
  close(out.subarray(0, 3), [1, 0, 0]); // x = 0: outside the slab
  const inside = [0.3, 0, 0.8];
  const length = Math.hypot(...inside);
  close(out.subarray(9, 12), inside.map((v) => v / length)); // x = 50: n_x / s, s = 2
});

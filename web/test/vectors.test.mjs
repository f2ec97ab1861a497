// The run time against the Python engine: test vectors written by tests/runtime_vectors.py
// (pytest runs this file with SAR_RUNTIME_VECTORS set; by hand:
//   .venv/bin/python -m tests.runtime_vectors out/runtime-vectors
//   SAR_RUNTIME_VECTORS=out/runtime-vectors node --test web/test/vectors.test.mjs).
// Positions must agree within 1e-5 of the model's largest extent, UVs within 1e-6 of their
// magnitude after the resize (at least 1): a texture that repeats reaches UVs of 40 and more,
// which float32 itself holds only to 2e-6.

import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';

import { readGLB } from '../sar-glb.js';
import {
  ResizeError, createResizer, resizeDimensions, resizePositions, resizeUVs, uvSharesOf,
} from '../sar-runtime.js';

const folder = process.env.SAR_RUNTIME_VECTORS;
const report = { models: {}, max_position_error_rel: 0, max_uv_error: 0, max_uv_error_rel: 0, cases: 0, refusals: 0,
  dimension_cases: 0, dimension_refusals: 0 };

// A case's resize in one call: by sizes alone, or by sizes and named dimensions
function oneShot(p, recipe, c, options) {
  const a = p.attributes;
  return c.dims ? resizeDimensions(a.POSITION, recipe, c.size, c.dims, { ...options, sample: a._SAR_SAMPLE })
    : resizePositions(a.POSITION, recipe, c.size, { ...options, sample: a._SAR_SAMPLE });
}

function maxError(actual, expected, offset) {
  let worst = 0;
  for (let k = 0; k < actual.length; k++) {
    const e = Math.abs(actual[k] - expected[offset + k]);
    if (!(e <= worst)) worst = e; // NaN counts as the worst
  }
  return worst;
}

test('test vectors written by Python', { skip: folder ? false : 'SAR_RUNTIME_VECTORS is not set (pytest sets it)' }, async (t) => {
  const names = JSON.parse(fs.readFileSync(path.join(folder, 'index.json'), 'utf8'));
  assert.ok(names.length >= 5, `expected several models, got ${names.length}`);
  for (const name of names) {
    await t.test(name, () => {
      const model = JSON.parse(fs.readFileSync(path.join(folder, `${name}.json`), 'utf8'));
      const glb = readGLB(fs.readFileSync(path.join(folder, model.glb)));
      assert.equal(glb.recipeError, null);
      assert.ok(glb.recipe, 'the GLB carries scenes[0].extras.sar');
      const raw = fs.readFileSync(path.join(folder, model.bin));
      const expected = new Float64Array(raw.buffer, raw.byteOffset, raw.byteLength / 8);
      const scale = Math.max(...model.extents);
      const byKey = new Map(glb.primitives.map((p) => [`${p.mesh}/${p.primitive}`, p]));
      const resizers = new Map();
      const stats = { position: 0, uv: 0, cases: 0, refusals: 0 };
      for (const c of model.cases) {
        const options = { anchor: c.anchor };
        if (c.dims) report[c.error ? 'dimension_refusals' : 'dimension_cases'] += 1;
        if (c.error) {
          for (const p of glb.primitives) {
            assert.throws(() => oneShot(p, glb.recipe, c, options), (error) => {
              assert.ok(error instanceof ResizeError, `${name} ${JSON.stringify(c.size)}: ${error}`);
              assert.equal(error.axis, c.error.axis);
              const bound = c.error.minimum ?? c.error.maximum;
              if (bound === null) {   // a size and a dimension that leave nothing to the size
                assert.ok(c.dims && error.message.includes('together'), `${name}: ${error.message}`);
              } else {
                assert.ok(error.message.includes(String(Number(bound.toPrecision(6)))),
                  `the message names the limit ${bound}: ${error.message}`);
              }
              return true;
            });
          }
          stats.refusals += 1;
          continue;
        }
        stats.cases += 1;
        for (const item of c.primitives) {
          const p = byKey.get(`${item.mesh}/${item.primitive}`);
          assert.ok(p, `primitive ${item.mesh}/${item.primitive} is in the GLB`);
          const a = p.attributes;
          const [offset, count] = item.positions;
          assert.equal(a.POSITION.length, count);
          const resized = oneShot(p, glb.recipe, c, options);
          assert.ok(resized instanceof Float32Array);
          const ep = maxError(resized, expected, offset) / scale;
          assert.ok(ep <= 1e-5, `${name} ${item.name} ${JSON.stringify(c.size)} ${c.anchor}: position error ${ep} of the extent`);
          stats.position = Math.max(stats.position, ep);
          if (!resizers.has(p)) {
            resizers.set(p, createResizer(a.POSITION, glb.recipe, { sample: a._SAR_SAMPLE, uvs: a.TEXCOORD_0,
              uvShares: a.TEXCOORD_0 ? uvSharesOf(a, glb.recipe) : null }));
          }
          const step = resizers.get(p).resize(c.size, { ...options, dims: c.dims ?? null });
          const er = maxError(step.positions, expected, offset) / scale;
          assert.ok(er <= 1e-5, `${name} ${item.name}: resizer position error ${er} of the extent`);
          if (item.uvs) {
            assert.ok(a._SAR_UVSHARE_X && a._SAR_UVSHARE_Y && a._SAR_UVSHARE_Z, 'textured primitives carry _SAR_UVSHARE_X/Y/Z');
            const [uvOffset, uvCount] = item.uvs;
            let uvScale = 1;
            for (let k = uvOffset; k < uvOffset + uvCount; k++) uvScale = Math.max(uvScale, Math.abs(expected[k]));
            // (the one-shot texture function takes sizes only: with dimensions the resizer's)
            const uvs = c.dims ? step.uvs : resizeUVs(a.TEXCOORD_0, uvSharesOf(a, glb.recipe), glb.recipe, c.size, options);
            const eu = maxError(uvs, expected, uvOffset);
            const eu2 = maxError(step.uvs, expected, uvOffset);
            assert.ok(eu <= 1e-6 * uvScale, `${name} ${item.name}: uv error ${eu} (uv magnitude ${uvScale})`);
            assert.ok(eu2 <= 1e-6 * uvScale, `${name} ${item.name}: resizer uv error ${eu2}`);
            stats.uv = Math.max(stats.uv, eu, eu2);
            report.max_uv_error_rel = Math.max(report.max_uv_error_rel, Math.max(eu, eu2) / uvScale);
          }
        }
      }
      assert.ok(stats.cases > 0 && stats.refusals > 0, 'each model has sizes that resize and sizes refused');
      report.models[name] = { max_position_error_rel: stats.position, max_uv_error: stats.uv, cases: stats.cases,
        refusals: stats.refusals, textured: model.textured, rigid: model.rigid, frame: model.frame };
      report.max_position_error_rel = Math.max(report.max_position_error_rel, stats.position);
      report.max_uv_error = Math.max(report.max_uv_error, stats.uv);
      report.cases += stats.cases;
      report.refusals += stats.refusals;
    });
  }
  const models = Object.values(report.models);
  assert.ok(models.some((m) => m.textured), 'textured models are among the vectors');
  assert.ok(models.some((m) => m.rigid), 'a model with rigid parts is among the vectors');
  assert.ok(models.some((m) => m.frame), 'a model analysed in its natural frame is among the vectors');
  if (process.env.SAR_RUNTIME_REPORT) fs.writeFileSync(process.env.SAR_RUNTIME_REPORT, JSON.stringify(report, null, 1));
});

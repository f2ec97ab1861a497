// resizedGLB (web/sar-glb.js): the page's "download this size", on every test-vector GLB that
// `sar export-runtime` wrote: the new positions and UVs are in the file, the recipe and the
// _SAR_* attributes are gone, everything else stays, and the Khronos validator finds nothing.

import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';

import { readGLB, resizedGLB, writeGLB } from '../sar-glb.js';
import { createResizer, uvSharesOf } from '../sar-runtime.js';

const folder = process.env.SAR_RUNTIME_VECTORS;
let validator = null;
try {
  validator = (await import('gltf-validator')).default;
} catch { /* not installed: make setup installs it */ }

test('writeGLB round-trips through readGLB', () => {
  const json = { asset: { version: '2.0' }, buffers: [{ byteLength: 5 }] };
  const bytes = writeGLB(json, Uint8Array.of(1, 2, 3, 4, 5));
  assert.equal(bytes.byteLength % 4, 0);
  const back = readGLB(bytes);
  assert.deepEqual(back.json, json);
  assert.deepEqual(Array.from(back.bin.subarray(0, 5)), [1, 2, 3, 4, 5]);
});

test('the download of a resized GLB', {
  skip: !folder ? 'SAR_RUNTIME_VECTORS is not set (pytest sets it)' : !validator ? 'gltf-validator is not installed (make setup)' : false,
}, async (t) => {
  const names = JSON.parse(fs.readFileSync(path.join(folder, 'index.json'), 'utf8'));
  for (const name of names) {
    await t.test(name, async () => {
      const source = fs.readFileSync(path.join(folder, `${name}.glb`));
      const glb = readGLB(source);
      const axis = glb.recipe.axes.findIndex((a) => a.canGrow);
      const size = [null, null, null];
      size[axis] = 1.3 * glb.recipe.axes[axis].extent;
      const primitives = glb.primitives.map((p) => {
        const a = p.attributes;
        const resizer = createResizer(a.POSITION, glb.recipe, { sample: a._SAR_SAMPLE ?? null, uvs: a.TEXCOORD_0 ?? null,
          uvShares: a.TEXCOORD_0 ? uvSharesOf(a, glb.recipe) : null });
        const step = resizer.resize(size, { anchor: 'min' });
        return { mesh: p.mesh, primitive: p.primitive, position: Float32Array.from(step.positions),
          uv: step.uvs ? Float32Array.from(step.uvs) : null };
      });
      const out = resizedGLB(source, primitives, { size, unit: glb.recipe.unit });
      assert.deepEqual(Array.from(readGLB(source).primitives[0].attributes.POSITION.subarray(0, 3)),
        Array.from(glb.primitives[0].attributes.POSITION.subarray(0, 3)), 'the source is not changed');
      const back = readGLB(out);
      assert.equal(back.recipe, null, 'no recipe: it described the old size');
      assert.deepEqual(back.json.scenes[0].extras.sarResized, { size, unit: glb.recipe.unit });
      assert.equal(back.primitives.length, glb.primitives.length);
      back.primitives.forEach((p, k) => {
        assert.deepEqual(Object.keys(p.attributes).filter((n) => n.startsWith('_SAR_')), []);
        assert.deepEqual(Array.from(p.attributes.POSITION), Array.from(primitives[k].position));
        if (primitives[k].uv) assert.deepEqual(Array.from(p.attributes.TEXCOORD_0), Array.from(primitives[k].uv));
        assert.deepEqual(Array.from(p.indices ?? []), Array.from(glb.primitives[k].indices ?? []));
        const accessor = back.json.accessors[back.json.meshes[p.mesh].primitives[p.primitive].attributes.POSITION];
        for (let c = 0; c < 3; c++) {
          let lo = Infinity;
          let hi = -Infinity;
          for (let v = c; v < p.attributes.POSITION.length; v += 3) {
            lo = Math.min(lo, p.attributes.POSITION[v]);
            hi = Math.max(hi, p.attributes.POSITION[v]);
          }
          assert.deepEqual([accessor.min[c], accessor.max[c]], [lo, hi]);
        }
      });
      assert.equal((back.json.images ?? []).length, (glb.json.images ?? []).length, 'textures kept');
      assert.deepEqual(back.json.materials, glb.json.materials);
      assert.ok(out.byteLength < source.byteLength, 'smaller: the _SAR_ attributes are dropped');
      const report = await validator.validateBytes(out, { maxIssues: 20 });
      assert.equal(report.issues.numErrors + report.issues.numWarnings, 0,
        JSON.stringify(report.issues.messages.filter((m) => m.severity <= 1).slice(0, 3)));
    });
  }
});

// Every GLB that `sar export-runtime` wrote for the test vectors passes the Khronos glTF
// validator without errors or warnings (custom attributes included).

import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';

const folder = process.env.SAR_RUNTIME_VECTORS;
let validator = null;
try {
  validator = (await import('gltf-validator')).default;
} catch { /* not installed: make setup installs it */ }

test('exported GLBs pass the glTF validator', {
  skip: !folder ? 'SAR_RUNTIME_VECTORS is not set (pytest sets it)' : !validator ? 'gltf-validator is not installed (make setup)' : false,
}, async () => {
  const names = JSON.parse(fs.readFileSync(path.join(folder, 'index.json'), 'utf8'));
  for (const name of names) {
    const bytes = new Uint8Array(fs.readFileSync(path.join(folder, `${name}.glb`)));
    const report = await validator.validateBytes(bytes, { maxIssues: 50 });
    const serious = report.issues.messages.filter((m) => m.severity <= 1);
    assert.equal(report.issues.numErrors + report.issues.numWarnings, 0,
      `${name}: ${JSON.stringify(serious.slice(0, 5))}`);
    const attributes = report.info?.totalVertexCount;
    assert.ok(attributes > 0, `${name}: the validator saw vertices`);
  }
});

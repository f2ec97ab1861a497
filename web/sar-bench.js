// The configurator's benchmark (web/tools/bench.mjs runs it through window.sarApp.benchmark):
// one slider step of a loaded model's controller against copying its position arrays, the
// plain work any resize must at least do. It leaves the controller reset to the file's size.

import { createResizer, resizePositions } from './sar-runtime.js';

export function benchmark(c, { steps = 200, rounds = 5 } = {}) {
  if (!c?.recipe) throw new Error('the benchmark needs a model with a SAR recipe');
  const meshes = c.meshes;
  const arrays = meshes.map((m) => m.geometry.attributes.position.array);
  const copies = arrays.map((a) => new Float32Array(a.length));
  const vertices = arrays.reduce((n, a) => n + a.length / 3, 0);
  const axis = c.recipe.axes.findIndex((a) => a.slabs.length > 0);
  const extent = c.recipe.axes[axis].extent;
  const sizeAt = (k) => {
    const size = [null, null, null];
    size[axis] = extent * (1.1 + 0.4 * ((k % 50) / 50));
    return size;
  };
  const resizers = meshes.map((m) => {
    const a = m.geometry.attributes;
    return createResizer(a.position.array, c.recipe, { sample: c.recipe.sample ? a[c.recipe.sample.toLowerCase()].array : null });
  });
  const sample = (m) => (c.recipe.sample ? m.geometry.attributes[c.recipe.sample.toLowerCase()].array : null);
  const time = (fn) => {
    const per = [];
    for (let r = 0; r < rounds; r++) {
      const t0 = performance.now();
      for (let k = 0; k < steps; k++) fn(k);
      per.push((performance.now() - t0) / steps);
    }
    per.sort((p, q) => p - q);
    return { median: per[Math.floor(per.length / 2)], best: per[0] };
  };
  const copy = time(() => { for (let j = 0; j < arrays.length; j++) copies[j].set(arrays[j]); });
  const step = time((k) => { for (let j = 0; j < resizers.length; j++) resizers[j].resize(sizeAt(k), { anchor: 'center', positions: copies[j] }); });
  const full = time((k) => c.resize(sizeAt(k), { anchor: 'center', mode: 'sar' }));
  const oneShot = time((k) => {
    for (let j = 0; j < meshes.length; j++) {
      resizePositions(arrays[j], c.recipe, sizeAt(k), { anchor: 'center', sample: sample(meshes[j]), out: copies[j] });
    }
  });
  const naive = time((k) => c.resize(sizeAt(k), { anchor: 'center', mode: 'naive' }));
  c.reset();
  const figures = { copy, step, full_step: full, one_shot: oneShot, naive_full_step: naive };
  const out = { vertices, steps, rounds, cross_origin_isolated: self.crossOriginIsolated };
  for (const [name, t] of Object.entries(figures)) {
    out[`${name}_ms`] = t.median;
    out[`${name}_best_ms`] = t.best;
  }
  return out;
}

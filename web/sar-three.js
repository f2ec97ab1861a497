// three.js adapter of the SAR run time: resize a loaded GLB (gltf.scene, or one mesh of it).
//
//   const gltf = await new GLTFLoader().loadAsync('sofa.glb');
//   applyToMesh(gltf.scene, [260, null, null], { anchor: 'center' });    // width 260, in place
//
// It imports nothing from three (it only touches geometry attributes), so it works with any
// recent three.js. The file's space is the analysis space (`sar export-runtime` bakes every
// node transform), so the adapter works on geometry coordinates; whatever the page does to the
// root object afterwards (turning a Z-up file upright, placing it in a room) does not matter.
// Where the GLB has no `sar` recipe, or a malformed one, `mode: 'sar'` is impossible: the
// controller says so (`controller.notice`) and resizes by naive scaling instead, never silently.

import { boundsOf, createResizer, dimensionMaps, parseRecipe, scalePositions, uvSharesOf } from './sar-runtime.js';

const controllers = new WeakMap();

/** The raw `extras.sar` of a loaded glTF scene (three puts scene extras in userData), or null. */
export function recipeOf(object) {
  for (let o = object; o; o = o.parent) {
    if (o.userData && o.userData.sar !== undefined) return o.userData.sar;
  }
  return null;
}

function floatArray(attribute, what) {
  if (!attribute) return null;
  if (attribute.isInterleavedBufferAttribute) {
    throw new Error(`${what} is interleaved; the SAR adapter needs plain float attributes`);
  }
  if (!(attribute.array instanceof Float32Array)) {
    throw new Error(`${what} is ${attribute.array.constructor.name}, not Float32Array (quantized meshes are not supported)`);
  }
  return attribute.array;
}

/**
 * Prepare an object for repeated resizing (a slider): one resizer per mesh, built once.
 *
 * @param {THREE.Object3D} object  gltf.scene or a mesh in it.
 * @param {{recipe?: object}} options  a recipe to use instead of the one in the scene's userData.
 * @returns controller: {mode ('sar' or 'naive' when impossible), recipe (parsed or null),
 *   notice (why 'sar' is impossible, or null), error (a RecipeError, or null), bounds,
 *   meshes, resize(size, {anchor, mode}), reset()}
 */
export function prepare(object, { recipe = undefined } = {}) {
  const meshes = [];
  object.traverse((o) => { if (o.isMesh && o.geometry?.attributes?.position) meshes.push(o); });
  const raw = recipe === undefined ? recipeOf(object) : recipe;
  let parsed = null;
  let error = null;
  let notice = null;
  if (raw === null || raw === undefined) {
    notice = 'This model has no SAR recipe (scenes[0].extras.sar): it is resized by naive scaling. ' +
      'Export it with `sar export-runtime` to keep its features.';
  } else {
    try {
      parsed = parseRecipe(raw);
    } catch (e) {
      error = e;
      notice = `The model's SAR recipe is malformed (${e.message}): it is resized by naive scaling.`;
    }
  }
  const parts = meshes.map((mesh) => {
    const g = mesh.geometry;
    const name = `mesh ${JSON.stringify(mesh.name)}`;
    const positions = floatArray(g.attributes.position, `${name}: position`);
    const uvs = floatArray(g.attributes.uv, `${name}: uv`);
    const normals = floatArray(g.attributes.normal, `${name}: normal`);
    return { mesh, base: Float32Array.from(positions), baseUVs: uvs && Float32Array.from(uvs),
      baseNormals: normals && Float32Array.from(normals), resizer: null };
  });
  for (const p of parts) p.baseBounds = boundsOf(p.base);
  const bounds = boundsOf(...parts.map((p) => p.base));
  if (parsed) {
    try {
      for (const p of parts) {
        const a = p.mesh.geometry.attributes;
        const sample = parsed.sample ? floatArray(a[parsed.sample.toLowerCase()], `mesh ${JSON.stringify(p.mesh.name)}: ${parsed.sample}`) : null;
        if (parsed.sample && !sample) throw new Error(`mesh ${JSON.stringify(p.mesh.name)} lacks the ${parsed.sample} attribute its recipe names`);
        const arrays = Object.fromEntries(Object.entries(a).map(([k, v]) => [k, floatArray(v, k)]));
        const uvShares = p.baseUVs ? uvSharesOf(arrays, parsed) : null;
        p.resizer = createResizer(p.base, parsed, { sample, uvs: p.baseUVs, uvShares, normals: p.baseNormals });
      }
    } catch (e) {
      error = e;
      parsed = null;
      notice = `The model's SAR data is unusable (${e.message}): it is resized by naive scaling.`;
    }
  }
  let current = null;
  for (const p of parts) {
    // three's own Box3 and Sphere, updated in place afterwards
    if (!p.mesh.geometry.boundingBox) p.mesh.geometry.computeBoundingBox();
    if (!p.mesh.geometry.boundingSphere) p.mesh.geometry.computeBoundingSphere();
  }

  // mark what changed; bounds come from the resize pass (a vertex loop less per step), the
  // sphere is the box's: conservative, which is all culling and picking need
  function write(part, positions, uvs, normals, bounds) {
    const g = part.mesh.geometry;
    const a = g.attributes;
    if (positions !== a.position.array) a.position.array.set(positions);
    a.position.needsUpdate = true;
    if (uvs && a.uv) {
      if (uvs !== a.uv.array) a.uv.array.set(uvs);
      a.uv.needsUpdate = true;
    }
    if (normals && a.normal) {
      if (normals !== a.normal.array) a.normal.array.set(normals);
      a.normal.needsUpdate = true;
    }
    const { lo, hi } = bounds ?? boundsOf(a.position.array);
    g.boundingBox.min.set(lo[0], lo[1], lo[2]);
    g.boundingBox.max.set(hi[0], hi[1], hi[2]);
    g.boundingSphere.center.set(0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2]));
    g.boundingSphere.radius = 0.5 * Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  }

  const controller = {
    meshes,
    recipe: parsed,
    error,
    notice,
    bounds,
    get mode() { return parsed ? 'sar' : 'naive'; },
    get size() { return current; },
    /**
     * Resize in place. mode 'sar' (default) stretches only the active slabs; 'naive' scales.
     * `dims` sets named dimensions ({seat_height: 48}); naive scaling scales to the overall
     * size they make. Throws a ResizeError (naming the limit) for a size or a dimension the
     * model cannot take in 'sar' mode; the meshes then keep their previous shape.
     */
    resize(size, { anchor = 'min', mode = 'sar', dims = null } = {}) {
      const useSar = mode === 'sar' && parsed;
      if (useSar) {
        // a refused size throws here, before any part is touched
        dimensionMaps(parsed, size, dims, { anchor });
        for (const p of parts) {
          const a = p.mesh.geometry.attributes;
          const step = p.resizer.resize(size, { anchor, dims, positions: a.position.array, uvs: a.uv?.array ?? null,
            normals: a.normal?.array ?? null });
          write(p, step.positions, step.uvs, step.normals, step.bounds);
        }
      } else {
        if (parsed && dims && Object.keys(dims).length) {
          // the overall size the dimensions make, where no size is given (the map's own count)
          let maps = null;
          try { maps = dimensionMaps(parsed, size, dims, { anchor }); } catch { /* naive scaling takes any size */ }
          if (maps) size = size.map((s, i) => (s ?? (maps.dimensioned[i] ? parsed.axes[i].extent + maps.deltas[i] : null)));
        }
        const scale = [0, 1, 2].map((i) => (size[i] == null ? 1 : size[i] / (bounds.hi[i] - bounds.lo[i] || 1)));
        for (const p of parts) {
          const a = p.mesh.geometry.attributes;
          scalePositions(p.base, bounds, size, { anchor, out: a.position.array });
          let normals = null;
          if (p.baseNormals) {
            normals = new Float32Array(p.baseNormals.length);
            for (let o = 0; o < normals.length; o += 3) {
              const x = p.baseNormals[o] / scale[0]; const y = p.baseNormals[o + 1] / scale[1]; const z = p.baseNormals[o + 2] / scale[2];
              const l = Math.hypot(x, y, z) || 1;
              normals[o] = x / l; normals[o + 1] = y / l; normals[o + 2] = z / l;
            }
          }
          // the part's box scales with it
          const box = scalePositions(Float32Array.of(...p.baseBounds.lo, ...p.baseBounds.hi), bounds, size, { anchor });
          write(p, a.position.array, p.baseUVs, normals, { lo: [box[0], box[1], box[2]], hi: [box[3], box[4], box[5]] });
        }
      }
      current = Array.from(size);
      return controller;
    },
    /** Back to the file's shape. */
    reset() {
      for (const p of parts) write(p, p.base, p.baseUVs, p.baseNormals, p.baseBounds);
      current = null;
      return controller;
    },
  };
  return controller;
}

/**
 * Resize a loaded GLB (or one of its meshes) in place, to size = [x, y, z] in the file's units
 * (null keeps an axis). The first call prepares (see `prepare`); later calls are one pass over
 * the vertices.
 *
 * @returns the controller (its `notice` says when the model fell back to naive scaling).
 */
export function applyToMesh(object, size, { anchor = 'min', mode = 'sar' } = {}) {
  if (!controllers.has(object)) controllers.set(object, prepare(object));
  return controllers.get(object).resize(size, { anchor, mode });
}

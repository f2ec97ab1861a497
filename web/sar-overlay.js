// The configurator's overlay: each slab as a translucent box in its axis' colour, and the
// range(s) of the named dimension being set as orange bands, where they are after the resize.

import * as THREE from 'three';

const AXIS_COLORS = [0xe5484d, 0x30a46c, 0x3e63dd];
// the band of the dimension being set
const DIMENSION_COLOR = 0xf08c2e;

// a box across the model (its lengths and centre per axis) with its edges drawn
function band(group, lengths, centre, color, opacity, edgeOpacity) {
  const geometry = new THREE.BoxGeometry(...lengths);
  const box = new THREE.Mesh(geometry, new THREE.MeshBasicMaterial({ color, transparent: true, opacity,
    depthWrite: false, side: THREE.DoubleSide }));
  box.position.set(...centre);
  box.renderOrder = 2;
  const edges = new THREE.LineSegments(new THREE.EdgesGeometry(geometry), new THREE.LineBasicMaterial(
    edgeOpacity < 1 ? { color, transparent: true, opacity: edgeOpacity } : { color }));
  edges.position.copy(box.position);
  group.add(box, edges);
  return box;
}

/**
 * Draw the overlay into `group` (emptied first).
 *
 * @param {THREE.Group} group
 * @param {object|null} recipe  the parsed recipe (`axes[i].lo/hi/slabs`); null draws nothing
 * @param {function} f  (axis, coordinate) -> the coordinate after the resize shown
 * @param {object} options  `extents` (the model's, per axis), `dimension` (the one being set:
 *   `index`, `name`, `ranges`; or null), `axes` (whose slabs to draw)
 */
export function drawOverlay(group, recipe, f, { extents, dimension = null, axes = [] }) {
  while (group.children.length) group.children.pop().geometry.dispose();
  if (!recipe) return;
  const ranges = recipe.axes.map((a, i) => [f(i, a.lo), f(i, a.hi)]);
  const across = (grow) => ({ lengths: ranges.map(([p, q]) => (q - p) * grow), centre: ranges.map(([p, q]) => 0.5 * (p + q)) });
  for (const [lo, hi] of dimension ? dimension.ranges : []) {
    const i = dimension.index;
    const { lengths, centre } = across(1.04);
    lengths[i] = f(i, hi) - f(i, lo);
    centre[i] = 0.5 * (f(i, lo) + f(i, hi));
    band(group, lengths, centre, DIMENSION_COLOR, 0.1, 1).userData.dimension = dimension.name;
  }
  for (const i of axes) {
    for (const [lo, hi] of recipe.axes[i].slabs) {
      const a = f(i, lo);
      const b = f(i, hi);
      const { lengths, centre } = across(1.02);
      lengths[i] = Math.max(b - a, 1e-6 * extents[i]);
      centre[i] = 0.5 * (a + b);
      band(group, lengths, centre, AXIS_COLORS[i], 0.22, 0.7);
    }
  }
}

// Framing the model in the configurator's view: the camera keeps the model inside the part of
// the window the panel leaves free, refitting (with a short tween) only when it must.
//
//   const { placeView, frame, framing } = createFraming({ camera, controls, scene, state, render, panel });
//
// `state` is the page's: framing reads `state.display` and keeps `grid`, `tween` and `refits` there.

import * as THREE from 'three';

// A refit leaves this much room around the model, so the next slider steps
// need none; it refits when the model no longer fits, or when it fills less than 1 / REFIT_FAR
// of what it could (shrunk a lot), or when its centre drifted by REFIT_DRIFT of its radius.
const FIT_ROOM = 1.25;
const REFIT_FAR = 2.2;
const REFIT_DRIFT = 0.25;
const REFIT_MS = 300;
// below this width the panel is a bottom sheet (the CSS says the same)
const PHONE_WIDTH = 720;

export function createFraming({ camera, controls, scene, state, render, panel }) {
  // ---- layout: the part of the window the panel leaves free, in pixels

  function isPhone() {
    return window.innerWidth <= PHONE_WIDTH;
  }

  function freeArea() {
    const w = window.innerWidth;
    const h = window.innerHeight;
    const sheet = panel.getBoundingClientRect();
    if (isPhone()) return { x: 0, y: 0, width: w, height: Math.max(h - sheet.height, 0.25 * h) };
    const left = Math.min(sheet.right + 12, 0.6 * w);
    return { x: left, y: 0, width: w - left, height: h };
  }

  // the projection centre at the free area's centre: the model sits beside (or above) the panel
  function placeView() {
    const w = window.innerWidth;
    const h = window.innerHeight;
    const free = freeArea();
    camera.aspect = w / h;
    camera.setViewOffset(w, h, -(free.x + free.width / 2 - w / 2), -(free.y + free.height / 2 - h / 2), w, h);
    camera.updateProjectionMatrix();
  }

  // ---- framing

  function modelBox() {
    return new THREE.Box3().setFromObject(state.display);
  }

  // the corners of a box on the screen (pixels) seen by a camera
  function screenRect(box, view) {
    const w = window.innerWidth;
    const h = window.innerHeight;
    let lo = [Infinity, Infinity];
    let hi = [-Infinity, -Infinity];
    for (let k = 0; k < 8; k++) {
      const p = new THREE.Vector3(k & 1 ? box.max.x : box.min.x, k & 2 ? box.max.y : box.min.y, k & 4 ? box.max.z : box.min.z);
      p.project(view);
      const x = (p.x + 1) / 2 * w;
      const y = (1 - p.y) / 2 * h;
      lo = [Math.min(lo[0], x), Math.min(lo[1], y)];
      hi = [Math.max(hi[0], x), Math.max(hi[1], y)];
    }
    return { x: lo[0], y: lo[1], width: hi[0] - lo[0], height: hi[1] - lo[1] };
  }

  function inside(rect, free) {
    return rect.x >= free.x - 0.5 && rect.x + rect.width <= free.x + free.width + 0.5 &&
      rect.y >= free.y - 0.5 && rect.y + rect.height <= free.y + free.height + 0.5;
  }

  // The nearest camera distance, looking from where the camera looks now at the box's centre,
  // at which the box's corners all land in the free area. Its bounding sphere gives a distance
  // that surely fits; the nearest is found by bisection (the corners move monotonically).
  function fitDistance(box) {
    const radius = 0.5 * box.getSize(new THREE.Vector3()).length() || 1;
    const free = freeArea();
    const k = window.innerHeight / (Math.tan(THREE.MathUtils.degToRad(camera.fov / 2)) * Math.min(free.width, free.height));
    const center = box.getCenter(new THREE.Vector3());
    const direction = camera.position.clone().sub(controls.target);
    if (direction.lengthSq() === 0) direction.set(0.55, 0.42, 1);
    direction.normalize();
    const view = camera.clone();
    const fitsAt = (d) => {
      view.position.copy(center).addScaledVector(direction, d);
      view.lookAt(center);
      view.updateMatrixWorld();
      return inside(screenRect(box, view), free);
    };
    let far = radius * Math.sqrt(1 + k * k);
    let near = radius * 1.01; // the camera stays outside the sphere
    if (!fitsAt(far)) return { radius, distance: far };
    for (let i = 0; i < 24; i++) {
      const mid = 0.5 * (near + far);
      if (fitsAt(mid)) far = mid;
      else near = mid;
    }
    return { radius, distance: far };
  }

  function setGrid(box, radius) {
    if (state.grid) scene.remove(state.grid);
    state.grid = new THREE.GridHelper(radius * 12, 24, 0xb8bec8, 0xd3d7de);
    state.grid.position.set(0.5 * (box.min.x + box.max.x), box.min.y, 0.5 * (box.min.z + box.max.z));
    scene.add(state.grid);
  }

  /**
   * Keep the model framed: refit when it no longer fits, became much smaller or moved away,
   * with room to spare so that the next slider steps need no refit (no jump on every step).
   */
  function frame({ force = false, animate = true } = {}) {
    if (!state.display) return false;
    const box = modelBox();
    const center = box.getCenter(new THREE.Vector3());
    const { radius, distance } = fitDistance(box);
    const now = camera.position.distanceTo(controls.target);
    const aim = state.tween ? state.tween.to : { distance: now, target: controls.target.clone() };
    const fits = aim.distance >= distance;
    const small = aim.distance > REFIT_FAR * distance;
    const drifted = aim.target.distanceTo(center) > REFIT_DRIFT * radius;
    if (!force && fits && !small && !drifted) return false;
    state.refits += 1;
    const to = { distance: FIT_ROOM * distance, target: center };
    camera.near = to.distance / 100;
    camera.far = to.distance * 100;
    camera.updateProjectionMatrix();
    if (force || !animate) {
      state.tween = null;
      applyView(to);
      if (force) setGrid(box, radius);
      return true;
    }
    state.tween = { from: { distance: now, target: controls.target.clone() }, to, start: performance.now() };
    requestAnimationFrame(step);
    return true;
  }

  function applyView({ distance, target }) {
    const direction = camera.position.clone().sub(controls.target);
    if (direction.lengthSq() === 0) direction.set(0.55, 0.42, 1);
    controls.target.copy(target);
    camera.position.copy(target).add(direction.normalize().multiplyScalar(distance));
    controls.update();
  }

  function step(time) {
    const tween = state.tween;
    if (!tween) return;
    const t = Math.min(1, (time - tween.start) / REFIT_MS);
    const ease = t * t * (3 - 2 * t);
    applyView({
      distance: tween.from.distance + (tween.to.distance - tween.from.distance) * ease,
      target: tween.from.target.clone().lerp(tween.to.target, ease),
    });
    if (t < 1) requestAnimationFrame(step);
    else state.tween = null;
    render();
  }

  // where the model's box lands on the screen, and whether it lies inside the free area
  function framing() {
    camera.updateMatrixWorld();
    const screen = screenRect(modelBox(), camera);
    const free = freeArea();
    return { screen, free, inside: inside(screen, free), distance: camera.position.distanceTo(controls.target),
      refits: state.refits, moving: Boolean(state.tween) };
  }

  return { isPhone, placeView, modelBox, frame, framing };
}

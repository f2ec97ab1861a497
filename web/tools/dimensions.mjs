// Drive the configurator's dimension sliders in real headless Chromium and report what the page
// shows, as JSON on stdout. Run by tests/test_runtime_browser_dimensions.py, which serves the
// page and checks the numbers against the Python engine.
//
//   node web/tools/dimensions.mjs '{"url": "http://127.0.0.1:8000/", "model": "examples/couch2.glb",
//     "dimension": "seat_height", "fraction": 0.3, "before": "before.png", "after": "after.png",
//     "naive": "naive.png"}'

import { launch } from './chromium.mjs';

const config = JSON.parse(process.argv[2] ?? '{}');
const url = config.url ?? 'http://127.0.0.1:8000/';
const result = {};

const appState = (page) => page.evaluate(() => window.sarApp.state());
const bbox = (page) => page.evaluate(() => window.sarApp.boundingBox());
const positions = (page) => page.evaluate(() => window.sarApp.positions());

async function settled(page) {
  await page.waitForFunction(() => !window.sarApp.framing().moving);
}

// click on the slider's track at a fraction of its width, as a person would
async function moveSlider(page, id, fraction) {
  const before = (await appState(page)).renders;
  const box = await page.locator(`#${id}`).boundingBox();
  await page.mouse.click(box.x + fraction * box.width, box.y + box.height / 2);
  await page.waitForFunction((n) => window.sarApp.state().renders > n, before);
  await settled(page);
  return appState(page);
}

const browser = await launch({ width: config.width ?? 1280, height: config.height ?? 800 });
const { page } = browser;
try {
  await page.goto(`${url}index.html?anchor=min&model=${encodeURIComponent(`./${config.model}`)}`);
  await page.evaluate(() => window.sarApp.ready);
  await settled(page);
  result.start = { state: await appState(page), bbox: await bbox(page) };
  if (config.before) await page.screenshot({ path: config.before });
  const id = `dim-${config.dimension}`;
  result.moved = { state: await moveSlider(page, id, config.fraction ?? 0.3), bbox: await bbox(page),
    positions: await positions(page), error: await page.locator('#error').textContent() };
  if (config.after) await page.screenshot({ path: config.after });
  await page.locator('#mode-naive').check();
  await settled(page);
  result.naive = { state: await appState(page), bbox: await bbox(page) };
  if (config.naive) await page.screenshot({ path: config.naive });
  await page.locator('#mode-sar').check();
  await page.locator('#reset').click();
  result.reset = { state: await appState(page), bbox: await bbox(page) };
} catch (error) {
  result.failure = String(error?.stack ?? error);
} finally {
  result.messages = browser.messages;
  await browser.close();
}
// the positions make the report long: exit once it is all written (a pipe takes 64 KiB at once)
process.stdout.write(JSON.stringify(result), () => process.exit(result.failure ? 1 : 0));

// Drive the configurator page in real headless Chromium and report what it shows, as JSON on
// stdout. Run by tests/test_runtime_browser.py (which serves the page and checks the numbers
// against the Python engine) and by `python -m scripts.web --screenshot PATH`.
//
//   node web/tools/browser.mjs '{"url": "http://127.0.0.1:8000/", "screenshot": "shot.png",
//     "slabs_screenshot": "slabs.png", "naive_screenshot": "naive.png",
//     "plain": "examples/plain.glb", "malformed": "examples/malformed.glb", "drop": "examples/x.glb"}'

import { launch } from './chromium.mjs';

const config = JSON.parse(process.argv[2] ?? '{}');
const url = config.url ?? 'http://127.0.0.1:8000/';
const result = { steps: [] };

const browser = await launch({ width: config.width ?? 1280, height: config.height ?? 800 });
const { page } = browser;

async function appState() {
  return page.evaluate(() => window.sarApp.state());
}

async function bbox() {
  return page.evaluate(() => window.sarApp.boundingBox());
}

// click on the slider's track at a fraction of its width, as a person would
async function moveSlider(id, fraction) {
  const box = await page.locator(`#${id}`).boundingBox();
  await page.mouse.click(box.x + fraction * box.width, box.y + box.height / 2);
  await page.waitForFunction(() => window.sarApp.state().renders > 0);
  return appState();
}

async function visible(selector) {
  return page.locator(selector).evaluate((e) => getComputedStyle(e).display !== 'none' ? e.textContent : null);
}

try {
  await page.goto(`${url}index.html?anchor=${config.anchor ?? 'center'}`);
  await page.evaluate(() => window.sarApp.ready);
  const start = await appState();
  result.start = { state: start, bbox: await bbox(), notice: await visible('#notice'), error: await visible('#error') };

  // move the width slider (by default to 42 % of its track: about 1.5 times the couch's width)
  const moved = await moveSlider('width', config.fraction ?? 0.42);
  result.moved = { state: moved, bbox: await bbox(), error: await visible('#error') };

  if (config.screenshot) await page.screenshot({ path: config.screenshot });
  // the slabs as translucent boxes: those along the width, then all
  await page.locator('#slabs').selectOption('width');
  result.widthSlabs = await page.evaluate(() => window.sarApp.state().slabBoxes);
  if (config.slabs_screenshot) await page.screenshot({ path: config.slabs_screenshot });
  await page.locator('#slabs').selectOption('all');
  result.slabs = await page.evaluate(() => window.sarApp.state().slabBoxes);
  await page.locator('#slabs').selectOption('off');

  // the same width by naive scaling
  await page.locator('#mode-naive').check();
  result.naive = { state: await appState(), bbox: await bbox() };
  if (config.naive_screenshot) await page.screenshot({ path: config.naive_screenshot });
  await page.locator('#mode-sar').check();
  result.back = { state: await appState(), bbox: await bbox() };

  // a GLB without the sar extras: naive scaling, with a visible notice
  if (config.plain) {
    await page.evaluate((u) => window.sarApp.loadURL(u), config.plain);
    const plain = await moveSlider('width', 0.8);
    result.plain = { state: plain, bbox: await bbox(), notice: await visible('#notice'),
      sarDisabled: await page.locator('#mode-sar').isDisabled() };
  }
  // a GLB whose recipe is malformed: a clear error, naive scaling
  if (config.malformed) {
    await page.evaluate((u) => window.sarApp.loadURL(u), config.malformed);
    result.malformed = { state: await appState(), notice: await visible('#notice') };
  }
  // a GLB dropped on the page
  if (config.drop) {
    await page.evaluate(async (u) => {
      const bytes = await (await fetch(u)).arrayBuffer();
      const transfer = new DataTransfer();
      transfer.items.add(new File([bytes], u.split('/').pop(), { type: 'model/gltf-binary' }));
      window.dispatchEvent(new DragEvent('drop', { dataTransfer: transfer, bubbles: true, cancelable: true }));
    }, config.drop);
    await page.waitForFunction((name) => window.sarApp.state().name === name, config.drop.split('/').pop(), { timeout: 20000 });
    result.drop = { state: await appState() };
  }
} catch (error) {
  result.failure = String(error?.stack ?? error);
} finally {
  result.messages = browser.messages;
  await browser.close();
}
process.stdout.write(JSON.stringify(result));
process.exit(result.failure ? 1 : 0);

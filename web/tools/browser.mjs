// Drive the configurator page in real headless Chromium and report what it shows, as JSON on
// stdout. Run by tests/test_runtime_browser.py (which serves the page and checks the numbers
// against the Python engine) and by `python -m scripts.web --screenshot PATH`.
//
//   node web/tools/browser.mjs '{"url": "http://127.0.0.1:8000/", "screenshot": "shot.png",
//     "slabs_screenshot": "slabs.png", "naive_screenshot": "naive.png", "download": "out.glb",
//     "plain": "examples/plain.glb", "malformed": "examples/malformed.glb", "drop": "examples/x.glb",
//     "zup": "examples/zup.glb", "zup_screenshot": "zup.png",
//     "phone": {"width": 390, "height": 844, "screenshot": "phone.png", "open_screenshot": "open.png"}}'

import fs from 'node:fs';

import { launch } from './chromium.mjs';

const config = JSON.parse(process.argv[2] ?? '{}');
const url = config.url ?? 'http://127.0.0.1:8000/';
const result = {};

async function appState(page) {
  return page.evaluate(() => window.sarApp.state());
}

async function bbox(page) {
  return page.evaluate(() => window.sarApp.boundingBox());
}

// the camera settled (a refit glides for a moment)
async function framing(page) {
  await page.waitForFunction(() => !window.sarApp.framing().moving);
  return page.evaluate(() => window.sarApp.framing());
}

// click on the slider's track at a fraction of its width, as a person would
async function moveSlider(page, id, fraction) {
  const before = (await appState(page)).renders;
  const box = await page.locator(`#${id}`).boundingBox();
  await page.mouse.click(box.x + fraction * box.width, box.y + box.height / 2);
  await page.waitForFunction((n) => window.sarApp.state().renders > n, before);
  return appState(page);
}

// a slider step as small as a drag makes: the value moved a little, an input event
async function nudge(page, id, fraction) {
  await page.evaluate(([name, f]) => {
    const slider = document.getElementById(name);
    slider.value = String(Number(slider.value) + f * (Number(slider.max) - Number(slider.min)));
    slider.dispatchEvent(new Event('input', { bubbles: true }));
  }, [id, fraction]);
  return framing(page);
}

async function visible(page, selector) {
  return page.locator(selector).evaluate((e) => getComputedStyle(e).display !== 'none' ? e.textContent : null);
}

async function validate(bytes) {
  try {
    const validator = (await import('gltf-validator')).default;
    const report = await validator.validateBytes(new Uint8Array(bytes), { maxIssues: 20 });
    return { errors: report.issues.numErrors, warnings: report.issues.numWarnings,
      messages: report.issues.messages.filter((m) => m.severity <= 1).slice(0, 5) };
  } catch (error) {
    return { failure: String(error) };
  }
}

async function desktop() {
  const browser = await launch({ width: config.width ?? 1280, height: config.height ?? 800 });
  const { page } = browser;
  try {
    await page.goto(`${url}index.html?anchor=${config.anchor ?? 'center'}`);
    await page.evaluate(() => window.sarApp.ready);
    const start = await appState(page);
    result.start = { state: start, bbox: await bbox(page), notice: await visible(page, '#notice'),
      error: await visible(page, '#error'), timings: await page.evaluate(() => window.sarApp.timings()),
      framing: await framing(page), units: await visible(page, '#units') };

    // move the width slider (by default to 42 % of its track: about 1.5 times the couch's width)
    const moved = await moveSlider(page, 'width', config.fraction ?? 0.42);
    result.moved = { state: moved, bbox: await bbox(page), error: await visible(page, '#error'), framing: await framing(page) };
    // a small step keeps the camera where it is; the widest the slider goes refits once more
    result.nudged = await nudge(page, 'width', 0.01);
    const widest = await moveSlider(page, 'width', 0.995);
    result.widest = { state: widest, framing: await framing(page) };
    await moveSlider(page, 'width', config.fraction ?? 0.42);
    result.back_to_moved = { state: await appState(page), framing: await framing(page) };

    if (config.screenshot) await page.screenshot({ path: config.screenshot });
    // the GLB of this size, made in the page, through its own button
    if (config.download) {
      const [download] = await Promise.all([page.waitForEvent('download'), page.locator('#download').click()]);
      await download.saveAs(config.download);
      result.download = { name: download.suggestedFilename(), state: await appState(page), bbox: await bbox(page),
        validator: await validate(fs.readFileSync(config.download)) };
    }
    // the slabs as translucent boxes: those along the width, then all
    await page.locator('#slabs').selectOption('width');
    result.widthSlabs = await page.evaluate(() => window.sarApp.state().slabBoxes);
    if (config.slabs_screenshot) await page.screenshot({ path: config.slabs_screenshot });
    await page.locator('#slabs').selectOption('all');
    result.slabs = await page.evaluate(() => window.sarApp.state().slabBoxes);
    await page.locator('#slabs').selectOption('off');

    // the same width by naive scaling
    await page.locator('#mode-naive').check();
    result.naive = { state: await appState(page), bbox: await bbox(page) };
    if (config.naive_screenshot) await page.screenshot({ path: config.naive_screenshot });
    await page.locator('#mode-sar').check();
    result.back = { state: await appState(page), bbox: await bbox(page) };

    // a GLB without the sar extras: naive scaling, with a visible notice
    if (config.plain) {
      await page.evaluate((u) => window.sarApp.loadURL(u), config.plain);
      const plain = await moveSlider(page, 'width', 0.8);
      result.plain = { state: plain, bbox: await bbox(page), notice: await visible(page, '#notice'),
        sarDisabled: await page.locator('#mode-sar').isDisabled() };
    }
    // a GLB whose recipe is malformed: a clear error, naive scaling
    if (config.malformed) {
      await page.evaluate((u) => window.sarApp.loadURL(u), config.malformed);
      result.malformed = { state: await appState(page), notice: await visible(page, '#notice') };
    }
    // a Z-up model without any material (an STL through sar export-runtime)
    if (config.zup) {
      await page.evaluate((u) => window.sarApp.loadURL(u), config.zup);
      result.zup = { state: await appState(page), framing: await framing(page), units: await visible(page, '#units') };
      if (config.zup_screenshot) await page.screenshot({ path: config.zup_screenshot });
    }
    // a GLB dropped on the page, under another name than the examples'
    if (config.drop) {
      const name = config.drop_name ?? config.drop.split('/').pop();
      await page.evaluate(async ([u, n]) => {
        const bytes = await (await fetch(u)).arrayBuffer();
        const transfer = new DataTransfer();
        transfer.items.add(new File([bytes], n, { type: 'model/gltf-binary' }));
        window.dispatchEvent(new DragEvent('drop', { dataTransfer: transfer, bubbles: true, cancelable: true }));
      }, [config.drop, name]);
      await page.waitForFunction((n) => window.sarApp.state().name === n, name, { timeout: 20000 });
      result.drop = { state: await appState(page) };
      // back to an example through the menu
      await page.locator('#examples').selectOption({ index: 1 });
      await page.waitForFunction((n) => window.sarApp.state().name !== n, name, { timeout: 20000 });
      result.picked = { state: await appState(page) };
    }
  } finally {
    result.messages = browser.messages;
    await browser.close();
  }
}

// a phone: the panel is a bottom sheet, folded to its summary at first
async function phone(options) {
  const browser = await launch({ width: options.width ?? 390, height: options.height ?? 844 });
  const { page } = browser;
  try {
    await page.goto(`${url}index.html?anchor=center`);
    await page.evaluate(() => window.sarApp.ready);
    result.phone = { start: { state: await appState(page), framing: await framing(page) } };
    await page.locator('#toggle').click();
    result.phone.open = { state: await appState(page), framing: await framing(page) };
    await moveSlider(page, 'width', options.fraction ?? 0.42);
    result.phone.moved = { state: await appState(page), framing: await framing(page) };
    if (options.open_screenshot) await page.screenshot({ path: options.open_screenshot });
    await page.locator('#toggle').click();
    result.phone.folded = { state: await appState(page), framing: await framing(page) };
    if (options.screenshot) await page.screenshot({ path: options.screenshot });
  } finally {
    result.phone_messages = browser.messages;
    await browser.close();
  }
}

try {
  await desktop();
  if (config.phone) await phone(config.phone);
} catch (error) {
  result.failure = String(error?.stack ?? error);
}
process.stdout.write(JSON.stringify(result));
process.exit(result.failure ? 1 : 0);

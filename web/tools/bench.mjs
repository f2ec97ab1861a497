// One slider step on a large mesh in headless Chromium, against copying its position array.
// Run by scripts/bench_runtime.py (make bench), which serves the page and the model:
//   node web/tools/bench.mjs '{"url": "http://127.0.0.1:8000/", "model": "examples/bench.glb"}'

import { launch } from './chromium.mjs';

const config = JSON.parse(process.argv[2] ?? '{}');
const browser = await launch();
let result;
try {
  const { page } = browser;
  await page.goto(`${config.url}index.html?model=${encodeURIComponent(config.model)}`);
  const state = await page.evaluate(() => window.sarApp.ready);
  if (!state.hasRecipe) throw new Error(`the benchmark model did not load with its recipe: ${JSON.stringify(state)}`);
  result = await page.evaluate((options) => window.sarApp.benchmark(options), { steps: config.steps ?? 100, rounds: config.rounds ?? 7 });
  result.browser = await page.evaluate(() => navigator.userAgent);
} catch (error) {
  result = { failure: String(error?.stack ?? error) };
} finally {
  result.messages = browser.messages.filter((m) => !m.includes('GPU stall'));
  await browser.close();
}
process.stdout.write(JSON.stringify(result));
process.exit(result.failure ? 1 : 0);

// Time to ready: how long the configurator page takes, from navigation to its first frame of
// the built-in example with sliders that work, in a fresh headless Chromium each time. Run by
// scripts/bench_runtime.py (make bench):
//   node web/tools/ready.mjs '{"url": "http://127.0.0.1:8000/", "runs": 5}'
// Prints per run the page's own marks (ms since navigation start: module evaluated, examples
// index read, GLB fetched, parsed by three, set up and drawn, ready) and the medians.

import { launch } from './chromium.mjs';

const config = JSON.parse(process.argv[2] ?? '{}');
const runs = [];
let failure = null;
try {
  for (let k = 0; k < (config.runs ?? 5); k++) {
    const browser = await launch({ width: config.width ?? 1280, height: config.height ?? 800 });
    try {
      const { page } = browser;
      await page.goto(`${config.url}index.html${config.query ?? ''}`);
      const state = await page.evaluate(() => window.sarApp.ready);
      if (!state.hasRecipe) throw new Error(`the example did not load with its recipe: ${JSON.stringify(state.name)}`);
      runs.push({ model: state.name, ...(await page.evaluate(() => window.sarApp.timings())) });
    } finally {
      await browser.close();
    }
  }
} catch (error) {
  failure = String(error?.stack ?? error);
}
const median = (values) => values.slice().sort((a, b) => a - b)[Math.floor(values.length / 2)];
const stages = runs.length ? Object.keys(runs[0]).filter((k) => k !== 'model') : [];
const medians = Object.fromEntries(stages.map((s) => [s, median(runs.map((r) => r[s]))]));
process.stdout.write(JSON.stringify({ runs, medians, failure }));
process.exit(failure ? 1 : 0);

// Headless Chromium (Debian's /usr/bin/chromium) through playwright-core, with the flags this
// closed network needs: without the background-networking ones Chromium's own connections
// are refused and slow it down. Each launch gets a fresh profile, removed on close.

import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

export const CHROMIUM = process.env.SAR_CHROMIUM ?? '/usr/bin/chromium';
export const ARGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];

/** {context, page, close()} of a fresh headless Chromium at the given window size. */
export async function launch({ width = 1280, height = 800 } = {}) {
  const { chromium } = await import('playwright-core');
  if (!fs.existsSync(CHROMIUM)) throw new Error(`no Chromium at ${CHROMIUM} (make setup installs Debian's chromium)`);
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'sar-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM, headless: true, args: ARGS, viewport: { width, height },
  });
  const page = context.pages()[0] ?? await context.newPage();
  const messages = [];
  page.on('console', (m) => { if (m.type() === 'error' || m.type() === 'warning') messages.push(`${m.type()}: ${m.text()}`); });
  page.on('pageerror', (e) => messages.push(`pageerror: ${e.message}`));
  return {
    context, page, messages,
    async close() {
      await context.close();
      fs.rmSync(profile, { recursive: true, force: true });
    },
  };
}

// Shared set-up for the page tests: the project's own server on a free port, Debian's
// chromium through playwright-core, and a page that records every console error.
import { spawn } from 'node:child_process';
import { mkdtempSync, mkdirSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { after, before } from 'node:test';
import { chromium } from 'playwright-core';

export const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
export const SCREENSHOTS = join(ROOT, 'target/page-screenshots');
/** The `overtake` binary: the server, and the CLI the page tests compare runs with. */
export const BIN = process.env.OVERTAKE_BIN ?? join(ROOT, 'target/debug/overtake');
const FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];

/** Starts `overtake serve --port 0` on the repository and resolves to its base URL. */
export function startServer() {
  const child = spawn(BIN, ['serve', '--port', '0', '--root', ROOT], { stdio: ['ignore', 'pipe', 'inherit'] });
  return new Promise((resolvePromise, reject) => {
    child.once('error', reject);
    child.stdout.once('data', (chunk) => {
      const match = /http:\/\/[\d.]+:(\d+)\//.exec(String(chunk));
      if (!match) reject(new Error(`unexpected server output: ${chunk}`));
      else resolvePromise({ url: `http://127.0.0.1:${match[1]}/`, stop: () => child.kill() });
    });
  });
}

/** Launches headless chromium with a fresh profile; `close()` removes everything it made. */
export async function launch() {
  const profile = mkdtempSync(join(tmpdir(), 'overtake-page-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    args: FLAGS,
    viewport: { width: 960, height: 640 },
    deviceScaleFactor: 2,
  });
  mkdirSync(SCREENSHOTS, { recursive: true });
  return {
    context,
    close: async () => {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

/** Opens `url`, waits for the app, and collects console errors and uncaught exceptions.
 * `prepare(page)`, when given, runs before the page loads (e.g. to route a request). */
export async function openPage(context, url, prepare = null) {
  const page = await context.newPage();
  if (prepare) await prepare(page);
  const errors = [];
  page.on('console', (message) => {
    if (message.type() === 'error') errors.push(message.text());
  });
  page.on('pageerror', (error) => errors.push(String(error)));
  await page.goto(url);
  await page.waitForFunction(() => window.__ready === true, null, { timeout: 30000 });
  return { page, errors };
}

/** Canvas pixel statistics at the given device-pixel points, plus a hash of the whole canvas. */
export async function canvasProbe(page, points) {
  return page.evaluate((pts) => {
    const canvas = document.getElementById('view');
    const ctx = canvas.getContext('2d');
    const image = ctx.getImageData(0, 0, canvas.width, canvas.height).data;
    const pixel = (x, y) => {
      const i = 4 * (Math.floor(y) * canvas.width + Math.floor(x));
      return [image[i], image[i + 1], image[i + 2]];
    };
    let hash = 2166136261;
    for (let i = 0; i < image.length; i += 4) {
      hash = Math.imul(hash ^ image[i] ^ (image[i + 1] << 8) ^ (image[i + 2] << 16), 16777619) >>> 0;
    }
    const samples = [];
    for (let k = 0; k + 1 < pts.length; k += 2) samples.push(pixel(pts[k], pts[k + 1]));
    return { width: canvas.width, height: canvas.height, hash, samples, corner: pixel(1, 1) };
  }, points);
}

export const colourDistance = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
export const hex = (h) => [1, 3, 5].map((i) => parseInt(h.slice(i, i + 2), 16));

/** Registers before/after hooks that start the server and the browser for a test file; the
 * returned object has `url` and `context` once the hooks have run. */
export function useServerAndBrowser() {
  const env = { url: null, context: null };
  let server;
  let browser;
  before(async () => {
    server = await startServer();
    browser = await launch();
    env.url = server.url;
    env.context = browser.context;
  });
  after(async () => {
    await browser?.close();
    server?.stop();
  });
  return env;
}

// Shared set-up of the end-to-end tests: a preview server of www/dist on 127.0.0.1
// (a free port) and Debian's Chromium driven by playwright-core.
import { before, after } from 'node:test';
import { preview } from 'vite';
import { chromium } from 'playwright-core';
import { mkdirSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

export const root = fileURLToPath(new URL('..', import.meta.url));
export const shots = fileURLToPath(new URL('../e2e-screenshots/', import.meta.url));
mkdirSync(shots, { recursive: true });

/** Serves www/dist on 127.0.0.1 at a free port; returns { url, close }. */
export async function serve() {
  const server = await preview({ root, preview: { host: '127.0.0.1', port: 0, strictPort: false }, logLevel: 'error' });
  const addr = server.httpServer.address();
  return { url: `http://127.0.0.1:${addr.port}/`, close: () => new Promise((r) => server.httpServer.close(r)) };
}

/** Launches Chromium with the flags this machine needs, and `extra` ones. */
export function launch(extra = []) {
  return chromium.launch({
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    args: ['--no-sandbox', '--headless', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run', ...extra],
  });
}

/** Opens the page and waits until the default data are loaded. Collects console errors. */
export async function open(browser, url) {
  const page = await browser.newPage({ viewport: { width: 1366, height: 768 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(m.text());
  });
  await page.goto(url);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 30000 });
  return { page, errors };
}

/** Clicks Train and waits for the training to finish. */
export async function train(page) {
  await page.getByTestId('train-button').click();
  await page.waitForFunction(() => /Trained|failed/.test(document.getElementById('status')?.textContent ?? ''), null, { timeout: 60000 });
}

/** A leg's R as shown by the page. */
export async function legR(page, leg) {
  return Number(await page.getByTestId(`metric-r-${leg}`).textContent());
}

/** Runs `action` and waits until the page has drawn a new state after it. */
export async function andRedraw(page, action) {
  const before = Number(await page.evaluate(() => document.body.dataset.revision ?? '0'));
  await action();
  await page.waitForFunction((b) => Number(document.body.dataset.revision ?? '0') > b, before, { timeout: 30000 });
  // A request may answer in more than one redraw (faults, then the plots): settle.
  await page.waitForTimeout(200);
}

/**
 * A test file's page environment: a preview server and a Chromium, started before its
 * first test and closed after its last. Read `env.browser` and `env.url` inside tests.
 */
export function pageEnv() {
  const env = { browser: null, server: null, url: '' };
  before(async () => {
    env.server = await serve();
    env.url = env.server.url;
    env.browser = await launch();
  });
  after(async () => {
    await env.browser?.close();
    await env.server?.close();
  });
  return env;
}

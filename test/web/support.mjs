// What every browser test of the web view shares: a real deployment (star-deploy in a child
// process, on a free port, with a token) and Debian's chromium, headless, driven by
// puppeteer-core, with software WebGL.
import { before, after } from 'node:test';
import { spawn } from 'node:child_process';
import { createRequire } from 'node:module';
import { mkdirSync } from 'node:fs';
import path from 'node:path';

const env = name => {
  const v = process.env[name];
  if (!v) throw new Error(`environment variable ${name} is not set (ctest sets it; see test/web/CMakeLists.txt)`);
  return v;
};
export const SOURCE_DIR = env('STAR_SOURCE_DIR');
export const BUILD_DIR = env('STAR_BUILD_DIR');
export const OUTPUT_DIR = path.join(BUILD_DIR, 'web', 'test-output');
mkdirSync(OUTPUT_DIR, { recursive: true });
// puppeteer-core lives where set-up's npm ci put it: in the build folder, not beside the tests.
const require = createRequire(path.join(BUILD_DIR, 'web', 'node_modules', 'noop.js'));
const puppeteer = require('puppeteer-core');

export const TOKEN = 'webview-test-token-0123456789';
const sleep = ms => new Promise(r => setTimeout(r, ms));

// A program in a child process; resolves once its output (stdout or stderr) matches `ready`.
export async function startProcess(program, args, ready, what = program) {
  const child = spawn(program, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  const d = { child, stdout: '', stderr: '', exited: null };
  child.stdout.on('data', b => { d.stdout += b; });
  child.stderr.on('data', b => { d.stderr += b; });
  d.exit = new Promise(resolve => child.on('exit', (code, signal) => {
    d.exited = { code, signal };
    resolve(d.exited);
  }));
  for (let i = 0; i < 600 && !d.exited; ++i) {
    const m = (d.stderr + d.stdout).match(ready);
    if (m) {
      d.match = m;
      return d;
    }
    await sleep(50);
  }
  child.kill('SIGKILL');
  throw new Error(`${what} did not get ready within 30 s (exit ${JSON.stringify(d.exited)}):\n${d.stderr}${d.stdout}`);
}

// star-deploy DEPLOYMENT with the view on `port` (0: a free one) and `token`, and --set SETS;
// resolves once the URL is printed (or, with `ready`, once that shows).
export async function startDeployment({ deployment = 'prob3_sim_view.xml', sets = [], port = 0,
                                        token = TOKEN, ready = null } = {}) {
  const args = [path.join(SOURCE_DIR, 'cfg', 'deployments', deployment)];
  if (!ready) args.push('--set', `WebView.Port=${port}`, ...(token ? ['--set', `WebView.Token=${token}`] : []));
  for (const s of sets) args.push('--set', s);
  const d = await startProcess(path.join(BUILD_DIR, 'bin', 'star-deploy'), args,
    ready || /web view: open (http:\/\/\S+)/, `star-deploy ${deployment}`);
  if (!ready) {
    d.url = d.match[1];
    d.base = d.url.replace(/\/\?token=.*$/, '');
  }
  return d;
}

// SIGINT, as Ctrl-C; resolves with the result line (the last line of stdout).
export async function stopDeployment(d) {
  if (!d.exited) d.child.kill('SIGINT');
  const timer = setTimeout(() => d.child.kill('SIGKILL'), 10000);
  await d.exit;
  clearTimeout(timer);
  const lines = d.stdout.trim().split('\n');
  return JSON.parse(lines[lines.length - 1]);
}

export async function launchBrowser() {
  return puppeteer.launch({
    executablePath: '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--use-gl=swiftshader', '--enable-unsafe-swiftshader',
      '--ignore-gpu-blocklist', '--disable-dev-shm-usage', '--window-size=1400,900',
      // Two pages at once, as two users: neither is throttled as a background tab.
      '--disable-background-timer-throttling', '--disable-backgrounding-occluded-windows',
      '--disable-renderer-backgrounding'],
    defaultViewport: { width: 1400, height: 900 },
    // Two cores shared with the deployment (and, in a loaded CI, with more): generous bounds.
    protocolTimeout: 120000,
  });
}

// A page of the view, with every console error and failed or foreign request recorded.
export async function openView(browser, url) {
  const page = await browser.newPage();
  const problems = [];
  page.on('console', m => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
  page.on('pageerror', e => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', r => {
    // A stream cut by a restart of the deployment is expected where a test restarts it.
    if (!r.url().endsWith('/api/events')) problems.push(`request failed: ${r.url()}`);
  });
  const origin = new URL(url).origin;
  page.on('request', r => {
    if (!r.url().startsWith(origin) && !r.url().startsWith('data:') && !r.url().startsWith('blob:'))
      problems.push(`request outside the web view: ${r.url()}`);
  });
  await page.goto(url, { waitUntil: 'load' });
  await page.waitForFunction(() => window.starView && window.starView.ready && window.starView.q,
    { timeout: 60000, polling: 100 });
  return { page, problems };
}

// Fills the goal form and clicks Plan; resolves with what the page then shows.
export async function planFromPage(page, goal) {
  for (const [k, v] of Object.entries(goal)) {
    if (k === 'motion') await page.select('#goal-motion', v);
    else await page.$eval(`#goal-${k === 'speed_scale' ? 'speed' : k}`, (el, x) => { el.value = String(x); }, v);
  }
  const before = await page.evaluate(() => window.starView.myPlanId);
  await page.click('#plan');
  await page.waitForFunction(
    b => window.starView.myPlanId !== b || document.getElementById('message').textContent.startsWith('plan refused'),
    { timeout: 60000, polling: 100 }, before);
  return page.evaluate(() => ({
    id: window.starView.myPlanId,
    plan: window.starView.plan,
    message: document.getElementById('message').textContent,
  }));
}

// Waits until predicate(...args) holds in the page; then what the status shows.
export async function waitForStatus(page, predicate, timeout = 30000, ...args) {
  try {
    await page.waitForFunction(predicate, { timeout, polling: 50 }, ...args);
  } catch (e) {
    const shown = await page.evaluate(() => [document.getElementById('status').textContent,
      document.getElementById('message').textContent]);
    throw new Error(`${e.message}; the page shows "${shown[0]}", message "${shown[1]}"`);
  }
  return page.evaluate(() => ({
    text: document.getElementById('status').textContent,
    state: document.getElementById('status').dataset.state,
    status: window.starView.status,
  }));
}

export const jointsShown = page => page.$$eval('#joints tbody tr td.value', cells => cells.map(c => Number(c.dataset.rad)));

// The first `name` event of the view's stream for which want(data) holds, read by a plain HTTP
// client (no browser); null if none within timeoutMs.
export async function firstEvent(base, name, want = () => true, timeoutMs = 10000) {
  const ctrl = new AbortController();
  const timer = setTimeout(() => ctrl.abort(), timeoutMs);
  try {
    const res = await fetch(`${base}/api/events`, { signal: ctrl.signal });
    const reader = res.body.getReader();
    const decoder = new TextDecoder();
    let text = '';
    for (;;) {
      const { value, done } = await reader.read();
      if (done) return null;
      text += decoder.decode(value, { stream: true });
      const end = text.lastIndexOf('\n\n');
      if (end < 0) continue;
      for (const m of text.slice(0, end).matchAll(/event: (\S+)\ndata: (.*)/g)) {
        if (m[1] !== name) continue;
        const data = JSON.parse(m[2]);
        if (want(data)) return data;
      }
      text = text.slice(end + 2);
    }
  } catch (e) {
    if (e.name === 'AbortError') return null;
    throw e;
  } finally {
    clearTimeout(timer);
    ctrl.abort();
  }
}

// The joints of the latest joint_state, as the server streams it.
export async function serverJoints(base) {
  const js = await firstEvent(base, 'joint_state');
  if (!js) throw new Error('no joint_state on the stream');
  return js.q;
}

export { sleep };

// The usual fixture of a test file: one deployment, one browser, one page of the view, for all
// the file's tests; `ctx` has them once `before` has run.
export function deploymentWithView(options = {}) {
  const ctx = {};
  before(async () => {
    ctx.deployment = await startDeployment(options);
    ctx.browser = await launchBrowser();
    ctx.view = await openView(ctx.browser, ctx.deployment.url);
  });
  after(async () => {
    if (ctx.browser) await ctx.browser.close();
    if (ctx.deployment) await stopDeployment(ctx.deployment);
  });
  return ctx;
}

// openView with the page's viewport set before it loads (a phone's: `{ width: 390, height:
// 844, isMobile: true, hasTouch: true }`), as a phone's browser would open it.
export async function openViewAt(browser, url, viewport) {
  const page = await browser.newPage();
  await page.setViewport(viewport);
  const problems = [];
  page.on('console', m => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
  page.on('pageerror', e => problems.push(`page error: ${e.message}`));
  await page.goto(url, { waitUntil: 'load' });
  await page.waitForFunction(() => window.starView && window.starView.ready && window.starView.q,
    { timeout: 60000, polling: 100 });
  return { page, problems };
}

// A cfg file's text with the property `name` set to `value`: replaced where the file sets it,
// added where it leaves it at its default (the shipped cfg files set only what differs).
export function withProperty(cfgText, name, value) {
  const set = `<property name="${name}">${value}</property>`;
  const existing = new RegExp(`<property name="${name}">[^<]*</property>`);
  if (existing.test(cfgText)) return cfgText.replace(existing, set);
  return cfgText.replace(/(\s*)<\/functionality>/, `\n  ${set}$1</functionality>`);
}

// The page reconnects when the deployment is restarted with the same token (and port): it says
// the connection is lost, then connected, and its commands work again without a reload.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import * as web from './support.mjs';

let deployment, browser;
after(async () => {
  if (browser) await browser.close();
  if (deployment) await web.stopDeployment(deployment);
});

test('the page reconnects to a restarted deployment with the same token', async () => {
  deployment = await web.startDeployment();
  const port = Number(new URL(deployment.base).port);
  browser = await web.launchBrowser();
  const { page } = await web.openView(browser, deployment.url);
  assert.equal(await page.$eval('#connection', el => el.dataset.state), 'connected');

  const result = await web.stopDeployment(deployment);
  assert.equal(result.result, 'interrupted');
  deployment = null;
  await page.waitForFunction(() => document.getElementById('connection').dataset.state === 'lost',
    { timeout: 10000, polling: 100 });

  deployment = await web.startDeployment({ port });
  await page.waitForFunction(() => document.getElementById('connection').dataset.state === 'connected',
    { timeout: 30000, polling: 100 });
  // The token the page kept from the first URL is still the deployment's: Plan works.
  const r = await web.planFromPage(page, { x: 0.30, y: 0.20, z: 0.25, roll: 3.14159265, pitch: 0, yaw: 3.14159265 });
  assert.match(r.message, /^plan \d+ shown/, r.message);
  const url = await page.url();
  assert.doesNotMatch(url, /token=/, 'the token stays in the address bar');
});

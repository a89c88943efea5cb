// The page reconnects when the deployment is restarted with the same token (and port): it says
// the connection is lost, keeps the arm as last seen meanwhile (marked stale), then draws what
// the new deployment says, its scene included, and its commands work again without a reload.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import * as web from './support.mjs';

let deployment, browser;
after(async () => {
  if (browser) await browser.close();
  if (deployment) await web.stopDeployment(deployment);
});

// The shipped scene with one more obstacle, and a collision cfg that names it: the files a user
// would change between two runs.
function pillarScene() {
  const scene = path.join(web.OUTPUT_DIR, 'scene-pillar.xml');
  writeFileSync(scene, `<?xml version="1.0"?>
<scene>
  <halfspace name="table" normal="0 0 1" offset="0"/>
  <box name="pillar" size="0.1 0.1 0.4" xyz="-0.4 -0.4 0.2"/>
</scene>
`);
  const cfg = path.join(web.OUTPUT_DIR, 'fcl_collision_pillar.xml');
  const shipped = readFileSync(path.join(web.SOURCE_DIR, 'cfg', 'plugins', 'fcl_collision.xml'), 'utf8');
  const changed = web.withProperty(shipped, 'Scene', scene);
  assert.notEqual(changed, shipped);
  writeFileSync(cfg, changed);
  return [`ArmDriver.Collision.Scene=${scene}`, `WebView.CollisionCfg=${cfg}`];
}

const modelJoints = page => page.evaluate(() => window.starView.scene.chain.map(j => j.angle));
const maxDiff = (a, b) => Math.max(...a.map((x, i) => Math.abs(x - b[i])));

test('the page reconnects to a restarted deployment with the same token, and draws its new scene', async () => {
  // Not where the arm starts: a restart puts the simulated arm back there.
  const start = '0.4 0.2 1.2 0.1 1.4 0.3';
  deployment = await web.startDeployment({ sets: [`ArmDriver.ArmInterface.InitialJointPositions=${start}`] });
  const port = Number(new URL(deployment.base).port);
  browser = await web.launchBrowser();
  const { page, problems } = await web.openView(browser, deployment.url);
  assert.equal(await page.$eval('#connection', el => el.dataset.state), 'connected');
  assert.deepEqual(await page.evaluate(() => window.starView.obstacles), ['table']);
  const seen = await page.evaluate(() => window.starView.q);
  assert.ok(maxDiff(seen, start.split(' ').map(Number)) < 1e-6, `${seen}`);

  const result = await web.stopDeployment(deployment);
  assert.equal(result.result, 'interrupted');
  deployment = null;
  await page.waitForFunction(() => document.getElementById('connection').dataset.state === 'lost',
    { timeout: 10000, polling: 100 });
  // The arm as last seen, and said to be so; not the URDF's zero pose.
  await web.sleep(1500);
  assert.ok(maxDiff(await modelJoints(page), seen) < 1e-9, `the model shows ${await modelJoints(page)} while the stream is lost`);
  assert.equal(await page.evaluate(() => window.starView.scene.robot.visible), true);
  assert.deepEqual(await page.evaluate(() => ['scene-panel', 'joints', 'status'].map(id =>
    document.getElementById(id).classList.contains('stale'))), [true, true, true]);
  assert.match(await page.$eval('#connection', el => el.textContent), /connection lost: the arm as last seen/);

  deployment = await web.startDeployment({ port, sets: pillarScene() });
  await page.waitForFunction(() => document.getElementById('connection').dataset.state === 'connected',
    { timeout: 30000, polling: 100 });
  // The new deployment's scene and joints (the arm starts from the cfg's pose again).
  await page.waitForFunction(() => window.starView.obstacles.includes('pillar'), { timeout: 10000, polling: 100 });
  assert.deepEqual(await page.evaluate(() => window.starView.scene.obstacles.children.map(m => m.name)), ['', 'pillar']);
  assert.match(await page.evaluate(() => window.starView.info.scene_file), /scene-pillar\.xml$/);
  await page.waitForFunction(() => !document.getElementById('scene-panel').classList.contains('stale'),
    { timeout: 10000, polling: 100 });
  const now = await web.serverJoints(deployment.base);
  assert.ok(maxDiff(await modelJoints(page), now) < 1e-6);
  // The token the page kept from the first URL is still the deployment's: Plan works.
  const r = await web.planFromPage(page, { x: 0.30, y: 0.20, z: 0.25, roll: 3.14159265, pitch: 0, yaw: 3.14159265 });
  assert.match(r.message, /^plan \d+ shown/, r.message);
  const url = await page.url();
  assert.doesNotMatch(url, /token=/, 'the token stays in the address bar');
  // The stream cut by the stop, and the reconnects refused while the deployment was down.
  const expected = /api\/events|net::ERR_(INCOMPLETE_CHUNKED_ENCODING|CONNECTION_REFUSED)/;
  assert.deepEqual(problems.filter(p => !expected.test(p)), []);
});

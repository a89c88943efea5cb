// A JOINT goal behind a post, planned from the page: the plan is the way around the post (the
// tool's path is no straight line), drawn point by point before Execute with the post in the 3D
// view, and nothing moves until Execute, which runs it to the goal; the same goal as a LINEAR
// motion is refused by name.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import * as web from './support.mjs';

fs.mkdirSync(web.OUTPUT_DIR, { recursive: true });
const SCENE = path.join(web.OUTPUT_DIR, 'planning_post.xml');
fs.writeFileSync(SCENE, '<?xml version="1.0"?>\n<scene>\n  <halfspace name="table" normal="0 0 1"/>\n' +
  '  <box name="post" size="0.08 0.08 0.45" xyz="0.40 0 0.225"/>\n</scene>\n');
// The view draws the scene of the collision cfg it is given: the shipped one with this scene.
const COLLISION_CFG = path.join(web.OUTPUT_DIR, 'planning_collision.xml');
fs.writeFileSync(COLLISION_CFG, web.withProperty(fs.readFileSync(
  path.join(web.SOURCE_DIR, 'cfg', 'plugins', 'fcl_collision.xml'), 'utf8'), 'Scene', SCENE));
const ctx = web.deploymentWithView({
  sets: [`ArmDriver.Collision.Scene=${SCENE}`, `WebView.CollisionCfg=${COLLISION_CFG}`,
    'ArmDriver.ArmInterface.InitialJointPositions=0.8 0.3 1.3 0 1.5415927 0'],
});
// The tool where joints (-0.7, 0.3, 1.3, 0, 1.5, 0.2) put it: on the other side of the post.
const GOAL = { x: 0.3154, y: -0.2657, z: 0.2144, roll: 3.1333, pitch: 0.0408, yaw: 2.2414, motion: 'JOINT', speed_scale: 1 };
const maxDiff = (a, b) => Math.max(...a.map((x, i) => Math.abs(x - b[i])));
const distance = (a, b) => Math.hypot(...a.map((x, i) => x - b[i]));
// How far p lies from the segment a-b (m).
function fromSegment(p, a, b) {
  const ab = b.map((x, i) => x - a[i]), ap = p.map((x, i) => x - a[i]);
  const len2 = ab.reduce((s, x) => s + x * x, 0);
  const t = Math.max(0, Math.min(1, ap.reduce((s, x, i) => s + x * ab[i], 0) / len2));
  return distance(p, a.map((x, i) => x + t * ab[i]));
}

test('a JOINT plan around the post is drawn as its curve beside the post, then executed', async () => {
  const { page, problems } = ctx.view;
  assert.deepEqual(await page.evaluate(() => window.starView.obstacles), ['table', 'post']);
  const before = await web.serverJoints(ctx.deployment.base);
  const line = await web.planFromPage(page, { ...GOAL, motion: 'LINEAR' });
  assert.match(line.message, /^plan refused: .*scene:post/);
  const planned = await web.planFromPage(page, GOAL);
  assert.match(planned.message, /^plan \d+ shown: nothing has moved/);
  assert.equal(planned.plan.trajectory.straight_line, false);
  const tcp = planned.plan.tcp_path;
  assert.equal(await page.evaluate(() => window.starView.scene.planPoints), tcp.length);
  const off = Math.max(...tcp.map(p => fromSegment(p, tcp[0], tcp.at(-1))));
  assert.ok(off > 0.05, `the drawn tool path leaves the straight line by ${off} m only`);
  assert.ok(distance(tcp.at(-1), [GOAL.x, GOAL.y, GOAL.z]) < 0.001);
  await page.screenshot({ path: path.join(web.OUTPUT_DIR, 'webview-planned-around.png') });
  await web.sleep(500);
  assert.ok(maxDiff(await web.serverJoints(ctx.deployment.base), before) < 1e-9, 'the arm moved on Plan');
  await page.click('#execute');
  const done = await web.waitForStatus(page, id =>
    window.starView.status.state === 'done' && window.starView.status.command_id === id, 30000, planned.id);
  assert.ok(distance(done.status.tcp.xyz, [GOAL.x, GOAL.y, GOAL.z]) < 0.001, done.text);
  // The LINEAR refusal's 422 is the one thing the browser reports.
  assert.deepEqual(problems,
    ['console: Failed to load resource: the server responded with a status of 422 (Unprocessable Entity)']);
});

// Plan, Execute, Stop and a refused goal, from the page as a user clicks them, against the
// simulated arm on the real-time clock.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import * as web from './support.mjs';

const ctx = web.deploymentWithView();
const GOAL = { x: 0.30, y: 0.20, z: 0.25, roll: 3.14159265, pitch: 0, yaw: 3.14159265, motion: 'LINEAR', speed_scale: 1 };
const FAR = { x: 0.40, y: -0.15, z: 0.30, roll: 3.14159265, pitch: 0, yaw: 3.14159265, motion: 'LINEAR', speed_scale: 0.5 };
const distance = (a, b) => Math.hypot(...a.map((x, i) => x - b[i]));
const maxDiff = (a, b) => Math.max(...a.map((x, i) => Math.abs(x - b[i])));

test('Plan shows the path and the arm does not move; Execute runs it to the goal', async () => {
  const { page, problems } = ctx.view;
  const before = await web.serverJoints(ctx.deployment.base);
  const planned = await web.planFromPage(page, GOAL);
  assert.match(planned.message, /^plan \d+ shown: nothing has moved/);
  assert.ok(planned.plan.awaiting_execute);
  assert.ok(planned.plan.tcp_path.length > 10, `${planned.plan.tcp_path.length} points`);
  const drawn = await page.evaluate(() => window.starView.scene.planLine.geometry.attributes.position.count);
  assert.equal(drawn, planned.plan.tcp_path.length);
  assert.ok(distance(planned.plan.tcp_path.at(-1), [GOAL.x, GOAL.y, GOAL.z]) < 0.001);
  await web.sleep(1500);
  assert.ok(maxDiff(await web.serverJoints(ctx.deployment.base), before) < 1e-9, 'the arm moved on Plan');
  assert.equal(await page.$eval('#status', el => el.dataset.state), 'idle');

  assert.equal(await page.$eval('#execute', el => el.disabled), false);
  await page.click('#execute');
  const done = await web.waitForStatus(page, id =>
    window.starView.status.state === 'done' && window.starView.status.command_id === id, 30000, planned.id);
  assert.ok(distance(done.status.tcp.xyz, [GOAL.x, GOAL.y, GOAL.z]) < 0.001, done.text);
  const trace = await page.evaluate(() => window.starView.scene.trace.length);
  assert.ok(trace > 10, `the executed trace has ${trace} points`);
  // After the motion the page shows the arm's final joint state.
  await web.sleep(1000);
  const shown = await web.jointsShown(page);
  const final = await web.serverJoints(ctx.deployment.base);
  assert.ok(maxDiff(shown, final) < 1e-6, `page ${shown} vs joint_state ${final}`);
  const model = await page.evaluate(() => window.starView.scene.chain.map(j => j.angle));
  assert.ok(maxDiff(model, final) < 1e-6, `3D model ${model} vs joint_state ${final}`);
  assert.deepEqual(problems, []);
  // The picture of docs/webview.md: a plan executed (scripts/update-screenshot.sh copies it).
  await page.screenshot({ path: path.join(web.OUTPUT_DIR, 'webview.png') });
});

test('a refused goal shows its reason and nothing moves', async () => {
  const { page } = ctx.view;
  const before = await web.serverJoints(ctx.deployment.base);
  const r = await web.planFromPage(page, { ...GOAL, x: 1.2, y: 0 });
  assert.match(r.message, /^plan refused: no straight line to the target/);
  await web.sleep(500);
  assert.ok(maxDiff(await web.serverJoints(ctx.deployment.base), before) < 1e-9);
  assert.equal(await page.$eval('#execute', el => el.disabled), true);
});

test('a second page cannot execute while the first one moves the arm', async () => {
  const { page } = ctx.view;
  // Another user: a browser of its own (a second tab of one headless browser is not rendered).
  const otherBrowser = await web.launchBrowser();
  const other = await web.openView(otherBrowser, ctx.deployment.url);
  try {
    // Both plan from where the arm is; the first one's motion is slow enough to be under way
    // while the second one tries.
    const mine = await web.planFromPage(page, { ...FAR, speed_scale: 0.1 });
    assert.ok(mine.plan, mine.message);
    const theirs = await web.planFromPage(other.page, { ...GOAL, z: 0.30 });
    assert.ok(theirs.plan, theirs.message);
    await page.click('#execute');
    await web.waitForStatus(page, id => window.starView.status.state === 'moving' &&
      window.starView.status.command_id === id, 30000, mine.id);
    // The second page sees the first page's motion, and its Execute is off meanwhile.
    const seen = await web.waitForStatus(other.page, id => window.starView.status.state === 'moving' &&
      window.starView.status.command_id === id, 30000, mine.id);
    assert.match(seen.text, /^moving: waypoint \d+ of \d+/);
    assert.equal(await other.page.$eval('#execute', el => el.disabled), true);
    // And the server refuses it all the same, to a page that sends it anyway.
    const refused = await other.page.evaluate(async id => {
      const v = window.starView;
      const r = await fetch('/api/execute', { method: 'POST', body: JSON.stringify({ id }),
        headers: { 'Content-Type': 'application/json', 'X-Star-Token': v.token, 'X-Star-Page': v.page } });
      return { status: r.status, body: await r.json() };
    }, theirs.id);
    assert.equal(refused.status, 409);
    assert.match(refused.body.error, new RegExp(`motion ${mine.id} is running`));
    await web.waitForStatus(page, id => window.starView.status.state === 'done' &&
      window.starView.status.command_id === id, 60000, mine.id);
  } finally {
    await otherBrowser.close();
  }
});

// Needs the driver's stop (JointControlActivity: brake, drop the trajectory, Idle "stopped").
test('Stop halts a motion midway; a new plan can then be executed', async () => {
  const { page } = ctx.view;
  const moving = await web.planFromPage(page, { ...GOAL, speed_scale: 0.3 });
  assert.ok(moving.plan, moving.message);
  await page.click('#execute');
  await web.waitForStatus(page, () => window.starView.status.state === 'moving' && window.starView.status.progress > 0.3);
  await page.click('#stop');
  const stopped = await web.waitForStatus(page, () => document.getElementById('status').dataset.state === 'stopped', 5000);
  assert.equal(stopped.text, 'stopped');
  await web.sleep(800);  // braking within the limits takes a moment
  const a = await web.serverJoints(ctx.deployment.base);
  await web.sleep(500);
  const b = await web.serverJoints(ctx.deployment.base);
  assert.ok(maxDiff(a, b) < 1e-4, 'the arm still moves after Stop');
  assert.ok(distance(stopped.status.tcp.xyz, [GOAL.x, GOAL.y, GOAL.z]) > 0.01, 'stopped at the goal: not midway');

  const again = await web.planFromPage(page, FAR);
  assert.ok(again.plan, again.message);
  await page.click('#execute');
  const done = await web.waitForStatus(page, id => window.starView.status.state === 'done' && window.starView.status.command_id === id, 30000, again.id);
  assert.ok(distance(done.status.tcp.xyz, [FAR.x, FAR.y, FAR.z]) < 0.001, done.text);
});

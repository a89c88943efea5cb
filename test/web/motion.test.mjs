// Plan, Execute, Stop and a refused goal, from the page as a user clicks them, against the
// simulated arm on the real-time clock.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import * as web from './support.mjs';

const ctx = web.deploymentWithView();
const GOAL = { x: 0.30, y: 0.20, z: 0.25, roll: 3.14159265, pitch: 0, yaw: 3.14159265, motion: 'LINEAR', speed_scale: 1 };
const FAR = { x: 0.40, y: -0.15, z: 0.30, roll: 3.14159265, pitch: 0, yaw: 3.14159265, motion: 'LINEAR', speed_scale: 0.5 };
const distance = (a, b) => Math.hypot(...a.map((x, i) => x - b[i]));
const maxDiff = (a, b) => Math.max(...a.map((x, i) => Math.abs(x - b[i])));

// The planned line as the 3D view shows it: each point of the plan projected with the view's
// camera, and whether the pixel there (or one next to it) has the line's colour.
const planLineSeen = page => page.evaluate(async () => {
  const s = window.starView.scene;
  s.render();
  await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
  const c = s.renderer.domElement;
  const g = document.createElement('canvas');
  g.width = c.width; g.height = c.height;
  const ctx = g.getContext('2d');
  ctx.drawImage(c, 0, 0);
  const img = ctx.getImageData(0, 0, g.width, g.height).data;
  const green = (x, y) => {
    const i = 4 * (y * g.width + x);
    return Math.abs(img[i] - 0x1b) + Math.abs(img[i + 1] - 0x9e) + Math.abs(img[i + 2] - 0x3e) < 60;
  };
  const Vector3 = s.camera.position.constructor;
  let inside = 0, onLine = 0;
  const path = window.starView.plan.tcp_path;
  for (const p of path) {
    const n = new Vector3(p[0], p[1], p[2]).project(s.camera);
    const x = Math.round((n.x + 1) / 2 * g.width), y = Math.round((1 - n.y) / 2 * g.height);
    if (x < 1 || y < 1 || x >= g.width - 1 || y >= g.height - 1 || Math.abs(n.z) > 1) continue;
    ++inside;
    let seen = false;
    for (let dx = -1; dx <= 1; ++dx) for (let dy = -1; dy <= 1; ++dy) seen = seen || green(x + dx, y + dy);
    if (seen) ++onLine;
  }
  let greenPixels = 0;
  for (let y = 0; y < g.height; ++y) for (let x = 0; x < g.width; ++x) if (green(x, y)) ++greenPixels;
  return { points: path.length, inside, onLine, greenPixels };
});

// The tool pose star-kinematics (the KDL plugin) computes for joints q.
const fk = q => JSON.parse(execFileSync(path.join(web.BUILD_DIR, 'bin', 'star-kinematics'),
  ['fk', ...q.map(String)], { encoding: 'utf8' }));
// R = Rz(yaw) Ry(pitch) Rx(roll), as everywhere in the project.
function rotation([r, p, y]) {
  const [cr, sr, cp, sp, cy, sy] = [Math.cos(r), Math.sin(r), Math.cos(p), Math.sin(p), Math.cos(y), Math.sin(y)];
  return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
    [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
    [-sp, cp * sr, cp * cr]];
}
const rotationDiff = (a, b) => maxDiff(a.flat(), b.flat());
const formPose = page => page.$$eval(['x', 'y', 'z', 'roll', 'pitch', 'yaw'].map(f => `#goal-${f}`).join(','),
  els => els.map(e => Number(e.value)));

test('Plan shows the path and the arm does not move; Execute runs it to the goal', async () => {
  const { page, problems } = ctx.view;
  const before = await web.serverJoints(ctx.deployment.base);
  const planned = await web.planFromPage(page, GOAL);
  assert.match(planned.message, /^plan \d+ shown: nothing has moved/);
  assert.ok(planned.plan.awaiting_execute);
  assert.ok(planned.plan.tcp_path.length > 10, `${planned.plan.tcp_path.length} points`);
  const drawn = await page.evaluate(() => window.starView.scene.planPoints);
  assert.equal(drawn, planned.plan.tcp_path.length);
  // In the view as it opens, the whole line is on the screen and over the arm, tool included.
  const seen = await planLineSeen(page);
  assert.equal(seen.inside, seen.points, `${seen.points - seen.inside} points of the line are off the screen`);
  assert.ok(seen.onLine >= 0.95 * seen.points, `the line shows at ${seen.onLine} of its ${seen.points} points`);
  assert.ok(distance(planned.plan.tcp_path.at(-1), [GOAL.x, GOAL.y, GOAL.z]) < 0.001);
  // Before Execute, the plan's joint velocities and accelerations are plotted: every point, the
  // peaks those of the plan's own points (within the P-Rob 3's limits), drawn on the page.
  const plotted = await page.evaluate(() => {
    const shown = window.starView.planPlots.shown;
    const inked = id => {
      const c = document.querySelector(`#${id} canvas`);
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) if (d[i + 3] > 0 && (d[i] !== d[i + 1] || d[i + 1] !== d[i + 2])) n++;
      return n;
    };
    return { ...shown, velocityInk: inked('plot-plan-velocities'), accelerationInk: inked('plot-plan-accelerations') };
  });
  const points = planned.plan.trajectory.points;
  assert.equal(plotted.points, points.length);
  const VELOCITY = [1.74533, 1.74533, 2.44346, 2.79253, 2.79253, 2.79253];
  const ACCELERATION = [2.61799, 2.61799, 4.36332, 3.49066, 3.49066, 6.98132];
  plotted.maxVelocity.forEach((v, j) => assert.ok(v <= VELOCITY[j], `joint ${j + 1}: ${v} rad/s plotted`));
  plotted.maxAcceleration.forEach((a, j) => assert.ok(a <= ACCELERATION[j], `joint ${j + 1}: ${a} rad/s² plotted`));
  assert.ok(Math.max(...plotted.maxVelocity) > 0.05, `peaks ${plotted.maxVelocity}`);
  assert.ok(plotted.velocityInk > 200 && plotted.accelerationInk > 200,
    `${plotted.velocityInk} and ${plotted.accelerationInk} coloured pixels in the plan's plots`);
  await page.screenshot({ path: path.join(web.OUTPUT_DIR, 'webview-plan.png'), fullPage: true });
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
  // The picture of docs/webview.md: a plan executed, its line on show beside the executed trace
  // (scripts/update-screenshot.sh copies it).
  const after = await planLineSeen(page);
  assert.ok(after.greenPixels > 100, `${after.greenPixels} pixels of the planned line after the motion`);
  await page.screenshot({ path: path.join(web.OUTPUT_DIR, 'webview.png') });
});

test('a refused goal shows its reason, nothing moves, and the arm status stays what it was', async () => {
  const { page } = ctx.view;
  const before = await web.serverJoints(ctx.deployment.base);
  const r = await web.planFromPage(page, { ...GOAL, x: 1.2, y: 0 });
  assert.match(r.message, /^plan refused: no straight line to the target/);
  await web.sleep(500);
  assert.ok(maxDiff(await web.serverJoints(ctx.deployment.base), before) < 1e-9);
  assert.equal(await page.$eval('#execute', el => el.disabled), true);
  // A refusal is an answer, not the arm's state: the arm is as fine as it was.
  const status = await page.$eval('#status', el => [el.dataset.state, el.textContent]);
  assert.deepEqual(status, ['done', status[1]], `the status shows ${status}`);
  assert.match(status[1], /^done: /);
});

test('after a refusal, "current pose" is where the arm is, and offsets are added to it', async () => {
  const { page } = ctx.view;
  const q = await web.serverJoints(ctx.deployment.base);
  const arm = fk(q);
  await page.click('#use-current');
  const shown = await formPose(page);
  assert.ok(distance(shown.slice(0, 3), arm.position) < 2e-4, `the form says ${shown}, the arm is at ${arm.position}`);
  assert.ok(rotationDiff(rotation(shown.slice(3)), arm.rotation) < 5e-4, `the form's angles ${shown.slice(3)}, the arm's rpy ${arm.rpy}`);

  await page.click('input[name="frame"][value="offset"]');
  const r = await web.planFromPage(page, { x: 0, y: 0.05, z: 0.03, roll: 0, pitch: 0, yaw: 0, motion: 'LINEAR', speed_scale: 1 });
  await page.click('input[name="frame"][value="absolute"]');
  assert.ok(r.plan, r.message);
  const want = [arm.position[0], arm.position[1] + 0.05, arm.position[2] + 0.03];
  assert.ok(distance(r.plan.goal.xyz, want) < 1e-3, `planned to ${r.plan.goal.xyz}, not ${want}`);
  assert.ok(rotationDiff(r.plan.goal.r, arm.rotation) < 1e-3, 'the offsets turned the tool');
});

test('a page opened after a refusal shows the state of the driver', async () => {
  const { page } = ctx.view;
  const r = await web.planFromPage(page, { ...GOAL, x: 1.2, y: 0 });
  assert.match(r.message, /^plan refused/);
  // The newest arm_status on the stream is now the refusal.
  const newest = await web.firstEvent(ctx.deployment.base, 'arm_status');
  assert.equal(newest.state, 'error');
  const otherBrowser = await web.launchBrowser();
  try {
    const other = await web.openView(otherBrowser, ctx.deployment.url);
    const shown = await web.waitForStatus(other.page,
      () => document.getElementById('status').dataset.state === 'idle', 10000);
    assert.equal(shown.text, 'idle');
    await other.page.click('#use-current');
    const pose = await formPose(other.page);
    const arm = fk(await web.serverJoints(ctx.deployment.base));
    assert.ok(distance(pose.slice(0, 3), arm.position) < 2e-4, `the new page's current pose ${pose}, the arm at ${arm.position}`);
    assert.deepEqual(other.problems, []);
  } finally {
    await otherBrowser.close();
  }
});

test('an empty or non-numeric goal field is refused on the page, naming it, and nothing is sent', async () => {
  const { page } = ctx.view;
  const sent = [];
  const record = r => { if (r.url().endsWith('/api/plan')) sent.push(r.url()); };
  page.on('request', record);
  try {
    for (const [id, text, name] of [['goal-x', '', 'x'], ['goal-pitch', '  ', 'pitch'], ['goal-speed', '', 'SpeedScale']]) {
      await page.$eval('#goal-x', el => { el.value = '0.3'; });
      await page.$eval(`#${id}`, (el, t) => { el.value = t; }, text);
      await page.$eval('#message', el => { el.textContent = ''; });
      await page.click('#plan');
      await web.sleep(300);
      const m = await page.$eval('#message', el => el.textContent);
      assert.equal(m, `${name} is empty: nothing sent`);
      await page.$eval(`#${id}`, (el, v) => { el.value = v; }, id === 'goal-speed' ? '1' : '0');
    }
    // Typed as a user would: a number field holding no number.
    await page.$eval('#goal-z', el => { el.value = ''; });
    await page.type('#goal-z', '1e');
    await page.click('#plan');
    await web.sleep(300);
    assert.equal(await page.$eval('#message', el => el.textContent), 'z is not a number: nothing sent');
    await page.$eval('#goal-z', el => { el.value = '0.25'; });
    await page.$eval('#goal-speed', el => { el.value = '0.001'; });
    await page.click('#plan');
    await web.sleep(300);
    assert.equal(await page.$eval('#message', el => el.textContent), 'SpeedScale must be in [0.01, 1]: nothing sent');
    await page.$eval('#goal-speed', el => { el.value = '1'; });
    assert.deepEqual(sent, [], 'a plan request was sent');
  } finally {
    page.off('request', record);
  }
});

test('an execute the driver refuses says so once, and the status stays the arm\'s', async () => {
  const { page } = ctx.view;
  const mine = await web.planFromPage(page, { ...GOAL, z: 0.32 });
  assert.ok(mine.plan, mine.message);
  // Eight plans of someone else's: the driver keeps the last eight, this page's is gone.
  for (let i = 0; i < 8; ++i) {
    const r = await fetch(`${ctx.deployment.base}/api/plan`, {
      method: 'POST', headers: { 'Content-Type': 'application/json', 'X-Star-Token': web.TOKEN },
      body: JSON.stringify({ ...GOAL, x: 0.29 - 0.01 * i }),
    });
    assert.equal(r.status, 200, await r.text());
  }
  assert.equal(await page.$eval('#execute', el => el.disabled), false);
  const before = await web.serverJoints(ctx.deployment.base);
  await page.click('#execute');
  await page.waitForFunction(() => document.getElementById('message').textContent.includes('refused'),
    { timeout: 20000, polling: 100 });
  const m = await page.$eval('#message', el => el.textContent);
  assert.match(m, new RegExp(`^execute refused: no plan ${mine.id} is kept`));
  assert.doesNotMatch(m, /execute refused: execute refused/);
  await web.sleep(300);
  assert.notEqual(await page.$eval('#status', el => el.dataset.state), 'error');
  assert.ok(maxDiff(await web.serverJoints(ctx.deployment.base), before) < 1e-9);
});

// The server's answers as they could be: a plan without a time, no plan at all, no JSON, no
// reason. The page must say something and go on, never throw or stay on "planning...".
test('odd answers to Plan are shown as such, and the page throws nothing', async () => {
  const { page, problems } = ctx.view;
  const answers = [
    [200, JSON.stringify({ id: 901, awaiting_execute: true, start_joints: [0, 0, 0, 0, 0, 0], tcp_path: [[0.3, 0.2, 0.25], [0.3, 0.2, 0.3]],
      trajectory: { straight_line: true, duration_s: null, points: [{}, {}] }, goal: { xyz: [0.3, 0.2, 0.3], rpy: [3.14, 0, 3.14], r: null } }),
      /^plan 901 shown/, /^plan 901: line, 2 points, \? s/],
    [200, '{}', /^plan refused: the web view's answer is not a plan the page can show \(no id\)/],
    [200, 'not json', /^plan refused: the web view's answer is not a plan/],
    [200, JSON.stringify({ id: 902, tcp_path: [[0, null, 0]], trajectory: {} }), /^plan refused: .*no tcp path/],
    [200, 'null', /^plan refused: the web view's answer is not a plan/],
    [500, '', /^plan refused: HTTP 500, no reason given$/],
    [422, JSON.stringify({ id: 903 }), /^plan refused: HTTP 422, no reason given$/],
    [422, JSON.stringify({ id: 904, error: { nested: 1 } }), /^plan refused: HTTP 422, no reason given$/],
  ];
  for (const [status, body, wantMessage, wantInfo] of answers) {
    await page.evaluate((status, body) => {
      const real = window.fetch;
      window.fetch = (url, opts) => {
        if (url !== '/api/plan') return real(url, opts);
        window.fetch = real;
        return Promise.resolve(new Response(body, { status }));
      };
    }, status, body);
    await page.click('#plan');
    await page.waitForFunction(() => document.getElementById('message').textContent !== 'planning…',
      { timeout: 5000, polling: 50 });
    const m = await page.$eval('#message', el => el.textContent);
    assert.match(m, wantMessage, `answer ${status} ${body}`);
    if (wantInfo) assert.match(await page.$eval('#plan-info', el => el.textContent), wantInfo);
  }
  // The refusals of the tests before are logged by chromium as failed loads (422): not problems.
  assert.deepEqual(problems.filter(p => !/status of 4\d\d/.test(p)), []);
  assert.deepEqual(await page.evaluate(() => window.starView.errors), []);
  // A real plan still works after all that.
  const r = await web.planFromPage(page, { ...GOAL, z: 0.28 });
  assert.match(r.message, /^plan \d+ shown/);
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

// Escape, or Space outside the goal's fields, stops the arm as the button does.
test('the Stop keys stop a running motion; Space in a field types', async () => {
  const { page } = ctx.view;
  assert.match(await page.$eval('#stop', el => el.textContent), /Esc/);
  for (const key of ['Escape', 'Space']) {
    const start = await web.serverJoints(ctx.deployment.base);
    const goal = fk(start).position[1] > 0 ? { ...FAR } : { ...GOAL };
    const moving = await web.planFromPage(page, { ...goal, speed_scale: 0.3 });
    assert.ok(moving.plan, moving.message);
    await page.click('#execute');
    await web.waitForStatus(page, id => window.starView.status.state === 'moving' &&
      window.starView.status.progress > 0.2 && window.starView.status.command_id === id, 30000, moving.id);
    if (key === 'Space') {
      await page.focus('#goal-roll');
      await page.keyboard.press('Space');
      await web.sleep(300);
      assert.equal(await page.$eval('#status', el => el.dataset.state), 'moving', 'Space in a field stopped the arm');
      // Focus on a button: Space stops, and does not click the button as well.
      await page.focus('#plan');
    } else {
      await page.$eval('#goal-x', el => el.blur());
    }
    const plansBefore = await page.evaluate(() => window.starView.myIds.size);
    await page.keyboard.press(key);
    const stopped = await web.waitForStatus(page, () => document.getElementById('status').dataset.state === 'stopped', 5000);
    assert.ok(distance(stopped.status.tcp.xyz, [goal.x, goal.y, goal.z]) > 0.01, `${key}: stopped at the goal, not midway`);
    await web.sleep(800);
    const a = await web.serverJoints(ctx.deployment.base);
    await web.sleep(400);
    assert.ok(maxDiff(a, await web.serverJoints(ctx.deployment.base)) < 1e-4, `${key}: the arm still moves`);
    assert.equal(await page.evaluate(() => window.starView.myIds.size), plansBefore, `${key} also planned`);
  }
});

// The page loads, draws the arm, and draws it where the kinematics says it is.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import * as web from './support.mjs';

const ctx = web.deploymentWithView();

test('the page loads from the web view alone, with no console error, and draws the arm', async () => {
  const { page, problems } = ctx.view;
  await web.sleep(1000);  // a few frames of joint_state
  // Pixels of the 3D view that change when the arm is hidden: the arm is drawn, and big.
  const drawn = await page.evaluate(async () => {
    const v = window.starView;
    const grab = () => new Promise(resolve => requestAnimationFrame(() => requestAnimationFrame(() => {
      const c = v.scene.renderer.domElement;
      const g = document.createElement('canvas');
      g.width = c.width; g.height = c.height;
      const ctx = g.getContext('2d');
      ctx.drawImage(c, 0, 0);
      resolve(ctx.getImageData(0, 0, g.width, g.height).data);
    })));
    const withArm = await grab();
    v.scene.robot.visible = false;
    v.scene.render();
    const without = await grab();
    v.scene.robot.visible = true;
    v.scene.render();
    let differ = 0;
    for (let i = 0; i < withArm.length; i += 4) {
      if (Math.abs(withArm[i] - without[i]) + Math.abs(withArm[i + 1] - without[i + 1]) +
          Math.abs(withArm[i + 2] - without[i + 2]) > 30) ++differ;
    }
    return { differ, total: withArm.length / 4 };
  });
  assert.ok(drawn.differ / drawn.total > 0.03,
    `the arm covers ${drawn.differ} of ${drawn.total} pixels of the 3D view`);
  await web.sleep(300);
  await page.screenshot({ path: path.join(web.OUTPUT_DIR, 'webview-start.png') });
  const joints = await page.$$eval('#joints tbody tr', rows => rows.length);
  assert.equal(joints, 6);
  const connection = await page.$eval('#connection', el => el.dataset.state);
  assert.equal(connection, 'connected');
  assert.deepEqual(problems, []);
});

test('the page draws the scene of the collision check', async () => {
  const names = await ctx.view.page.evaluate(() => window.starView.obstacles);
  assert.deepEqual(names, ['table']);  // cfg/scenes/default.xml
});

// The kinematics plugin's forward kinematics (star-kinematics, the KDL plugin with the shipped
// cfg) against the tool frame of the model the page loaded from the URDF.
test('the tcp of the page model equals the kinematics plugin FK within 1 mm', async () => {
  const configurations = [
    [0, 0.3, 1.3, 0, 1.5415927, 0],
    [0.5, -0.4, 1.0, 0.3, 0.8, -1.0],
    [-1.2, 0.9, 0.4, -0.7, 1.2, 2.0],
    [2.0, 0.2, 2.0, 1.5, -0.5, 0.7],
    [0, 0, 0, 0, 0, 0],
  ];
  for (const q of configurations) {
    const fk = JSON.parse(execFileSync(path.join(web.BUILD_DIR, 'bin', 'star-kinematics'),
      ['fk', ...q.map(String)], { encoding: 'utf8' }));
    const tcp = await ctx.view.page.evaluate(q => {
      const v = window.starView;
      const p = v.scene.tcpFor(q);
      v.scene.setJoints(v.q);
      return p;
    }, q);
    const d = Math.hypot(...tcp.map((x, i) => x - fk.position[i]));
    assert.ok(d < 0.001, `q = ${q}: the page's tcp ${tcp} is ${(1000 * d).toFixed(3)} mm from FK ${fk.position}`);
  }
});

// No inline script runs but the import map, which its hash allows: an injected <script> would
// not. The hash is the one of the file's import map (an edit of it needs WebServer.cpp's too).
test('the Content-Security-Policy allows no inline script but the import map', async () => {
  const res = await fetch(`${ctx.deployment.base}/`);
  const csp = res.headers.get('content-security-policy');
  const directives = Object.fromEntries(csp.split(';').map(d => d.trim().split(/\s+/)).map(([k, ...v]) => [k, v]));
  assert.deepEqual(directives['default-src'], ["'self'"]);
  assert.ok(!csp.includes("'unsafe-inline'"), csp);
  assert.ok(!csp.includes("'unsafe-eval'"), csp);
  const html = readFileSync(path.join(web.SOURCE_DIR, 'Components', 'WebView', 'page', 'index.html'), 'utf8');
  const maps = [...html.matchAll(/<script type="importmap">([\s\S]*?)<\/script>/g)];
  assert.equal(maps.length, 1);
  const hash = `'sha256-${createHash('sha256').update(maps[0][1]).digest('base64')}'`;
  assert.deepEqual(directives['script-src'], ["'self'", hash],
    `script-src must be 'self' ${hash} (the import map of index.html): put that hash in WebServer.cpp`);
  assert.equal((await (await fetch(`${ctx.deployment.base}/view.js`)).headers.get('content-security-policy')), csp);
  // The page (loaded in the first test) runs, and an inline script added to it does not.
  const { page, problems } = ctx.view;
  const ran = await page.evaluate(async () => {
    const s = document.createElement('script');
    s.textContent = 'window.injected = true;';
    const refused = new Promise(r => document.addEventListener('securitypolicyviolation',
      e => r(e.violatedDirective), { once: true }));
    document.head.appendChild(s);
    return { injected: window.injected === true, refused: await refused };
  });
  assert.deepEqual(ran, { injected: false, refused: 'script-src-elem' });
  const others = problems.filter(p => !p.includes('window.injected') && !/Content Security Policy/.test(p));
  assert.deepEqual(others, []);
});

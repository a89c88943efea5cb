// A page that moves a robot is not open to whoever reaches the port: Plan, Execute and Recover
// need the token (403 without it, and nothing moves); Stop never does; the server listens on
// loopback unless Address says otherwise.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import * as web from './support.mjs';

let deployment, browser;
const GOAL = { x: 0.30, y: 0.20, z: 0.25, roll: 3.14159265, pitch: 0, yaw: 3.14159265 };
const maxDiff = (a, b) => Math.max(...a.map((x, i) => Math.abs(x - b[i])));

before(async () => {
  deployment = await web.startDeployment();
  browser = await web.launchBrowser();
});
after(async () => {
  if (browser) await browser.close();
  if (deployment) await web.stopDeployment(deployment);
});

const send = (base, path, body, token) => fetch(`${base}${path}`, {
  method: 'POST',
  headers: { 'Content-Type': 'application/json', ...(token ? { 'X-Star-Token': token } : {}) },
  body: JSON.stringify(body),
});

test('a page opened without the token is refused Plan with the reason, and nothing moves', async () => {
  const before = await web.serverJoints(deployment.base);
  const { page, problems } = await web.openView(browser, `${deployment.base}/`);
  try {
    const note = await page.$eval('#message', el => el.textContent);
    assert.match(note, /no token in the URL/);
    const r = await web.planFromPage(page, GOAL);
    assert.match(r.message, /^plan refused: this command needs the web view's token/);
    await web.sleep(1000);
    assert.ok(maxDiff(await web.serverJoints(deployment.base), before) < 1e-9, 'the arm moved');
    // The browser reports the 403 of the refused request; nothing else went wrong.
    assert.ok(problems.every(p => /403/.test(p)), problems.join('\n'));
  } finally {
    await page.close();
  }
});

test('without the token, or with a wrong one, Plan, Execute and Recover answer 403 and send nothing', async () => {
  const before = await web.serverJoints(deployment.base);
  // A real plan first (with the token), so that an unauthorised execute would have one to run.
  const planned = await send(deployment.base, '/api/plan', GOAL, web.TOKEN);
  assert.equal(planned.status, 200);
  const { id } = await planned.json();
  for (const token of [null, 'wrong-token-wrong-token', `${web.TOKEN}x`, web.TOKEN.slice(0, -1)]) {
    for (const [path, body] of [['/api/plan', GOAL], ['/api/execute', { id }], ['/api/recover', {}]]) {
      const r = await send(deployment.base, path, body, token);
      assert.equal(r.status, 403, `${path} with token ${token}`);
      assert.match((await r.json()).error, /needs the web view's token/);
    }
  }
  await web.sleep(1000);
  assert.ok(maxDiff(await web.serverJoints(deployment.base), before) < 1e-9, 'the arm moved');
  // Every refusal is in the log, none reached the driver: no command but the one plan.
  const commands = deployment.stderr.match(/ToolControlActivity\] command \d+: LINEAR/g) || [];
  assert.equal(commands.length, 1, deployment.stderr);
  assert.doesNotMatch(deployment.stderr, /executing the kept plan/);
  // And the kept plan still runs for the token's holder.
  const executed = await send(deployment.base, '/api/execute', { id }, web.TOKEN);
  assert.equal(executed.status, 200, await executed.text());
});

test('Stop needs no token', async () => {
  const r = await send(deployment.base, '/api/stop', {}, null);
  assert.equal(r.status, 200);
  assert.match(deployment.stderr, /stop from web view page/);
});

test('bad goals are refused with the field named', async () => {
  for (const [body, why] of [
    [{ ...GOAL, x: 'a' }, /'x' must be a number/],
    [{ ...GOAL, motion: 'CIRCLE' }, /'motion' must be/],
    [{ ...GOAL, speed_scale: 2 }, /'speed_scale' must be a number in \[0\.01, 1\]/],
    // Just outside the bounds, and the tiny scales that once gave a plan of no finite duration.
    [{ ...GOAL, speed_scale: 0.009999999 }, /'speed_scale' must be a number in \[0\.01, 1\]/],
    [{ ...GOAL, speed_scale: 1.000000001 }, /'speed_scale' must be a number in \[0\.01, 1\]/],
    [{ ...GOAL, speed_scale: 5e-324 }, /'speed_scale' must be a number in \[0\.01, 1\]/],
    [{ ...GOAL, speed_scale: 1e-9 }, /'speed_scale' must be a number in \[0\.01, 1\]/],
    // Misspelt, it was ignored and the goal planned at full speed.
    [{ ...GOAL, speedscale: 0.05 }, /goal field 'speedscale' is unknown \(known: x, y, z/],
  ]) {
    const r = await send(deployment.base, '/api/plan', body, web.TOKEN);
    assert.equal(r.status, 400);
    assert.match((await r.json()).error, why);
  }
  // Just inside: the slowest scale plans, with a finite duration.
  const slowest = await send(deployment.base, '/api/plan', { ...GOAL, speed_scale: 0.01 }, web.TOKEN);
  assert.equal(slowest.status, 200, await slowest.clone().text());
  const plan = await slowest.json();
  assert.ok(Number.isFinite(plan.trajectory.points.at(-1).t), JSON.stringify(plan).slice(0, 200));
  const garbage = await fetch(`${deployment.base}/api/plan`, {
    method: 'POST', headers: { 'X-Star-Token': web.TOKEN }, body: '{"x": [}' });
  assert.equal(garbage.status, 400);
});

test('the server listens on loopback only by default', async () => {
  assert.match(deployment.url, /^http:\/\/127\.0\.0\.1:\d+\//);
  // The kernel's own table of listening sockets (state 0A): address:port in hex.
  const port = Number(new URL(deployment.base).port).toString(16).toUpperCase().padStart(4, '0');
  const listening = ['/proc/net/tcp', '/proc/net/tcp6']
    .flatMap(f => readFileSync(f, 'utf8').split('\n').slice(1))
    .map(l => l.trim().split(/\s+/))
    .filter(c => c.length > 3 && c[3] === '0A' && c[1].endsWith(`:${port}`))
    .map(c => c[1]);
  assert.deepEqual(listening, [`0100007F:${port}`]);  // 127.0.0.1, and nothing else
});

test('a deployment without a fixed token makes a random one and prints it with the URL', async () => {
  const other = await web.startDeployment({ token: null });
  try {
    const token = new URL(other.url).searchParams.get('token');
    assert.match(token, /^[0-9a-f]{32}$/);
    const r = await send(other.base, '/api/plan', GOAL, web.TOKEN);
    assert.equal(r.status, 403);
  } finally {
    await web.stopDeployment(other);
  }
});

test('a token file that another user owns, that others may read, or that is no regular file is refused, as ssh refuses such keys', async () => {
  const { mkdtempSync, writeFileSync, chmodSync, chownSync, symlinkSync } = await import('node:fs');
  const { execFileSync, spawnSync } = await import('node:child_process');
  const os = await import('node:os');
  const path = await import('node:path');
  const dir = mkdtempSync(path.join(os.tmpdir(), 'star-token-'));
  const token = 'a-token-of-the-attackers-0123';
  const file = name => path.join(dir, name);
  writeFileSync(file('others'), `${token}\n`, { mode: 0o600 });
  chownSync(file('others'), 65534, 65534);  // nobody's: the tests run as root
  writeFileSync(file('readable'), `${token}\n`, { mode: 0o600 });
  chmodSync(file('readable'), 0o644);
  writeFileSync(file('group'), `${token}\n`, { mode: 0o600 });
  chmodSync(file('group'), 0o620);
  execFileSync('mkfifo', [file('fifo')]);
  symlinkSync(file('readable'), file('link'));
  for (const [name, why] of [
    ['others', /is owned by uid 65534, not by this user \(uid 0\)/],
    ['readable', /has mode 0644: others may read or change it/],
    ['group', /has mode 0620/],
    ['fifo', /is not a regular file/],
    ['link', /cannot open .*link'/],
  ]) {
    const run = spawnSync(path.join(web.BUILD_DIR, 'bin', 'star-deploy'),
      [path.join(web.SOURCE_DIR, 'cfg', 'deployments', 'prob3_sim_view.xml'),
        '--set', 'WebView.Port=0', '--set', `WebView.TokenFile=${file(name)}`],
      { encoding: 'utf8', timeout: 30000 });
    assert.match(run.stderr, why, `${name}: ${run.stderr}`);
    assert.doesNotMatch(run.stderr, /web view: open/, `${name}: the view started`);
    assert.equal(run.status, 2, `${name}: a configuration error, before anything starts`);
  }
  // Just inside: the user's own file, mode 0600, is used.
  writeFileSync(file('mine'), `${token}\n`, { mode: 0o600 });
  const ok = await web.startDeployment({ token: null, sets: [`WebView.TokenFile=${file('mine')}`, 'WebView.Port=0'],
    ready: /web view: open (http:\/\/\S+)/ });
  try {
    assert.equal(new URL(ok.match[1]).searchParams.get('token'), token);
  } finally {
    await web.stopDeployment(ok);
  }
});

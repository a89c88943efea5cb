// Jogging from the page and from a script: the panel sends POST /api/jog about every 50 ms while
// a button or a key is held (at the slider's speed as it is now), one zero jog on release and
// nothing after it, nothing once the
// window loses focus or the connection is lost; the arm moves up while +z is held and stops when
// released or when the connection is lost; /api/jog needs the token and names what is wrong with
// a bad jog.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import * as web from './support.mjs';

let deployment, browser;
before(async () => {
  deployment = await web.startDeployment();
  browser = await web.launchBrowser();
});
after(async () => {
  if (browser) await browser.close();
  if (deployment) await web.stopDeployment(deployment);
});

const jog = (body, token = web.TOKEN) => fetch(`${deployment.base}/api/jog`, {
  method: 'POST',
  headers: { 'Content-Type': 'application/json', ...(token ? { 'X-Star-Token': token } : {}) },
  body: JSON.stringify(body),
});

// Every jog the page sends, with when it went (ms since the recording began).
function recordJogs(page) {
  const sent = [];
  const t0 = Date.now();
  page.on('request', r => {
    if (r.url().endsWith('/api/jog') && r.method() === 'POST') sent.push({ t: Date.now() - t0, body: JSON.parse(r.postData()) });
  });
  return sent;
}

async function holdButton(page, selector, ms) {
  const box = await (await page.$(selector)).boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await web.sleep(ms);
  await page.mouse.up();
}

test('holding +z sends a jog every 50 ms; releasing sends one zero jog, then nothing', async () => {
  const { page, problems } = await web.openView(browser, deployment.url);
  const sent = recordJogs(page);
  await holdButton(page, '#jog-z-plus', 1000);
  await web.sleep(400);
  const afterRelease = sent.length;
  await web.sleep(400);
  assert.equal(sent.length, afterRelease, 'jogs were sent after the release');
  const moving = sent.slice(0, -1), last = sent[sent.length - 1];
  // About 20 a second for as long as the button was down (a loaded machine delivers the release
  // late, and may skip a tick, never queue one).
  const rate = (moving.length - 1) / ((moving[moving.length - 1].t - moving[0].t) / 1000);
  assert.ok(moving.length >= 12, `${moving.length} jogs`);
  assert.ok(rate >= 12 && rate <= 21, `${rate.toFixed(1)} jogs a second`);
  for (const s of moving) {
    assert.equal(s.body.frame, 'base');
    assert.deepEqual(s.body.twist, [0, 0, 0.25, 0, 0, 0]);
    assert.equal(s.body.speed, 0.25);
  }
  assert.deepEqual(last.body.twist, [0, 0, 0, 0, 0, 0], 'no zero jog on release');
  assert.deepEqual(problems, []);
  await page.close();
});

test('a key jogs a joint while it is down; Shift with it the other way; the tool frame by its radio', async () => {
  const { page, problems } = await web.openView(browser, deployment.url);
  const sent = recordJogs(page);
  const moving = body => (body.velocities || body.twist).some(v => v !== 0);
  // Each key's jogs are judged once its release's zero jog has been recorded: on a loaded
  // machine the browser reports requests late, after the next key is already down.
  const keyJogs = async () => {
    for (let waited = 0; !sent.some(r => !moving(r.body)) && waited < 3000; waited += 20)
      await web.sleep(20);
    const jogs = sent.filter(r => moving(r.body));
    assert.ok(jogs.length > 0 && sent.some(r => !moving(r.body)), JSON.stringify(sent));
    sent.length = 0;
    return jogs.map(r => r.body);
  };
  await page.keyboard.down('2');
  await web.sleep(300);
  await page.keyboard.up('2');
  const joint = await keyJogs();
  assert.ok(joint.length >= 2, `${joint.length} jogs`);
  for (const b of joint) {
    assert.equal(b.frame, 'joint');
    assert.equal(b.velocities.length, 6);
    assert.ok(b.velocities[1] > 0 && b.velocities.every((v, i) => i === 1 || v === 0), JSON.stringify(b));
  }
  await page.keyboard.down('Shift');
  await page.keyboard.down('2');
  await web.sleep(200);
  await page.keyboard.up('2');
  await page.keyboard.up('Shift');
  for (const b of await keyJogs()) assert.ok(b.frame === 'joint' && b.velocities[1] < 0, JSON.stringify(b));
  await page.click('input[name="jog-frame"][value="tool"]');
  await page.keyboard.down('f');
  await web.sleep(200);
  await page.keyboard.up('f');
  for (const b of await keyJogs()) {
    assert.equal(b.frame, 'tool');
    assert.deepEqual(b.twist, [0, 0, -0.25, 0, 0, 0]);
  }
  assert.deepEqual(problems, []);
  await page.close();
});

test('losing the focus or the connection mid-jog ends the sending', async () => {
  const { page } = await web.openView(browser, deployment.url);
  const sent = recordJogs(page);
  const box = await (await page.$('#jog-x-plus')).boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await web.sleep(300);
  await page.evaluate(() => window.dispatchEvent(new Event('blur')));
  await web.sleep(200);
  const n = sent.length;
  await web.sleep(400);
  assert.equal(sent.length, n, 'still sending after the window lost the focus');
  await page.mouse.up();
  // Held again, then the network goes: the page stops sending (the driver's deadman stops the arm).
  await page.mouse.down();
  await web.sleep(300);
  await page.setOfflineMode(true);
  await web.sleep(600);
  const m = sent.length;
  await web.sleep(400);
  assert.equal(sent.length, m, 'still sending after the connection was lost');
  await page.setOfflineMode(false);
  await page.mouse.up();
  await page.close();
});

const maxDiff = (a, b) => Math.max(...a.map((x, i) => Math.abs(x - b[i])));
const toolZ = (page, q) => page.evaluate(q => window.starView.scene.poseFor(q)[2], q);

test('holding +z for a second moves the tool up; released, the arm stops', async () => {
  const { page, problems } = await web.openView(browser, deployment.url);
  // Down first, as far as the tests before it took the arm up: from the ready pose the arm stops
  // about 11 cm up, where link 6 comes within 5 mm of link 4 (docs/jogging.md, "Its own links").
  await holdButton(page, '#jog-z-minus', 1200);
  await web.sleep(600);
  const q0 = await web.serverJoints(deployment.base);
  const t0 = Date.now();
  await holdButton(page, '#jog-z-plus', 1000);
  const held = (Date.now() - t0) / 1000;  // a loaded machine delivers the release late
  await web.sleep(600);
  const q1 = await web.serverJoints(deployment.base);
  await web.sleep(300);
  const q2 = await web.serverJoints(deployment.base);
  assert.ok(maxDiff(q1, q2) < 1e-4, `still moving 0.6 s after the release: ${maxDiff(q1, q2)} rad`);
  // At most 25 % of 0.25 m/s for as long as the button was down and the stop after it (0.1 s
  // more is generous); less for the jerk-limited start, and as the wrist folds up link 6 nears
  // link 4 (closer than 2 cm: the jog slows, docs/jogging.md).
  const up = (await toolZ(page, q2)) - (await toolZ(page, q0));
  assert.ok(up > 0.01 && up < 0.0625 * (held + 0.1), `the tool rose ${up} m in ${held} s`);
  await page.waitForFunction(() => /jog|stopped|idle/.test(document.getElementById('status').textContent),
    { timeout: 5000, polling: 100 });
  assert.deepEqual(problems, []);
  await page.close();
});

test('a connection lost mid-jog stops the arm within the deadman and stopping time', async () => {
  const { page } = await web.openView(browser, deployment.url);
  const q0 = await web.serverJoints(deployment.base);
  const box = await (await page.$('#jog-z-minus')).boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await web.sleep(500);
  await page.setOfflineMode(true);
  // The deadman (0.1 s) and a stop from a quarter of the tool's speed (well under 0.5 s).
  await web.sleep(600);
  const q1 = await web.serverJoints(deployment.base);
  await web.sleep(300);
  const q2 = await web.serverJoints(deployment.base);
  await page.setOfflineMode(false);
  await page.mouse.up();
  assert.ok(maxDiff(q0, q1) > 0.005, 'it never moved');
  assert.ok(maxDiff(q1, q2) < 1e-4, `still moving after the connection was lost: ${maxDiff(q1, q2)} rad`);
  await page.close();
});

test('POST /api/jog needs the token and names what is wrong with a bad jog', async () => {
  const ok = await jog({ frame: 'base', twist: [0, 0, 0, 0, 0, 0], speed: 1 });
  assert.equal(ok.status, 200, await ok.clone().text());
  assert.deepEqual(await ok.json(), { sent: 'jog' });
  assert.equal((await jog({ frame: 'base', twist: [0, 0, 0, 0, 0, 0] }, null)).status, 403);
  const cases = [
    [{ frame: 'up', twist: [0, 0, 0, 0, 0, 0] }, "jog field 'frame'"],
    [{ frame: 'base', twist: [0, 0, 1, 0, 0] }, "must hold 6 numbers"],
    [{ frame: 'joint', velocities: [0, 0, 1] }, '3 velocities for a 6-joint arm'],
    [{ frame: 'joint', twist: [0, 0, 0, 0, 0, 0] }, "does not go with frame joint"],
    [{ frame: 'tool', twist: [0, 0, 0, 0, 0, 0], speed: 0 }, 'speed 0 is outside (0, 1]'],
    [{ frame: 'tool', twist: [0, 0, 0, 0, 0, 0], speed: 1.0000001 }, 'outside (0, 1]'],
    [{ frame: 'tool', twist: [0, 'x', 0, 0, 0, 0] }, 'numbers only'],
    // A misspelt field is refused, not ignored (ignored, "sped" jogged at the full speed).
    [{ frame: 'base', twist: [0, 0, 0, 0, 0, 0], sped: 0.05 }, "jog field 'sped' is unknown"],
  ];
  for (const [body, why] of cases) {
    const r = await jog(body);
    assert.equal(r.status, 400, JSON.stringify(body));
    assert.match((await r.json()).error, new RegExp(why.replace(/[()[\]]/g, '\\$&')), JSON.stringify(body));
  }
  // Just inside the speed's range: taken.
  assert.equal((await jog({ frame: 'tool', twist: [0, 0, 0, 0, 0, 0], speed: 1e-9 })).status, 200);
});

test('the speed slider moved while +y is held takes effect on the next jog', async () => {
  // Last, and along y: the tests before it need the room the arm has to go up.
  const { page, problems } = await web.openView(browser, deployment.url);
  const sent = recordJogs(page);
  const box = await (await page.$('#jog-y-plus')).boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await web.sleep(300);
  // As a second hand (or a gamepad's trigger) would: the slider to 50 % while the button stays down.
  await page.evaluate(() => {
    const s = document.getElementById('jog-speed');
    s.value = '0.5';
    s.dispatchEvent(new Event('input', { bubbles: true }));
  });
  const changedAt = sent.length;
  await web.sleep(400);
  await page.mouse.up();
  await web.sleep(200);
  assert.ok(changedAt >= 3, `${changedAt} jogs before the change`);
  for (const s of sent.slice(0, changedAt)) assert.equal(s.body.speed, 0.25);
  const after = sent.slice(changedAt, -1);  // the held ones after the change (the last is the zero jog)
  // The first jog after the change may have been on its way already; from the next one on, 50 %.
  assert.ok(after.length >= 4, `${after.length} jogs after the change`);
  for (const s of after.slice(1)) assert.equal(s.body.speed, 0.5, JSON.stringify(s.body));
  assert.deepEqual(after[1].body.twist, [0, 0.25, 0, 0, 0, 0]);
  assert.equal(sent[sent.length - 1].body.speed, 0.5, 'the release jog at the old speed');
  assert.equal(await page.$eval('#jog-speed-value', e => e.textContent), '50 %');
  assert.deepEqual(problems, []);
  await page.close();
});

// The page on a phone (390 x 844, touch): the 3D view does not cover the buttons, Stop is on the
// screen wherever the page is scrolled, and a tap on it stops the arm.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import * as web from './support.mjs';

const ctx = web.deploymentWithView();
const PHONE = { width: 390, height: 844, isMobile: true, hasTouch: true, deviceScaleFactor: 1 };
const GOAL = { x: 0.30, y: 0.20, z: 0.25, roll: 3.14159265, pitch: 0, yaw: 3.14159265, motion: 'LINEAR', speed_scale: 1 };

// Where a button is, and whether a tap at its centre reaches it (nothing drawn over it).
const reach = (page, id) => page.$eval(id, (el, id) => {
  const b = el.getBoundingClientRect();
  const hit = document.elementFromPoint(b.x + b.width / 2, b.y + b.height / 2);
  return { x: b.x, y: b.y, right: b.right, bottom: b.bottom, width: b.width, height: b.height,
    hit: hit ? (hit.closest(id) === el) : false, vw: window.innerWidth, vh: window.innerHeight };
}, id);
const onScreen = b => b.x >= 0 && b.y >= 0 && b.right <= b.vw && b.bottom <= b.vh;

test('on a phone, every button is on the screen and reachable, however far the page is scrolled', async () => {
  const phone = await web.openViewAt(ctx.browser, ctx.deployment.url, PHONE);
  try {
    const { page } = phone;
    const planned = await web.planFromPage(page, GOAL);
    assert.ok(planned.plan, planned.message);
    for (const scroll of ['top', 'bottom']) {
      await page.evaluate(s => window.scrollTo(0, s === 'top' ? 0 : document.documentElement.scrollHeight), scroll);
      await web.sleep(200);
      for (const id of ['#plan', '#execute', '#stop', '#recover']) {
        const b = await reach(page, id);
        assert.ok(onScreen(b), `${id} (${scroll}) at ${JSON.stringify(b)}`);
        assert.ok(b.hit, `${id} (${scroll}): something else is drawn over its centre`);
        assert.ok(b.height >= 40 && b.width >= 60, `${id} is ${b.width} x ${b.height} px: too small for a finger`);
      }
    }
    // The 3D view takes a good part of the screen, and nothing of the side runs off it sideways.
    await page.evaluate(() => window.scrollTo(0, 0));
    const scene = await page.$eval('#scene', el => el.getBoundingClientRect().toJSON());
    assert.ok(scene.height > 250 && scene.width >= 380, `the 3D view is ${scene.width} x ${scene.height}`);
    const wide = await page.evaluate(() => document.documentElement.scrollWidth);
    assert.ok(wide <= PHONE.width, `the page is ${wide} px wide on a ${PHONE.width} px screen`);
    await web.sleep(300);
    await page.screenshot({ path: path.join(web.OUTPUT_DIR, 'webview-phone.png') });
    assert.deepEqual(phone.problems, []);
  } finally {
    await phone.page.close();
  }
});

test('on a phone, a tap on Stop sends the stop', async () => {
  const phone = await web.openViewAt(ctx.browser, ctx.deployment.url, PHONE);
  try {
    const { page } = phone;
    const id = await page.evaluate(() => window.starView.page);
    const want = `stop from web view page ${id}`;
    assert.ok(!ctx.deployment.stderr.includes(want));
    await page.evaluate(() => window.scrollTo(0, 400));
    await page.tap('#stop');
    for (let i = 0; i < 50 && !ctx.deployment.stderr.includes(want); ++i) await web.sleep(100);
    assert.ok(ctx.deployment.stderr.includes(want), `no "${want}" in the deployment's log`);
    await web.waitForStatus(page, () => document.getElementById('status').dataset.state === 'stopped', 5000);
  } finally {
    await phone.page.close();
  }
});

test('on a desktop, Stop is on the screen and reachable, also in a low window scrolled down', async () => {
  const b = await reach(ctx.view.page, '#stop');
  assert.ok(onScreen(b) && b.hit, JSON.stringify(b));
  const low = await web.openViewAt(ctx.browser, ctx.deployment.url, { width: 1100, height: 500 });
  try {
    await low.page.$eval('#side', el => { el.scrollTop = el.scrollHeight; });
    await web.sleep(200);
    assert.ok(await low.page.$eval('#side', el => el.scrollTop > 300), 'the side panel did not scroll');
    const l = await reach(low.page, '#stop');
    assert.ok(onScreen(l) && l.hit, JSON.stringify(l));
  } finally {
    await low.page.close();
  }
});

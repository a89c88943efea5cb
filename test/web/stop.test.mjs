// A Stop always wins: sent right after an Execute (0, 1 and 2 ms later, while the Execute is on
// its way) the motion never runs; it needs no body and no token; and under a hostile load (idle
// and slowloris connections, a flood of requests without the token) it is still answered within
// 100 ms and reaches the arm. Also what the gate in front of the server checks: Host and Origin
// on every endpoint, the internal server refusing anything but the gate, the event streams kept
// for token holders, and what untrusted clients may write to the log.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import net from 'node:net';
import { spawn } from 'node:child_process';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import * as web from './support.mjs';

let deployment;
const GOAL = { x: 0.30, y: 0.20, z: 0.25, roll: 3.14159265, pitch: 0, yaw: 3.14159265 };
const maxDiff = (a, b) => Math.max(...a.map((x, i) => Math.abs(x - b[i])));
const here = path.dirname(fileURLToPath(import.meta.url));

before(async () => { deployment = await web.startDeployment(); });
after(async () => { if (deployment) await web.stopDeployment(deployment); });

const send = (p, body, token, headers = {}) => fetch(`${deployment.base}${p}`, {
  method: 'POST',
  headers: { 'Content-Type': 'application/json', ...(token ? { 'X-Star-Token': token } : {}), ...headers },
  body: JSON.stringify(body),
});

// One request written by hand on a socket (fetch cannot send a wrong Host, or no body at all);
// resolves with the status and the whole answer.
function raw(text) {
  const { hostname, port } = new URL(deployment.base);
  return new Promise((resolve, reject) => {
    const s = net.connect({ host: hostname, port: Number(port) }, () => s.write(text));
    let got = '';
    s.on('data', b => { got += b; });
    s.on('error', reject);
    s.on('close', () => resolve({ status: Number(got.split(' ')[1]), text: got }));
    s.setTimeout(10000, () => { s.destroy(); reject(new Error(`no answer to ${text.split('\r\n')[0]}`)); });
  });
}
const hostHeader = () => `Host: ${new URL(deployment.base).host}`;

async function status() {
  return web.firstEvent(deployment.base, 'arm_status');
}

test('a Stop sent 0, 1 or 2 ms after an Execute wins: the motion never runs', async () => {
  for (const gap of [0, 1, 2]) {
    for (let i = 0; i < 4; ++i) {
      const planned = await send('/api/plan', GOAL, web.TOKEN);
      assert.equal(planned.status, 200, await planned.clone().text());
      const { id } = await planned.json();
      const q0 = await web.serverJoints(deployment.base);
      const executed = send('/api/execute', { id }, web.TOKEN);
      if (gap) await web.sleep(gap);
      const stopped = await send('/api/stop', {}, null);
      assert.equal(stopped.status, 200);
      await executed;  // 200 (sent, then cancelled) or 422 (cancelled before it was sent)
      await web.sleep(800);
      const q1 = await web.serverJoints(deployment.base);
      // At most a cycle of motion before the brake (the trajectory may have started in the
      // driver before the stop came); never the motion itself (0.6 rad and more).
      assert.ok(maxDiff(q1, q0) < 0.01, `gap ${gap} ms, try ${i + 1}: the arm moved by ${maxDiff(q1, q0)} rad`);
      const s = await status();
      assert.notEqual(s.state, 'moving', `gap ${gap} ms, try ${i + 1}: ${JSON.stringify(s)}`);
    }
  }
  assert.doesNotMatch(deployment.stderr, /done in/, 'a motion ran to its end');
});

test('POST /api/stop with no body and no Content-Length is answered at once', async () => {
  const t0 = performance.now();
  const r = await raw(`POST /api/stop HTTP/1.1\r\n${hostHeader()}\r\n\r\n`);
  const ms = performance.now() - t0;
  assert.equal(r.status, 200, r.text);
  assert.match(r.text, /"sent":"stop"/);
  assert.ok(ms < 500, `answered after ${ms} ms`);
});

test('Host and Origin are checked on every endpoint: another name is refused, loopback names are not', async () => {
  const { port } = new URL(deployment.base);
  const endpoints = ['GET /', 'GET /api/info', 'GET /robot.urdf', 'GET /scene.xml', 'GET /api/events',
    'POST /api/plan', 'POST /api/execute', 'POST /api/stop', 'POST /api/recover'];
  for (const e of endpoints) {
    const [method, p] = e.split(' ');
    const body = method === 'POST' ? 'Content-Length: 2\r\n\r\n{}' : '\r\n';
    const evil = await raw(`${method} ${p} HTTP/1.1\r\nHost: evil.example:${port}\r\n${body}`);
    assert.equal(evil.status, 403, `${e} with Host evil.example: ${evil.text}`);
    assert.match(evil.text, /is not a name of this web view/);
    const other = await raw(`${method} ${p} HTTP/1.1\r\nHost: localhost:${Number(port) + 1}\r\n${body}`);
    assert.equal(other.status, 403, `${e} with another port`);
    const noHost = await raw(`${method} ${p} HTTP/1.0\r\n${body}`);
    assert.equal(noHost.status, 403, `${e} without Host`);
    const origin = await raw(`${method} ${p} HTTP/1.1\r\n${hostHeader()}\r\nOrigin: http://evil.example:${port}\r\n${body}`);
    assert.equal(origin.status, 403, `${e} from another origin`);
    assert.match(origin.text, /Origin 'http:\/\/evil\.example:\d+' is not this web view's/);
  }
  for (const name of ['127.0.0.1', 'localhost', 'LOCALHOST', '[::1]']) {
    const ok = await raw(`GET /api/info HTTP/1.1\r\nHost: ${name}:${port}\r\n\r\n`);
    assert.equal(ok.status, 200, `Host ${name}: ${ok.text}`);
  }
  const sameOrigin = await raw(`POST /api/stop HTTP/1.1\r\n${hostHeader()}\r\nOrigin: ${deployment.base}\r\n\r\n`);
  assert.equal(sameOrigin.status, 200);
  // What the Host check costs a rebinding page: it sees neither the joints nor the URDF's path.
  assert.doesNotMatch(deployment.stderr.slice(-2000), /\u001b/);
});

// The gate's bounds at their edges: a body of exactly 64 KiB is read (and refused by the server
// for what it says), one byte more is 413; a head of 8 KiB is read, one byte more is 431; a request complete 1.5 s after its connection is answered, one not complete after its
// 2 s is 408; chunked bodies are 501.
test('the gate takes a request just inside each of its limits and refuses one just outside', async () => {
  const body = n => `POST /api/plan HTTP/1.1\r\n${hostHeader()}\r\nContent-Length: ${n}\r\n\r\n${'x'.repeat(n)}`;
  const inside = await raw(body(64 * 1024));
  assert.equal(inside.status, 403, inside.text.slice(0, 200));  // read whole, then: no token
  const outside = await raw(body(64 * 1024 + 1));
  assert.equal(outside.status, 413, outside.text.slice(0, 200));
  const head = n => `GET /api/info HTTP/1.1\r\n${hostHeader()}\r\nX-Padding: ${'a'.repeat(n)}\r\n\r\n`;
  const fixed = head(0).length;
  assert.equal((await raw(head(8 * 1024 - fixed))).status, 200);
  assert.equal((await raw(head(8 * 1024 - fixed + 1))).status, 431);
  const slowly = (text, pauseMs) => {
    const { hostname, port } = new URL(deployment.base);
    return new Promise((resolve, reject) => {
      const sock = net.connect({ host: hostname, port: Number(port) }, () => {
        sock.write(text.slice(0, 10));
        setTimeout(() => sock.write(text.slice(10)), pauseMs);
      });
      let got = '';
      sock.on('data', b => { got += b; });
      sock.on('error', reject);
      sock.on('close', () => resolve(Number(got.split(' ')[1])));
    });
  };
  assert.equal(await slowly(`GET /api/info HTTP/1.1\r\n${hostHeader()}\r\n\r\n`, 1500), 200);
  assert.equal(await slowly(`GET /api/info HTTP/1.1\r\n${hostHeader()}\r\n\r\n`, 2400), 408);
  const chunked = await raw(`POST /api/plan HTTP/1.1\r\n${hostHeader()}\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n`);
  assert.equal(chunked.status, 501);
});

test('the internal server answers only the gate', async () => {
  const m = deployment.stderr.match(/internal server on 127\.0\.0\.1:(\d+)/);
  assert.ok(m, 'the internal port is logged');
  const r = await fetch(`http://127.0.0.1:${m[1]}/api/info`, { headers: { 'X-Star-Gate': 'guess' } });
  assert.equal(r.status, 403);
  assert.match((await r.json()).error, /connect to the web view's own port/);
});

test('pages without the token cannot use up the event streams', async () => {
  const ctrl = new AbortController();
  const open = async suffix => {
    const r = await fetch(`${deployment.base}/api/events${suffix}`, { signal: ctrl.signal });
    return r.status;
  };
  try {
    // MaxPages 8: four kept for pages with the token.
    const without = [];
    for (let i = 0; i < 4; ++i) without.push(await open(''));
    assert.deepEqual(without, [200, 200, 200, 200]);
    assert.equal(await open(''), 503, 'a fifth stream without the token');
    assert.equal(await open('?token=wrong-token-wrong-token'), 503, 'a wrong token counts as none');
    for (let i = 0; i < 4; ++i) assert.equal(await open(`?token=${web.TOKEN}`), 200, `token stream ${i + 1}`);
    assert.equal(await open(`?token=${web.TOKEN}`), 503, 'the ninth stream');
  } finally {
    ctrl.abort();
  }
  await web.sleep(2500);  // the aborted streams are closed by their next heartbeat
});

test('what an untrusted client sends reaches the log printable and at a bounded rate', async () => {
  const before = deployment.stderr.length;
  // fetch refuses control characters in headers: the escape goes on a raw socket.
  const esc = await raw(`POST /api/stop HTTP/1.1\r\n${hostHeader()}\r\nX-Star-Page: \u001b[31mred\u0007\r\n\r\n`);
  assert.ok(esc.status === 200 || esc.status === 400, esc.text);
  const flood = [];
  for (let i = 0; i < 300; ++i) flood.push(send('/api/plan', GOAL, null).then(x => x.status));
  const statuses = await Promise.all(flood);
  assert.ok(statuses.every(s => s === 403), JSON.stringify(statuses.filter(s => s !== 403)));
  // The next refusal after the window says how many were left out.
  await web.sleep(1100);
  assert.equal((await send('/api/plan', GOAL, null)).status, 403);
  await web.sleep(300);
  const log = deployment.stderr.slice(before);
  assert.doesNotMatch(log, /\u001b|\u0007/, 'a control character reached the log');
  const refusals = (log.match(/refused, no or wrong token/g) || []).length;
  assert.ok(refusals >= 1 && refusals <= 20, `${refusals} refusal lines for 300 refused requests`);
  assert.match(log, /more such lines left out/);
});

test('under 200 idle connections, 32 slowloris ones and 1000 requests a second, Stop is answered within 100 ms (p99 of 100) and stops the arm', async () => {
  const load = spawn(process.execPath, [path.join(here, 'load.mjs'), deployment.base, '200', '32', '1000'],
    { stdio: ['ignore', 'pipe', 'inherit'] });
  let report = '';
  load.stdout.on('data', b => { report += b; });
  const ended = new Promise(resolve => load.on('exit', resolve));
  try {
    await web.sleep(3000);  // the load at full strength, slowloris connections past their first bytes
    const times = [];
    for (let i = 0; i < 100; ++i) {
      const t0 = performance.now();
      const r = await raw(`POST /api/stop HTTP/1.1\r\n${hostHeader()}\r\n\r\n`);
      times.push(performance.now() - t0);
      assert.equal(r.status, 200, r.text);
      await web.sleep(20);
    }
    times.sort((a, b) => a - b);
    const p99 = times[98];
    console.log(`stop under load: median ${times[50].toFixed(1)} ms, p99 ${p99.toFixed(1)} ms, max ${times[99].toFixed(1)} ms`);
    assert.ok(p99 < 100, `p99 ${p99} ms`);
    // And it reaches the arm: a motion started under the same load is stopped.
    const planned = await send('/api/plan', { ...GOAL, x: 0.25, y: -0.20, z: 0.30 }, web.TOKEN);
    assert.equal(planned.status, 200, await planned.clone().text());
    const { id } = await planned.json();
    assert.equal((await send('/api/execute', { id }, web.TOKEN)).status, 200);
    await web.sleep(500);
    const stoppedAt = performance.now();
    assert.equal((await send('/api/stop', {}, null)).status, 200);
    const s = await web.firstEvent(deployment.base, 'arm_status', x => x.command_id === id && x.state !== 'moving', 5000);
    assert.ok(s, 'no status after the stop');
    assert.equal(s.reason, 'stopped');
    console.log(`the arm stopped ${(performance.now() - stoppedAt).toFixed(0)} ms after the request was sent`);
  } finally {
    load.kill('SIGTERM');
    await ended;
    console.log(`load: ${report.trim()}`);
  }
  const stats = JSON.parse(report);
  assert.ok(stats.requests > 1000 && stats.slow_opened >= 32 && stats.idle_opened >= 200, report);
});

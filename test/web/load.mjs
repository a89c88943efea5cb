// A hostile load on a web view, run as a process of its own (so that the test measuring Stop is
// not slowed by its own load): idle connections that never send a byte, slowloris connections
// that send their headers a byte a second, and a flood of requests without the token. Each kind
// reopens what the server closes. It runs until SIGTERM, for at most 120 s, then prints one
// JSON line of what it did.
//   node load.mjs BASE_URL IDLE SLOW REQUESTS_PER_SECOND
import net from 'node:net';

const [base, idleN, slowN, rate] = [process.argv[2], ...process.argv.slice(3).map(Number)];
const { hostname, port } = new URL(base);
const stats = { idle_opened: 0, slow_opened: 0, slow_bytes: 0, requests: 0, answered: 0, errors: 0 };
let running = true;
const sockets = new Set();

function open(onConnect) {
  const s = net.connect({ host: hostname, port: Number(port) });
  sockets.add(s);
  s.on('connect', () => onConnect(s));
  s.on('error', () => {});
  s.on('close', () => sockets.delete(s));
  return s;
}

function idle() {
  if (!running) return;
  stats.idle_opened += 1;
  open(() => {}).on('close', () => setTimeout(idle, 10));
}

function slow() {
  if (!running) return;
  stats.slow_opened += 1;
  const head = `GET /api/info HTTP/1.1\r\nHost: ${hostname}:${port}\r\nX-Padding: ${'a'.repeat(200)}\r\n\r\n`;
  let i = 0;
  let timer = null;
  const s = open(() => {
    timer = setInterval(() => {
      if (i < head.length) { s.write(head[i++]); stats.slow_bytes += 1; }
    }, 1000);
  });
  s.on('close', () => { clearInterval(timer); setTimeout(slow, 10); });
}

// Plan without the token: refused (403) by the server behind the gate, logged at a bounded rate.
const request = `POST /api/plan HTTP/1.1\r\nHost: ${hostname}:${port}\r\nContent-Type: application/json\r\nContent-Length: 2\r\n\r\n{}`;
function flood() {
  const perTick = Math.max(1, Math.round(rate / 100));
  const timer = setInterval(() => {
    if (!running) { clearInterval(timer); return; }
    for (let k = 0; k < perTick; ++k) {
      stats.requests += 1;
      let got = '';
      const s = open(c => c.end(request));
      s.on('data', b => { got += b; });
      s.on('close', () => { if (got.startsWith('HTTP/1.1 403')) stats.answered += 1; else stats.errors += 1; });
      s.setTimeout(5000, () => s.destroy());
    }
  }, 10);
}

for (let k = 0; k < idleN; ++k) idle();
for (let k = 0; k < slowN; ++k) slow();
if (rate > 0) flood();
const finish = () => {
  running = false;
  for (const s of sockets) s.destroy();
  process.stdout.write(`${JSON.stringify(stats)}\n`);
  process.exit(0);
};
process.on('SIGTERM', finish);
setTimeout(finish, 120000);

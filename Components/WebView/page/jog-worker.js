// The jog panel's sender, in a worker of its own: while a button is held it posts the jog every
// 50 ms whatever the page's own thread is busy with (drawing a moving arm in software WebGL can
// hold it for a quarter of a second), so that a held button never lapses into the driver's
// deadman. The page says hold (with the request) and release (with the zero jog to send last);
// update replaces the held request (the speed slider moved) from the next tick on; the worker
// answers each request it sent with {ok, status, error}.
const PERIOD_MS = 50;
let held = null, timer = 0, inFlight = false;

async function send(request) {
  inFlight = true;
  let answer;
  try {
    const res = await fetch('/api/jog', { method: 'POST', headers: request.headers, body: request.body });
    let json = {};
    try { json = await res.json(); } catch (e) { /* not JSON: the status says it */ }
    answer = { ok: res.ok, status: res.status, error: typeof json.error === 'string' ? json.error : '' };
  } catch (e) {
    answer = { ok: false, status: 0, error: `the web view does not answer (${e.message})` };
  }
  inFlight = false;
  postMessage(answer);
}

// Never a queue: a slow answer skips a tick, and the deadman covers the gap.
function tick() {
  if (held && !inFlight) send(held);
}

onmessage = e => {
  const m = e.data;
  if (m.type === 'update') {  // the same hold at another speed or frame: no new tick, no gap
    if (held) held = m.request;
    return;
  }
  clearInterval(timer);
  held = null;
  if (m.type === 'hold') {
    held = m.request;
    tick();
    timer = setInterval(tick, PERIOD_MS);
  } else if (m.type === 'release' && m.request) {
    send(m.request);
  }
};

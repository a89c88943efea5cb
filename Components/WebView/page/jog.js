// The jog panel: hold a button (or a key) and a joint or the tool moves; let go and it stops.
// While held, POST /api/jog goes out every 50 ms (20 Hz, from jog-worker.js, so that a page busy
// drawing never lapses); on release one zero jog (the arm brakes at once) and nothing more. Whatever else ends the sending (the window loses
// focus, the tab is hidden, the connection is lost, a request fails) the driver stops the arm by
// itself once no jog came for its deadman time (100 ms): the page never has to say "stop".

const AXES = ['x', 'y', 'z', 'roll', 'pitch', 'yaw'];
// The tool's axes on the keyboard: + and - of each (letters, so that no key types into a field
// the user is not in: they only act outside the form's fields).
const AXIS_KEYS = { x: ['d', 'a'], y: ['w', 's'], z: ['r', 'f'], roll: ['l', 'j'], pitch: ['i', 'k'], yaw: ['o', 'u'] };
// What the buttons ask for at speed 1; the driver caps them at its own limits.
const LINEAR_M_S = 0.25, ANGULAR_RAD_S = 0.5;

// Each joint's velocity limit (rad/s) from the URDF's <limit velocity>, by name; 1 where none.
function velocityLimits(urdfText, joints) {
  const doc = new DOMParser().parseFromString(urdfText || '', 'application/xml');
  const byName = new Map();
  for (const j of doc.querySelectorAll('joint')) {
    const v = Number(j.querySelector('limit')?.getAttribute('velocity'));
    if (Number.isFinite(v) && v > 0) byName.set(j.getAttribute('name'), v);
  }
  return joints.map(j => byName.get(j.name) ?? 1);
}

export class JogPanel {
  // `headers()` gives a request's headers (the token, the page's id); `connected()` says whether
  // the stream is up; `say(text, kind)` shows a message.
  constructor(root, { headers, connected, say }) {
    this.root = root;
    this.headers = headers;
    this.connected = connected;
    this.say = say;
    this.held = null;      // {key, body} of the button or key held
    this.sent = 0;         // jogs answered since the page opened
    this.limits = [];
    this.worker = new Worker('/jog-worker.js');
    this.worker.onmessage = e => this.answered(e.data);
    // A lost stream ends the jog even when no request fails (the worker's may still get through).
    this.watch = setInterval(() => { if (this.held && !this.connected()) this.release(); }, 100);
    // A change while a button is held goes out with the next jog, not only with the next press.
    root.querySelector('#jog-speed').addEventListener('input', () => { this.showSpeed(); this.update(); });
    for (const r of root.querySelectorAll('input[name="jog-frame"]')) r.addEventListener('change', () => this.update());
    this.showSpeed();
    this.axisButtons(root.querySelector('#jog-axes'));
    // Anything that takes the user's hand off ends the jog.
    window.addEventListener('blur', () => this.release());
    document.addEventListener('visibilitychange', () => { if (document.hidden) this.release(); });
    window.addEventListener('pointerup', () => this.release());
  }

  speed() { return Number(this.root.querySelector('#jog-speed').value); }
  showSpeed() { this.root.querySelector('#jog-speed-value').textContent = `${Math.round(100 * this.speed())} %`; }
  frame() { return this.root.querySelector('input[name="jog-frame"]:checked').value; }

  // The joints' buttons, once the URDF is read (again after it changed).
  setJoints(joints, urdfText) {
    this.release();
    this.limits = velocityLimits(urdfText, joints);
    const box = this.root.querySelector('#jog-joints');
    box.replaceChildren();
    joints.forEach((j, i) => {
      box.append(this.row(`${i + 1}`, j.name, `joint-${i + 1}`, sign => {
        const v = joints.map(() => 0);
        v[i] = sign * this.limits[i];
        return { frame: 'joint', velocities: v };
      }));
    });
  }

  axisButtons(box) {
    AXES.forEach((axis, i) => {
      const [plus, minus] = AXIS_KEYS[axis];
      box.append(this.row(axis, `${axis}: ${plus} / ${minus}`, axis, sign => {
        const twist = [0, 0, 0, 0, 0, 0];
        twist[i] = sign * (i < 3 ? LINEAR_M_S : ANGULAR_RAD_S);
        return { frame: this.frame(), twist };
      }));
    });
  }

  // A label and a -/+ pair of hold-to-move buttons (ids jog-NAME-minus, jog-NAME-plus).
  row(label, title, name, bodyFor) {
    const row = document.createElement('div');
    row.className = 'jog-row';
    row.title = title;
    const text = document.createElement('span');
    text.textContent = label;
    row.append(text);
    for (const [sign, mark] of [[-1, '−'], [1, '+']]) {
      const b = document.createElement('button');
      b.type = 'button';
      b.id = `jog-${name}-${sign > 0 ? 'plus' : 'minus'}`;
      b.textContent = mark;
      b.jogBody = () => bodyFor(sign);
      b.addEventListener('pointerdown', e => {
        e.preventDefault();
        try { b.setPointerCapture(e.pointerId); } catch (err) { /* a pointer that is gone */ }
        this.hold(b.id, b.jogBody);
      });
      for (const end of ['pointerup', 'pointercancel', 'lostpointercapture']) b.addEventListener(end, () => this.release(b.id));
      row.append(b);
    }
    return row;
  }

  // Keys: the tool's axes by AXIS_KEYS, joint N by the digit N (+) and Shift+N (-). Only outside
  // the form's fields, and a key held down sends as long as it is down (its auto-repeat ignored).
  key(e, down) {
    if (e.target instanceof Element && e.target.closest('input:not([type="range"]):not([type="radio"]), select, textarea')) return false;
    let id = null;
    const digit = /^Digit([1-9])$/.exec(e.code || '');
    if (digit) id = `jog-joint-${digit[1]}-${e.shiftKey ? 'minus' : 'plus'}`;
    for (const axis of AXES) {
      const k = (e.key || '').toLowerCase();
      if (k === AXIS_KEYS[axis][0]) id = `jog-${axis}-plus`;
      if (k === AXIS_KEYS[axis][1]) id = `jog-${axis}-minus`;
    }
    const button = id && this.root.querySelector(`#${id}`);
    if (!button) return false;
    e.preventDefault();
    if (!down) this.release(id);
    else if (!e.repeat) this.hold(id, button.jogBody);
    return true;
  }

  request(body) {
    return { headers: { ...this.headers(), 'Content-Type': 'application/json' },
      body: JSON.stringify({ ...body, speed: this.speed() }) };
  }

  hold(key, body) {
    this.release();
    if (!this.connected()) return this.say('not connected: the jog would not be seen moving');
    this.held = { key, body };
    this.root.classList.add('jogging');
    this.worker.postMessage({ type: 'hold', request: this.request(body()) });
  }

  // The held jog with the slider and the frame as they are now: the worker sends it from its
  // next tick on (its 50 ms rhythm kept).
  update() {
    if (this.held) this.worker.postMessage({ type: 'update', request: this.request(this.held.body()) });
  }

  // Ends the jog held (or only `key`'s): one zero jog so that the arm brakes now, not after the
  // deadman time.
  release(key) {
    if (!this.held || (key && key !== this.held.key)) return;
    const last = this.held.body();
    this.held = null;
    this.root.classList.remove('jogging');
    if (last.frame === 'joint') last.velocities = last.velocities.map(() => 0);
    else last.twist = [0, 0, 0, 0, 0, 0];
    this.worker.postMessage({ type: 'release', request: this.request(last) });
  }

  answered(r) {
    ++this.sent;
    if (r.ok) return;
    this.say(`jog refused: ${r.error || `HTTP ${r.status}`}`);
    if (this.held) this.release();
  }
}

// The jog panel: hold a button (or a key) and a joint or the tool moves; let go and it stops.
// While held, the page sends POST /api/jog every 50 ms (20 Hz); on release it sends one zero jog
// (the arm brakes at once) and nothing more. Whatever else ends the sending (the window loses
// focus, the tab is hidden, the connection is lost, a request fails) the driver stops the arm by
// itself once no jog came for its deadman time (100 ms): the page never has to say "stop".

const PERIOD_MS = 50;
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
  // `post(path, body)` resolves with {ok, status, body}; `connected()` says whether the stream is
  // up; `say(text, kind)` shows a message.
  constructor(root, { post, connected, say }) {
    this.root = root;
    this.post = post;
    this.connected = connected;
    this.say = say;
    this.held = null;      // {key, body} of the button or key held
    this.timer = 0;
    this.inFlight = false;
    this.sent = 0;         // jogs sent since the page opened (the browser tests read it)
    this.limits = [];
    root.querySelector('#jog-speed').addEventListener('input', () => this.showSpeed());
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

  hold(key, body) {
    this.release();
    if (!this.connected()) return this.say('not connected: the jog would not be seen moving');
    this.held = { key, body };
    this.root.classList.add('jogging');
    this.tick();
    this.timer = setInterval(() => this.tick(), PERIOD_MS);
  }

  // Ends the jog held (or only `key`'s): one zero jog so that the arm brakes now, not after the
  // deadman time.
  release(key) {
    if (!this.held || (key && key !== this.held.key)) return;
    const last = this.held.body();
    this.held = null;
    clearInterval(this.timer);
    this.root.classList.remove('jogging');
    if (last.frame === 'joint') last.velocities = last.velocities.map(() => 0);
    else last.twist = [0, 0, 0, 0, 0, 0];
    this.send(last);
  }

  tick() {
    if (!this.held) return;
    if (!this.connected()) return this.release();
    if (this.inFlight) return;  // never a queue: a slow answer skips a tick, the deadman covers it
    this.send(this.held.body());
  }

  async send(body) {
    this.inFlight = true;
    const r = await this.post('/api/jog', { ...body, speed: this.speed() });
    this.inFlight = false;
    ++this.sent;
    if (!r.ok) {
      this.say(`jog refused: ${typeof r.body.error === 'string' ? r.body.error : `HTTP ${r.status}`}`);
      if (this.held) this.release();
    }
  }
}

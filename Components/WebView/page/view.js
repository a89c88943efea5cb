// The page: connects to the web view's event stream, draws what it says, and sends the user's
// Plan, Execute, Stop and Recover. The token comes with the URL (?token=...), like Jupyter's; it
// is kept for this tab and taken out of the address bar.
import { Scene3D } from './scene3d.js';
import { JointPlots, PlanPlots } from './plots.js';
import { JogPanel } from './jog.js';

const $ = id => document.getElementById(id);

function takeToken() {
  const url = new URL(window.location.href);
  const fromUrl = url.searchParams.get('token');
  if (fromUrl) {
    sessionStorage.setItem('star-token', fromUrl);
    url.searchParams.delete('token');
    history.replaceState(null, '', url.pathname + url.search + url.hash);
  }
  return sessionStorage.getItem('star-token') || '';
}

function pageId() {
  const bytes = new Uint8Array(8);
  crypto.getRandomValues(bytes);
  return Array.from(bytes, b => b.toString(16).padStart(2, '0')).join('');
}

const view = {
  token: takeToken(),
  page: pageId(),
  joints: [],        // [{name, lower, upper}] of the chain, from the URDF
  q: null,           // the last joint_state's positions
  v: null,           // and velocities
  status: null,      // the arm's own last state (an arm_status that is not a refusal)
  plan: null,        // the plan shown
  planPlots: null,   // its joint velocities and accelerations (PlanPlots)
  myPlanId: 0,       // the last plan this page asked for
  myIds: new Set(),  // every command this page sent
  moved: new Set(),  // commands that went to the arm (a trajectory or a motion was seen)
  plans: new Map(),  // recent plans by id, of every page and component
  motionId: 0,       // the motion whose trace is drawn
  connected: false,
  stale: false,      // the arm drawn is as last seen: the stream is lost
  errors: [],
};
window.starView = view;  // for the browser tests and the curious

// Whatever the server or the stream says, a number is shown only if it is one.
const fixed = (x, digits) => (typeof x === 'number' && Number.isFinite(x) ? x.toFixed(digits) : '?');
const isPoint = p => Array.isArray(p) && p.length === 3 && p.every(Number.isFinite);

function log(text) {
  const li = document.createElement('li');
  li.textContent = `${new Date().toLocaleTimeString()} ${text}`;
  $('log').prepend(li);
  while ($('log').children.length > 50) $('log').lastChild.remove();
}

function message(text, kind = 'error') {
  $('message').textContent = text;
  $('message').dataset.kind = kind;
}

// What every command carries: the page's id and, if it has one, the token.
function commandHeaders() {
  const headers = { 'X-Star-Page': view.page };
  if (view.token) headers['X-Star-Token'] = view.token;
  return headers;
}

async function post(path, body) {
  const headers = { 'Content-Type': 'application/json', ...commandHeaders() };
  let res;
  try {
    res = await fetch(path, { method: 'POST', headers, body: JSON.stringify(body || {}) });
  } catch (e) {
    return { ok: false, status: 0, body: { error: `the web view does not answer (${e.message})` } };
  }
  let json = null;
  try { json = await res.json(); } catch (e) { /* not JSON: said below */ }
  if (!json || typeof json !== 'object' || Array.isArray(json)) json = {};
  return { ok: res.ok, status: res.status, body: json };
}

// The server's reason, or what the page can say when it gave none.
function reasonOf(r) {
  const e = r.body.error;
  return typeof e === 'string' && e ? e : `HTTP ${r.status}, no reason given`;
}

// --- what the stream says -------------------------------------------------------------------

// An Error for a command that never went to the arm is the refusal of that command: the answer
// to whoever sent it, not the arm's state, which stays what it was.
function isRefusal(s) {
  return s.state === 'error' && s.command_id > 0 && !view.moved.has(s.command_id);
}

function onArmStatus(s) {
  if (!s || typeof s.state !== 'string') throw new Error('no state');
  if (s.state === 'moving' || s.state === 'done') view.moved.add(s.command_id);
  // A new stream starts with the newest event of each kind, arm_status first: whether an Error
  // is a refusal is known once the rest of that first batch (the trajectory) has come.
  if (view.firstBatch) return view.firstBatch.push(s);
  if (isRefusal(s)) {
    // This page's own refusals are shown with the answer to its request.
    if (!view.myIds.has(s.command_id)) log(`command ${s.command_id} (not this page's) refused: ${s.reason}`);
    return;
  }
  showStatus(s);
}

// The first batch has come (its joint_state is the last of it), or it never will.
function endFirstBatch() {
  const batch = view.firstBatch;
  if (!batch) return;
  view.firstBatch = null;
  clearTimeout(view.firstBatchTimer);
  batch.forEach(onArmStatus);
  // The newest status was a refusal, so the arm's own last one is not on the stream: what the
  // joints say is all there is. The driver reports a motion as it runs, an arm at rest is idle.
  if (!view.status && view.v) {
    const moving = view.v.some(x => Math.abs(x) > 1e-3);
    showStatus({ state: moving ? 'moving' : 'idle', command_id: 0, reason: '', inferred: true });
  }
}

function showStatus(s) {
  const prev = view.status;
  // The driver says Idle right after Done: the page goes on showing how the motion ended.
  if (s.state === 'idle' && !s.reason && prev && prev.state === 'done' && prev.command_id === s.command_id) {
    view.status = { ...s, state: 'done', distance_to_goal_m: prev.distance_to_goal_m };
    return;
  }
  view.status = s;
  let state = s.state, text;
  const jog = typeof s.reason === 'string' && s.reason.startsWith('jog ');  // docs/jogging.md
  if (s.state === 'moving') {
    text = s.inferred ? 'moving' : jog ? s.reason :
      `moving: waypoint ${s.waypoint} of ${s.waypoints} (${fixed(100 * s.progress, 0)} %)`;
  } else if (s.state === 'idle' && jog) {
    text = `idle: ${s.reason}`;
  } else if (s.state === 'idle' && s.reason === 'stopped') {
    state = 'stopped';
    text = 'stopped';
  } else if (s.state === 'error') {
    text = `error: ${s.reason}`;
  } else if (s.state === 'done') {
    text = `done: ${fixed(1000 * s.distance_to_goal_m, 2)} mm from the goal`;
  } else {
    text = s.state;
  }
  $('status').textContent = text;
  $('status').dataset.state = state;
  $('status').dataset.commandId = String(s.command_id);
  if (s.state === 'moving' && s.command_id && s.command_id !== view.motionId) {
    view.motionId = s.command_id;
    view.scene.clearTrace();
  }
  if (s.state === 'error' || state === 'stopped' || s.state === 'done') log(text);
  updateButtons();
}

function showJointState(js) {
  if (!Array.isArray(js.q) || !js.q.every(Number.isFinite)) throw new Error('no joint positions');
  view.q = js.q;
  view.v = Array.isArray(js.v) ? js.v : [];
  view.jointStamp = js.stamp;
  setStale(false);
  view.scene.setJoints(js.q);
  view.plots.add(js.stamp, js.q, view.v);
  const rows = $('joints').tBodies[0].rows;
  js.q.forEach((x, i) => {
    const row = rows[i];
    const j = view.joints[i];
    if (!row || !j) return;
    row.cells[1].textContent = x.toFixed(4);
    row.cells[1].dataset.rad = String(x);
    const f = (x - j.lower) / (j.upper - j.lower);
    const bar = row.cells[2].firstChild;
    bar.firstChild.style.left = `${Math.min(100, Math.max(0, 100 * f))}%`;
    bar.classList.toggle('near', f < 0.05 || f > 0.95);
  });
  if (view.status && view.status.state === 'moving') {
    const here = view.scene.tcpFor(js.q);
    view.scene.addTrace(here);
  }
  endFirstBatch();
}

// What keeps a plan from being drawn ('' if nothing): the page draws only what it can.
function planProblem(p) {
  if (!p || typeof p !== 'object') return 'no plan';
  if (!Number.isSafeInteger(p.id) || p.id <= 0) return 'no id';
  if (!Array.isArray(p.tcp_path) || !p.tcp_path.every(isPoint)) return 'no tcp path';
  if (!p.trajectory || !Array.isArray(p.trajectory.points)) return 'no trajectory';
  return '';
}

function showPlan(p) {
  view.plan = p;
  const goal = p.goal && isPoint(p.goal.xyz) && isPoint(p.goal.rpy) ? p.goal : null;
  view.scene.showPlan(p.tcp_path, goal);
  const t = p.trajectory;
  if (view.planPlots) view.planPlots.show(t.points);
  $('plan-info').textContent =
    `plan ${p.id}: ${t.straight_line ? 'line' : 'joint motion'}, ${t.points.length} points, ` +
    `${fixed(t.duration_s, 2)} s` + (p.awaiting_execute ? ', not executed yet' : '');
  updateButtons();
}

function updateButtons() {
  const moving = view.status && view.status.state === 'moving';
  const canExecute = view.plan && view.plan.awaiting_execute && view.plan.id === view.myPlanId;
  $('execute').disabled = !view.connected || !canExecute || moving;
  $('plan').disabled = !view.connected;
  $('recover').disabled = !view.connected;
}

function setStale(stale) {
  if (view.stale === stale) return;
  view.stale = stale;
  $('scene-panel').classList.toggle('stale', stale);
  $('joints').classList.toggle('stale', stale);
  $('status').classList.toggle('stale', stale);
}

function connect() {
  // With the token the stream may use the streams kept for token holders: pages opened by
  // others without it cannot lock this one out.
  const events = new EventSource(view.token ? `/api/events?token=${encodeURIComponent(view.token)}` : '/api/events');
  events.onopen = () => {
    const again = view.everConnected;
    view.everConnected = true;
    view.connected = true;
    view.firstBatch = [];
    view.firstBatchTimer = setTimeout(endFirstBatch, 2000);  // a driver that sends no joints
    $('connection').textContent = 'connected';
    $('connection').dataset.state = 'connected';
    if (again) reconnected();
    updateButtons();
  };
  events.onerror = () => {
    if (view.connected) log('connection lost');
    view.connected = false;
    setStale(true);
    $('connection').textContent = 'connection lost: the arm as last seen; reconnecting…';
    $('connection').dataset.state = 'lost';
    updateButtons();
    if (events.readyState === EventSource.CLOSED) setTimeout(connect, 1000);
  };
  const on = (name, f) => events.addEventListener(name, e => {
    try {
      f(JSON.parse(e.data));
    } catch (err) {
      log(`a ${name} event the page cannot use (${err.message})`);
    }
  });
  on('joint_state', showJointState);
  on('arm_status', onArmStatus);
  on('planned_trajectory', p => {
    if (planProblem(p)) throw new Error(planProblem(p));
    view.plans.set(p.id, p);
    if (view.plans.size > 16) view.plans.delete(view.plans.keys().next().value);
    // Another page's plan waits for its own Execute: this page keeps showing its own.
    if (p.awaiting_execute && p.id !== view.myPlanId) return log(`plan ${p.id} made by another page`);
    showPlan(p);
  });
  on('joint_trajectory', t => {
    view.moved.add(t.command_id);
    if (t.command_id !== view.motionId) {
      view.motionId = t.command_id;
      view.scene.clearTrace();
    }
    // Whoever started it, the path that now runs is drawn.
    const running = view.plans.get(t.command_id);
    if (running && running !== view.plan) showPlan({ ...running, awaiting_execute: false });
    if (view.plan && view.plan.id === t.command_id) view.plan.awaiting_execute = false;
    log(`trajectory ${t.command_id} sent to the arm (${Array.isArray(t.points) ? t.points.length : '?'} points)`);
    updateButtons();
  });
  on('tool_command', c => log(`command ${c.id}: ${c.mode}, ${c.motion}`));
  on('lagged', l => log(`this page fell behind: ${l.missed} events skipped`));
}

// The stream is back, maybe from a deployment started again, with other files and a driver that
// keeps none of the plans made before: what the page knew of commands is dropped, the model read
// again.
function reconnected() {
  view.myIds.clear();
  view.moved.clear();
  view.plans.clear();
  view.motionId = 0;
  view.status = null;
  if (view.plan && view.plan.awaiting_execute) {
    view.plan = null;
    view.myPlanId = 0;
    view.scene.showPlan([], null);
    $('plan-info').textContent = '';
    message('reconnected: plan again (a restarted driver keeps no plan made before)', 'ok');
  }
  loadModel().catch(e => {
    view.errors.push(String(e));
    message(`reconnected, but the model could not be read again: ${e.message}`);
  });
}

// --- the user's commands --------------------------------------------------------------------
const FIELDS = ['x', 'y', 'z', 'roll', 'pitch', 'yaw'];

// Where the tool is now: the arm's own status if it was sent for the joints the arm has now,
// else the page's model at the last joint_state. Never a refusal's (it has no pose).
function currentPose() {
  if (!view.q) return null;
  const s = view.status;
  if (s && s.tcp && isPoint(s.tcp.xyz) && isPoint(s.tcp.rpy) && Array.isArray(s.joints) &&
      s.joints.length === view.q.length && s.joints.every((x, i) => Math.abs(x - view.q[i]) < 1e-9))
    return [...s.tcp.xyz, ...s.tcp.rpy];
  return view.scene.poseFor(view.q);
}

// A field's number; an empty field is not 0.
function fieldNumber(id, name) {
  const el = $(id);
  if (el.validity && el.validity.badInput) throw new Error(`${name} is not a number: nothing sent`);
  const text = el.value.trim();
  if (text === '') throw new Error(`${name} is empty: nothing sent`);
  const x = Number(text);
  if (!Number.isFinite(x)) throw new Error(`${name} is not a number: nothing sent`);
  return x;
}

function goalFromForm() {
  const v = FIELDS.map(f => fieldNumber(`goal-${f}`, f));
  const speed = fieldNumber('goal-speed', 'SpeedScale');
  if (!(speed >= 0.01 && speed <= 1)) throw new Error('SpeedScale must be in [0.01, 1]: nothing sent');
  let pose = v;
  if (document.querySelector('input[name="frame"]:checked').value === 'offset') {
    const here = currentPose();
    if (!here) throw new Error('the current pose is not known yet');
    pose = here.map((x, i) => x + v[i]);  // offsets in the base frame, rpy added
  }
  const goal = Object.fromEntries(FIELDS.map((f, i) => [f, pose[i]]));
  goal.motion = $('goal-motion').value;
  goal.speed_scale = speed;
  return goal;
}

async function plan() {
  let goal;
  try { goal = goalFromForm(); } catch (e) { return message(e.message); }
  view.scene.showGoal([goal.x, goal.y, goal.z], [goal.roll, goal.pitch, goal.yaw]);
  message('planning…', 'ok');
  const r = await post('/api/plan', goal);
  const id = Number.isSafeInteger(r.body.id) ? r.body.id : 0;
  if (id) view.myIds.add(id);
  if (!r.ok) {
    message(`plan refused: ${reasonOf(r)}`);
    log(`plan${id ? ` ${id}` : ''} refused: ${reasonOf(r)}`);
    return;
  }
  const problem = planProblem(r.body);
  if (problem) {
    message(`plan refused: the web view's answer is not a plan the page can show (${problem})`);
    log(`plan answer not understood: ${problem}`);
    return;
  }
  view.myPlanId = id;
  showPlan(r.body);
  message(`plan ${id} shown: nothing has moved. Execute runs exactly it.`, 'ok');
}

async function execute() {
  if (!view.plan) return;
  const id = view.plan.id;
  $('execute').disabled = true;
  const r = await post('/api/execute', { id });
  if (!r.ok) {
    // The driver's reasons say "execute refused: ..." themselves; the web view's (409) do not.
    const why = reasonOf(r);
    const text = /^execute refused\b/.test(why) ? why : `execute refused: ${why}`;
    message(text);
    log(`plan ${id}: ${text}`);
    updateButtons();
    return;
  }
  view.plan.awaiting_execute = false;
  message(`executing plan ${id}`, 'ok');
  updateButtons();
}

async function stop() {
  const r = await post('/api/stop');
  message(r.ok ? 'stop sent' : `stop failed: ${reasonOf(r)}`, r.ok ? 'ok' : 'error');
}

async function recover() {
  const r = await post('/api/recover');
  message(r.ok ? 'recover sent' : `recover refused: ${reasonOf(r)}`, r.ok ? 'ok' : 'error');
}

function useCurrentPose() {
  const here = currentPose();
  if (!here) return message('the current pose is not known yet');
  document.querySelector('input[name="frame"][value="absolute"]').checked = true;
  FIELDS.forEach((f, i) => { $(`goal-${f}`).value = here[i].toFixed(4); });
}

// Escape stops from anywhere, Space wherever it does not type or choose something: the key
// must never wait for a click to find the button.
function stopKey(e) {
  if (e.key !== 'Escape' && e.key !== ' ') return false;
  if (e.key === ' ' && e.target instanceof Element &&
      e.target.closest('input, select, textarea, [contenteditable=""], [contenteditable="true"]')) return false;
  e.preventDefault();  // Space on a focused button would click it as well
  return true;
}

// A handler that fails says so on the page instead of leaving "planning…" up.
const guarded = f => async () => {
  try {
    await f();
  } catch (e) {
    view.errors.push(String(e));
    message(`the page failed: ${e.message}`);
    console.error(e);
  }
};

// --- start ----------------------------------------------------------------------------------

// What the page draws from the deployment's files: the URDF, the scene, the names in /api/info.
// Read at start and again on every reconnect; only what changed is built again.
async function loadModel() {
  const info = await (await fetch('/api/info')).json();
  const [urdf, scene] = await Promise.all([
    fetch(info.urdf).then(r => r.text()), fetch(info.scene).then(r => r.text())]);
  const robotChanged = urdf !== view.urdfText || info.base_link !== view.info?.base_link ||
    info.tip_link !== view.info?.tip_link;
  view.info = info;
  if (robotChanged) {
    view.urdfText = urdf;
    view.joints = view.scene.loadRobot(urdf, info);
    if (view.q) view.scene.setJoints(view.q);
    const body = $('joints').tBodies[0];
    body.replaceChildren();
    view.joints.forEach((j, i) => {
      const row = body.insertRow();
      row.insertCell().textContent = `${i + 1} ${j.name}`;
      row.insertCell().className = 'value';
      const bar = document.createElement('div');
      bar.className = 'limit-bar';
      bar.title = `${j.lower.toFixed(3)} … ${j.upper.toFixed(3)} rad`;
      bar.appendChild(document.createElement('div')).className = 'mark';
      row.insertCell().appendChild(bar);
    });
    if (view.plots) view.plots.destroy();
    view.plots = new JointPlots($('plot-positions'), $('plot-velocities'), view.joints.map(j => j.name));
    if (view.planPlots) view.planPlots.destroy();
    view.planPlots = new PlanPlots($('plot-plan-velocities'), $('plot-plan-accelerations'),
      view.joints.map(j => j.name));
    view.jog.setJoints(view.joints, urdf);
    if (view.urdfLoads++) log('the URDF has changed: the arm is drawn from the new one');
  }
  if (scene !== view.sceneText) {
    view.sceneText = scene;
    view.obstacles = view.scene.loadScene(scene);
    if (view.sceneLoads++) log(`the scene has changed: ${view.obstacles.join(', ') || 'no obstacle'}`);
  }
}

async function start() {
  view.scene = new Scene3D($('scene'));
  view.urdfLoads = 0;
  view.sceneLoads = 0;
  view.jog = new JogPanel($('jog'), { headers: commandHeaders, connected: () => view.connected, say: message });
  await loadModel();
  $('plan').addEventListener('click', guarded(plan));
  $('execute').addEventListener('click', guarded(execute));
  $('stop').addEventListener('click', guarded(stop));
  $('recover').addEventListener('click', guarded(recover));
  $('use-current').addEventListener('click', guarded(useCurrentPose));
  document.addEventListener('keydown', e => { if (stopKey(e)) guarded(stop)(); else view.jog.key(e, true); });
  document.addEventListener('keyup', e => { if (!stopKey(e)) view.jog.key(e, false); });
  if (!view.token) message('no token in the URL: you can watch and Stop; Plan, Execute and Recover need the URL star-deploy printed');
  connect();
  updateButtons();
  view.ready = true;
}

start().catch(e => {
  view.errors.push(String(e));
  message(`the page could not start: ${e.message}`);
  console.error(e);
});

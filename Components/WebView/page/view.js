// The page: connects to the web view's event stream, draws what it says, and sends the user's
// Plan, Execute, Stop and Recover. The token comes with the URL (?token=...), like Jupyter's; it
// is kept for this tab and taken out of the address bar.
import { Scene3D } from './scene3d.js';
import { JointPlots } from './plots.js';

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
  status: null,      // the last arm_status
  plan: null,        // the plan shown
  myPlanId: 0,       // the last plan this page asked for
  myIds: new Set(),  // every command this page sent
  plans: new Map(),  // recent plans by id, of every page and component
  motionId: 0,       // the motion whose trace is drawn
  connected: false,
  errors: [],
};
window.starView = view;  // for the browser tests and the curious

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

async function post(path, body) {
  const headers = { 'Content-Type': 'application/json', 'X-Star-Page': view.page };
  if (view.token) headers['X-Star-Token'] = view.token;
  let res;
  try {
    res = await fetch(path, { method: 'POST', headers, body: JSON.stringify(body || {}) });
  } catch (e) {
    return { ok: false, status: 0, body: { error: `the web view does not answer (${e.message})` } };
  }
  let json = {};
  try { json = await res.json(); } catch (e) { json = { error: `HTTP ${res.status}` }; }
  return { ok: res.ok, status: res.status, body: json };
}

// --- what the stream says -------------------------------------------------------------------
function showStatus(s) {
  const prev = view.status;
  // The driver says Idle right after Done: the page goes on showing how the motion ended.
  if (s.state === 'idle' && !s.reason && prev && prev.state === 'done' && prev.command_id === s.command_id) {
    view.status = { ...s, state: 'done', distance_to_goal_m: prev.distance_to_goal_m };
    return;
  }
  view.status = s;
  let state = s.state, text;
  if (s.state === 'moving') {
    text = `moving: waypoint ${s.waypoint} of ${s.waypoints} (${Math.round(100 * s.progress)} %)`;
  } else if (s.state === 'idle' && s.reason === 'stopped') {
    state = 'stopped';
    text = 'stopped';
  } else if (s.state === 'error') {
    // Another page's (or component's) refused command is theirs to show: logged here.
    if (s.command_id && !view.myIds.has(s.command_id) && s.command_id !== view.motionId) {
      log(`command ${s.command_id} (not this page's) refused: ${s.reason}`);
      return;
    }
    text = `error: ${s.reason}`;
  } else if (s.state === 'done') {
    text = `done: ${(1000 * s.distance_to_goal_m).toFixed(2)} mm from the goal`;
  } else {
    text = s.state;
  }
  $('status').textContent = text;
  $('status').dataset.state = state;
  $('status').dataset.commandId = String(s.command_id);
  if (s.state === 'moving' && s.command_id !== view.motionId) {
    view.motionId = s.command_id;
    view.scene.clearTrace();
  }
  if (s.state === 'error' || state === 'stopped' || s.state === 'done') log(text);
  updateButtons();
}

function showJointState(js) {
  view.q = js.q;
  view.jointStamp = js.stamp;
  view.scene.setJoints(js.q);
  view.plots.add(js.stamp, js.q, js.v);
  const rows = $('joints').tBodies[0].rows;
  js.q.forEach((x, i) => {
    const row = rows[i];
    if (!row) return;
    const j = view.joints[i];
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
}

function showPlan(p) {
  view.plan = p;
  view.scene.showPlan(p.tcp_path, p.goal);
  const t = p.trajectory;
  $('plan-info').textContent =
    `plan ${p.id}: ${t.straight_line ? 'line' : 'joint motion'}, ${t.points.length} points, ` +
    `${t.duration_s.toFixed(2)} s` + (p.awaiting_execute ? ', not executed yet' : '');
  updateButtons();
}

function updateButtons() {
  const moving = view.status && view.status.state === 'moving';
  const canExecute = view.plan && view.plan.awaiting_execute && view.plan.id === view.myPlanId;
  $('execute').disabled = !view.connected || !canExecute || moving;
  $('plan').disabled = !view.connected;
  $('recover').disabled = !view.connected;
}

function connect() {
  // With the token the stream may use the streams kept for token holders: pages opened by
  // others without it cannot lock this one out.
  const events = new EventSource(view.token ? `/api/events?token=${encodeURIComponent(view.token)}` : '/api/events');
  events.onopen = () => {
    view.connected = true;
    $('connection').textContent = 'connected';
    $('connection').dataset.state = 'connected';
    updateButtons();
  };
  events.onerror = () => {
    view.connected = false;
    $('connection').textContent = 'connection lost: reconnecting…';
    $('connection').dataset.state = 'lost';
    updateButtons();
    if (events.readyState === EventSource.CLOSED) setTimeout(connect, 1000);
  };
  const on = (name, f) => events.addEventListener(name, e => f(JSON.parse(e.data)));
  on('joint_state', showJointState);
  on('arm_status', showStatus);
  on('planned_trajectory', p => {
    view.plans.set(p.id, p);
    if (view.plans.size > 16) view.plans.delete(view.plans.keys().next().value);
    // Another page's plan waits for its own Execute: this page keeps showing its own.
    if (p.awaiting_execute && p.id !== view.myPlanId) return log(`plan ${p.id} made by another page`);
    showPlan(p);
  });
  on('joint_trajectory', t => {
    if (t.command_id !== view.motionId) {
      view.motionId = t.command_id;
      view.scene.clearTrace();
    }
    // Whoever started it, the path that now runs is drawn.
    const running = view.plans.get(t.command_id);
    if (running && running !== view.plan) showPlan({ ...running, awaiting_execute: false });
    if (view.plan && view.plan.id === t.command_id) view.plan.awaiting_execute = false;
    log(`trajectory ${t.command_id} sent to the arm (${t.points.length} points)`);
    updateButtons();
  });
  on('tool_command', c => log(`command ${c.id}: ${c.mode}, ${c.motion}`));
  on('lagged', l => log(`this page fell behind: ${l.missed} events skipped`));
}

// --- the user's commands --------------------------------------------------------------------
const FIELDS = ['x', 'y', 'z', 'roll', 'pitch', 'yaw'];

function currentPose() {
  if (view.status && view.status.tcp) return [...view.status.tcp.xyz, ...view.status.tcp.rpy];
  return null;
}

function goalFromForm() {
  const v = FIELDS.map(f => Number($(`goal-${f}`).value));
  if (!v.every(Number.isFinite)) throw new Error('every goal field needs a number');
  let pose = v;
  if (document.querySelector('input[name="frame"]:checked').value === 'offset') {
    const here = currentPose();
    if (!here) throw new Error('the current pose is not known yet');
    pose = here.map((x, i) => x + v[i]);  // offsets in the base frame, rpy added
  }
  const goal = Object.fromEntries(FIELDS.map((f, i) => [f, pose[i]]));
  goal.motion = $('goal-motion').value;
  goal.speed_scale = Number($('goal-speed').value);
  return goal;
}

async function plan() {
  let goal;
  try { goal = goalFromForm(); } catch (e) { return message(e.message); }
  view.scene.showGoal([goal.x, goal.y, goal.z], [goal.roll, goal.pitch, goal.yaw]);
  message('planning…', 'ok');
  const r = await post('/api/plan', goal);
  if (r.body.id) view.myIds.add(r.body.id);
  if (!r.ok) {
    message(`plan refused: ${r.body.error}`);
    log(`plan refused: ${r.body.error}`);
    return;
  }
  view.myPlanId = r.body.id;
  showPlan(r.body);
  message(`plan ${r.body.id} shown: nothing has moved. Execute runs exactly it.`, 'ok');
}

async function execute() {
  if (!view.plan) return;
  const id = view.plan.id;
  $('execute').disabled = true;
  const r = await post('/api/execute', { id });
  if (!r.ok) {
    message(`execute refused: ${r.body.error}`);
    log(`execute of plan ${id} refused: ${r.body.error}`);
    updateButtons();
    return;
  }
  view.plan.awaiting_execute = false;
  message(`executing plan ${id}`, 'ok');
  updateButtons();
}

async function stop() {
  const r = await post('/api/stop');
  message(r.ok ? 'stop sent' : `stop failed: ${r.body.error}`, r.ok ? 'ok' : 'error');
}

async function recover() {
  const r = await post('/api/recover');
  message(r.ok ? 'recover sent' : `recover refused: ${r.body.error}`, r.ok ? 'ok' : 'error');
}

function useCurrentPose() {
  const here = currentPose();
  if (!here) return message('the current pose is not known yet');
  document.querySelector('input[name="frame"][value="absolute"]').checked = true;
  FIELDS.forEach((f, i) => { $(`goal-${f}`).value = here[i].toFixed(4); });
}

// --- start ----------------------------------------------------------------------------------
async function start() {
  const info = await (await fetch('/api/info')).json();
  view.info = info;
  const [urdf, scene] = await Promise.all([
    fetch(info.urdf).then(r => r.text()), fetch(info.scene).then(r => r.text())]);
  view.scene = new Scene3D($('scene'));
  view.joints = view.scene.loadRobot(urdf, info);
  view.obstacles = view.scene.loadScene(scene);
  const body = $('joints').tBodies[0];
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
  view.plots = new JointPlots($('plot-positions'), $('plot-velocities'), view.joints.map(j => j.name));
  $('plan').addEventListener('click', plan);
  $('execute').addEventListener('click', execute);
  $('stop').addEventListener('click', stop);
  $('recover').addEventListener('click', recover);
  $('use-current').addEventListener('click', useCurrentPose);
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

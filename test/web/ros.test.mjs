// The view of a driver in another process, over ROS: prob3_ros_driver.xml against myp-sim-node,
// prob3_ros_view.xml alone in a third process, a real master (ROS_MASTER_URI; test-all starts
// one). Plan and execute through the view's HTTP API: the plan-only command, the plan, the
// execute and the trajectory all cross ROS (star_manipulation_msgs and trajectory_msgs); then
// a jog, which the deadman stops.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import * as web from './support.mjs';

const running = [];
after(async () => {
  for (const p of running.reverse()) {
    if (!p.exited) p.child.kill('SIGINT');
    await Promise.race([p.exit, web.sleep(10000)]);
    if (!p.exited) p.child.kill('SIGKILL');
  }
});

const post = (base, p, body) => fetch(`${base}${p}`, {
  method: 'POST', body: JSON.stringify(body),
  headers: { 'Content-Type': 'application/json', 'X-Star-Token': web.TOKEN },
});

const statusEvent = (base, want, timeoutMs) => web.firstEvent(base, 'arm_status', want, timeoutMs);

test('plan and execute from the view through ROS to a driver in another process', async () => {
  assert.ok(process.env.ROS_MASTER_URI, 'needs ROS_MASTER_URI (source scripts/ros-master.sh)');
  const ns = `/star_web_${process.pid}`;
  running.push(await web.startProcess(path.join(web.BUILD_DIR, 'bin', 'myp-sim-node'),
    [`__name:=myp_sim_web_${process.pid}`, `_namespace:=${ns}`], /serving/, 'myp-sim-node'));
  const driver = await web.startDeployment({ deployment: 'prob3_ros_driver.xml',
    sets: [`ArmDriver.ArmInterface.Namespace=${ns}`], ready: /started ArmDriver/ });
  running.push(driver);
  const view = await web.startDeployment({ deployment: 'prob3_ros_view.xml',
    sets: ['WebView.AnswerTimeout=3'] });
  running.push(view);
  // The driver's state arrives over ROS.
  const idle = await statusEvent(view.base, s => s.joints.length === 6, 20000);
  assert.ok(idle, `no arm_status over ROS:\n${view.stderr}`);

  const goal = { x: 0.30, y: 0.20, z: 0.25, roll: 3.14159265, pitch: 0, yaw: 3.14159265 };
  // Over ROS a command sent before the driver's subscriber has connected to the view's new
  // publisher is lost (commands are not latched): the view answers 504 after AnswerTimeout,
  // and a user (here the test) plans again.
  let planned, plan;
  for (let i = 0; i < 5; ++i) {
    planned = await post(view.base, '/api/plan', goal);
    plan = await planned.json();
    if (planned.status !== 504) break;
  }
  assert.equal(planned.status, 200, `${JSON.stringify(plan)}\n--- driver:\n${driver.stderr}\n--- view:\n${view.stderr}`);
  assert.ok(plan.awaiting_execute);
  const end = plan.tcp_path.at(-1);
  assert.ok(Math.hypot(end[0] - goal.x, end[1] - goal.y, end[2] - goal.z) < 0.001, String(end));
  assert.doesNotMatch(driver.stderr, /JointControlActivity\] command \d+: \d+ points/, 'Plan moved the arm');

  const done = statusEvent(view.base, s => s.state === 'done' && s.command_id === plan.id, 30000);
  const executed = await post(view.base, '/api/execute', { id: plan.id });
  assert.equal(executed.status, 200, await executed.text());
  const s = await done;
  assert.ok(s, `no done over ROS:\n${driver.stderr}`);
  assert.ok(Math.hypot(s.tcp.xyz[0] - goal.x, s.tcp.xyz[1] - goal.y, s.tcp.xyz[2] - goal.z) < 0.001);
  // The driver ran exactly the plan it kept (the same number of points).
  assert.match(driver.stderr, new RegExp(`command ${plan.id}: executing the kept plan \\(${plan.trajectory.points.length} points`));

  // A jog from the view crosses ROS as star_manipulation_msgs/JogCommand: 0.8 s of +z at 20 Hz
  // (as the page sends while a button is held) moves the arm, and once the jogs stop the
  // driver's deadman stops it. The first jogs may be lost while the driver's subscriber connects
  // to the view's publisher; the later ones are what a held button is for.
  await web.sleep(500);
  const q0 = await web.serverJoints(view.base);
  const stopped = statusEvent(view.base, st => /jog stopped: deadman/.test(st.reason), 20000);
  for (let i = 0; i < 16; ++i) {
    const r = await post(view.base, '/api/jog', { frame: 'base', twist: [0, 0, 0.1, 0, 0, 0], speed: 1 });
    assert.equal(r.status, 200, await r.text());
    await web.sleep(50);
  }
  assert.ok(await stopped, `no deadman stop over ROS:\n${driver.stderr}`);
  await web.sleep(500);  // the node's joint_states, and the view's copy of them, a little behind
  const q1 = await web.serverJoints(view.base);
  assert.ok(Math.max(...q0.map((x, i) => Math.abs(x - q1[i]))) > 0.005, 'the jog did not move the arm');
  await web.sleep(300);
  const q2 = await web.serverJoints(view.base);
  const still = Math.max(...q1.map((x, i) => Math.abs(x - q2[i])));
  assert.ok(still < 1e-4, `still moving after the deadman stop: ${still} rad in 0.3 s`);
});

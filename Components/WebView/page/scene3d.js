// The 3D view: the arm from the URDF the kinematics uses (urdf-loader), the scene the collision
// check uses, a floor grid, the planned tcp line, the executed tcp trace and the goal frame.
// Z is up, as in the robot's base frame, which is the world frame here.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { Line2 } from 'three/examples/jsm/lines/Line2.js';
import { LineGeometry } from 'three/examples/jsm/lines/LineGeometry.js';
import { LineMaterial } from 'three/examples/jsm/lines/LineMaterial.js';
import URDFLoader from 'urdf-loader';

// RPY about the fixed x, y, z axes, x first: R = Rz(yaw) Ry(pitch) Rx(roll), three's 'ZYX'.
function eulerFromRpy(rpy) {
  return new THREE.Euler(rpy[0], rpy[1], rpy[2], 'ZYX');
}
function numbers(text, count, fallback) {
  if (text == null) return fallback;
  const v = text.trim().split(/\s+/).map(Number);
  return v.length === count && v.every(Number.isFinite) ? v : fallback;
}

export class Scene3D {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio);
    this.renderer.setClearColor(0xf4f5f7);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.01, 50);
    this.camera.up.set(0, 0, 1);
    this.camera.position.set(1.45, -1.2, 0.95);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(0.15, 0, 0.25);
    this.controls.update();
    this.controls.addEventListener('change', () => this.render());

    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 2.0));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(2, -1.5, 3);
    this.scene.add(sun);
    const grid = new THREE.GridHelper(2, 20, 0x9aa3b0, 0xc9ced6);
    grid.rotation.x = Math.PI / 2;  // GridHelper lies in x-z; the floor is x-y
    this.scene.add(grid);
    this.scene.add(new THREE.AxesHelper(0.15));

    // WebGL draws GL lines 1 px wide whatever linewidth says: Line2 has a width in pixels. Both
    // are drawn over the arm (no depth test), or the tool hides the path it is about to take.
    this.planLine = this.makeLine(0x1b9e3e, 9, 1);
    this.traceLine = this.makeLine(0xe07b00, 2.5, 2);
    this.planPoints = 0;
    this.trace = [];
    this.goal = new THREE.AxesHelper(0.08);
    this.goal.visible = false;
    this.scene.add(this.goal);
    this.obstacles = new THREE.Group();
    this.scene.add(this.obstacles);

    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  makeLine(color, width, order) {
    const line = new Line2(new LineGeometry(),
      new LineMaterial({ color, linewidth: width, depthTest: false, depthWrite: false }));
    line.renderOrder = order;
    line.frustumCulled = false;
    line.visible = false;
    this.scene.add(line);
    return line;
  }

  setLine(line, points) {
    line.geometry.dispose();
    line.geometry = new LineGeometry();
    // A Line2 needs two points at least.
    line.visible = points.length >= 2;
    if (line.visible) line.geometry.setPositions(points.flatMap(p => [p.x, p.y, p.z]));
  }

  resize() {
    const w = this.container.clientWidth, h = this.container.clientHeight;
    if (w === 0 || h === 0) return;
    this.renderer.setSize(w, h, false);
    this.renderer.domElement.style.width = '100%';
    this.renderer.domElement.style.height = '100%';
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  render() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      this.renderer.render(this.scene, this.camera);
    });
  }

  loadRobot(urdfText, info) {
    const loader = new URDFLoader();
    loader.parseCollision = false;
    const robot = loader.parse(urdfText);
    if (!robot.links[info.tip_link]) throw new Error(`the URDF has no link '${info.tip_link}'`);
    if (this.robot) this.scene.remove(this.robot);
    this.robot = robot;
    // Hidden until the first joint_state: the arm is never drawn in a pose it is not in.
    this.robot.visible = false;
    this.posed = false;
    this.tipLink = info.tip_link;
    this.baseLink = info.base_link;
    // The chain's joints from base to tip, in order: the order of the driver's joint vectors.
    this.chain = [];
    for (let o = this.robot.links[this.tipLink]; o && o !== this.robot; o = o.parent) {
      if (o.isURDFJoint && o.jointType !== 'fixed') this.chain.unshift(o);
    }
    this.scene.add(this.robot);
    this.render();
    return this.chain.map(j => ({
      name: j.name, lower: Number(j.limit.lower), upper: Number(j.limit.upper),
    }));
  }

  setJoints(q) {
    if (!this.robot) return;
    // setJointValue says whether the joint changed: an arm at rest costs no frame.
    let changed = false;
    q.forEach((v, i) => { if (this.chain[i] && this.chain[i].setJointValue(v)) changed = true; });
    if (!this.posed) {
      this.posed = true;
      this.robot.visible = true;
      changed = true;
    }
    if (changed) this.render();
  }

  // The tool's pose [x, y, z, roll, pitch, yaw] in the base frame from the loaded URDF's link
  // frames for joints q; the model goes on showing the joints it showed.
  poseFor(q) {
    const shown = this.chain.map(j => j.angle);
    this.setJoints(q);
    this.robot.updateMatrixWorld(true);
    const base = this.robot.links[this.baseLink] || this.robot;
    const m = new THREE.Matrix4().copy(base.matrixWorld).invert()
      .multiply(this.robot.links[this.tipLink].matrixWorld);
    const p = new THREE.Vector3().setFromMatrixPosition(m);
    const e = new THREE.Euler().setFromRotationMatrix(m, 'ZYX');
    this.setJoints(shown);
    return [p.x, p.y, p.z, e.x, e.y, e.z];
  }

  // The tool's position from the loaded URDF's link frames for joints q (the model then shows
  // q; the caller sets it back).
  tcpFor(q) {
    this.setJoints(q);
    this.robot.updateMatrixWorld(true);
    const p = new THREE.Vector3().setFromMatrixPosition(this.robot.links[this.tipLink].matrixWorld);
    return [p.x, p.y, p.z];
  }

  showPlan(tcpPath, goal) {
    this.setLine(this.planLine, tcpPath.map(p => new THREE.Vector3(p[0], p[1], p[2])));
    this.planPoints = tcpPath.length;
    if (goal) this.showGoal(goal.xyz, goal.rpy);
    else if (tcpPath.length === 0) this.goal.visible = false;
    this.render();
  }

  showGoal(xyz, rpy) {
    this.goal.position.set(xyz[0], xyz[1], xyz[2]);
    this.goal.setRotationFromEuler(eulerFromRpy(rpy));
    this.goal.visible = true;
    this.render();
  }

  clearTrace() {
    this.trace = [];
    this.setLine(this.traceLine, this.trace);
    this.render();
  }

  addTrace(p) {
    const last = this.trace[this.trace.length - 1];
    if (last && last.distanceToSquared(new THREE.Vector3(...p)) < 1e-8) return;
    this.trace.push(new THREE.Vector3(p[0], p[1], p[2]));
    this.setLine(this.traceLine, this.trace);
    this.render();
  }

  // The collision check's scene file (docs/collision.md): boxes, cylinders (axis z), spheres
  // and half-spaces (drawn as a 2 m square of their boundary plane).
  loadScene(xmlText) {
    const doc = new DOMParser().parseFromString(xmlText, 'application/xml');
    const material = new THREE.MeshStandardMaterial({
      color: 0xb04a4a, transparent: true, opacity: 0.45, side: THREE.DoubleSide,
    });
    for (const old of [...this.obstacles.children]) {
      this.obstacles.remove(old);
      old.geometry.dispose();
    }
    const names = [];
    for (const el of doc.documentElement ? doc.documentElement.children : []) {
      const xyz = numbers(el.getAttribute('xyz'), 3, [0, 0, 0]);
      const rpy = numbers(el.getAttribute('rpy'), 3, [0, 0, 0]);
      let mesh = null;
      if (el.tagName === 'box') {
        const s = numbers(el.getAttribute('size'), 3, null);
        if (s) mesh = new THREE.Mesh(new THREE.BoxGeometry(s[0], s[1], s[2]), material);
      } else if (el.tagName === 'cylinder') {
        const r = Number(el.getAttribute('radius')), l = Number(el.getAttribute('length'));
        mesh = new THREE.Mesh(new THREE.CylinderGeometry(r, r, l, 32), material);
        mesh.geometry.rotateX(Math.PI / 2);  // three's cylinders stand on y; the scene's on z
      } else if (el.tagName === 'sphere') {
        mesh = new THREE.Mesh(new THREE.SphereGeometry(Number(el.getAttribute('radius')), 32, 16),
          material);
      } else if (el.tagName === 'halfspace') {
        const n = new THREE.Vector3(...numbers(el.getAttribute('normal'), 3, [0, 0, 1])).normalize();
        const offset = Number(el.getAttribute('offset') || 0);
        mesh = new THREE.Mesh(new THREE.PlaneGeometry(2, 2), new THREE.MeshStandardMaterial({
          color: 0xc8a878, transparent: true, opacity: 0.35, side: THREE.DoubleSide,
          depthWrite: false,
        }));
        mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 0, 1), n);
        mesh.position.copy(n.clone().multiplyScalar(offset - 0.0005));  // just under the grid
        this.obstacles.add(mesh);
        names.push(el.getAttribute('name'));
        continue;
      }
      if (!mesh) continue;
      mesh.position.set(xyz[0], xyz[1], xyz[2]);
      mesh.setRotationFromEuler(eulerFromRpy(rpy));
      mesh.name = el.getAttribute('name');
      this.obstacles.add(mesh);
      names.push(mesh.name);
    }
    this.render();
    return names;
  }
}

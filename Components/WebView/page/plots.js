// Joint positions and velocities over the last seconds (uPlot), redrawn a few times a second.
import uPlot from 'uplot';

const COLORS = ['#2f6fd6', '#d6452f', '#2f9e44', '#9c36b5', '#e07b00', '#0b7285'];
const WINDOW_S = 20;

// One line per joint over time, in `unit`.
function jointPlot(el, unit, jointNames) {
  return new uPlot({
    width: el.clientWidth || 400, height: 150,
    legend: { show: true },
    scales: { x: { time: false } },
    axes: [{ label: 's' }, { label: unit, size: 50 }],
    series: [{ label: 't' }, ...jointNames.map((n, i) => ({
      label: `${i + 1}`, stroke: COLORS[i % COLORS.length], width: 1.5,
    }))],
  }, [[], ...jointNames.map(() => [])], el);
}

export class JointPlots {
  constructor(positionsEl, velocitiesEl, jointNames) {
    this.t = [];
    this.q = jointNames.map(() => []);
    this.v = jointNames.map(() => []);
    const make = (el, unit) => jointPlot(el, unit, jointNames);
    this.positions = make(positionsEl, 'rad');
    this.velocities = make(velocitiesEl, 'rad/s');
    this.dirty = false;
    this.timer = setInterval(() => this.redraw(), 200);
  }

  destroy() {
    clearInterval(this.timer);
    this.positions.destroy();
    this.velocities.destroy();
  }

  add(stamp, q, v) {
    if (this.t.length && stamp < this.t[this.t.length - 1]) {  // another clock: a restart
      this.t = [];
      this.q.forEach(s => { s.length = 0; });
      this.v.forEach(s => { s.length = 0; });
    }
    this.t.push(stamp);
    q.forEach((x, i) => this.q[i] && this.q[i].push(x));
    (v || []).forEach((x, i) => this.v[i] && this.v[i].push(x));
    while (this.t.length > 1 && this.t[this.t.length - 1] - this.t[0] > WINDOW_S) {
      this.t.shift();
      this.q.forEach(s => s.shift());
      this.v.forEach(s => s.shift());
    }
    this.dirty = true;
  }

  redraw() {
    if (!this.dirty || this.t.length === 0) return;
    this.dirty = false;
    const t0 = this.t[this.t.length - 1];
    const t = this.t.map(x => x - t0);
    this.positions.setData([t, ...this.q]);
    this.velocities.setData([t, ...this.v]);
  }
}

// The planned motion's joint velocities and accelerations over its time, shown with the plan,
// before Execute: what the arm will be asked for. Accelerations are the points' velocity
// differences over their time steps (what the driver's setpoints will change by).
export class PlanPlots {
  constructor(velocitiesEl, accelerationsEl, jointNames) {
    const make = (el, unit) => jointPlot(el, unit, jointNames);
    this.joints = jointNames.length;
    this.velocities = make(velocitiesEl, 'rad/s');
    this.accelerations = make(accelerationsEl, 'rad/s²');
    this.shown = { points: 0, maxVelocity: [], maxAcceleration: [] };
  }

  destroy() {
    this.velocities.destroy();
    this.accelerations.destroy();
  }

  // points: [{t, q, v}] as the plan carries them.
  show(points) {
    const ok = Array.isArray(points) && points.every(p =>
      Number.isFinite(p.t) && Array.isArray(p.v) && p.v.length === this.joints);
    const pts = ok ? points : [];
    const t = pts.map(p => p.t);
    const v = [...Array(this.joints).keys()].map(j => pts.map(p => p.v[j]));
    const a = v.map(vj => vj.map((x, i) => {
      if (i === 0) return 0;
      const dt = t[i] - t[i - 1];
      return dt > 0 ? (x - vj[i - 1]) / dt : 0;
    }));
    this.velocities.setData([t, ...v]);
    this.accelerations.setData([t, ...a]);
    const peak = s => s.map(xs => xs.reduce((m, x) => Math.max(m, Math.abs(x)), 0));
    this.shown = { points: pts.length, maxVelocity: peak(v), maxAcceleration: peak(a) };
  }
}

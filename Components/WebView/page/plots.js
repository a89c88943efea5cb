// Joint positions and velocities over the last seconds (uPlot), redrawn a few times a second.
import uPlot from 'uplot';

const COLORS = ['#2f6fd6', '#d6452f', '#2f9e44', '#9c36b5', '#e07b00', '#0b7285'];
const WINDOW_S = 20;

export class JointPlots {
  constructor(positionsEl, velocitiesEl, jointNames) {
    this.t = [];
    this.q = jointNames.map(() => []);
    this.v = jointNames.map(() => []);
    const make = (el, unit) => new uPlot({
      width: el.clientWidth || 400, height: 150,
      legend: { show: true },
      scales: { x: { time: false } },
      axes: [{ label: 's' }, { label: unit, size: 50 }],
      series: [{ label: 't' }, ...jointNames.map((n, i) => ({
        label: `${i + 1}`, stroke: COLORS[i % COLORS.length], width: 1.5,
      }))],
    }, [[], ...jointNames.map(() => [])], el);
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

// A small strip-chart plotter on a canvas: time series with a sliding time window, optional
// "overlay" curves (e.g. the preview's plan ahead of now), a legend and autoscaled y axis.
'use strict';

class StripChart {
  constructor(canvas, { series, window = 10, label = '' }) {
    this.canvas = canvas;
    this.series = series.map((s) => ({ ...s, t: [], v: [] }));
    this.overlays = new Map();  // name -> {color, t: [], v: [], dash}
    this.window = window;
    this.label = label;
    this.updates = 0;
    this.dirty = true;
  }

  // Appends one sample per series at time t (null/undefined values leave a gap).
  push(t, values) {
    this.series.forEach((s, i) => {
      const v = values[i];
      if (s.t.length && t < s.t[s.t.length - 1]) { s.t = []; s.v = []; }  // time went back
      s.t.push(t);
      s.v.push(typeof v === 'number' && isFinite(v) ? v : null);
      const start = t - 2 * this.window;
      let drop = 0;
      while (drop < s.t.length && s.t[drop] < start) drop++;
      if (drop) { s.t.splice(0, drop); s.v.splice(0, drop); }
    });
    this.now = t;
    this.updates++;
    this.dirty = true;
  }

  // Replaces an overlay curve (arrays of equal length).
  overlay(name, color, t, v, dash = [5, 4]) {
    this.overlays.set(name, { color, t, v, dash });
    this.dirty = true;
  }

  clear() {
    this.series.forEach((s) => { s.t = []; s.v = []; });
    this.overlays.clear();
    this.dirty = true;
  }

  draw() {
    if (!this.dirty) return;
    this.dirty = false;
    const c = this.canvas, dpr = window.devicePixelRatio || 1;
    const w = Math.max(50, c.clientWidth), h = Math.max(40, c.clientHeight);
    if (c.width !== Math.round(w * dpr) || c.height !== Math.round(h * dpr)) {
      c.width = Math.round(w * dpr); c.height = Math.round(h * dpr);
    }
    const g = c.getContext('2d');
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.clearRect(0, 0, w, h);
    const now = this.now ?? 0, t0 = now - this.window * 0.8, t1 = now + this.window * 0.2;
    let lo = Infinity, hi = -Infinity;
    const scan = (ts, vs) => ts.forEach((t, i) => {
      const v = vs[i];
      if (v !== null && t >= t0 && t <= t1) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    });
    this.series.forEach((s) => scan(s.t, s.v));
    this.overlays.forEach((o) => scan(o.t, o.v));
    if (!isFinite(lo)) { lo = -1; hi = 1; }
    if (hi - lo < 1e-9) { lo -= 0.5; hi += 0.5; }
    const pad = 0.08 * (hi - lo); lo -= pad; hi += pad;
    const L = 48, R = 6, T = 6, B = 14;
    const x = (t) => L + ((t - t0) / (t1 - t0)) * (w - L - R);
    const y = (v) => T + (1 - (v - lo) / (hi - lo)) * (h - T - B);
    g.strokeStyle = '#e3e6ea'; g.fillStyle = '#556'; g.font = '10px sans-serif'; g.lineWidth = 1;
    for (let k = 0; k <= 4; k++) {
      const v = lo + ((hi - lo) * k) / 4, yy = y(v);
      g.beginPath(); g.moveTo(L, yy); g.lineTo(w - R, yy); g.stroke();
      g.fillText(v.toPrecision(3), 2, yy + 3);
    }
    g.strokeStyle = '#99a'; g.beginPath(); g.moveTo(x(now), T); g.lineTo(x(now), h - B); g.stroke();
    g.fillText(`t = ${now.toFixed(2)} s`, L + 2, h - 3);
    const line = (ts, vs, color, dash, width) => {
      g.strokeStyle = color; g.setLineDash(dash); g.lineWidth = width; g.beginPath();
      let pen = false;
      ts.forEach((t, i) => {
        const v = vs[i];
        if (v === null || t < t0 || t > t1) { pen = false; return; }
        if (pen) g.lineTo(x(t), y(v)); else g.moveTo(x(t), y(v));
        pen = true;
      });
      g.stroke(); g.setLineDash([]);
    };
    this.overlays.forEach((o) => line(o.t, o.v, o.color, o.dash, 1.5));
    this.series.forEach((s) => line(s.t, s.v, s.color, s.dash || [], s.width || 1.5));
    let lx = w - R - 4;
    g.textAlign = 'right';
    [...this.series].reverse().forEach((s) => {
      g.fillStyle = s.color; g.fillText(s.name, lx, T + 9); lx -= g.measureText(s.name).width + 10;
    });
    g.textAlign = 'left';
    if (this.label) { g.fillStyle = '#334'; g.fillText(this.label, L + 2, T + 9); }
  }
}

window.StripChart = StripChart;

/* inklearn study report: SVG plots drawn for the page (no library). */
"use strict";
const Plots = (() => {
  const NS = "http://www.w3.org/2000/svg";
  function el(name, attrs, parent) {
    const e = document.createElementNS(NS, name);
    for (const k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }
  function text(parent, x, y, s, attrs) {
    const t = el("text", Object.assign({ x: x, y: y }, attrs || {}), parent);
    t.textContent = s;
    return t;
  }
  // About `count` round tick values covering [lo, hi].
  function ticks(lo, hi, count) {
    if (!(hi > lo)) { const d = Math.abs(lo) * 0.1 || 1; lo -= d; hi += d; }
    const raw = (hi - lo) / count, mag = Math.pow(10, Math.floor(Math.log10(raw)));
    const step = [1, 2, 2.5, 5, 10].map((m) => m * mag).find((s) => s >= raw);
    const out = [];
    for (let t = Math.ceil(lo / step) * step; t <= hi + step * 1e-9; t += step) out.push(Math.abs(t) < step * 1e-9 ? 0 : t);
    return { values: out, lo: Math.min(lo, out[0]), hi: Math.max(hi, out[out.length - 1]) };
  }
  function short(v) {
    if (v === 0) return "0";
    const a = Math.abs(v);
    return a >= 1e4 || a < 1e-3 ? v.toExponential(1) : String(+v.toPrecision(4));
  }
  function quantile(sorted, p) {
    const h = (sorted.length - 1) * p, i = Math.floor(h);
    return i + 1 < sorted.length ? sorted[i] + (h - i) * (sorted[i + 1] - sorted[i]) : sorted[i];
  }
  // Gaussian kernel density on a grid, Silverman's bandwidth.
  function density(sorted, lo, hi, steps) {
    const n = sorted.length;
    const mean = sorted.reduce((a, b) => a + b, 0) / n;
    const sd = Math.sqrt(sorted.reduce((a, b) => a + (b - mean) * (b - mean), 0) / Math.max(1, n - 1));
    const iqr = quantile(sorted, 0.75) - quantile(sorted, 0.25);
    const spread = Math.min(sd, iqr / 1.34) || sd || Math.abs(mean) * 0.05 || 1;
    const h = 0.9 * spread * Math.pow(n, -0.2);
    const out = [];
    for (let k = 0; k <= steps; ++k) {
      const y = lo + ((hi - lo) * k) / steps;
      let s = 0;
      for (const v of sorted) { const z = (y - v) / h; if (z > -5 && z < 5) s += Math.exp(-0.5 * z * z); }
      out.push([y, s / (n * h)]);
    }
    return out;
  }
  function frame(width, height) {
    return el("svg", { width: width, height: height, viewBox: "0 0 " + width + " " + height, role: "img" });
  }
  function yAxis(svg, scale, t, left, right) {
    const g = el("g", { class: "axis" }, svg);
    for (const v of t.values) {
      const y = scale(v);
      el("line", { x1: left, x2: right, y1: y, y2: y, class: "grid" }, g);
      text(g, left - 4, y + 4, short(v), { "text-anchor": "end" });
    }
    el("line", { x1: left, x2: left, y1: scale(t.hi), y2: scale(t.lo) }, g);
  }

  // One violin + box per group: quartiles and median as given (the summary's), whiskers to the
  // furthest value within 1.5 IQR, the values beyond as points; every value as a faint dot
  // when there are at most 400.
  function box(container, spec) {
    const groups = spec.groups, W = Math.max(320, 90 + groups.length * 120), H = 300;
    const top = 26, bottom = H - 40, left = 60, right = W - 10;
    const svg = frame(W, H);
    svg.setAttribute("data-plot", "box");
    text(svg, left, 16, spec.title, { "font-weight": "600" });
    const all = [].concat(...groups.map((g) => g.values));
    if (all.length === 0) {
      text(svg, W / 2, H / 2, "no values", { "text-anchor": "middle" });
      container.appendChild(svg);
      return svg;
    }
    const t = ticks(Math.min(...all), Math.max(...all), 6);
    const scale = (v) => bottom - ((v - t.lo) / (t.hi - t.lo)) * (bottom - top);
    yAxis(svg, scale, t, left, right);
    const slot = (right - left) / groups.length;
    groups.forEach((g, i) => {
      const cx = left + slot * (i + 0.5), half = Math.min(40, slot * 0.38);
      text(svg, cx, bottom + 16, g.name, { "text-anchor": "middle" });
      text(svg, cx, bottom + 30, "n = " + g.values.length + (g.hidden ? " (+" + g.hidden + " inf)" : ""), { "text-anchor": "middle", class: "muted" });
      if (g.values.length === 0) return;
      const s = g.values.slice().sort((a, b) => a - b);
      if (s.length > 1 && s[s.length - 1] > s[0]) {
        const d = density(s, s[0], s[s.length - 1], 60), peak = Math.max(...d.map((p) => p[1]));
        const pts = d.map((p) => [cx + (p[1] / peak) * half, scale(p[0])]);
        const back = d.slice().reverse().map((p) => [cx - (p[1] / peak) * half, scale(p[0])]);
        el("polygon", { points: pts.concat(back).map((p) => p.join(",")).join(" "), fill: "#c9d7f2", stroke: "#8fa9dc" }, svg);
      }
      const q1 = g.stats.q1, q3 = g.stats.q3, med = g.stats.median, iqr = q3 - q1;
      const inside = s.filter((v) => v >= q1 - 1.5 * iqr && v <= q3 + 1.5 * iqr);
      const lo = inside.length ? inside[0] : q1, hi = inside.length ? inside[inside.length - 1] : q3;
      el("line", { x1: cx, x2: cx, y1: scale(lo), y2: scale(hi), stroke: "#1d2433" }, svg);
      for (const w of [lo, hi]) el("line", { x1: cx - 8, x2: cx + 8, y1: scale(w), y2: scale(w), stroke: "#1d2433" }, svg);
      el("rect", { x: cx - 12, width: 24, y: scale(q3), height: Math.max(1, scale(q1) - scale(q3)), fill: "#fff", stroke: "#1d2433" }, svg);
      el("line", { x1: cx - 12, x2: cx + 12, y1: scale(med), y2: scale(med), stroke: "#b3261e", "stroke-width": 2 }, svg);
      if (s.length <= 400)
        s.forEach((v, k) => el("circle", { cx: cx + 18 + ((k * 7919) % 13), cy: scale(v), r: 1.8, fill: "#2f5fb3", "fill-opacity": 0.55 }, svg));
      s.filter((v) => v < lo || v > hi).forEach((v) => el("circle", { cx: cx, cy: scale(v), r: 2.5, fill: "none", stroke: "#1d2433" }, svg));
    });
    container.appendChild(svg);
    return svg;
  }

  // A histogram of paired differences a - b, zero marked; bars coloured by which side is better.
  function diff(container, spec) {
    const W = 460, H = 260, top = 26, bottom = H - 40, left = 46, right = W - 12;
    const svg = frame(W, H);
    svg.setAttribute("data-plot", "diff");
    text(svg, left, 16, spec.title, { "font-weight": "600" });
    const d = spec.values;
    if (d.length === 0) {
      text(svg, W / 2, H / 2, "no paired values", { "text-anchor": "middle" });
      container.appendChild(svg);
      return svg;
    }
    const t = ticks(Math.min(0, ...d), Math.max(0, ...d), 6);
    const x = (v) => left + ((v - t.lo) / (t.hi - t.lo)) * (right - left);
    const bins = Math.max(8, Math.min(40, Math.round(Math.sqrt(d.length) * 2)));
    const width = (t.hi - t.lo) / bins, counts = new Array(bins).fill(0);
    for (const v of d) counts[Math.min(bins - 1, Math.floor((v - t.lo) / width))]++;
    const peak = Math.max(...counts);
    const y = (c) => bottom - (c / peak) * (bottom - top);
    const g = el("g", { class: "axis" }, svg);
    for (const v of t.values) {
      el("line", { x1: x(v), x2: x(v), y1: bottom, y2: bottom + 4 }, g);
      text(g, x(v), bottom + 16, short(v), { "text-anchor": "middle" });
    }
    el("line", { x1: left, x2: right, y1: bottom, y2: bottom }, g);
    counts.forEach((c, k) => {
      if (c === 0) return;
      const mid = t.lo + (k + 0.5) * width, aBetter = spec.higherIsBetter ? mid > 0 : mid < 0;
      el("rect", { x: x(t.lo + k * width) + 0.5, width: Math.max(1, x(t.lo + width) - x(t.lo) - 1), y: y(c), height: bottom - y(c), fill: aBetter ? "#4f8a4b" : "#c0504d" }, svg);
    });
    el("line", { x1: x(0), x2: x(0), y1: top, y2: bottom, stroke: "#1d2433", "stroke-dasharray": "4 3" }, svg);
    text(svg, left, H - 8, spec.caption, { class: "muted" });
    container.appendChild(svg);
    return svg;
  }
  return { box: box, diff: diff };
})();

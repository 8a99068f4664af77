/* inklearn study report: the page (docs/report.md). Everything it shows comes from the JSON in
   #inklearn-data; nothing is fetched. window.inklearnReport tells tests when it is drawn. */
"use strict";
(() => {
  const t0 = performance.now();
  const D = JSON.parse(document.getElementById("inklearn-data").textContent);
  const h = ItemsTable.h;
  const S = D.study, V = S.variants.length, U = D.units.item.length;
  const STATES = ["ok", "failed", "not run", "folder missing"];
  const num = (x) => (x === null || x === undefined ? NaN : x === "inf" ? Infinity : x === "-inf" ? -Infinity : x);
  // summary.md's formats: 4 decimals, 1 from 1000 on; shares in %; p-values.
  const fmt = (x) => { const v = num(x); if (Number.isNaN(v)) return "n/a"; if (!Number.isFinite(v)) return v > 0 ? "inf" : "-inf"; return Math.abs(v) >= 1000 ? v.toFixed(1) : v.toFixed(4); };
  const fmtDiff = (v) => (Number.isNaN(v) ? "n/a" : (v > 0 ? "+" : "") + fmt(v));
  const pct = (x) => (x === null ? "n/a" : (100 * x).toFixed(0) + " %");
  const pText = (r) => (r.wilcoxon_p === null ? "n/a (no differences)" : (r.wilcoxon_p < 1e-4 ? r.wilcoxon_p.toExponential(1) : r.wilcoxon_p.toFixed(4)) + (r.wilcoxon_method === "exact" ? " (exact)" : " (normal approx.)"));
  const arrow = (m) => (m.better === "higher" ? "↑" : "↓");
  const rows = D.summary.rows;
  const rowOf = (section, metric, variant, versus) => rows.find((r) => r.section === section && r.metric === metric && r.variant === variant && (versus === undefined || r.versus === versus));
  const seg = (s) => encodeURIComponent(String(s));
  const runPath = (v, u) => "runs/" + seg(D.units.item[u]) + "/" + seg(S.variants[v].name) + "/seed-" + D.units.seed[u];
  const base = D.link_base ? D.link_base.replace(/\/?$/, "/") : "";
  const firstOk = (u) => { for (let v = 0; v < V; ++v) if (D.state[v][u] === 0) return v; return null; };

  const chain = D.summary.ordering ? D.summary.ordering.chain.map((n) => S.variants.findIndex((v) => v.name === n)) : [];
  const ui = {
    metricIndex: 0,
    pairAB: chain.length >= 2 ? [chain[chain.length - 1], chain[chain.length - 2]] : [0, Math.min(1, V - 1)],
    num: num, fmt: fmt, fmtDiff: fmtDiff, firstOk: firstOk,
    firstOkOr0: (u) => (firstOk(u) === null ? 0 : firstOk(u)),
    metric: () => ui.metricIndex, metricSpec: () => S.metrics[ui.metricIndex], pair: () => ui.pairAB,
    stateName: (s) => STATES[s],
    runLink: (v, u) => base + runPath(v, u) + "/",
    imageLink: (v, u, kind) => { const n = D.images[kind]; return n ? base + runPath(v, u) + "/" + n.replace("{item}", seg(D.units.item[u])) : ""; },
    showRun: (v, u) => { location.hash = "run=" + v + "," + u; },
  };

  function table(head, body, attrs) {
    return h("div", { class: "scroll" }, h("table", attrs || {}, h("thead", {}, h("tr", {}, ...head.map((c, i) => h("th", { class: i === 0 ? "l" : "" }, c)))),
      h("tbody", {}, ...body.map((r) => h("tr", { class: r.grp ? "grp" : "" }, ...r.cells.map((c, i) => h("td", { class: i === 0 || (r.left || []).includes(i) ? "l" : "" }, c)))))));
  }

  function summaryPart() {
    const sec = h("section", { id: "summary" }, h("h2", {}, "Summary"));
    sec.append(table(["variant", "description"], S.variants.map((v) => ({ cells: [v.name, v.description], left: [1] }))));
    const ref = D.summary.reference;
    if (ref) {
      const head = ["metric"];
      S.variants.forEach((v) => head.push(v.name + " here", v.name + " published"));
      sec.append(h("h3", {}, "Beside " + ref.source), h("p", { class: "muted" }, U === 1 ? "This study's value next to the published figure." : "This study's median over the units next to the published figure."),
        table(head, S.metrics.map((m) => { const cells = [m.name + arrow(m)]; S.variants.forEach((v) => { const r = rowOf("variant", m.id, v.name); cells.push(r.n ? fmt(r.median) : "unavailable", r.reference === null ? "—" : fmt(r.reference)); }); return { cells: cells }; }), { id: "reference-table" }));
    }
    const ord = D.summary.ordering;
    if (ord) {
      const steps = ord.metrics.find((m) => m.steps.length) || { steps: [] };
      const head = ["metric", "n", "whole chain"].concat(steps.steps.map((s) => s.better + " ≥ " + s.than));
      const one = U === 1;
      sec.append(h("h3", {}, "Claimed ordering: " + ord.text), h("p", { class: "muted" }, "Share of units where each variant is at least as good as the one after it (in the metric's direction)."),
        table(head, ord.metrics.map((e) => { const m = S.metrics.find((x) => x.id === e.metric); if (!e.n) return { cells: [m.name + arrow(m), "0", "unavailable"] }; return { cells: [m.name + arrow(m), String(e.n), one ? (e.share_holds === 1 ? "holds" : "does not hold") : pct(e.share_holds)].concat(e.steps.map((s) => (one ? (s.share === 1 ? "yes" : "no") : pct(s.share)))) }; }), { id: "ordering-table" }),
        h("p", {}, "On every available metric at once: " + ord.every_metric.holds + " of " + ord.every_metric.units + " units" + (ord.every_metric.units ? " (" + pct(ord.every_metric.holds / ord.every_metric.units) + ")" : "") + "."));
    }
    const vrows = [];
    S.metrics.forEach((m) => S.variants.forEach((v, i) => { const r = rowOf("variant", m.id, v.name); vrows.push({ grp: i === 0 && vrows.length > 0, cells: [i === 0 ? m.name + " " + arrow(m) : "", v.name, String(r.n)].concat(r.n ? [fmt(r.median), fmt(r.iqr) + " (" + fmt(r.q1) + " – " + fmt(r.q3) + ")", fmt(r.mean), fmt(r.std), fmt(r.min), fmt(r.max)] : ["n/a", "", "", "", "", ""]), left: [1] }); }));
    sec.append(h("h3", {}, "Per variant"), h("p", { class: "muted" }, "median, interquartile range (IQR = q3 − q1) and mean ± standard deviation over the " + U + " units (item × seed) where the metric is available."),
      table(["metric", "variant", "n", "median", "IQR (q1 – q3)", "mean", "std", "min", "max"], vrows, { id: "variant-table" }));
    if (V > 1) {
      const prows = [];
      S.metrics.forEach((m) => rows.filter((r) => r.section === "pair" && r.metric === m.id).forEach((r, i) => prows.push({ grp: i === 0 && prows.length > 0, cells: [i === 0 ? m.name + " " + arrow(m) : "", r.variant + " vs " + r.versus, String(r.n)].concat(r.n ? [pct(r.share_better), pct(r.share_worse), pct(r.share_tied), pText(r)] : ["n/a", "n/a", "n/a", "n/a (no differences)"]), left: [1] })));
      sec.append(h("h3", {}, "Pairwise"), h("p", { class: "muted" }, "Share of units where each variant is strictly better (in the metric's direction), and the two-sided Wilcoxon signed-rank p-value of the paired differences."),
        table(["metric", "A vs B", "n", "A better", "B better", "tied", "Wilcoxon p"], prows, { id: "pair-table" }));
    }
    if (D.unavailable.length)
      sec.append(h("h3", {}, "Unavailable metrics"), table(["metric", "runs", "reason"], D.unavailable.map((x) => ({ cells: [x.metric, String(x.runs), x.reason], left: [2] }))));
    return sec;
  }

  const dist = { plots: h("div", { class: "plots", id: "plots" }) };
  function drawPlots() {
    const m = ui.metricIndex, spec = S.metrics[m], [a, b] = ui.pairAB;
    const groups = S.variants.map((v, i) => { const all = D.values[m][i].map(num).filter((x) => !Number.isNaN(x)); const fin = all.filter(Number.isFinite); const r = rowOf("variant", spec.id, v.name); return { name: v.name, values: fin, hidden: all.length - fin.length, stats: r.n ? { q1: num(r.q1), median: num(r.median), q3: num(r.q3) } : { q1: 0, median: 0, q3: 0 } }; });
    const diffs = [];
    for (let u = 0; u < U; ++u) { const d = num(D.values[m][a][u]) - num(D.values[m][b][u]); if (Number.isFinite(d)) diffs.push(d); }
    const pr = rowOf("pair", spec.id, S.variants[Math.min(a, b)].name, S.variants[Math.max(a, b)].name);
    let caption = diffs.length + " paired units";
    if (pr && pr.n) { const ab = a < b ? [pr.share_better, pr.share_worse] : [pr.share_worse, pr.share_better]; caption += ": " + S.variants[a].name + " better on " + pct(ab[0]) + ", " + S.variants[b].name + " on " + pct(ab[1]) + ", Wilcoxon p " + pText(pr); }
    dist.plots.replaceChildren();
    const p1 = h("div", { class: "plot" }), p2 = h("div", { class: "plot" });
    dist.plots.append(p1, p2);
    Plots.box(p1, { title: spec.name + " " + arrow(spec) + " per variant (" + spec.better + " is better)", groups: groups });
    Plots.diff(p2, { title: spec.name + ": " + S.variants[a].name + " − " + S.variants[b].name + " per unit", values: diffs, higherIsBetter: spec.better === "higher", caption: caption });
  }
  function distPart(onChange) {
    const msel = h("select", { id: "metric-select" }, ...S.metrics.map((m, i) => h("option", { value: i }, m.name)));
    const asel = h("select", { id: "pair-a" }, ...S.variants.map((v, i) => h("option", { value: i }, v.name)));
    const bsel = h("select", { id: "pair-b" }, ...S.variants.map((v, i) => h("option", { value: i }, v.name)));
    asel.value = ui.pairAB[0]; bsel.value = ui.pairAB[1];
    const changed = () => { ui.metricIndex = +msel.value; ui.pairAB = [+asel.value, +bsel.value]; drawPlots(); onChange(); };
    for (const s of [msel, asel, bsel]) s.addEventListener("change", changed);
    return h("section", { id: "distributions" }, h("h2", {}, "Distributions"),
      h("div", { class: "controls" }, h("label", {}, "metric ", msel), h("label", {}, "paired difference ", asel, " − ", bsel),
        h("span", { class: "muted" }, "(the metric and the pair also choose the item table's columns)")), dist.plots);
  }

  const runSec = h("section", { id: "run" }, h("h2", {}, "Run"), h("p", { class: "muted" }, "Choose a run in the item table (a thumbnail or an item's name)."));
  function showRun(v, u) {
    if (!(v >= 0 && v < V && u >= 0 && u < U)) return;
    const st = D.state[v][u], det = D.details[v + "," + u], path = runPath(v, u);
    const title = D.units.label[u] + " · " + S.variants[v].name + " · seed " + D.units.seed[u];
    const kids = [h("h2", {}, "Run: " + title),
      h("p", {}, "state: ", h("span", { class: st ? "state-failed" : "" }, STATES[st]), " · folder ", h("a", { href: base + path + "/" }, path),
        det && det.seconds !== null ? " · " + det.seconds.toFixed(3) + " s" : "")];
    const err = D.errors.find((e) => e.v === v && e.u === u);
    if (err) kids.push(h("p", { class: "state-failed" }, "error: " + err.error));
    kids.push(h("h3", {}, "Metrics of this unit"), table(["metric"].concat(S.variants.map((x, i) => x.name + (i === v ? " (this run)" : ""))),
      S.metrics.map((m, mi) => ({ cells: [m.name + " " + arrow(m)].concat(S.variants.map((x, i) => fmt(D.values[mi][i][u]))) }))));
    if (det && Object.keys(det.stages).length)
      kids.push(h("h3", {}, "Stages (seconds)"), table(["stage", "seconds"], Object.entries(det.stages).map(([k, s]) => ({ cells: [k, s.toFixed(4)] }))));
    if (det && det.strokes.length) {
      const cols = Object.keys(det.strokes[0]);
      kids.push(h("h3", {}, "Strokes"), table(cols, det.strokes.map((s) => ({ cells: cols.map((c) => (s[c] === null ? "" : typeof s[c] === "number" && !Number.isInteger(s[c]) ? s[c].toPrecision(4) : String(s[c]))) }))));
    } else if (D.units.strokes[u] !== null) kids.push(h("p", { class: "muted" }, D.units.strokes[u] + " strokes; the stroke measures of this run are in its folder (strokes/*/stroke.json)."));
    const figs = h("div", { class: "figures" });
    const pics = det ? det.pictures : st === 0 ? ["demonstration", "result"].filter((k) => D.images[k]).map((k) => ({ name: D.images[k].replace("{item}", D.units.item[u]), uri: null })) : [];
    for (const p of pics) figs.append(h("figure", {}, h("img", { src: p.uri || base + path + "/" + p.name.split("/").map(seg).join("/"), alt: p.name, loading: "lazy" }), h("figcaption", {}, p.name + (p.uri ? "" : " (from the run folder)"))));
    if (pics.length) kids.push(h("h3", {}, "Figures"), figs);
    kids.push(h("h3", {}, "Config"), h("p", { class: "muted" }, "The variant's config before the item is set; the run's own is ", h("a", { href: base + path + "/config.resolved.json" }, "config.resolved.json"), "."),
      h("pre", { class: "config" }, JSON.stringify(S.configs[v], null, 2)));
    runSec.replaceChildren(...kids);
    runSec.scrollIntoView();
  }

  function failedPart() {
    const sec = h("section", { id: "failed" }, h("h2", {}, "Failed and missing runs"));
    if (!D.errors.length) sec.append(h("p", {}, "No run failed."));
    else sec.append(table(["item", "variant", "seed", "error"], D.errors.map((e) => ({ cells: [h("a", { href: "#run=" + e.v + "," + e.u }, D.units.label[e.u]), S.variants[e.v].name, String(D.units.seed[e.u]), e.error] })), { id: "failed-table" }));
    const missing = [];
    for (let v = 0; v < V; ++v) for (let u = 0; u < U; ++u) if (D.state[v][u] >= 2) missing.push([v, u]);
    if (missing.length) {
      sec.append(h("h3", {}, missing.length + " runs not run or without their folder"));
      sec.append(table(["item", "variant", "seed", "state"], missing.slice(0, 500).map(([v, u]) => ({ cells: [D.units.label[u], S.variants[v].name, String(D.units.seed[u]), STATES[D.state[v][u]]] }))));
      if (missing.length > 500) sec.append(h("p", { class: "muted" }, "(the first 500 are listed)"));
    }
    return sec;
  }

  const app = document.getElementById("app");
  const nav = h("nav", { class: "tabs" }, ...[["summary", "Summary"], ["distributions", "Distributions"], ["items", "Items"], ["run", "Run"], ["failed", "Failed (" + D.status.failed + ")"]].map(([id, l]) => h("a", { href: "#" + id }, l)));
  let items = null;
  const itemsSec = h("section", { id: "items" }, h("h2", {}, "Items"));
  app.replaceChildren(nav, h("main", {}, summaryPart(), distPart(() => items.render()), itemsSec, runSec, failedPart()));
  items = ItemsTable.create(D, ui);
  itemsSec.append(items.element);
  drawPlots();
  const route = () => { const m = /^#run=(\d+),(\d+)$/.exec(location.hash); if (m) showRun(+m[1], +m[2]); };
  window.addEventListener("hashchange", route);
  route();
  window.inklearnReport = { ready: true, renderMs: performance.now() - t0, readyAt: performance.now(), units: U, variants: V };
  document.body.setAttribute("data-ready", "1");
})();

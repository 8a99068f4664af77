/* inklearn study report: the items table -- one row per unit (item x seed), sortable by any
   column, filtered by text, state, stroke count and the chosen pair, shown a page at a time. */
"use strict";
const ItemsTable = (() => {
  const PAGE = 50;
  function h(tag, attrs, ...kids) {
    const e = document.createElement(tag);
    for (const k in attrs || {}) {
      if (k === "class") e.className = attrs[k];
      else if (k.startsWith("on")) e.addEventListener(k.slice(2), attrs[k]);
      else e.setAttribute(k, attrs[k]);
    }
    for (const c of kids) if (c !== null && c !== undefined) e.append(c);
    return e;
  }

  function create(D, ui) {
    const V = D.study.variants.length, U = D.units.item.length;
    const state = { sort: "unit", dir: 1, page: 0, text: "", only: "all", smin: "", smax: "", pairOnly: "all" };
    const root = h("div");
    const text = h("input", { type: "search", placeholder: "item or key", size: 14, "data-filter": "text" });
    const only = h("select", { "data-filter": "state" },
      ...[["all", "all runs"], ["failed", "with a failed run"], ["missing", "with a run not run or gone"], ["ok", "all runs ok"]]
        .map(([v, l]) => h("option", { value: v }, l)));
    const smin = h("input", { type: "number", min: 0, style: "width:5em", placeholder: "min" });
    const smax = h("input", { type: "number", min: 0, style: "width:5em", placeholder: "max" });
    const pairOnly = h("select", { "data-filter": "pair" });
    const info = h("span", { class: "muted" });
    const table = h("table", { id: "items-table" });
    const pager = h("div", { class: "pager" });
    const controls = h("div", { class: "controls" },
      h("label", {}, "filter ", text), h("label", {}, "units ", only),
      h("label", {}, "strokes ", smin, " – ", smax), h("label", {}, "pair ", pairOnly), info);
    root.append(controls, h("div", { class: "scroll" }, table), pager);
    const refresh = () => { state.page = 0; render(); };
    text.addEventListener("input", () => { state.text = text.value.trim().toLowerCase(); refresh(); });
    only.addEventListener("change", () => { state.only = only.value; refresh(); });
    smin.addEventListener("input", () => { state.smin = smin.value; refresh(); });
    smax.addEventListener("input", () => { state.smax = smax.value; refresh(); });
    pairOnly.addEventListener("change", () => { state.pairOnly = pairOnly.value; refresh(); });

    const value = (m, v, u) => ui.num(D.values[m][v][u]);
    const diffOf = (u) => { const a = value(ui.metric(), ui.pair()[0], u), b = value(ui.metric(), ui.pair()[1], u); return a - b; };
    function key(col, u) {
      if (col === "unit") return u;
      if (col === "label") return D.units.label[u];
      if (col === "seed") return D.units.seed[u];
      if (col === "strokes") return D.units.strokes[u] === null ? NaN : D.units.strokes[u];
      if (col === "state") { let n = 0; for (let v = 0; v < V; ++v) n += D.state[v][u] !== 0 ? 1 : 0; return n; }
      if (col === "diff") return diffOf(u);
      if (col[0] === "v") return value(ui.metric(), +col.slice(1), u);
      return u;
    }
    function keep(u) {
      if (state.text && !(D.units.label[u].toLowerCase().includes(state.text) || D.units.item[u].toLowerCase().includes(state.text))) return false;
      const st = D.state.map((col) => col[u]);
      if (state.only === "failed" && !st.includes(1)) return false;
      if (state.only === "missing" && !st.some((s) => s >= 2)) return false;
      if (state.only === "ok" && st.some((s) => s !== 0)) return false;
      const n = D.units.strokes[u];
      if (state.smin !== "" && !(n !== null && n >= +state.smin)) return false;
      if (state.smax !== "" && !(n !== null && n <= +state.smax)) return false;
      if (state.pairOnly !== "all") {
        const d = diffOf(u), higher = ui.metricSpec().better === "higher";
        if (!Number.isFinite(d) && d !== Infinity && d !== -Infinity) return false;
        const aBetter = higher ? d > 0 : d < 0, bBetter = higher ? d < 0 : d > 0;
        if (state.pairOnly === "a" && !aBetter) return false;
        if (state.pairOnly === "b" && !bBetter) return false;
        if (state.pairOnly === "tie" && d !== 0) return false;
      }
      return true;
    }
    function compare(a, b) {
      const x = key(state.sort, a), y = key(state.sort, b);
      const xn = typeof x === "number" && Number.isNaN(x), yn = typeof y === "number" && Number.isNaN(y);
      if (xn || yn) return xn && yn ? a - b : xn ? 1 : -1;  // no value: always last
      if (x < y) return -state.dir;
      if (x > y) return state.dir;
      return a - b;
    }
    function header() {
      const [a, b] = ui.pair(), m = ui.metricSpec();
      const cols = [["unit", "#"], ["label", "item"], ["seed", "seed"], ["strokes", "strokes"], ["state", "not ok"]];
      if (D.images.demonstration) cols.push([null, "demonstration"]);
      for (let v = 0; v < V; ++v) cols.push([null, D.study.variants[v].name]);
      for (let v = 0; v < V; ++v) cols.push(["v" + v, m.name + " " + D.study.variants[v].name]);
      cols.push(["diff", m.name + " " + D.study.variants[a].name + " − " + D.study.variants[b].name], [null, "run folders"]);
      const tr = h("tr");
      for (const [col, label] of cols) {
        const th = h("th", { class: col ? "sortable" : "" }, label);
        if (col) {
          th.dataset.sort = col;
          if (col === state.sort) th.classList.add(state.dir > 0 ? "sorted-asc" : "sorted-desc");
          th.addEventListener("click", () => { state.dir = state.sort === col ? -state.dir : (col === "label" || col === "unit" ? 1 : -1); state.sort = col; render(); });
        }
        tr.append(th);
      }
      return h("thead", {}, tr);
    }
    function picture(u, v) {
      const thumbs = D.thumbs[String(u)];
      const uri = thumbs ? thumbs[v === null ? 0 : v + 1] : undefined;
      const run = v === null ? ui.firstOk(u) : v;
      const title = D.units.label[u] + (v === null ? " demonstration" : " " + D.study.variants[v].name);
      if (run === null || (v !== null && D.state[v][u] !== 0)) return h("span", { class: "noimg" }, v === null ? "none" : ui.stateName(D.state[v][u]));
      let src = uri;
      if (uri === undefined) src = ui.imageLink(run, u, v === null ? "demonstration" : "result");
      if (!src) return h("span", { class: "noimg" }, "no picture");
      const img = h("img", { class: "thumb", src: src, alt: title, title: title, loading: "lazy" });
      img.addEventListener("click", () => ui.showRun(run, u));
      return img;
    }
    function row(u) {
      const tr = h("tr", { "data-unit": u });
      const notOk = key("state", u);
      const label = h("a", { href: "#run=" + ui.firstOkOr0(u) + "," + u }, D.units.label[u]);
      tr.append(h("td", {}, String(u + 1)), h("td", { class: "l" }, label, D.units.item[u] === D.units.label[u] ? "" : " ", D.units.item[u] === D.units.label[u] ? "" : h("span", { class: "muted" }, D.units.item[u])),
        h("td", {}, String(D.units.seed[u])), h("td", {}, D.units.strokes[u] === null ? "" : String(D.units.strokes[u])),
        h("td", { class: notOk ? "state-failed" : "" }, String(notOk)));
      if (D.images.demonstration) tr.append(h("td", {}, picture(u, null)));
      for (let v = 0; v < V; ++v) tr.append(h("td", {}, picture(u, v)));
      for (let v = 0; v < V; ++v) tr.append(h("td", {}, ui.fmt(D.values[ui.metric()][v][u])));
      tr.append(h("td", {}, ui.fmtDiff(diffOf(u))));
      const links = h("td", { class: "l" });
      for (let v = 0; v < V; ++v) {
        if (v) links.append(" ");
        links.append(h("a", { href: ui.runLink(v, u), title: "the run's folder beside the page" }, D.study.variants[v].name));
      }
      tr.append(links);
      return tr;
    }
    function render() {
      const [a, b] = ui.pair(), an = D.study.variants[a].name, bn = D.study.variants[b].name, keepSel = state.pairOnly;
      pairOnly.replaceChildren(...[["all", "any"], ["a", an + " better"], ["b", bn + " better"], ["tie", "tied"]].map(([v, l]) => h("option", { value: v }, l)));
      pairOnly.value = keepSel;
      const rows = [];
      for (let u = 0; u < U; ++u) if (keep(u)) rows.push(u);
      rows.sort(compare);
      const pages = Math.max(1, Math.ceil(rows.length / PAGE));
      state.page = Math.min(state.page, pages - 1);
      const shown = rows.slice(state.page * PAGE, (state.page + 1) * PAGE);
      table.replaceChildren(header(), h("tbody", {}, ...shown.map(row)));
      info.textContent = rows.length + " of " + U + " units";
      const prev = h("button", { onclick: () => { state.page--; render(); } }, "‹ previous");
      const next = h("button", { onclick: () => { state.page++; render(); } }, "next ›");
      prev.disabled = state.page === 0;
      next.disabled = state.page >= pages - 1;
      pager.replaceChildren(prev, h("span", {}, "page " + (state.page + 1) + " of " + pages), next);
    }
    render();
    return { element: root, render: render };
  }
  return { create: create, h: h };
})();

// ClearRig dashboard: vanilla JS, no build step, no external resources. Reads /api/v1 only.
'use strict';

const API = '/api/v1';
const SVGNS = 'http://www.w3.org/2000/svg';
const state = { campaign: null, offset: 0, pageSize: 50, timer: null, lastProgress: null,
                pending: 0 };

// ---------- small helpers ----------
function el(tag, attrs, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (k === 'class') e.className = v;
    else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else e.setAttribute(k, v);
  }
  for (const c of children) if (c != null) e.append(c instanceof Node ? c : String(c));
  return e;
}
function svgEl(tag, attrs, parent) {
  const e = document.createElementNS(SVGNS, tag);
  for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
  if (parent) parent.appendChild(e);
  return e;
}
function fmt(v, digits = 4) {
  if (v === null || v === undefined) return '–';
  if (typeof v !== 'number') return String(v);
  if (v !== 0 && (Math.abs(v) < 1e-3 || Math.abs(v) >= 1e5)) return v.toExponential(2);
  return String(Number(v.toPrecision(digits)));
}
async function getJson(path) {
  state.pending++;
  try {
    const r = await fetch(API + path, { headers: { Accept: 'application/json' } });
    const body = await r.json();
    if (!r.ok) throw new Error((body.error && body.error.message) || r.statusText);
    return body;
  } finally {
    state.pending--;
    if (state.pending === 0) document.body.dataset.ready = '1';
  }
}
const tooltip = document.getElementById('tooltip');
function showTip(ev, text) {
  tooltip.textContent = text;
  tooltip.hidden = false;
  tooltip.style.left = (ev.clientX + 14) + 'px';
  tooltip.style.top = (ev.clientY + 10) + 'px';
}
function hideTip() { tooltip.hidden = true; }
const COLORS = ['#2d5fa8', '#d0342c', '#2e9d4f', '#8e44ad', '#e67e22', '#16a085', '#7f8c8d'];

// ---------- plotting ----------
// A 2-D plot frame: linear or log10 axes, ticks and labels; returns data -> pixel mappers.
function frame(svg, w, h, xr, yr, opts) {
  const m = { l: 56, r: 12, t: 10, b: 36 };
  const logx = !!opts.logx, logy = !!opts.logy;
  const tx = v => (logx ? Math.log10(v) : v), ty = v => (logy ? Math.log10(v) : v);
  let [x0, x1] = [tx(xr[0]), tx(xr[1])], [y0, y1] = [ty(yr[0]), ty(yr[1])];
  if (!(x1 > x0)) { x0 -= 0.5; x1 += 0.5; }
  if (!(y1 > y0)) { y0 -= 0.5; y1 += 0.5; }
  const X = v => m.l + (tx(v) - x0) / (x1 - x0) * (w - m.l - m.r);
  const Y = v => h - m.b - (ty(v) - y0) / (y1 - y0) * (h - m.t - m.b);
  svg.setAttribute('viewBox', `0 0 ${w} ${h}`);
  svg.setAttribute('width', w);
  svg.setAttribute('height', h);
  const ticks = (a, b, log) => {
    if (log) {
      const out = [];
      for (let e = Math.ceil(a); e <= Math.floor(b); e++) out.push(Math.pow(10, e));
      return out.length ? out : [Math.pow(10, a), Math.pow(10, b)];
    }
    const step = Math.pow(10, Math.floor(Math.log10((b - a) / 5)));
    const s = [1, 2, 5, 10].map(k => k * step).find(k => (b - a) / k <= 6);
    const out = [];
    for (let v = Math.ceil(a / s) * s; v <= b + 1e-12 * Math.abs(b); v += s) out.push(v);
    return out;
  };
  for (const v of ticks(x0, x1, logx)) {
    svgEl('line', { class: 'grid', x1: X(v), x2: X(v), y1: m.t, y2: h - m.b }, svg);
    svgEl('text', { x: X(v), y: h - m.b + 14, 'text-anchor': 'middle' }, svg).textContent = fmt(v, 3);
  }
  for (const v of ticks(y0, y1, logy)) {
    svgEl('line', { class: 'grid', x1: m.l, x2: w - m.r, y1: Y(v), y2: Y(v) }, svg);
    svgEl('text', { x: m.l - 4, y: Y(v) + 4, 'text-anchor': 'end' }, svg).textContent = fmt(v, 3);
  }
  svgEl('rect', { class: 'axis', x: m.l, y: m.t, width: w - m.l - m.r, height: h - m.t - m.b }, svg);
  svgEl('text', { x: (m.l + w - m.r) / 2, y: h - 4, 'text-anchor': 'middle' }, svg).textContent =
      opts.xlabel || '';
  const yl = svgEl('text', { x: 12, y: (m.t + h - m.b) / 2, 'text-anchor': 'middle',
                             transform: `rotate(-90 12 ${(m.t + h - m.b) / 2})` }, svg);
  yl.textContent = opts.ylabel || '';
  return { X, Y };
}
function polyline(svg, pts, X, Y, attrs) {
  const d = pts.filter(p => Number.isFinite(p[0]) && Number.isFinite(p[1]))
      .map((p, i) => (i ? 'L' : 'M') + X(p[0]).toFixed(2) + ',' + Y(p[1]).toFixed(2)).join('');
  if (d) svgEl('path', Object.assign({ d, class: 'curve' }, attrs), svg);
}
function extent(values, log) {
  const v = values.filter(x => Number.isFinite(x) && (!log || x > 0));
  if (!v.length) return log ? [0.1, 10] : [0, 1];
  return [Math.min(...v), Math.max(...v)];
}

// ---------- campaign list ----------
async function loadCampaigns() {
  const list = document.getElementById('campaign-list');
  try {
    const page = await getJson(`/campaigns?limit=${state.pageSize}&offset=${state.offset}`);
    list.replaceChildren();
    for (const c of page.items) {
      const frac = c.progress && c.progress.fraction != null ? c.progress.fraction : 0;
      const bar = el('div');
      bar.style.width = Math.round(100 * Math.min(1, frac)) + '%';
      const li = el('li', { 'data-id': c.id, onclick: () => selectCampaign(c.id) },
                    el('strong', {}, `#${c.id} ${c.name}`), ' ',
                    el('span', { class: 'status ' + c.status }, c.status),
                    el('div', { class: 'muted' }, `${c.stage_count} stages · ${c.created_utc}`),
                    el('div', { class: 'progress' }, bar));
      if (state.campaign === c.id) li.classList.add('selected');
      list.append(li);
    }
    const pager = document.getElementById('campaign-pager');
    pager.replaceChildren();
    if (state.offset > 0)
      pager.append(el('button', { onclick: () => { state.offset -= state.pageSize; loadCampaigns(); } }, '‹ newer'));
    if (state.offset + page.items.length < page.total)
      pager.append(el('button', { onclick: () => { state.offset += state.pageSize; loadCampaigns(); } }, 'older ›'));
    if (!page.items.length) list.append(el('li', { class: 'muted' }, 'no campaigns stored yet'));
    const fromHash = Number((location.hash.match(/campaign=(\d+)/) || [])[1]);
    if (state.campaign === null && (fromHash || page.items.length))
      selectCampaign(fromHash || page.items[0].id);
  } catch (e) {
    list.replaceChildren(el('li', { class: 'error' }, 'cannot list campaigns: ' + e.message));
  }
}

async function selectCampaign(id) {
  state.campaign = id;
  state.lastProgress = null;
  history.replaceState(null, '', '#campaign=' + id);
  for (const li of document.querySelectorAll('#campaign-list li'))
    li.classList.toggle('selected', Number(li.dataset.id) === id);
  await renderCampaign(true);
}

// ---------- one campaign ----------
async function renderCampaign(force) {
  const id = state.campaign;
  const main = document.getElementById('detail');
  let c;
  try {
    c = await getJson(`/campaigns/${id}`);
  } catch (e) {
    main.replaceChildren(el('p', { class: 'error' }, `campaign ${id}: ${e.message}`));
    return;
  }
  if (id !== state.campaign) return;
  const progress = JSON.stringify([c.status, c.progress, c.stages.map(s => [s.status, s.counts])]);
  if (!force && progress === state.lastProgress) return;
  state.lastProgress = progress;
  const p = c.progress || {};
  main.replaceChildren(
      el('div', { class: 'card' },
         el('h3', {}, `Campaign #${c.id} ${c.name} `, el('span', { class: 'status ' + c.status }, c.status)),
         el('div', { class: 'muted' },
            `seed ${c.seed} · created ${c.created_utc}` + (c.finished_utc ? ` · finished ${c.finished_utc}` : '') +
            ` · progress ${p.done || 0}/${p.total || '?'}` + (c.source_path ? ` · ${c.source_path}` : ''))));
  for (const s of c.stages) main.append(stageCard(c, s));
  clearTimeout(state.timer);
  if (c.status === 'running') state.timer = setTimeout(() => renderCampaign(false), 3000);
}

function stageCard(c, s) {
  const n = s.counts || {};
  const card = el('section', { class: 'card stage', 'data-stage': s.id, 'data-method': s.method },
      el('h3', {}, `${s.index + 1}. ${s.name} `, el('span', { class: 'muted' }, s.method), ' ',
         el('span', { class: 'status ' + s.status }, s.status)),
      el('div', { class: 'muted' },
         `${s.evaluation_count} evaluations · parameters ${s.parameters.map(p => p.name).join(', ') || '–'}` +
         ` · criteria ${s.criteria.join(', ') || '–'}`));
  if (s.summary && Object.keys(s.summary).length)
    card.append(el('pre', { class: 'summary' }, JSON.stringify(s.summary, null, 1)));
  const base = `/campaigns/${c.id}/methods/${s.id}`;
  const row = el('div', { class: 'row' });
  card.append(row);
  if (s.parameters.length >= 2 && ((n.boxes || 0) > 0 || (n.samples || 0) > 0) && s.method !== 'hil')
    row.append(mapPanel(base, s));
  if ((n.probabilities || 0) > 0) row.append(asyncPanel(() => getJson(base + '/probabilities'), probPanel));
  if ((n.mu_points || 0) > 0) row.append(asyncPanel(() => getJson(base + '/mu'), muPanel));
  if ((n.failing_samples || 0) > 0)
    row.append(asyncPanel(() => getJson(base + '/samples?verdict=fail&limit=10'), samplesPanel));
  if ((n.hil_runs || 0) > 0) row.append(asyncPanel(() => getJson(base + '/hil-runs?limit=100'), hilPanel));
  return card;
}

function asyncPanel(load, render) {
  const div = el('div', { class: 'panel' }, el('span', { class: 'muted' }, 'loading…'));
  load().then(d => div.replaceChildren(render(d))).catch(e =>
      div.replaceChildren(el('span', { class: 'error' }, e.message)));
  return div;
}

// ---------- clearance map ----------
function mapPanel(base, s) {
  const names = s.parameters.map(p => p.name);
  const pick = (axis, sel) => el('select', { class: 'axis-' + axis }, ...names.map(nm => {
    const o = el('option', { value: nm }, nm);
    if (nm === sel) o.selected = true;
    return o;
  }));
  const xs = pick('x', names[0]), ys = pick('y', names[1]);
  const holder = el('div');
  // Slice values of the other parameters (nominal by default), sent as at=NAME:VALUE.
  const slice = el('span', { class: 'controls' });
  const atInputs = {};
  for (const p of s.parameters) {
    const step = Number.isFinite(p.hi - p.lo) && p.hi > p.lo ? String((p.hi - p.lo) / 20) : 'any';
    atInputs[p.name] = el('input', { type: 'number', size: 6, step, value: p.nominal ?? '',
                                     min: p.lo ?? '', max: p.hi ?? '', 'data-param': p.name });
  }
  const draw = () => {
    if (xs.value === ys.value) { holder.replaceChildren(el('span', { class: 'error' }, 'choose two parameters')); return; }
    slice.replaceChildren();
    let q = `x=${encodeURIComponent(xs.value)}&y=${encodeURIComponent(ys.value)}`;
    for (const [name, input] of Object.entries(atInputs)) {
      if (name === xs.value || name === ys.value) continue;
      slice.append(el('label', {}, name), input);
      if (input.value !== '' && Number.isFinite(Number(input.value)))
        q += `&at=${encodeURIComponent(name + ':' + Number(input.value))}`;
    }
    getJson(`${base}/map?${q}`)
        .then(m => holder.replaceChildren(drawMap(m, s)))
        .catch(e => holder.replaceChildren(el('span', { class: 'error' }, e.message)));
  };
  xs.addEventListener('change', draw);
  ys.addEventListener('change', draw);
  for (const input of Object.values(atInputs)) input.addEventListener('change', draw);
  draw();
  return el('div', { class: 'panel' },
      el('div', { class: 'controls' }, el('label', {}, 'x'), xs, el('label', {}, 'y'), ys, slice),
      holder);
}

function drawMap(m, s) {
  const items = m.items || [];
  // Axis range: the stage's parameter range joined with every drawn box (grid cells reach
  // halfway past the outer grid values).
  const range = (axis, key, valueKey) => extent([axis.lo, axis.hi].concat(
      items.flatMap(b => b[key] || [b[valueKey]])));
  const xr = range(m.x, 'x', 'x_value'), yr = range(m.y, 'y', 'y_value');
  const svg = svgEl('svg', { class: 'plot map', 'data-stage': s.id, 'data-kind': m.kind });
  const { X, Y } = frame(svg, 460, 380, xr, yr, { xlabel: m.x.name, ylabel: m.y.name });
  const g = svgEl('g', {}, svg);
  let drawn = 0;
  for (const b of items) {
    let shape;
    if (b.x && b.y) {
      const x0 = X(b.x[0]), x1 = X(b.x[1]), y0 = Y(b.y[1]), y1 = Y(b.y[0]);
      shape = svgEl('rect', { class: 'box ' + b.label, x: x0, y: y0,
                              width: Math.max(0.5, x1 - x0), height: Math.max(0.5, y1 - y0) }, g);
    } else {
      shape = svgEl('circle', { class: 'pt ' + b.label, cx: X(b.x_value), cy: Y(b.y_value), r: 3 }, g);
    }
    shape.dataset.i = drawn++;
  }
  svg.setAttribute('data-box-count', drawn);
  svg.setAttribute('data-total', m.total);
  g.addEventListener('mousemove', ev => {
    const b = items[Number(ev.target.dataset.i)];
    if (!b) return hideTip();
    const lines = [`#${b.index} ${b.label}`];
    if (b.x) lines.push(`${m.x.name} ∈ [${fmt(b.x[0])}, ${fmt(b.x[1])}]`, `${m.y.name} ∈ [${fmt(b.y[0])}, ${fmt(b.y[1])}]`);
    else lines.push(`${m.x.name} = ${fmt(b.x_value)}`, `${m.y.name} = ${fmt(b.y_value)}`);
    lines.push(`margin ${fmt(b.margin)}`);
    if (b.depth != null) lines.push(`depth ${b.depth}, fit error ${fmt(b.fit_error)}`);
    showTip(ev, lines.join('\n'));
  });
  g.addEventListener('mouseleave', hideTip);
  const counts = m.counts || {};
  const at = Object.entries(m.at || {}).map(([k, v]) => `${k}=${fmt(v)}`).join(', ');
  return el('div', {},
      svg,
      el('div', { class: 'legend' },
         ...['cleared', 'not_cleared', 'undetermined'].filter(k => k in counts).map(k =>
             el('span', {}, el('span', { class: 'swatch ' + k }), `${k.replace('_', ' ')} ${counts[k]}`))),
      el('div', { class: 'muted' }, `${m.kind}: ${drawn} of ${m.total} drawn` + (at ? ` · slice ${at}` : '')));
}

// ---------- probabilities ----------
function probPanel(p) {
  const curves = p.curves || [];
  const pts = curves.flatMap(c => c.points);
  const svg = svgEl('svg', { class: 'plot prob', 'data-curve-count': curves.length });
  const xr = extent(pts.map(q => q.rho));
  const yr = extent(pts.flatMap(q => [q.ci_lo, q.ci_hi, q.p_hat]));
  yr[0] = Math.max(0, yr[0] - 0.02); yr[1] = Math.min(1, yr[1] + 0.02);
  const { X, Y } = frame(svg, 420, 300, xr, yr, { xlabel: 'ρ (range amplification)', ylabel: 'P(pass)' });
  const legend = el('div', { class: 'legend' });
  curves.forEach((c, k) => {
    const color = COLORS[k % COLORS.length];
    const band = c.points.filter(q => Number.isFinite(q.ci_lo) && Number.isFinite(q.ci_hi));
    if (band.length) {
      const d = band.map((q, i) => (i ? 'L' : 'M') + X(q.rho) + ',' + Y(q.ci_hi)).join('') +
                band.slice().reverse().map(q => 'L' + X(q.rho) + ',' + Y(q.ci_lo)).join('') + 'Z';
      svgEl('path', { d, class: 'band', fill: color }, svg);
    }
    polyline(svg, c.points.map(q => [q.rho, q.p_hat]), X, Y, { stroke: color });
    for (const q of c.points) {
      const dot = svgEl('circle', { cx: X(q.rho), cy: Y(q.p_hat), r: 3, fill: color }, svg);
      dot.addEventListener('mousemove', ev => showTip(ev,
          `${c.criterion}${c.candidate ? ' / ' + c.candidate : ''}\nρ = ${fmt(q.rho)}\n` +
          `p̂ = ${fmt(q.p_hat)} (${q.passes}/${q.n})\nCI [${fmt(q.ci_lo)}, ${fmt(q.ci_hi)}]`));
      dot.addEventListener('mouseleave', hideTip);
    }
    legend.append(el('span', {}, el('span', { class: 'swatch', 'data-color': color }),
                     `${c.criterion}${c.candidate ? ' / ' + c.candidate : ''}`));
  });
  for (const sw of legend.querySelectorAll('.swatch')) sw.style.background = sw.dataset.color;
  return el('div', {}, el('strong', {}, 'Probability degradation'), el('br'), svg, legend);
}

// ---------- mu ----------
function muPanel(mu) {
  const out = el('div', {}, el('strong', {}, 'μ and worst-case sensitivity vs 1/|W_S|'));
  for (const dp of mu.design_points || []) {
    const names = Object.keys(dp.curves);
    const all = names.flatMap(n => dp.curves[n].frequency_rad_s);
    const mags = names.flatMap(n => dp.curves[n].upper.concat(dp.curves[n].lower));
    const svg = svgEl('svg', { class: 'plot mu', 'data-curve-count': names.length });
    const { X, Y } = frame(svg, 420, 300, extent(all, true), extent(mags, true),
                           { logx: true, logy: true, xlabel: 'ω (rad/s)', ylabel: 'magnitude' });
    const legend = el('div', { class: 'legend' });
    names.forEach((n, k) => {
      const c = dp.curves[n], color = COLORS[k % COLORS.length];
      const dash = n === 'inv_ws' ? { 'stroke-dasharray': '6 3' } : {};
      polyline(svg, c.frequency_rad_s.map((w, i) => [w, c.upper[i]]), X, Y, Object.assign({ stroke: color }, dash));
      if (c.lower.some(v => v !== null))
        polyline(svg, c.frequency_rad_s.map((w, i) => [w, c.lower[i]]), X, Y,
                 { stroke: color, 'stroke-dasharray': '2 2', 'stroke-width': 1 });
      const pk = dp.peaks && dp.peaks[n];
      legend.append(el('span', {}, el('span', { class: 'swatch', 'data-color': color }),
                       n + (pk ? ` (peak ${fmt(pk.upper)} @ ${fmt(pk.frequency_rad_s)} rad/s)` : '')));
    });
    for (const sw of legend.querySelectorAll('.swatch')) sw.style.background = sw.dataset.color;
    out.append(el('div', { class: 'muted' }, dp.name), svg, legend);
  }
  return out;
}

// ---------- failing samples ----------
function samplesPanel(s) {
  const items = s.items || [];
  const params = items.length ? Object.keys(items[0].params) : [];
  const table = el('table', {},
      el('tr', {}, el('th', {}, '#'), ...params.map(p => el('th', {}, p)), el('th', {}, 'min margin'),
         el('th', {}, 'failed criteria')));
  for (const it of items)
    table.append(el('tr', {}, el('td', {}, it.index), ...params.map(p => el('td', {}, fmt(it.params[p]))),
                    el('td', {}, fmt(it.min_margin)),
                    el('td', {}, it.verdicts.filter(v => !v.pass).map(v => v.criterion).join(', '))));
  return el('div', {}, el('strong', {}, `Worst failing samples (${items.length} of ${s.total})`), table);
}

// ---------- HIL runs ----------
function hilPanel(list) {
  const trace = el('div');
  // The station column only when a station is named (runs stored before stations have none).
  const stations = list.items.some(r => r.station);
  const table = el('table', {},
      el('tr', {}, el('th', {}, 'point'), el('th', {}, 'rig'), el('th', {}, 'margin'), el('th', {}, 'model'),
         el('th', {}, 'agree'), ...(stations ? [el('th', {}, 'station')] : [])));
  const open = (run, tr) => {
    for (const r of table.querySelectorAll('tr')) r.classList.remove('selected');
    tr.classList.add('selected');
    getJson(`/hil-runs/${run.id}`).then(d => trace.replaceChildren(tracePlot(d)))
        .catch(e => trace.replaceChildren(el('span', { class: 'error' }, e.message)));
  };
  let first = null;
  for (const run of list.items) {
    const tr = el('tr', { class: 'clickable', 'data-run': run.id },
        el('td', {}, run.point_label || '#' + run.point_index), el('td', {}, run.verdict),
        el('td', {}, fmt(run.margin)), el('td', {}, run.model.pass ? 'pass' : 'fail'),
        el('td', {}, run.agreement === null ? '–' : run.agreement ? 'yes' : 'NO'),
        ...(stations ? [el('td', { class: 'station' }, run.station || '–')] : []));
    tr.addEventListener('click', () => open(run, tr));
    table.append(tr);
    if (!first) first = () => open(run, tr);
  }
  if (first) first();
  return el('div', {}, el('strong', {}, `HIL runs (${list.items.length} of ${list.total})`), table, trace);
}

// One plot per unit (the channel name's suffix: _rad, _rad_s, _pct, ...), so attitudes in rad are
// not flattened by actuator commands in %.
function tracePlot(run) {
  const t = run.trace || {};
  const chans = t.channels || [];
  const unitOf = c => (c.match(/_(rad_s|rad|pct|deg|m_s|m|s)$/) || [null, 'value'])[1];
  const units = [...new Set(chans.map(unitOf))];
  const svg = svgEl('svg', { class: 'plot trace', 'data-run': run.id, 'data-channel-count': chans.length });
  const plots = [svg];
  const legend = el('div', { class: 'legend' });
  let k = 0;
  units.forEach((u, j) => {
    const group = chans.filter(c => unitOf(c) === u);
    const target = j === 0 ? svg : svgEl('svg', { class: 'plot trace-unit', 'data-unit': u });
    if (j > 0) plots.push(target);
    const { X, Y } = frame(target, 460, 200, extent(t.time_s || []), extent(group.flatMap(c => t.values[c])),
                           { xlabel: 'rig time (s)', ylabel: u });
    for (const c of group) {
      const color = COLORS[k++ % COLORS.length];
      polyline(target, t.time_s.map((x, i) => [x, t.values[c][i]]), X, Y, { stroke: color });
      legend.append(el('span', {}, el('span', { class: 'swatch', 'data-color': color }), c));
    }
  });
  for (const sw of legend.querySelectorAll('.swatch')) sw.style.background = sw.dataset.color;
  return el('div', {}, el('div', { class: 'muted' },
      `run ${run.id}: ${run.point_label} · rig ${run.verdict}` + (run.station ? ` on station ${run.station}` : '') +
      (run.fault ? ` (${run.fault})` : '')), ...plots, legend);
}

// ---------- start ----------
getJson('/health').then(h => {
  document.getElementById('health').textContent = `server ${h.version} · ${h.campaigns} campaigns`;
}).catch(e => { document.getElementById('health').textContent = 'server unreachable: ' + e.message; });
loadCampaigns();
setInterval(loadCampaigns, 10000);

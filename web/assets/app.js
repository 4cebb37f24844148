// ClearRig dashboard: vanilla JS, no build step, no external resources. Reads /api/v1 only.
// Tables and figures are the server's views (web/report.h, the same code as `clearance report`);
// this file only navigates, holds the controls and inserts the fragments.
'use strict';

const API = '/api/v1';
const state = { campaign: null, offset: 0, pageSize: 50, timer: null, lastProgress: null,
                pending: 0 };

// ---------- small helpers ----------
// Every request answered: the page is drawn (data-ready, read by the page test and the bench).
function settled() { document.body.dataset.ready = '1'; }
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
async function getJson(path) {
  state.pending++;
  document.body.dataset.ready = '0';
  try {
    const r = await fetch(API + path, { headers: { Accept: 'application/json' } });
    const body = await r.json();
    if (!r.ok) throw new Error((body.error && body.error.message) || r.statusText);
    return body;
  } finally {
    state.pending--;
    if (state.pending === 0) settled();
  }
}
// A view (HTML fragment) of the API; the error body of a failed request is JSON.
async function getView(path) {
  state.pending++;
  document.body.dataset.ready = '0';
  try {
    const r = await fetch(API + path, { headers: { Accept: 'text/html' } });
    const text = await r.text();
    if (!r.ok) {
      let msg = r.statusText;
      try { msg = JSON.parse(text).error.message; } catch (e) { /* not JSON */ }
      throw new Error(msg);
    }
    return text;
  } finally {
    state.pending--;
    if (state.pending === 0) settled();
  }
}
// Fills `holder` with the view at `path` (or the error), then calls `after(holder)`.
// Only the latest request for a holder fills it: a slow older answer is dropped.
function loadView(holder, path, after) {
  const seq = (holder.viewSeq = (holder.viewSeq || 0) + 1);
  holder.classList.add('loading');
  return getView(path).then(html => {
    if (seq !== holder.viewSeq) return;
    holder.innerHTML = html;
    holder.classList.remove('loading');
    if (after) after(holder);
  }).catch(e => {
    if (seq !== holder.viewSeq) return;
    holder.replaceChildren(el('span', { class: 'error' }, e.message));
    holder.classList.remove('loading');
  });
}

// ---------- campaign list ----------
async function loadCampaigns() {
  const list = document.getElementById('campaign-list');
  try {
    const page = await getJson(`/campaigns?limit=${state.pageSize}&offset=${state.offset}`);
    state.campaigns = page.items;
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
// Redrawn when its progress changes (checked every 3 s while it runs): the header and verdict
// view, and the cards of the stages that changed.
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
  const frac = p.total ? Math.min(1, (p.done || 0) / p.total) : 0;
  const bar = el('div');
  bar.style.width = Math.round(100 * frac) + '%';
  const verdict = el('div', { class: 'campaign-view' }, el('span', { class: 'muted' }, 'loading…'));
  main.replaceChildren(
      el('div', { class: 'card', id: 'campaign-card' },
         el('h3', {}, `Campaign #${c.id} ${c.name} `, el('span', { class: 'status ' + c.status }, c.status)),
         c.status === 'running'
             ? el('div', { class: 'live' }, el('div', { class: 'progress' }, bar),
                  el('span', { class: 'muted' }, `running: ${p.done || 0} of ${p.total || '?'} evaluations`))
             : null,
         verdict, comparePanel(c)));
  loadView(verdict, `/campaigns/${c.id}/view`);
  // A stage whose status and counts did not change keeps its card (and the reader's axes,
  // criterion, slice and open panel); the others are drawn afresh.
  const kept = state.cards && state.cards.campaign === c.id ? state.cards.byStage : {};
  const byStage = {};
  for (const s of c.stages) {
    const key = JSON.stringify([s.status, s.counts, s.evaluation_count]);
    const card = kept[s.id] && kept[s.id].key === key ? kept[s.id].card : stageCard(c, s);
    byStage[s.id] = { key, card };
    main.append(card);
  }
  state.cards = { campaign: c.id, byStage };
  clearTimeout(state.timer);
  if (c.status === 'running') state.timer = setTimeout(() => renderCampaign(false), 3000);
}

// Compare this campaign (candidate) with another of the database (baseline): /compare/view.
function comparePanel(c) {
  const others = (state.campaigns || []).filter(o => o.id !== c.id);
  if (!others.length) return null;
  const pick = el('select', { class: 'compare-base' },
                  ...others.map(o => el('option', { value: o.id }, `#${o.id} ${o.name}`)));
  const out = el('div', { class: 'compare-out' });
  const go = el('button', { onclick: () => loadView(out, `/compare/view?base=${pick.value}&cand=${c.id}`) }, 'compare');
  return el('details', { class: 'compare-panel' }, el('summary', {}, 'Compare with a baseline campaign'),
            el('div', { class: 'controls' }, el('label', {}, 'baseline'), pick, go), out);
}

function stageCard(c, s) {
  const card = el('section', { class: 'card stage', 'data-stage': s.id, 'data-method': s.method },
      el('h3', {}, `${s.index + 1}. ${s.name} `, el('span', { class: 'muted' }, s.method), ' ',
         el('span', { class: 'status ' + s.status }, s.status)),
      el('div', { class: 'muted' },
         `stage ${s.id} · ${s.evaluation_count} evaluations · parameters ${s.parameters.map(p => p.name).join(', ') || '–'}` +
         ` · criteria ${s.criteria.join(', ') || '–'}`));
  const view = el('div', { class: 'stage-view' }, el('span', { class: 'muted' }, 'loading…'));
  const extra = el('div', { class: 'stage-extra' });
  const base = `/campaigns/${c.id}/methods/${s.id}`;
  const n = s.counts || {};
  const mapped = s.parameters.length >= 2 && s.method !== 'hil' && s.method !== 'mu' &&
                 ((n.boxes || 0) > 0 || (n.samples || 0) > 0);
  const controls = el('div', { class: 'controls' });
  let query = () => '';
  if (mapped) {
    const names = s.parameters.map(p => p.name);
    const pick = (axis, sel) => el('select', { class: 'axis-' + axis }, ...names.map(nm => {
      const o = el('option', { value: nm }, nm);
      if (nm === sel) o.selected = true;
      return o;
    }));
    // The stage's own axes (its `axes` setting) when it names two of its parameters, as the report.
    const axes = s.settings && Array.isArray(s.settings.axes) ? s.settings.axes : [];
    const own = axes.length >= 2 && axes[0] !== axes[1] && names.includes(axes[0]) && names.includes(axes[1]);
    const xs = pick('x', own ? axes[0] : names[0]), ys = pick('y', own ? axes[1] : names[1]);
    const crit = el('select', { class: 'criterion' }, el('option', { value: '' }, 'all criteria'),
                    ...s.criteria.map(k => el('option', { value: k }, k)));
    const atInputs = {};
    for (const p of s.parameters) {
      const step = Number.isFinite(p.hi - p.lo) && p.hi > p.lo ? String((p.hi - p.lo) / 20) : 'any';
      atInputs[p.name] = el('input', { type: 'number', size: 6, step, value: p.nominal ?? '',
                                       min: p.lo ?? '', max: p.hi ?? '', 'data-param': p.name });
    }
    const slice = el('span', { class: 'controls' });
    query = () => {
      slice.replaceChildren();
      let q = `?x=${encodeURIComponent(xs.value)}&y=${encodeURIComponent(ys.value)}`;
      if (crit.value) q += `&criterion=${encodeURIComponent(crit.value)}`;
      for (const [name, input] of Object.entries(atInputs)) {
        if (name === xs.value || name === ys.value) continue;
        slice.append(el('label', {}, name), input);
        if (input.value !== '' && Number.isFinite(Number(input.value)))
          q += `&at=${encodeURIComponent(name + ':' + Number(input.value))}`;
      }
      return q;
    };
    const redraw = () => {
      if (xs.value === ys.value) { view.replaceChildren(el('span', { class: 'error' }, 'choose two parameters')); return; }
      loadView(view, base + '/view' + query(), after);
    };
    for (const e of [xs, ys, crit, ...Object.values(atInputs)]) e.addEventListener('change', redraw);
    controls.append(el('label', {}, 'x'), xs, el('label', {}, 'y'), ys, el('label', {}, 'criterion'), crit, slice);
  }
  // Click-through: a mu design point opens its curves, a HIL point its traces.
  const wire = holder => {
    for (const a of holder.querySelectorAll('a.mu-point'))
      a.addEventListener('click', ev => {
        ev.preventDefault();
        loadView(extra, `${base}/mu-view?design_point=${encodeURIComponent(a.dataset.designPoint)}`);
      });
    const runs = holder.querySelectorAll('a.hil-run');
    for (const a of runs)
      a.addEventListener('click', ev => {
        ev.preventDefault();
        for (const r of holder.querySelectorAll('tr.selected')) r.classList.remove('selected');
        a.closest('tr').classList.add('selected');
        loadView(extra, `/hil-runs/${a.dataset.run}/view`);
      });
    // The worst run (lowest rig margin) opens first; a mu design point only when the view has
    // no curves inline already.
    let worst = null;
    for (const a of runs)
      if (!worst || Number(a.dataset.margin) < Number(worst.dataset.margin)) worst = a;
    if (worst) worst.click();
    const first = holder.querySelector('a.mu-point');
    if (first && !holder.querySelector('svg.mu')) first.click();
  };
  // After drawing: how far below the stage title the first map starts (px), for the layout test.
  const measure = holder => {
    const map = holder.querySelector('svg.map');
    if (map) card.dataset.mapOffset = String(Math.round(map.getBoundingClientRect().top -
                                                        card.querySelector('h3').getBoundingClientRect().top));
  };
  const after = holder => { wire(holder); measure(holder); };
  card.append(controls, view, extra);
  loadView(view, base + '/view' + query(), after);
  return card;
}

// ---------- start ----------
getJson('/health').then(h => {
  document.getElementById('health').textContent = `server ${h.version} · ${h.campaigns} campaigns`;
}).catch(e => { document.getElementById('health').textContent = 'server unreachable: ' + e.message; });
loadCampaigns();
setInterval(loadCampaigns, 10000);

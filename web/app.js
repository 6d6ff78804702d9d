// The Corniche viewer page: one WebSocket, one dispatch function per direction (handle() for
// what arrives, send() for what leaves), nothing evaluated. Protocol: server/http/PROTOCOL.md.
'use strict';

const PROTOCOL = 1;
const $ = (id) => document.getElementById(id);

// Counters the browser test reads.
const stats = { frames: 0, states: 0, plans: 0, replies: 0, errors: 0, lastReply: null };
window.corniche = { stats };

let ws = null;
let nextId = 1;
let frameUrl = null;
let lastState = null;
let reconnectDelay = 500;

const charts = {
  com: ['x', 'y', 'z'].map((axis, i) => new StripChart($(`plot-com-${axis}`), {
    label: `CoM ${axis} (m)`,
    series: [
      { name: 'measured', color: '#d0342c' },
      { name: 'plan', color: '#1f5fd6', dash: [5, 4] },
    ],
    index: i,
  })),
  forces: new StripChart($('plot-forces'), { label: 'normal force (N)', series: [] }),
  ldot: new StripChart($('plot-ldot'), {
    label: 'L̇z (N m)',
    series: [
      { name: 'whole body', color: '#d0342c', width: 1 },
      { name: 'preview', color: '#777', width: 3 },
    ],
  }),
};
const forceColors = ['#2e7d32', '#1565c0', '#ef6c00', '#6a1b9a', '#00838f', '#ad1457'];
const forceIndex = new Map();  // robot surface -> series index

function send(msg) {
  if (ws && ws.readyState === WebSocket.OPEN) { ws.send(JSON.stringify(msg)); return true; }
  showReply(false, 'not connected');
  return false;
}

function command(kind, fields = {}) {
  const id = nextId++;
  send({ type: 'command', id, kind, ...fields });
  $('reply').textContent = `${kind}: sent…`;
  $('reply').className = 'reply';
  return id;
}

function showReply(accepted, text) {
  const el = $('reply');
  el.textContent = text;
  el.className = 'reply ' + (accepted ? 'accepted' : 'rejected');
}

function setConnection(ok, text) {
  const el = $('connection');
  el.textContent = text;
  el.className = 'status ' + (ok ? 'connected' : 'disconnected');
}

// ---- incoming ------------------------------------------------------------------------------

function handle(msg) {
  switch (msg.type) {
    case 'hello': return onHello(msg);
    case 'state': return onState(msg);
    case 'plan': return onPlan(msg);
    case 'stances': return onStances(msg);
    case 'reply': return onReply(msg);
    case 'error': return onError(msg);
    case 'event': return onEvent(msg);
    case 'pong': return;
    default:
      console.warn('unknown message type', msg.type);
      stats.errors++;
  }
}

function onFrame(buffer) {
  const view = new DataView(buffer);
  const magic = String.fromCharCode(...new Uint8Array(buffer, 0, 4));
  if (magic !== 'CJPG') { stats.errors++; return; }
  const headerLength = view.getUint32(4, true);
  const seq = Number(view.getBigUint64(8, true));
  const captureMs = view.getFloat64(16, true);
  const step = Number(view.getBigUint64(24, true));
  const blob = new Blob([new Uint8Array(buffer, headerLength)], { type: 'image/jpeg' });
  const url = URL.createObjectURL(blob);
  const img = $('frame');
  img.onload = () => {
    if (frameUrl) URL.revokeObjectURL(frameUrl);
    frameUrl = url;
    stats.frames++;
    stats.lastFrameLatencyMs = Date.now() - captureMs;
    $('frame-info').textContent = `frame ${seq}, step ${step}`;
    send({ type: 'frame_ack', seq });  // the server sends the next frame only after this
  };
  img.onerror = () => { URL.revokeObjectURL(url); stats.errors++; send({ type: 'frame_ack', seq }); };
  img.src = url;
}

function onHello(msg) {
  if (msg.protocol !== PROTOCOL) {
    setConnection(false, `protocol ${msg.protocol} not supported`);
    ws.close();
    return;
  }
  send({ type: 'hello', protocol: PROTOCOL });
  $('instance').textContent = msg.instance || '';
  const sel = $('scene');
  sel.replaceChildren(...(msg.scenes || []).map((s) => new Option(s, s)));
  setConnection(true, 'connected');
}

function onState(s) {
  stats.states++;
  lastState = s;
  const t = s.sim_time;
  charts.com.forEach((c, i) => c.push(t, [s.com[i], s.com_plan ? s.com_plan[i] : null]));
  for (const ct of s.contacts) {
    if (!forceIndex.has(ct.robot_surface)) {
      const i = charts.forces.series.length;
      forceIndex.set(ct.robot_surface, i);
      charts.forces.series.push({ name: ct.robot_surface, color: forceColors[i % forceColors.length], t: [], v: [] });
    }
  }
  const forces = charts.forces.series.map(() => 0);
  for (const ct of s.contacts) forces[forceIndex.get(ct.robot_surface)] = ct.normal_force;
  charts.forces.push(t, forces);
  charts.ldot.push(t, [s.ldot_z.wholebody, s.ldot_z.preview]);
  const flags = [s.paused ? 'paused' : 'running', s.clock, `rtf ${s.realtime_factor.toFixed(2)}`,
    s.phase, s.fallen ? 'FALLEN' : '', s.done ? 'done' : ''].filter(Boolean);
  $('simstatus').textContent = `${s.scene} · t = ${t.toFixed(2)} s · ${flags.join(' · ')}`;
  $('held').textContent = s.held_object ? `holding ${s.held_object}` : '';
  if (!$('object').value && s.objects && s.objects.length) $('object').value = s.objects[0];
  if ($('scene').value === '' && s.scene) $('scene').value = s.scene;
}

function onPlan(p) {
  stats.plans++;
  charts.com.forEach((c, i) => c.overlay('plan ahead', '#8fb0ea', p.t, p.com.map((q) => q[i])));
  charts.ldot.overlay('preview plan', 'rgba(120,120,120,0.45)', p.t, p.ldot_z, []);
}

function onReply(r) {
  stats.replies++;
  stats.lastReply = r;
  if (r.accepted) showReply(true, `command ${r.id} accepted at step ${r.step}${r.message ? ': ' + r.message : ''}`);
  else showReply(false, `command ${r.id} rejected (${r.code}${r.field ? ', ' + r.field : ''}): ${r.message}`);
}

function onError(e) {
  stats.errors++;
  showReply(false, `error ${e.code}: ${e.message}`);
}

function onEvent(e) {
  $('frame-info').title = `${e.kind} ${e.subject || ''} ${e.message || ''}`;
}

function onStances(msg) {
  const body = $('stances').tBodies[0];
  const rows = msg.stances.map((st) => {
    const tr = document.createElement('tr');
    tr.className = st.status;
    const cell = (content) => { const td = document.createElement('td'); td.append(content); tr.append(td); return td; };
    cell(String(st.index));
    cell(st.label || '');
    cell(st.status);
    const editable = st.status === 'future';
    const dur = document.createElement('input');
    dur.type = 'number'; dur.step = '0.1'; dur.min = '0.1';
    dur.value = st.duration ?? ''; dur.placeholder = 'auto'; dur.disabled = !editable;
    dur.addEventListener('change', () => {
      const d = Number(dur.value);
      command('set_timing', { stance_index: st.index, duration: d });
    });
    cell(dur);
    const contacts = document.createElement('div');
    for (const c of st.contacts) {
      const line = document.createElement('div');
      line.append(`${c.robot_surface} on ${c.environment_surface} `);
      const inputs = c.position.map((v) => {
        const inp = document.createElement('input');
        inp.type = 'number'; inp.step = '0.01'; inp.value = v.toFixed(3); inp.disabled = !editable;
        return inp;
      });
      const move = () => command('move_contact', {
        stance_index: st.index, robot_surface: c.robot_surface,
        environment_surface: c.environment_surface,
        pose: { position: inputs.map((i) => Number(i.value)), orientation: c.orientation },
      });
      inputs.forEach((i) => i.addEventListener('change', move));
      line.append(...inputs);
      contacts.append(line);
    }
    cell(contacts);
    const del = document.createElement('button');
    del.textContent = 'delete'; del.disabled = !editable;
    del.addEventListener('click', () => command('delete_stance', { stance_index: st.index }));
    cell(del);
    return tr;
  });
  body.replaceChildren(...rows);
}

// ---- connection ----------------------------------------------------------------------------

function connect() {
  const url = `${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`;
  ws = new WebSocket(url);
  ws.binaryType = 'arraybuffer';
  setConnection(false, 'connecting…');
  ws.onopen = () => { reconnectDelay = 500; };
  ws.onmessage = (ev) => {
    if (ev.data instanceof ArrayBuffer) return onFrame(ev.data);
    let msg;
    try { msg = JSON.parse(ev.data); } catch { stats.errors++; return; }
    handle(msg);
  };
  ws.onclose = () => {
    setConnection(false, `disconnected, retrying in ${(reconnectDelay / 1000).toFixed(1)} s`);
    // A fresh connection gets the whole state again (hello, stances, plan, state).
    Object.values(charts).flat().forEach((c) => c.clear());
    setTimeout(connect, reconnectDelay);
    reconnectDelay = Math.min(reconnectDelay * 2, 5000);
  };
}

// ---- controls ------------------------------------------------------------------------------

$('pause').onclick = () => command('pause');
$('resume').onclick = () => command('resume');
$('step').onclick = () => command('step', { steps: Math.max(1, Math.round(Number($('step-count').value) || 1)) });
$('reset').onclick = () => command('reset');
$('load-scene').onclick = () => command('load_scene', { scene: $('scene').value });
$('pickup').onclick = () => command('pickup', { object: $('object').value });
$('release').onclick = () => command('release', $('object').value ? { object: $('object').value } : {});
$('follow').onchange = () => send({ type: 'camera', follow: $('follow').checked });
$('view-reset').onclick = () => { $('follow').checked = true; send({ type: 'camera', reset: true }); };

(() => {
  const img = $('frame');
  let drag = null;
  img.addEventListener('dragstart', (e) => e.preventDefault());
  img.addEventListener('pointerdown', (e) => { drag = { x: e.clientX, y: e.clientY }; img.setPointerCapture(e.pointerId); });
  img.addEventListener('pointerup', () => { drag = null; });
  img.addEventListener('pointermove', (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    if (Math.abs(dx) + Math.abs(dy) < 3) return;
    drag = { x: e.clientX, y: e.clientY };
    send({ type: 'camera', orbit: [-dx * 0.01, dy * 0.01] });
  });
  img.addEventListener('wheel', (e) => {
    e.preventDefault();
    send({ type: 'camera', zoom: e.deltaY > 0 ? 1.1 : 1 / 1.1 });
  }, { passive: false });
})();

function drawLoop() {
  charts.com.forEach((c) => c.draw());
  charts.forces.draw();
  charts.ldot.draw();
  stats.plotUpdates = charts.com[0].updates + charts.forces.updates + charts.ldot.updates;
  requestAnimationFrame(drawLoop);
}

connect();
requestAnimationFrame(drawLoop);

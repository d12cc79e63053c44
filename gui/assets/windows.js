// VFleet GUI: the windows (.window panels: placing, focus, dragging by the title, close
// and help buttons) and the Help window (texts from help.js).
(() => {
  'use strict';

  const V = window.vfleet;
  const { $, $$, el, clamp } = V;

  // ------------------------------------------------------------------ windows
  let zTop = 200;
  let cascade = 0;
  const DEFAULT_POS = {
    'win-file': [300, 60], 'win-camera': [1020, 36], 'win-renderer': [1020, 540], 'win-quality': [650, 580],
    'win-tfun': [250, 36], 'win-logger': [300, 420], 'win-console': [360, 360], 'win-help': [420, 80],
    'win-free': [400, 120], 'win-size': [400, 120],
  };
  function focusWindow(w) {
    for (const o of $$('.window.focused')) if (o !== w) o.classList.remove('focused');
    w.classList.add('focused');
    w.style.zIndex = String(++zTop);
  }
  function placeWindow(w) {
    if (w.dataset.placed) return;
    w.dataset.placed = '1';
    let [x, y] = DEFAULT_POS[w.id] || [280 + 28 * (cascade % 10), 50 + 28 * (cascade % 10)];
    if (!DEFAULT_POS[w.id]) cascade++;
    const vw = window.innerWidth;
    const vh = window.innerHeight - 28;
    const r = w.getBoundingClientRect();
    x = clamp(x, 4, Math.max(4, vw - r.width - 4));
    y = clamp(y, 4, Math.max(4, vh - Math.min(r.height, vh - 8) - 4));
    w.style.left = `${x}px`;
    w.style.top = `${y}px`;
  }
  function openWindow(id) {
    const w = typeof id === 'string' ? document.getElementById(id) : id;
    if (!w) return null;
    const wasHidden = w.hidden;
    w.hidden = false;
    placeWindow(w);
    focusWindow(w);
    if (wasHidden) w.dispatchEvent(new CustomEvent('win-open'));
    return w;
  }
  function closeWindow(w) {
    w.hidden = true;
    w.classList.remove('focused');
    w.dispatchEvent(new CustomEvent('win-close'));
  }
  function wireWindow(w) {
    const title = $('.win-title', w);
    title.addEventListener('pointerdown', (e) => {
      if (e.button !== 0 || e.target.closest('button')) return;
      e.preventDefault();
      focusWindow(w);
      const r = w.getBoundingClientRect();
      const dx = e.clientX - r.left;
      const dy = e.clientY - r.top;
      title.setPointerCapture(e.pointerId);
      const move = (ev) => {
        const x = clamp(ev.clientX - dx, -r.width + 80, window.innerWidth - 60);
        const y = clamp(ev.clientY - dy - 28, 0, window.innerHeight - 60);
        w.style.left = `${x}px`;
        w.style.top = `${y}px`;
      };
      const up = () => {
        title.removeEventListener('pointermove', move);
        title.removeEventListener('pointerup', up);
        title.removeEventListener('pointercancel', up);
      };
      title.addEventListener('pointermove', move);
      title.addEventListener('pointerup', up);
      title.addEventListener('pointercancel', up);
    });
    w.addEventListener('pointerdown', () => focusWindow(w), true);
    for (const b of $$('.win-close, .win-close-btn', w)) {
      if (b.closest('.window') === w) b.addEventListener('click', () => closeWindow(w));
    }
    const help = $('.win-help', w);
    if (help) help.addEventListener('click', () => showHelp(w.dataset.help || 'index'));
  }
  $$('.window').forEach(wireWindow);

  // ------------------------------------------------------------------ help
  const HELP = window.VFLEET_HELP || {};
  function showHelp(topic) {
    const t = HELP[topic] || HELP.index || { title: 'Help', html: '<p>No help text.</p>' };
    $('#help-title').textContent = `Help — ${t.title}`;
    const body = $('#help-body');
    body.innerHTML = t.html;
    if (topic === 'index' || !HELP[topic]) {
      const ul = el('ul');
      for (const [k, v] of Object.entries(HELP)) {
        if (k === 'index') continue;
        ul.append(el('li', {}, el('a', { dataset: { topic: k }, text: v.title })));
      }
      body.append(ul);
    }
    for (const a of $$('a[data-topic]', body)) a.addEventListener('click', () => showHelp(a.dataset.topic));
    body.dataset.topic = topic;
    openWindow('win-help');
    body.scrollTop = 0;
  }

  Object.assign(V, { openWindow, closeWindow, wireWindow, showHelp });
})();

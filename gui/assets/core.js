// VFleet GUI, the page's core: basics ($, el, the token, api), the State and its hooks,
// the message area, talking to the session (POST /api/tcl, abort) and the event stream.
// The page is one more client of the Tcl session: every action is a Tcl command sent to
// POST /api/tcl; everything shown comes from /api/state and the server-sent events of
// /api/events (docs/gui.md). The page keeps no renderer state, only dialog state: edits
// not yet Set, which slice views are open, tear-off copies.
// The page's files share one namespace, window.vfleet, made here; each file adds what the
// others use. Load order (index.html): help.js, core.js, windows.js, menus.js, files.js,
// mainwindow.js, trackball.js, camera.js, settings.js, editor.js, slices.js, logger.js,
// console.js, app.js.
(() => {
  'use strict';

  // The namespace of the page's files. Tests read state, serial, pendingCommands(KEY),
  // previewFrames(), openWindow, showHelp and runAction (docs/gui.md).
  const V = {
    get state() { return S; },
    get serial() { return lastSerial; },
    get busy() { return busy; },
  };
  window.vfleet = V;

  // ------------------------------------------------------------------ basics
  const $ = (sel, root = document) => root.querySelector(sel);
  const $$ = (sel, root = document) => Array.from(root.querySelectorAll(sel));
  const el = (tag, attrs = {}, ...kids) => {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs)) {
      if (v === undefined || v === null || v === false) continue;
      if (k === 'class') e.className = v;
      else if (k === 'text') e.textContent = v;
      else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
      else if (k === 'dataset') Object.assign(e.dataset, v);
      else e.setAttribute(k, v === true ? '' : v);
    }
    for (const kid of kids.flat()) {
      if (kid === null || kid === undefined || kid === false) continue;
      e.append(kid instanceof Node ? kid : document.createTextNode(String(kid)));
    }
    return e;
  };

  const TOKEN = (() => {
    const q = new URLSearchParams(location.search).get('token');
    if (q) return q;
    const m = document.querySelector('meta[name="vfleet-token"]');
    const t = m ? m.getAttribute('content') : '';
    return t && !t.includes('{{') ? t : '';
  })();

  /** The URL of an endpoint with the token and query parameters. */
  function api(path, params = {}) {
    const u = new URL(path, location.origin);
    u.searchParams.set('token', TOKEN);
    for (const [k, v] of Object.entries(params)) u.searchParams.set(k, String(v));
    return u.pathname + u.search;
  }

  const HEADERS = { 'Content-Type': 'application/json', 'X-VFleet-Token': TOKEN };

  /** A number as the page shows it: at most 6 significant digits, no trailing zeros. */
  function fmt(x, digits = 6) {
    if (typeof x !== 'number' || !isFinite(x)) return String(x);
    const s = Number(x.toPrecision(digits)).toString();
    return s === '-0' ? '0' : s;
  }
  const clamp = (v, lo, hi) => Math.min(hi, Math.max(lo, v));

  // ------------------------------------------------------------------ state
  let S = null; // the last State from the server
  let lastSerial = -1;
  const stateHooks = [];
  const onState = (f) => stateHooks.push(f);

  function applyState(s) {
    if (!s || typeof s !== 'object') return;
    S = s;
    lastSerial = s.serial;
    document.body.dataset.serial = String(s.serial);
    for (const f of stateHooks) {
      try {
        f(s);
      } catch (e) {
        console.error(e);
      }
    }
  }

  async function fetchState() {
    try {
      const r = await fetch(api('/api/state'), { headers: HEADERS });
      if (r.ok) applyState(await r.json());
    } catch (e) {
      /* the event stream reports the connection */
    }
  }

  // ------------------------------------------------------------------ messages
  const messagesEl = $('#messages');
  const MAX_MESSAGES = 1500;
  function timeStamp() {
    const d = new Date();
    return d.toTimeString().slice(0, 8);
  }
  /** Adds a line to the message area. kind: cmd, result, error, log, info. */
  function message(kind, source, text) {
    const atBottom = messagesEl.scrollHeight - messagesEl.scrollTop - messagesEl.clientHeight < 30;
    const line = el('div', { class: `msg ${kind}` },
      el('span', { class: 'time', text: timeStamp() }),
      el('span', { class: `src ${source || ''}`, text: source ? `[${source}]` : '' }), ' ',
      el('span', { class: 'text', text }));
    if (kind === 'log' && !$('#messages-show-log').checked) line.hidden = true;
    messagesEl.append(line);
    while (messagesEl.childElementCount > MAX_MESSAGES) messagesEl.firstElementChild.remove();
    if (atBottom) messagesEl.scrollTop = messagesEl.scrollHeight;
  }
  $('#messages-clear').addEventListener('click', () => { messagesEl.textContent = ''; });
  $('#messages-show-log').addEventListener('change', (e) => {
    for (const m of $$('.msg.log', messagesEl)) m.hidden = !e.target.checked;
    messagesEl.scrollTop = messagesEl.scrollHeight;
  });

  function shorten(text, maxLines = 6, maxChars = 600) {
    let t = String(text);
    const lines = t.split('\n');
    if (lines.length > maxLines) t = lines.slice(0, maxLines).join('\n') + `\n… (${lines.length - maxLines} more lines)`;
    if (t.length > maxChars) t = t.slice(0, maxChars) + '…';
    return t;
  }

  // ------------------------------------------------------------------ talking to the session
  let connected = false;

  /** Shows an error (or clears it) in a dialog's error line. */
  function showError(target, text) {
    if (!target) return;
    const e = typeof target === 'string' ? $(target) : target;
    if (!e) return;
    e.classList.remove('ok');
    e.textContent = text || '';
  }

  /**
   * Runs one Tcl command given as words (strings, or {path: REL} for a path inside
   * --root). opts.errorEl: the dialog's error line; opts.source: "console" or default.
   * Resolves to the server's answer {ok, result|error, command}.
   */
  async function tcl(words, opts = {}) {
    const body = { words: words.map((w) => (typeof w === 'object' ? w : String(w))) };
    if (opts.source) body.source = opts.source;
    return post('/api/tcl', body, opts, words.map((w) => (typeof w === 'object' ? w.path : w)).join(' '));
  }

  /** Runs Tcl text (the console). */
  async function tclScript(text, opts = {}) {
    const body = { script: text };
    if (opts.source) body.source = opts.source;
    return post('/api/tcl', body, opts, text);
  }

  async function post(path, body, opts, what) {
    let answer;
    try {
      const r = await fetch(api(path), { method: 'POST', headers: HEADERS, body: JSON.stringify(body) });
      let j = null;
      try {
        j = await r.json();
      } catch (e) {
        j = null;
      }
      if (r.status !== 200 || !j) {
        answer = { ok: false, error: (j && j.error) || `HTTP ${r.status} ${r.statusText}`, command: what, http: r.status };
        // Refused before it reached Tcl: no command event will tell the other pages.
        message('error', 'gui', `${shorten(what, 1, 200)}: ${answer.error}`);
      } else {
        answer = j;
        if (!connected && !j.ok) message('error', opts.source || 'gui', `${shorten(what, 1, 200)}: ${j.error}`);
      }
    } catch (e) {
      answer = { ok: false, error: `cannot reach VFleet: ${e.message || e}`, command: what };
      message('error', 'gui', answer.error);
    }
    if (opts.errorEl) showError(opts.errorEl, answer.ok ? '' : answer.error);
    return answer;
  }

  /** Runs commands one after another, stopping at the first error. */
  async function tclSeq(list, opts = {}) {
    let last = { ok: true, result: '' };
    for (const words of list) {
      last = await tcl(words, opts);
      if (!last.ok) return last;
    }
    if (opts.errorEl) showError(opts.errorEl, '');
    return last;
  }

  async function abort() {
    try {
      const r = await fetch(api('/api/abort'), { method: 'POST', headers: HEADERS, body: '{}' });
      if (!r.ok) message('error', 'gui', `abort: HTTP ${r.status}`);
      else message('info', 'gui', 'abort requested');
    } catch (e) {
      message('error', 'gui', `abort: ${e.message || e}`);
    }
  }

  // ------------------------------------------------------------------ events
  let events = null;
  let quitting = false;
  function setConn(kind, text) {
    const c = $('#conn-status');
    c.className = `conn ${kind}`;
    c.textContent = text;
    connected = kind === 'ok';
  }
  function connect() {
    events = new EventSource(api('/api/events'));
    events.addEventListener('open', () => setConn('ok', 'connected'));
    events.addEventListener('error', () => {
      if (quitting) {
        $('#quit-overlay').hidden = false;
        events.close();
        setConn('bad', 'quit');
        return;
      }
      setConn('bad', 'reconnecting…');
    });
    events.addEventListener('state', (e) => applyState(JSON.parse(e.data)));
    events.addEventListener('command', (e) => onCommand(JSON.parse(e.data)));
    events.addEventListener('busy', (e) => onBusy(JSON.parse(e.data)));
    events.addEventListener('log', (e) => V.onLog(JSON.parse(e.data)));
  }

  /** File → Quit: the stream's end that follows is the quit, not a lost connection. */
  function quit() {
    quitting = true;
    tcl(['quit_vfleet']).then(() => { $('#quit-overlay').hidden = false; });
  }

  function onCommand(c) {
    message('cmd', c.source, c.command);
    if (!c.ok) message('error', c.source, c.result);
    else if (c.result) message('result', c.source, shorten(c.result));
  }

  let busy = false;
  function onBusy(b) {
    busy = !!b.busy;
    const bi = $('#busy-indicator');
    bi.dataset.busy = busy ? '1' : '0';
    $('#busy-text').textContent = busy ? `running: ${shorten(b.command || '…', 1, 80)}` : 'idle';
    $('#running-text').textContent = busy ? shorten(b.command || '…', 1, 200) : '—';
    $('#running-text').title = busy ? b.command || '' : '';
    document.body.classList.toggle('is-busy', busy);
  }

  Object.assign(V, {
    $, $$, el, TOKEN, api, HEADERS, fmt, clamp, onState, fetchState, message, shorten,
    showError, tcl, tclScript, tclSeq, abort, setConn, connect, quit, onBusy,
  });
})();

// VFleet GUI: the page. One more client of the Tcl session: every action is a Tcl
// command sent to POST /api/tcl; everything shown comes from /api/state and the
// server-sent events of /api/events (docs/gui.md). The page keeps no renderer state,
// only dialog state: edits not yet Set, which slice views are open, tear-off copies.
(() => {
  'use strict';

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
    events.addEventListener('log', (e) => onLog(JSON.parse(e.data)));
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

  // ------------------------------------------------------------------ menus
  const menubar = $('#menubar');
  function closeMenus() {
    for (const m of $$('.menu.open', menubar)) m.classList.remove('open');
  }
  for (const m of $$('.menu', menubar)) {
    const title = $('.menu-title', m);
    const items = $('.menu-items', m);
    title.addEventListener('click', (e) => {
      e.stopPropagation();
      if (!items) {
        closeMenus();
        runAction(title.dataset.action);
        return;
      }
      const open = m.classList.contains('open');
      closeMenus();
      if (!open) m.classList.add('open');
    });
    title.addEventListener('mouseenter', () => {
      if ($('.menu.open', menubar) && items && !m.classList.contains('open')) {
        closeMenus();
        m.classList.add('open');
      }
    });
    if (items) {
      items.addEventListener('click', (e) => {
        const b = e.target.closest('button[data-action]');
        if (!b || b.disabled) return;
        closeMenus();
        runAction(b.dataset.action);
      });
    }
  }
  document.addEventListener('click', (e) => {
    if (!e.target.closest('#menubar')) closeMenus();
  });
  // Buttons elsewhere that stand for a menu item.
  for (const b of $$('button[data-action]')) {
    if (b.closest('#menubar')) continue;
    b.addEventListener('click', () => runAction(b.dataset.action));
  }

  function runAction(action) {
    if (!action) return;
    const [name, ...args] = action.split(':');
    switch (name) {
      case 'open-data':
        return fileDialog({
          title: 'Open Data File', ok: 'Open', kind: 'data', filter: 'data',
          run: (p) => {
            const opts = loadOptions();
            if (opts.error) {
              showError('#file-error', opts.error);
              return Promise.resolve({ ok: false });
            }
            return tcl(['load_data', ...opts.words, { path: p }], { errorEl: '#file-error' });
          },
        });
      case 'open-remote':
        return fileDialog({
          title: 'Open Remote Data File', ok: 'Open', filter: 'data', allowNew: true,
          run: (p) => tcl(['load_remote_data', { path: p }], { errorEl: '#file-error' }),
        });
      case 'free-data':
        return openFree();
      case 'open-tfun':
        return fileDialog({
          title: 'Open Transfer Function', ok: 'Open', filter: 'tfn',
          run: (p) => tcl(['load_tfun', { path: p }], { errorEl: '#file-error' }),
        });
      case 'edit-tfun':
        return openWindow('win-tfun');
      case 'save-tfun':
        return fileDialog({
          title: 'Save Transfer Function', ok: 'Save', filter: 'tfn', save: true, name: 'tfun.tfn',
          run: (p) => tcl(['save_tfun', { path: p }], { errorEl: '#file-error' }),
        });
      case 'save-image':
        // The chooser is the session's image type once a script or this dialog set one
        // (set_image_type); until then the file's extension picks the format.
        if (S && S.image_type) $('#file-image-format').value = S.image_type;
        return fileDialog({
          title: 'Save Image', ok: 'Save', filter: 'image', save: true, kind: 'image', name: 'image.tiff',
          run: (p) => {
            const chosen = $('#file-image-format').value;
            const cmds = [];
            if (S && S.image_type && S.image_type !== chosen) cmds.push(['set_image_type', chosen]);
            cmds.push(['save_image', { path: p }]);
            return tclSeq(cmds, { errorEl: '#file-error' });
          },
        });
      case 'load-script':
        return fileDialog({
          title: 'Load Tcl Script', ok: 'Run', filter: 'tcl',
          run: (p) => tcl(['source', { path: p }], { errorEl: '#file-error' }),
        });
      case 'abort-script':
        return abort();
      case 'save-session':
        return fileDialog({
          title: 'Save Session as Script', ok: 'Save', filter: 'tcl', save: true, name: 'session.tcl',
          run: (p) => tcl(['save_session', { path: p }], { errorEl: '#file-error' }),
        });
      case 'quit':
        if (window.confirm('Quit VFleet? The renderers shut down and every page is disconnected.')) {
          quitting = true;
          tcl(['quit_vfleet']).then(() => { $('#quit-overlay').hidden = false; });
        }
        return undefined;
      case 'go':
        return go();
      case 'abort-render':
        return abort();
      case 'win':
        return openWindow(`win-${args[0]}`);
      case 'slice':
        return newSliceView(args[0]);
      case 'tearoff':
        return tearOff();
      case 'size':
        return tcl(['resize_image', args[0], args[1]], { errorEl: '#main-error' });
      case 'help':
        return showHelp(args[0] || 'index');
      default:
        console.warn('unknown action', action);
        return undefined;
    }
  }

  async function go() {
    const r = await tcl(['render'], { errorEl: '#main-error' });
    return r;
  }

  // Keys: Ctrl+Enter = Go!, Esc = Abort Render (or closes the open menu).
  document.addEventListener('keydown', (e) => {
    if (e.key === 'Escape') {
      if ($('.menu.open', menubar)) {
        closeMenus();
        return;
      }
      if (busy && !e.target.closest('#win-console')) abort();
    } else if (e.key === 'Enter' && (e.ctrlKey || e.metaKey) && !e.target.closest('#win-console')) {
      e.preventDefault();
      go();
    }
  });

  // Menu items that depend on the state.
  onState((s) => {
    const hasData = s.volumes && s.volumes.length > 0;
    $('#mi-open-remote').disabled = !(s.mode && s.mode.remote);
    $('#mi-open-remote').title = s.mode && s.mode.remote ? '' : 'Only when renderers run on other MPI ranks';
    $('#mi-free-data').disabled = !hasData;
    $('#btn-free-data').disabled = !hasData;
    $('#mi-save-tfun').disabled = !s.tfun;
    $('#mi-tfun-save').disabled = !s.tfun;
    $('#mi-save-image').disabled = !s.image;
    $('#mi-tearoff').disabled = !s.image;
    $('#btn-tearoff').disabled = !s.image;
  });

  // ------------------------------------------------------------------ file browser
  const FILTERS = {
    data: { label: 'HDF files (.hdf .h5 .hdf5 .nc)', re: /\.(hdf|hdf4|h4|h5|hdf5|he5|nc)$/i },
    hdf4: { label: 'HDF4 files (.hdf .h4 .nc)', re: /\.(hdf|hdf4|h4|nc)$/i },
    hdf5: { label: 'HDF5 files (.h5 .hdf5 .he5)', re: /\.(h5|hdf5|he5)$/i },
    tfn: { label: 'transfer functions (.tfn)', re: /\.tfn$/i },
    tcl: { label: 'Tcl scripts (.tcl)', re: /\.tcl$/i },
    image: { label: 'images (.tiff .png .ppm .ps .jpg)', re: /\.(tif|tiff|png|ppm|ps|eps|jpg|jpeg)$/i },
  };
  const IMAGE_EXT = { tiff: '.tiff', png: '.png', ppm: '.ppm', ps: '.ps', jpeg: '.jpg' };
  const fileState = { dir: '.', opts: null, entries: [], busy: false };
  const lastDir = {};

  function joinRel(dir, name) {
    if (!dir || dir === '.' || dir === './') return name;
    return `${dir.replace(/\/+$/, '')}/${name}`;
  }
  function parentRel(dir) {
    if (!dir || dir === '.') return '.';
    const parts = dir.split('/').filter((p) => p && p !== '.');
    parts.pop();
    return parts.length ? parts.join('/') : '.';
  }

  function fileDialog(opts) {
    fileState.opts = opts;
    $('#file-title').textContent = opts.title;
    $('#file-ok').textContent = opts.ok || 'OK';
    $('#file-data-opts').hidden = opts.kind !== 'data';
    $('#file-image-opts').hidden = opts.kind !== 'image';
    const filter = $('#file-filter');
    filter.textContent = '';
    const filters = opts.filter === 'data' ? ['data', 'hdf4', 'hdf5'] : [opts.filter];
    for (const f of filters) if (f && FILTERS[f]) filter.append(el('option', { value: f, text: FILTERS[f].label }));
    filter.append(el('option', { value: '', text: 'all files' }));
    const name = $('#file-name');
    name.value = opts.name || '';
    if (opts.kind === 'image') syncImageExt();
    showError('#file-error', '');
    const w = openWindow('win-file');
    w.dataset.mode = opts.filter || '';
    listDir(lastDir[opts.filter || ''] || fileState.dir || '.');
    name.focus();
  }

  async function listDir(dir) {
    const list = $('#file-list');
    list.dataset.loading = '1';
    try {
      const r = await fetch(api('/api/files', { dir }), { headers: HEADERS });
      const j = await r.json().catch(() => ({ ok: false, error: `HTTP ${r.status}` }));
      if (!r.ok || !j.ok) {
        showError('#file-error', j.error || `HTTP ${r.status}`);
        return;
      }
      fileState.dir = j.dir || dir;
      lastDir[(fileState.opts && fileState.opts.filter) || ''] = fileState.dir;
      fileState.entries = j.entries || [];
      renderFileList();
      showError('#file-error', '');
    } catch (e) {
      showError('#file-error', `cannot list ${dir}: ${e.message || e}`);
    } finally {
      list.dataset.loading = '0';
    }
  }

  function humanSize(n) {
    if (n === undefined || n === null) return '';
    if (n < 1024) return `${n} B`;
    if (n < 1024 * 1024) return `${(n / 1024).toFixed(1)} KiB`;
    if (n < 1024 * 1024 * 1024) return `${(n / 1024 / 1024).toFixed(1)} MiB`;
    return `${(n / 1024 / 1024 / 1024).toFixed(2)} GiB`;
  }

  function renderFileList() {
    const list = $('#file-list');
    list.textContent = '';
    $('#file-dir').textContent = fileState.dir === '.' ? '(root)/' : `(root)/${fileState.dir}/`;
    $('#file-dir').title = S && S.root ? `${S.root}/${fileState.dir === '.' ? '' : fileState.dir}` : '';
    $('#file-up').disabled = fileState.dir === '.';
    const f = FILTERS[$('#file-filter').value];
    let shown = 0;
    for (const e of fileState.entries) {
      const isDir = e.kind === 'dir';
      if (!isDir && f && !f.re.test(e.name)) continue;
      shown++;
      const li = el('li', { class: isDir ? 'dir' : 'file', dataset: { name: e.name, kind: e.kind } },
        el('span', { class: 'fname', text: e.name }),
        el('span', { class: 'fsize', text: isDir ? '' : humanSize(e.size) }));
      li.addEventListener('click', () => {
        for (const o of $$('li.selected', list)) o.classList.remove('selected');
        li.classList.add('selected');
        if (!isDir) {
          $('#file-name').value = e.name;

        }
      });
      li.addEventListener('dblclick', () => {
        if (isDir) listDir(joinRel(fileState.dir, e.name));
        else fileOk();
      });
      list.append(li);
    }
    if (!shown) list.append(el('li', { class: 'other', text: 'no matching files here' }));
  }

  async function fileOk() {
    const opts = fileState.opts;
    if (!opts) return;
    const name = $('#file-name').value.trim();
    if (!name) {
      const sel = $('#file-list li.selected.dir');
      if (sel) {
        listDir(joinRel(fileState.dir, sel.dataset.name));
        return;
      }
      showError('#file-error', 'type or pick a file name');
      return;
    }
    const rel = joinRel(fileState.dir, name);
    const entry = fileState.entries.find((e) => e.name === name);
    if (entry && entry.kind === 'dir') {
      listDir(rel);
      $('#file-name').value = '';
      return;
    }
    const okButton = $('#file-ok');
    okButton.disabled = true;
    try {
      const r = await opts.run(rel);
      if (r && r.ok) {
        closeWindow($('#win-file'));
        if (opts.save) message('info', 'gui', `wrote ${rel}`);
      }
    } finally {
      okButton.disabled = false;
    }
  }

  function syncImageExt() {
    const fmtName = $('#file-image-format').value;
    const input = $('#file-name');
    const base = input.value.replace(/\.(tif|tiff|png|ppm|ps|eps|jpg|jpeg)$/i, '') || 'image';
    input.value = base + IMAGE_EXT[fmtName];
  }
  $('#file-image-format').addEventListener('change', syncImageExt);
  // The data format chooses which files are listed (auto: the loader tells HDF4 and HDF5
  // apart by their content) and whether the raw layout is asked for.
  $('#file-format').addEventListener('change', () => {
    const v = $('#file-format').value;
    $('#file-raw').hidden = v !== 'raw';
    $('#file-filter').value = FILTERS[v] ? v : v === 'raw' ? '' : 'data';
    renderFileList();
  });

  /** The options of load_data the Open Data File dialog's fields stand for. */
  function loadOptions() {
    const words = [];
    const fmtName = $('#file-format').value;
    if (fmtName !== 'auto') words.push('-format', fmtName);
    const size = ['#file-dim-x', '#file-dim-y', '#file-dim-z'].map((s) => $(s).value.trim());
    if (size.some((v) => v !== '')) {
      if (size.some((v) => v === '')) return { error: 'give all three physical lengths, or none' };
      words.push('-size', ...size);
    }
    if (fmtName === 'raw') {
      const dims = ['#file-raw-nx', '#file-raw-ny', '#file-raw-nz'].map((s) => $(s).value.trim());
      if (dims.some((v) => v === '')) return { error: 'a raw file needs its dims nx ny nz' };
      words.push('-dims', ...dims, '-type', $('#file-raw-type').value);
      if ($('#file-raw-order').value !== 'native') words.push('-order', $('#file-raw-order').value);
      const header = $('#file-raw-header').value.trim();
      if (header && header !== '0') words.push('-header', header);
    }
    return { words };
  }
  $('#file-name').addEventListener('change', () => {
    if (fileState.opts && fileState.opts.kind === 'image') {
      const m = /\.(tif|tiff|png|ppm|ps|eps|jpg|jpeg)$/i.exec($('#file-name').value);
      if (m) {
        const ext = m[1].toLowerCase();
        const fmtName = { tif: 'tiff', tiff: 'tiff', png: 'png', ppm: 'ppm', ps: 'ps', eps: 'ps', jpg: 'jpeg', jpeg: 'jpeg' }[ext];
        $('#file-image-format').value = fmtName;
      } else syncImageExt();
    }
  });
  $('#file-ok').addEventListener('click', fileOk);
  $('#file-cancel').addEventListener('click', () => closeWindow($('#win-file')));
  $('#file-up').addEventListener('click', () => listDir(parentRel(fileState.dir)));
  $('#file-refresh').addEventListener('click', () => listDir(fileState.dir));
  $('#file-filter').addEventListener('change', renderFileList);
  $('#file-name').addEventListener('keydown', (e) => {
    if (e.key === 'Enter') {
      e.preventDefault();
      fileOk();
    }
  });

  // ------------------------------------------------------------------ Free DataVolume, Free Size
  let selectedVolume = null; // 1-based
  function openFree() {
    const sel = $('#free-volume');
    sel.textContent = '';
    for (const v of (S && S.volumes) || []) {
      sel.append(el('option', { value: v.index, text: `${v.index}: ${v.name} (${v.dims.join('×')})` }));
    }
    if (selectedVolume) sel.value = String(selectedVolume);
    showError('#free-error', '');
    openWindow('win-free');
  }
  $('#free-ok').addEventListener('click', async () => {
    const i = $('#free-volume').value;
    if (!i) return;
    const r = await tcl(['free_data', i], { errorEl: '#free-error' });
    if (r.ok) closeWindow($('#win-free'));
  });
  $('#win-size').addEventListener('win-open', () => {
    if (S && S.size) {
      $('#size-w').value = S.size[0];
      $('#size-h').value = S.size[1];
    }
  });
  $('#size-ok').addEventListener('click', async () => {
    const r = await tcl(['resize_image', $('#size-w').value.trim(), $('#size-h').value.trim()], { errorEl: '#size-error' });
    if (r.ok) closeWindow($('#win-size'));
  });

  // ------------------------------------------------------------------ main window: volumes, session
  onState((s) => {
    const list = $('#volume-list');
    list.textContent = '';
    const vols = s.volumes || [];
    if (!vols.length) list.append(el('li', { class: 'empty', text: 'No data loaded' }));
    if (selectedVolume && !vols.find((v) => v.index === selectedVolume)) selectedVolume = null;
    for (const v of vols) {
      const li = el('li', { dataset: { index: v.index }, title: `${v.path || ''}\n${v.description || ''}` },
        el('div', { class: 'vname', text: `${v.index}. ${v.name}` }),
        el('div', { class: 'vmeta', text: `${(v.dims || []).join(' × ')}${v.description ? `  ${v.description}` : ''}` }));
      if (v.index === selectedVolume) li.classList.add('selected');
      li.addEventListener('click', () => {
        selectedVolume = v.index;
        for (const o of $$('li', list)) o.classList.toggle('selected', o === li);
      });
      list.append(li);
    }
    $('#tfun-summary').textContent = `Transfer function: ${s.tfun ? tfunSummary(s.tfun) : 'none'}`;
    const m = s.mode || {};
    $('#mode-text').textContent = m.distributed ? `${m.renderers} renderers${m.remote ? ', MPI' : ''}` : 'local';
    $('#size-text').textContent = s.size ? `${s.size[0]} × ${s.size[1]}` : '—';
    const im = s.image;
    $('#render-time').textContent = im ? `${fmt(im.render_ms, 4)} ms${im.aborted ? ' (aborted)' : ''}` : '—';
    if ('running' in s) {
      $('#running-text').textContent = s.running || '—';
      $('#running-text').title = s.running || '';
    }
    if (typeof s.busy === 'boolean' && s.busy !== busy) onBusy({ busy: s.busy, command: s.running });
  });

  function tfunSummary(t) {
    if (!t) return 'none';
    switch (t.kind) {
      case 'Sum':
      case 'SSum':
        return `${t.kind}(${(t.children || []).map((c) => tfunSummary(c.tfun)).join(', ')})`;
      case 'Mask':
        return `Mask(${tfunSummary(t.mask)}, ${tfunSummary(t.input)})`;
      default:
        return t.kind;
    }
  }

  // ------------------------------------------------------------------ the image
  const mainImg = $('#main-image');
  const previewImg = $('#preview-image');
  let shownSerial = null;
  let hidePreviewOnImage = false;
  onState((s) => {
    const im = s.image;
    $('#image-placeholder').hidden = !!im;
    if (!im) {
      mainImg.hidden = true;
      shownSerial = null;
      $('#image-caption').textContent = '';
      return;
    }
    if (im.serial !== shownSerial) {
      shownSerial = im.serial;
      const serial = im.serial;
      const url = api('/api/image.png', { serial });
      const pre = new Image();
      pre.onload = () => {
        if (serial !== shownSerial) return;
        mainImg.src = url;
        mainImg.hidden = false;
        mainImg.dataset.serial = String(serial);
        applyZoom();
        if (hidePreviewOnImage && !trackballDragging) {
          previewImg.hidden = true;
          hidePreviewOnImage = false;
        }
      };
      pre.onerror = () => message('error', 'gui', `cannot load image ${serial}`);
      pre.src = url;
    }
    $('#image-caption').textContent = `image ${im.serial} · ${im.width} × ${im.height} · ${fmt(im.render_ms, 4)} ms${im.aborted ? ' · aborted' : ''}`;
  });

  /** Shows the image at the zoom chosen (1×, 2×, 3×, or fitted to the area). */
  function applyZoom() {
    const z = $('#image-zoom').value;
    const w = mainImg.naturalWidth || (S && S.image && S.image.width) || 0;
    const h = mainImg.naturalHeight || (S && S.image && S.image.height) || 0;
    if (!w || !h) return;
    let k = Number(z);
    if (z === 'fit') {
      const area = $('#image-area');
      k = Math.max(0.05, Math.min((area.clientWidth - 24) / w, (area.clientHeight - 44) / h));
    }
    mainImg.style.width = `${Math.round(w * k)}px`;
    mainImg.style.height = `${Math.round(h * k)}px`;
    mainImg.classList.toggle('pixelated', k >= 2 && Number.isInteger(k));
    previewImg.classList.toggle('pixelated', false);
  }
  $('#image-zoom').addEventListener('change', applyZoom);
  window.addEventListener('resize', () => { if ($('#image-zoom').value === 'fit') applyZoom(); });

  // The main window's own error line (Go!, the trackball, image sizes).
  const mainErr = el('div', { id: 'main-error', class: 'win-error' });
  $('#image-area').append(mainErr);

  // Tear Off Image: a copy of the current image beside the live one.
  async function tearOff() {
    if (!S || !S.image) return;
    const im = S.image;
    try {
      const r = await fetch(api('/api/image.png', { serial: im.serial }), { headers: HEADERS });
      if (!r.ok) throw new Error(`HTTP ${r.status}`);
      const url = URL.createObjectURL(await r.blob());
      const box = el('div', { class: 'tearoff', dataset: { serial: im.serial } },
        el('div', { class: 'tear-head' },
          el('span', { text: `image ${im.serial} · ${im.width}×${im.height}` }),
          el('button', { type: 'button', class: 'mini', title: 'Discard this copy', text: '×', onclick: () => { URL.revokeObjectURL(url); box.remove(); } })),
        el('img', { src: url, alt: `image ${im.serial}`, draggable: 'false' }));
      $('#tearoffs').prepend(box);
    } catch (e) {
      message('error', 'gui', `tear off: ${e.message || e}`);
    }
  }

  // Shift drag in the image (middle button, or shift + left): camera shift DX DY at|both.
  (() => {
    const frame = $('#image-frame');
    const overlay = $('#shift-overlay');
    let drag = null;
    frame.addEventListener('mousedown', (e) => {
      if (e.button === 1) e.preventDefault(); // no auto-scroll
    });
    frame.addEventListener('auxclick', (e) => e.preventDefault());
    frame.addEventListener('pointerdown', (e) => {
      if (!(e.button === 1 || (e.button === 0 && e.shiftKey))) return;
      if (!S || !S.image) return;
      e.preventDefault();
      frame.setPointerCapture(e.pointerId);
      const r = frame.getBoundingClientRect();
      drag = { x0: e.clientX, y0: e.clientY, w: r.width, h: r.height, id: e.pointerId };
      frame.classList.add('shifting');
      overlay.hidden = false;
      overlay.style.left = '0px';
      overlay.style.top = '0px';
      overlay.style.width = `${r.width}px`;
      overlay.style.height = `${r.height}px`;
    });
    frame.addEventListener('pointermove', (e) => {
      if (!drag || e.pointerId !== drag.id) return;
      overlay.style.left = `${e.clientX - drag.x0}px`;
      overlay.style.top = `${e.clientY - drag.y0}px`;
    });
    const end = async (e) => {
      if (!drag || e.pointerId !== drag.id) return;
      const d = drag;
      drag = null;
      frame.classList.remove('shifting');
      overlay.hidden = true;
      const big = Math.max(d.w, d.h);
      const dx = (e.clientX - d.x0) / big;
      const dy = -(e.clientY - d.y0) / big;
      if (Math.abs(dx) + Math.abs(dy) < 1e-4 || e.type === 'pointercancel') return;
      const mode = $('#shift-mode').value;
      const r = await tcl(['camera', 'shift', fmt(dx, 7), fmt(dy, 7), mode], { errorEl: '#main-error' });
      if (r.ok && $('#render-on-release').checked) go();
    };
    frame.addEventListener('pointerup', end);
    frame.addEventListener('pointercancel', end);
  })();

  // ------------------------------------------------------------------ trackball (§6.4)
  const tb = $('#trackball');
  const tbc = tb.getContext('2d');
  const TB_R = 0.8;
  let trackballDragging = false;
  let dragRot = null; // {angle, axis}
  const IDENTITY = [1, 0, 0, 0, 1, 0, 0, 0, 1];

  /** The trackball vector of a canvas position (pixels, y down), by cball.cc's rule. */
  function tbVector(x, y) {
    const hw = Math.floor(tb.width / 2);
    const hh = Math.floor(tb.height / 2);
    let px = (x - hw) / hw;
    let py = (hh - y) / hh; // y upward
    const len = Math.hypot(px, py);
    let pz;
    if (len > TB_R) {
      px *= TB_R / len;
      py *= TB_R / len;
      pz = 0;
    } else {
      pz = Math.sqrt(TB_R * TB_R - len * len);
    }
    return [px, py, pz];
  }
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const norm = (a) => Math.hypot(a[0], a[1], a[2]);

  /** The rotation taking s onto e: {angle (degrees), axis}. */
  function rotationBetween(s, e) {
    const ns = norm(s);
    const ne = norm(e);
    if (ns === 0 || ne === 0) return { angle: 0, axis: [0, 0, 1] };
    const c = clamp(dot(s, e) / (ns * ne), -1, 1);
    if (c > 1 - 1e-7) return { angle: 0, axis: [0, 0, 1] };
    if (c < -1 + 1e-7) {
      // Anti-parallel: a half turn about any axis perpendicular to s.
      let p = cross(s, [1, 0, 0]);
      if (norm(p) < 1e-6) p = cross(s, [0, 1, 0]);
      const n = norm(p);
      return { angle: 180, axis: [p[0] / n, p[1] / n, p[2] / n] };
    }
    const a = cross(s, e);
    const n = norm(a);
    return { angle: (Math.acos(c) * 180) / Math.PI, axis: [a[0] / n, a[1] / n, a[2] / n] };
  }

  /** R(axis, angle) row-major (Rodrigues, right-handed, degrees). */
  function rotMatrix(angle, axis) {
    let [x, y, z] = axis;
    const n = Math.hypot(x, y, z);
    if (n === 0) return IDENTITY.slice();
    x /= n; y /= n; z /= n;
    const t = (angle * Math.PI) / 180;
    const c = Math.cos(t);
    const s = Math.sin(t);
    const k = 1 - c;
    return [
      c + x * x * k, x * y * k - z * s, x * z * k + y * s,
      y * x * k + z * s, c + y * y * k, y * z * k - x * s,
      z * x * k - y * s, z * y * k + x * s, c + z * z * k,
    ];
  }
  function matMul(a, b) {
    const r = new Array(9).fill(0);
    for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) for (let k = 0; k < 3; k++) r[3 * i + j] += a[3 * i + k] * b[3 * k + j];
    return r;
  }
  const apply = (m, v) => [m[0] * v[0] + m[1] * v[1] + m[2] * v[2], m[3] * v[0] + m[4] * v[1] + m[5] * v[2], m[6] * v[0] + m[7] * v[1] + m[8] * v[2]];

  function currentMatrix() {
    const m = (S && Array.isArray(S.orientation) && S.orientation.length === 9) ? S.orientation : IDENTITY;
    return dragRot && dragRot.angle ? matMul(rotMatrix(dragRot.angle, dragRot.axis), m) : m;
  }

  function drawTrackball() {
    const w = tb.width;
    const h = tb.height;
    const cx = w / 2;
    const cy = h / 2;
    const rad = (TB_R * Math.floor(w / 2));
    const g = tbc;
    g.clearRect(0, 0, w, h);
    // the box
    g.fillStyle = '#0f1113';
    g.fillRect(0, 0, w, h);
    g.strokeStyle = '#3a4148';
    g.lineWidth = 1;
    g.strokeRect(0.5, 0.5, w - 1, h - 1);
    // the sphere, shaded
    const grad = g.createRadialGradient(cx - rad * 0.35, cy - rad * 0.4, rad * 0.1, cx, cy, rad);
    grad.addColorStop(0, trackballDragging ? '#4a6e92' : '#3e5570');
    grad.addColorStop(1, '#141c25');
    g.fillStyle = grad;
    g.beginPath();
    g.arc(cx, cy, rad, 0, Math.PI * 2);
    g.fill();
    g.strokeStyle = '#56708c';
    g.stroke();
    // meridians and parallels of the model, turned by M (object -> world), seen from +z.
    const m = currentMatrix();
    const circle = (pt, color, width) => {
      let prev = null;
      for (let i = 0; i <= 64; i++) {
        const p = apply(m, pt((i / 64) * Math.PI * 2));
        const sx = cx + p[0] * rad;
        const sy = cy - p[1] * rad;
        if (prev) {
          const front = (p[2] + prev[2]) / 2 >= 0;
          g.strokeStyle = front ? color : 'rgba(120,140,160,0.18)';
          g.lineWidth = front ? width : 1;
          g.beginPath();
          g.moveTo(prev[0], prev[1]);
          g.lineTo(sx, sy);
          g.stroke();
        }
        prev = [sx, sy, p[2]];
      }
    };
    for (const lat of [-60, -30, 0, 30, 60]) {
      const r = Math.cos((lat * Math.PI) / 180);
      const z = Math.sin((lat * Math.PI) / 180);
      circle((t) => [r * Math.cos(t), z, r * Math.sin(t)], lat === 0 ? 'rgba(220,230,240,0.75)' : 'rgba(200,215,230,0.45)', lat === 0 ? 1.5 : 1);
    }
    for (const lon of [0, 45, 90, 135]) {
      const a = (lon * Math.PI) / 180;
      circle((t) => [Math.cos(t) * Math.cos(a), Math.sin(t), Math.cos(t) * Math.sin(a)], 'rgba(200,215,230,0.45)', 1);
    }
    // the object's axes
    const axes = [[[1, 0, 0], '#e25b5b', 'x'], [[0, 1, 0], '#5cc46e', 'y'], [[0, 0, 1], '#5a8ee8', 'z']];
    axes.sort((A, B) => apply(m, A[0])[2] - apply(m, B[0])[2]);
    g.font = '10px sans-serif';
    for (const [v, color, name] of axes) {
      const p = apply(m, v);
      const ex = cx + p[0] * rad * 1.12;
      const ey = cy - p[1] * rad * 1.12;
      g.strokeStyle = color;
      g.globalAlpha = p[2] >= -0.05 ? 1 : 0.45;
      g.lineWidth = 2;
      g.beginPath();
      g.moveTo(cx, cy);
      g.lineTo(ex, ey);
      g.stroke();
      g.fillStyle = color;
      g.fillText(name, ex + 2, ey - 2);
      g.globalAlpha = 1;
    }
    if (dragRot && dragRot.angle) {
      g.fillStyle = '#d7dbe0';
      g.font = '11px sans-serif';
      g.fillText(`${dragRot.angle.toFixed(1)}°`, 6, h - 7);
    }
  }
  onState((s) => {
    if (!trackballDragging) drawTrackball();
    const m = s.orientation || IDENTITY;
    const tr = clamp((m[0] + m[4] + m[8] - 1) / 2, -1, 1);
    const ang = (Math.acos(tr) * 180) / Math.PI;
    $('#orientation-text').textContent = ang < 1e-4 ? 'orientation: identity' : `orientation: turned ${ang.toFixed(1)}°`;
    $('#orientation-text').title = `M = [${m.map((x) => fmt(x, 5)).join(' ')}]`;
  });

  // The live preview: one request in flight, the latest rotation wins.
  const preview = { inFlight: false, wanted: null, generation: 0, frames: 0, t0: 0 };
  function previewSize() {
    const [W, H] = (S && S.size) || [300, 300];
    const k = 128 / Math.max(W, H);
    return [Math.max(1, Math.round(W * k)), Math.max(1, Math.round(H * k))];
  }
  async function pumpPreview() {
    if (preview.inFlight || !preview.wanted) return;
    const rot = preview.wanted;
    preview.wanted = null;
    preview.inFlight = true;
    const gen = preview.generation;
    const [w, h] = previewSize();
    try {
      const r = await fetch(api('/api/preview'), {
        method: 'POST', headers: HEADERS,
        body: JSON.stringify({ width: w, height: h, angle: rot.angle, axis: rot.axis }),
      });
      if (r.ok && gen === preview.generation) {
        const blob = await r.blob();
        if (gen === preview.generation) {
          const old = previewImg.src;
          previewImg.src = URL.createObjectURL(blob);
          if (old.startsWith('blob:')) URL.revokeObjectURL(old);
          previewImg.hidden = false;
          preview.frames++;
          previewImg.dataset.frames = String(preview.frames);
        }
      } else if (!r.ok) {
        const j = await r.json().catch(() => null);
        showError('#main-error', `preview: ${(j && j.error) || `HTTP ${r.status}`}`);
      }
    } catch (e) {
      showError('#main-error', `preview: ${e.message || e}`);
    } finally {
      preview.inFlight = false;
    }
    if (trackballDragging && preview.wanted) pumpPreview();
  }

  (() => {
    let start = null;
    let id = null;
    const pos = (e) => {
      const r = tb.getBoundingClientRect();
      return [((e.clientX - r.left) * tb.width) / r.width, ((e.clientY - r.top) * tb.height) / r.height];
    };
    tb.addEventListener('pointerdown', (e) => {
      if (e.button !== 0) return;
      e.preventDefault();
      tb.setPointerCapture(e.pointerId);
      id = e.pointerId;
      const [x, y] = pos(e);
      start = tbVector(Math.floor(x), Math.floor(y));
      trackballDragging = true;
      tb.classList.add('dragging');
      dragRot = { angle: 0, axis: [0, 0, 1] };
      preview.generation++;
      drawTrackball();
    });
    tb.addEventListener('pointermove', (e) => {
      if (!trackballDragging || e.pointerId !== id) return;
      const [x, y] = pos(e);
      dragRot = rotationBetween(start, tbVector(Math.floor(x), Math.floor(y)));
      drawTrackball();
      if ($('#live-preview').checked && S && S.image && dragRot.angle) {
        preview.wanted = dragRot;
        pumpPreview();
      }
    });
    const end = async (e) => {
      if (!trackballDragging || e.pointerId !== id) return;
      const [x, y] = pos(e);
      const rot = e.type === 'pointercancel' ? { angle: 0 } : rotationBetween(start, tbVector(Math.floor(x), Math.floor(y)));
      trackballDragging = false;
      tb.classList.remove('dragging');
      preview.wanted = null;
      const willRender = rot.angle > 0 && $('#render-on-release').checked;
      if (!willRender) {
        preview.generation++;
        previewImg.hidden = true;
      } else {
        hidePreviewOnImage = true;
      }
      if (!rot.angle) {
        dragRot = null;
        drawTrackball();
        return;
      }
      const r = await tcl(['rotate', String(rot.angle), String(rot.axis[0]), String(rot.axis[1]), String(rot.axis[2])], { errorEl: '#main-error' });
      dragRot = null;
      drawTrackball();
      if (r.ok && willRender) {
        const g = await go();
        if (!g.ok) {
          previewImg.hidden = true;
          hidePreviewOnImage = false;
        }
      } else {
        previewImg.hidden = true;
      }
    };
    tb.addEventListener('pointerup', end);
    tb.addEventListener('pointercancel', end);
  })();
  drawTrackball();

  // ------------------------------------------------------------------ Camera Controls
  const camFields = {
    from: ['#cam-from-x', '#cam-from-y', '#cam-from-z'],
    at: ['#cam-at-x', '#cam-at-y', '#cam-at-z'],
    up: ['#cam-up-x', '#cam-up-y', '#cam-up-z'],
  };
  let camShown = null; // the texts put into the fields from the state
  let camDirty = false;
  let dollyEdited = false;
  function setCamDirty(d) {
    camDirty = d;
    $('#cam-dirty').hidden = !d;
    $('#cam-set').classList.toggle('attention', d);
    if (!d) for (const i of $$('#win-camera .edited')) i.classList.remove('edited');
  }
  function camTexts(c) {
    return {
      from: c.from.map((x) => fmt(x)), at: c.at.map((x) => fmt(x)), up: c.up.map((x) => fmt(x)),
      fovea: fmt(c.fovea), hither: fmt(c.hither), yon: fmt(c.yon), parallel: !!c.parallel,
    };
  }
  function fillCamera(force) {
    if (!S || !S.camera) return;
    if (camDirty && !force) return;
    const t = camTexts(S.camera);
    camShown = t;
    for (const k of ['from', 'at', 'up']) camFields[k].forEach((sel, i) => { $(sel).value = t[k][i]; });
    $('#cam-fovea').value = t.fovea;
    $('#cam-fovea-range').value = String(Math.round(S.camera.fovea));
    $('#cam-hither').value = t.hither;
    $('#cam-yon').value = t.yon;
    $('#cam-parallel').checked = t.parallel;
    $('#cam-perspective').checked = !t.parallel;
    setCamDirty(false);
    if (!dollyEdited) {
      const c = S.camera;
      const d = Math.hypot(c.at[0] - c.from[0], c.at[1] - c.from[1], c.at[2] - c.from[2]);
      $('#cam-dolly-amount').value = fmt(0.1 * d, 4);
    }
  }
  function fillCameraList() {
    const sel = $('#cam-list');
    const prev = sel.selectedIndex;
    sel.textContent = '';
    const list = (S && S.camera_list) || [];
    list.forEach((c, i) => {
      sel.append(el('option', { value: i + 1, text: `${i + 1}. from (${c.from.map((x) => fmt(x, 4)).join(', ')}) at (${c.at.map((x) => fmt(x, 4)).join(', ')}) ${fmt(c.fovea)}° ${c.parallel ? 'par' : 'persp'}` }));
    });
    if (!list.length) sel.append(el('option', { disabled: true, text: '(empty list)' }));
    else if (prev >= 0 && prev < list.length) sel.selectedIndex = prev;
    for (const id of ['#cam-choose', '#cam-prev', '#cam-next', '#cam-clear', '#cam-save-list']) $(id).disabled = !list.length;
  }
  onState(() => {
    fillCamera(false);
    fillCameraList();
  });
  for (const inp of $$('#win-camera .cam-field')) {
    inp.addEventListener('input', () => {
      inp.classList.add('edited');
      setCamDirty(true);
      if (inp.id === 'cam-fovea') $('#cam-fovea-range').value = inp.value;
    });
    inp.addEventListener('change', () => {
      inp.classList.add('edited');
      setCamDirty(true);
    });
    inp.addEventListener('keydown', (e) => {
      if (e.key === 'Enter') $('#cam-set').click();
    });
  }
  $('#cam-fovea-range').addEventListener('input', (e) => {
    $('#cam-fovea').value = e.target.value;
    $('#cam-fovea').classList.add('edited');
    setCamDirty(true);
  });
  $('#cam-dolly-amount').addEventListener('input', () => { dollyEdited = true; });
  $('#cam-revert').addEventListener('click', () => {
    showError('#cam-error', '');
    fillCamera(true);
  });
  $('#cam-set').addEventListener('click', async () => {
    if (!camShown) return;
    const vals = (k) => camFields[k].map((s) => $(s).value.trim());
    const cmds = [];
    for (const k of ['from', 'at', 'up']) {
      const v = vals(k);
      if (v.join(' ') !== camShown[k].join(' ')) cmds.push(['camera', `set_${k}`, ...v]);
    }
    const fov = $('#cam-fovea').value.trim();
    if (fov !== camShown.fovea) cmds.push(['camera', 'set_fovea', fov]);
    const hi = $('#cam-hither').value.trim();
    const yo = $('#cam-yon').value.trim();
    if (hi !== camShown.hither || yo !== camShown.yon) cmds.push(['camera', 'set_hither_yon', hi, yo]);
    const par = $('#cam-parallel').checked;
    if (par !== camShown.parallel) cmds.push(['camera', par ? 'parallel' : 'perspective']);
    const r = await tclSeq(cmds, { errorEl: '#cam-error' });
    if (r.ok) {
      setCamDirty(false);
      fillCamera(true);
    }
  });
  $('#cam-dolly-in').addEventListener('click', () => tcl(['camera', 'dolly', $('#cam-dolly-amount').value.trim()], { errorEl: '#cam-error' }));
  $('#cam-dolly-out').addEventListener('click', () => {
    const a = $('#cam-dolly-amount').value.trim();
    tcl(['camera', 'dolly', a.startsWith('-') ? a.slice(1) : `-${a}`], { errorEl: '#cam-error' });
  });
  $('#cam-twist-left').addEventListener('click', () => {
    const a = $('#cam-twist-amount').value.trim();
    tcl(['camera', 'twist', a.startsWith('-') ? a.slice(1) : `-${a}`], { errorEl: '#cam-error' });
  });
  $('#cam-twist-right').addEventListener('click', () => tcl(['camera', 'twist', $('#cam-twist-amount').value.trim()], { errorEl: '#cam-error' }));
  $('#cam-add').addEventListener('click', () => tcl(['camera', 'add_cam_to_list'], { errorEl: '#cam-error' }));
  const chooseCam = (i) => tcl(['camera', 'choose', String(i)], { errorEl: '#cam-error' });
  $('#cam-choose').addEventListener('click', () => {
    const v = $('#cam-list').value;
    if (v) chooseCam(v);
    else showError('#cam-error', 'pick a camera in the list first');
  });
  $('#cam-list').addEventListener('dblclick', () => $('#cam-choose').click());
  const step = (d) => {
    const sel = $('#cam-list');
    const n = ((S && S.camera_list) || []).length;
    if (!n) return;
    let i = sel.selectedIndex < 0 ? (d > 0 ? -1 : n) : sel.selectedIndex;
    i = (i + d + n) % n;
    sel.selectedIndex = i;
    chooseCam(i + 1);
  };
  $('#cam-prev').addEventListener('click', () => step(-1));
  $('#cam-next').addEventListener('click', () => step(1));
  $('#cam-clear').addEventListener('click', () => tcl(['camera', 'clear_list'], { errorEl: '#cam-error' }));
  $('#cam-save-list').addEventListener('click', () => fileDialog({
    title: 'Save Camera List', ok: 'Save', filter: 'tcl', save: true, name: 'cameras.tcl',
    run: (p) => tcl(['camera', 'save_list', { path: p }], { errorEl: '#file-error' }),
  }));
  $('#cam-load-list').addEventListener('click', () => fileDialog({
    title: 'Load Camera List', ok: 'Load', filter: 'tcl',
    run: (p) => tcl(['camera', 'load_list', { path: p }], { errorEl: '#file-error' }),
  }));

  // ------------------------------------------------------------------ Renderer and Quality Settings
  let activeSlider = null;
  for (const s of $$('input[type=range]')) {
    s.addEventListener('pointerdown', () => { activeSlider = s; });
    s.addEventListener('pointerup', () => { if (activeSlider === s) activeSlider = null; });
    s.addEventListener('blur', () => { if (activeSlider === s) activeSlider = null; });
  }
  for (const t of $$('.ctl-toggle')) {
    t.addEventListener('change', async () => {
      const r = await tcl(['set_control', t.dataset.key, t.checked ? '1' : '0'], { errorEl: '#renderer-error' });
      if (!r.ok && S) t.checked = !!S.controls[t.dataset.key];
    });
  }
  const op = $('#ctl-opacity');
  op.addEventListener('input', () => { $('#ctl-opacity-value').textContent = Number(op.value).toFixed(1); });
  op.addEventListener('change', () => tcl(['set_control', 'opacity', Number(op.value).toFixed(1)], { errorEl: '#renderer-error' }));
  onState((s) => {
    const c = s.controls || {};
    for (const t of $$('.ctl-toggle')) t.checked = !!c[t.dataset.key];
    if (activeSlider !== op && typeof c.opacity === 'number') {
      op.value = String(c.opacity);
      $('#ctl-opacity-value').textContent = fmt(c.opacity, 4);
    }
  });

  const qualityValue = (q, key) => {
    if (!q) return undefined;
    if (key === 'color_comp_error') return q.color_comp_error !== undefined ? q.color_comp_error : q.color_error;
    return q[key];
  };
  const qText = (key, v) => (key === 'opacity_minimum' ? String(Math.round(v)) : Number(v).toFixed(2));
  for (const s of $$('.q-slider')) {
    const out = $(`#${s.id}-value`);
    s.addEventListener('input', () => { out.textContent = qText(s.dataset.key, s.value); });
    s.addEventListener('change', () => tcl(['set_quality', s.dataset.key, qText(s.dataset.key, s.value)], { errorEl: '#quality-error' }));
  }
  onState((s) => {
    for (const sl of $$('.q-slider')) {
      const v = qualityValue(s.quality, sl.dataset.key);
      if (typeof v !== 'number' || activeSlider === sl) continue;
      sl.value = String(v);
      $(`#${sl.id}-value`).textContent = qText(sl.dataset.key, v);
    }
  });

  // ------------------------------------------------------------------ Transfer Function Editor (§10.2, §10.3)
  const KINDS = ['Table', 'GradTable', 'Sum', 'SSum', 'Mask', 'Block', 'BoundBox'];
  const CHANNELS = ['r', 'g', 'b', 'a'];
  const CH_COLOR = { r: '#e25b5b', g: '#5cc46e', b: '#5a8ee8', a: '#d9d9d9' };
  /** Pending edits, by path key ("" = root, "0 1" = child 1 of child 0). */
  const edits = new Map();
  const uiChannel = new Map(); // path key -> selected channel
  let tfunDragging = false;
  let tfunRenderWanted = false;

  const keyOf = (path) => path.join(' ');
  const isWithin = (key, top) => top === '' || key === top || key.startsWith(`${top} `);

  function nodeAt(root, path) {
    let n = root;
    for (const i of path) {
      if (!n) return null;
      if (n.kind === 'Sum' || n.kind === 'SSum') n = n.children && n.children[i] ? n.children[i].tfun : null;
      else if (n.kind === 'Mask') n = i === 0 ? n.mask : i === 1 ? n.input : null;
      else return null;
    }
    return n;
  }
  /** The weight of the node at path within its Sum/SSum parent (undefined otherwise). */
  function weightAt(root, path) {
    if (!path.length) return undefined;
    const parent = nodeAt(root, path.slice(0, -1));
    if (!parent || !(parent.kind === 'Sum' || parent.kind === 'SSum')) return undefined;
    const c = parent.children[path[path.length - 1]];
    return c ? c.weight : undefined;
  }
  function editFor(path, kind) {
    const k = keyOf(path);
    let e = edits.get(k);
    if (!e || e.kind !== kind) {
      e = { kind };
      edits.set(k, e);
    }
    return e;
  }
  /** The node as the editor shows it: the state's values with the pending edits over them. */
  function shown(node, path) {
    const e = edits.get(keyOf(path));
    if (!e || e.kind !== node.kind) return node;
    const out = Object.assign({}, node);
    for (const c of CHANNELS) if (e[c]) out[c] = e[c];
    for (const f of ['volume', 'mask_weight', 'input_weight', 'min', 'max', 'color', 'inside']) if (e[f] !== undefined) out[f] = e[f];
    return out;
  }

  /** The Tcl commands that make the state's tree equal to the edited one at `top` and below. */
  function commandsFor(top) {
    const cmds = [];
    const keys = Array.from(edits.keys()).filter((k) => isWithin(k, top));
    keys.sort((a, b) => (a.split(' ').length - b.split(' ').length) || (a < b ? -1 : a > b ? 1 : 0));
    for (const k of keys) {
      const e = edits.get(k);
      const path = k === '' ? [] : k.split(' ').map(Number);
      const node = S && S.tfun ? nodeAt(S.tfun, path) : null;
      if (!node || node.kind !== e.kind) continue;
      const w = weightAt(S.tfun, path);
      if (e.weight !== undefined && w !== undefined && Number(e.weight) !== w) cmds.push(['tfun', 'set_weight', k, String(e.weight)]);
      if (e.volume !== undefined && Number(e.volume) !== node.volume) cmds.push(['tfun', 'set_volume', k, String(e.volume)]);
      for (const c of CHANNELS) {
        if (!e[c]) continue;
        let first = -1;
        let last = -1;
        for (let i = 0; i < 256; i++) {
          if (e[c][i] !== node[c][i]) {
            if (first < 0) first = i;
            last = i;
          }
        }
        if (first >= 0) cmds.push(['tfun', 'set_entries', k, c, String(first), ...e[c].slice(first, last + 1).map(String)]);
      }
      for (const f of ['mask_weight', 'input_weight']) {
        if (e[f] !== undefined && Number(e[f]) !== node[f]) cmds.push(['tfun', 'set_param', k, f, String(e[f])]);
      }
      for (const f of ['min', 'max', 'color']) {
        if (e[f] !== undefined && e[f].some((v, i) => Number(v) !== node[f][i])) cmds.push(['tfun', 'set_param', k, f, ...e[f].map(String)]);
      }
      if (e.inside !== undefined && e.inside !== node.inside) cmds.push(['tfun', 'set_param', k, 'inside', e.inside ? '1' : '0']);
    }
    return cmds;
  }

  function pendingCount(top) {
    return commandsFor(top).length;
  }

  async function setPanel(top, errorEl) {
    const cmds = commandsFor(top);
    if (!cmds.length) {
      // Nothing differs: still a Set (the flag that makes the next render rebuild).
      showError(errorEl, '');
      for (const k of Array.from(edits.keys())) if (isWithin(k, top)) edits.delete(k);
      renderTfun();
      return;
    }
    const r = await tclSeq(cmds, { errorEl });
    if (r.ok) {
      for (const k of Array.from(edits.keys())) if (isWithin(k, top)) edits.delete(k);
      showError('#tfun-error', '');
    } else {
      showError('#tfun-error', r.error);
    }
    renderTfun();
  }
  function resetPanel(top) {
    for (const k of Array.from(edits.keys())) if (isWithin(k, top)) edits.delete(k);
    renderTfun();
  }

  function renderTfun() {
    if (tfunDragging) {
      tfunRenderWanted = true;
      return;
    }
    tfunRenderWanted = false;
    const tree = $('#tfun-tree');
    const scroll = tree.scrollTop;
    tree.textContent = '';
    const t = S && S.tfun;
    if (!t) {
      tree.append(el('div', { class: 'empty', text: S && S.volumes && S.volumes.length
        ? 'No transfer function. Create one (New …) or open a .tfn file.'
        : 'No transfer function. Load a data volume first (File → Open Data File).' }));
    } else {
      // Forget edits whose node went away or changed kind.
      for (const [k, e] of Array.from(edits.entries())) {
        const n = nodeAt(t, k === '' ? [] : k.split(' ').map(Number));
        if (!n || n.kind !== e.kind) edits.delete(k);
      }
      tree.append(panel(t, [], null));
    }
    tree.scrollTop = scroll;
    updatePendingNote();
  }
  function updatePendingNote() {
    const n = S && S.tfun ? pendingCount('') : 0;
    const note = $('#tfun-pending');
    note.hidden = !n;
    note.textContent = `${n} change${n === 1 ? '' : 's'} not Set`;
    $('#tfun-set-all').disabled = !(S && S.tfun);
    $('#tfun-reset-all').disabled = !n;
    for (const p of $$('.tf-panel')) {
      const k = p.dataset.path;
      const own = edits.has(k) && commandsFor(k).some((c) => c[2] === k);
      p.classList.toggle('pending', own);
    }
  }
  onState(() => renderTfun());

  function numInput(value, cls, onchange, title) {
    const i = el('input', { type: 'text', class: `num ${cls || ''}`, value: value === undefined ? '' : String(value), title });
    i.addEventListener('change', () => onchange(i.value.trim(), i));
    i.addEventListener('keydown', (e) => {
      if (e.key === 'Enter') i.dispatchEvent(new Event('change'));
    });
    return i;
  }

  function panel(node, path, parentKind) {
    const k = keyOf(path);
    const view = shown(node, path);
    const e = edits.get(k);
    const errLine = el('div', { class: 'win-error tf-error' });
    const p = el('div', { class: 'tf-panel', dataset: { path: k, kind: node.kind } });
    // head: kind, weight, buttons
    const head = el('div', { class: 'tf-head' });
    head.append(el('span', { class: 'tf-kind', text: node.kind }));
    head.append(el('span', { class: 'tf-path', text: path.length ? `{${k}}` : 'top' }));
    const w = weightAt(S.tfun, path);
    const shownW = e && e.weight !== undefined ? e.weight : w;
    const weight = numInput(shownW === undefined ? '' : fmt(shownW, 7), 'tf-weight', (v) => {
      if (v === '' || !isFinite(Number(v))) {
        showError(errLine, `bad weight "${v}": must be a number`);
        return;
      }
      showError(errLine, '');
      editFor(path, node.kind).weight = v;
      updatePendingNote();
    }, path.length ? (parentKind === 'Mask' ? 'Set on the Mask panel' : 'Weight in the parent sum') : 'The top node has no weight');
    weight.disabled = w === undefined;
    if (weight.disabled) weight.placeholder = '—';
    head.append(el('span', { class: 'label', text: 'weight' }), weight);
    head.append(el('span', { class: 'fill' }));
    if (node.kind === 'Sum' || node.kind === 'SSum' || (node.kind === 'Mask' && (!node.mask || !node.input))) {
      const kindSel = el('select', { class: 'tf-add-kind', title: 'Kind of the new child (or a .tfn file)' },
        KINDS.map((x) => el('option', { value: x, text: x })), el('option', { value: 'file', text: 'from file…' }));
      kindSel.value = 'Table';
      head.append(kindSel);
      head.append(el('button', {
        type: 'button', class: 'mini tf-add', text: 'Add', title: 'Append a default child of this kind, or one read from a .tfn file',
        onclick: () => {
          if (kindSel.value !== 'file') {
            tcl(['tfun', 'add', k, kindSel.value], { errorEl: errLine });
            return;
          }
          fileDialog({
            title: 'Add Transfer Function from File', ok: 'Add', filter: 'tfn',
            run: (f) => tcl(['tfun', 'add_file', k, { path: f }], { errorEl: '#file-error' }),
          });
        },
      }));
    }
    head.append(el('span', { class: 'tf-gap' }));
    head.append(el('button', {
      type: 'button', class: 'mini tf-save', text: 'Save…', title: 'Write this subtree as a .tfn file',
      onclick: () => fileDialog({
        title: `Save ${node.kind}${path.length ? ` {${k}}` : ''}`, ok: 'Save', filter: 'tfn', save: true, name: `${node.kind.toLowerCase()}.tfn`,
        run: (f) => tcl(['tfun', 'save', k, { path: f }], { errorEl: '#file-error' }),
      }),
    }));
    head.append(el('button', {
      type: 'button', class: 'mini danger tf-delete', text: 'Delete', title: path.length ? 'Remove this node' : 'Remove the whole transfer function',
      onclick: () => tcl(['tfun', 'delete', k], { errorEl: errLine }),
    }));
    head.append(el('button', { type: 'button', class: 'mini tf-reset', text: 'Reset', title: 'Forget this panel\'s and its children\'s edits', onclick: () => resetPanel(k) }));
    head.append(el('button', { type: 'button', class: 'mini primary tf-set', text: 'Set', title: 'Apply this panel and its children', onclick: () => setPanel(k, errLine) }));
    head.append(el('button', { type: 'button', class: 'mini tf-help', text: '?', title: 'Help', onclick: () => showHelp(`tfun-${node.kind}`) }));
    p.append(head);

    const content = el('div', { class: 'tf-content' });
    switch (node.kind) {
      case 'Table':
      case 'GradTable':
        content.append(tablePanel(node, view, path, errLine));
        break;
      case 'Sum':
      case 'SSum': {
        const kids = el('div', { class: 'tf-children' });
        (node.children || []).forEach((c, i) => kids.append(panel(c.tfun, [...path, i], node.kind)));
        if (!(node.children || []).length) kids.append(el('div', { class: 'tf-empty-slot', text: 'No children: Add one.' }));
        content.append(kids);
        content.classList.add('tf-content-sum');
        break;
      }
      case 'Mask':
        content.append(maskPanel(node, view, path, errLine));
        break;
      case 'Block':
        content.append(blockPanel(node, view, path, errLine));
        break;
      case 'BoundBox':
        content.append(el('div', { class: 'small dim', text: 'Draws the edges of the data volume\'s box. No parameters.' }));
        break;
      default:
        content.append(el('div', { class: 'small dim', text: `(${node.kind}: not editable here)` }));
    }
    p.append(content, errLine);
    return p;
  }

  function maskPanel(node, view, path, errLine) {
    const box = el('div');
    const row = el('div', { class: 'field-row' });
    for (const f of ['mask_weight', 'input_weight']) {
      row.append(el('span', { class: 'label', text: f === 'mask_weight' ? 'Mask weight' : 'Input weight' }));
      row.append(numInput(fmt(view[f], 7), `tf-${f.replace('_', '-')}`, (v) => {
        if (v === '' || !isFinite(Number(v))) {
          showError(errLine, `bad ${f} "${v}": must be a number`);
          return;
        }
        showError(errLine, '');
        editFor(path, 'Mask')[f] = v;
        updatePendingNote();
      }));
    }
    box.append(row);
    const kids = el('div', { class: 'tf-children' });
    [['mask', 0, 'Mask'], ['input', 1, 'Input']].forEach(([slot, i, label]) => {
      kids.append(el('div', { class: 'sub-head', text: `${label} child` }));
      if (node[slot]) kids.append(panel(node[slot], [...path, i], 'Mask'));
      else kids.append(el('div', { class: 'tf-empty-slot', text: `(empty: Add fills it)` }));
    });
    box.append(kids);
    return box;
  }

  function blockPanel(node, view, path, errLine) {
    const grid = el('div', { class: 'tf-params' });
    const swatch = el('span', { class: 'tf-swatch' });
    const paint = (c) => { swatch.style.background = `rgba(${c[0]},${c[1]},${c[2]},${c[3] / 255})`; };
    paint(view.color);
    const row = (label, field, names, parse, cls) => {
      grid.append(el('span', { class: 'label', text: label }));
      names.forEach((n, i) => {
        const inp = numInput(fmt(view[field][i], 7), `${cls}`, (v) => {
          const x = parse(v);
          if (x === null) {
            showError(errLine, `bad ${field} ${n} "${v}"`);
            return;
          }
          showError(errLine, '');
          const e = editFor(path, 'Block');
          e[field] = (e[field] || view[field].slice()).slice();
          e[field][i] = x;
          if (field === 'color') paint(e.color);
          updatePendingNote();
        }, `${field} ${n}`);
        inp.dataset.i = String(i);
        grid.append(inp);
      });
      if (names.length < 4) grid.append(field === 'color' ? swatch : el('span'));
    };
    const frac = (v) => (v !== '' && isFinite(Number(v)) && Number(v) >= 0 && Number(v) <= 1 ? Number(v) : null);
    const byte = (v) => (/^\d+$/.test(v) && Number(v) <= 255 ? Number(v) : null);
    row('Min (fraction)', 'min', ['x', 'y', 'z'], frac, 'tf-block-min');
    row('Max (fraction)', 'max', ['x', 'y', 'z'], frac, 'tf-block-max');
    row('Colour (0–255)', 'color', ['r', 'g', 'b', 'a'], byte, 'tf-block-color');
    const box = el('div', {}, grid);
    const inside = el('input', { type: 'checkbox', class: 'tf-block-inside' });
    inside.checked = !!view.inside;
    inside.addEventListener('change', () => {
      editFor(path, 'Block').inside = inside.checked;
      updatePendingNote();
    });
    box.append(el('div', { class: 'field-row' }, swatch.parentNode ? '' : swatch,
      el('label', { class: 'check small' }, inside, 'colour the inside of the block (off: the outside)')));
    const dims = S.volumes && S.volumes[0] ? S.volumes[0].dims : null;
    if (dims) {
      box.append(el('div', { class: 'small dim', text: `fractions of the volume: voxel p of n is p/(n−1); first volume ${dims.join('×')}` }));
    }
    return box;
  }

  /** Table value → graph row (§10.3: y = (101·(255 − v)) >> 8, 0 = top). */
  const valueToY = (v) => (101 * (255 - v)) >> 8;
  /** Graph row → value (§10.3: v = min(255, ⌊256·(100 − y)/100⌋)). */
  const yToValue = (y) => Math.min(255, Math.floor((256 * (100 - y)) / 100));

  function tablePanel(node, view, path, errLine) {
    const k = keyOf(path);
    const box = el('div');
    const tools = el('div', { class: 'tf-table-tools' });
    // data volume selector
    const vsel = el('select', { class: 'tf-volume', title: 'The data volume this table reads' });
    const vols = S.volumes || [];
    vols.forEach((v) => vsel.append(el('option', { value: v.index, text: `${v.index}: ${v.name}` })));
    if (!vols.find((v) => v.index === view.volume)) {
      vsel.prepend(el('option', { value: view.volume, text: view.volume === 0 ? '(first volume)' : `(${view.volume}: not loaded → first)` }));
    }
    vsel.value = String(view.volume);
    vsel.addEventListener('change', () => {
      editFor(path, node.kind).volume = Number(vsel.value);
      updatePendingNote();
    });
    tools.append(el('span', { class: 'label', text: 'Volume' }), vsel);
    // channel selector
    const ch = uiChannel.get(k) || 'a';
    const chs = el('span', { class: 'tf-chs', title: 'The component the mouse edits' });
    for (const c of CHANNELS) {
      chs.append(el('button', {
        type: 'button', class: `tf-ch${c === ch ? ' on' : ''}`, dataset: { ch: c }, text: c.toUpperCase(),
        onclick: () => {
          uiChannel.set(k, c);
          for (const b of $$('button', chs)) b.classList.toggle('on', b.dataset.ch === c);
          graph.dataset.channel = c;
          draw();
        },
      }));
    }
    tools.append(el('span', { class: 'label', text: 'Component' }), chs);
    const readout = el('span', { class: 'tf-readout' });
    tools.append(readout);
    box.append(tools);

    const bar = el('canvas', { class: 'tf-bar', width: 256, height: 2, title: 'The table\'s colour (top) and colour × opacity (bottom)' });
    const graph = el('canvas', { class: 'tf-canvas', width: 256, height: 101, dataset: { channel: ch } });
    box.append(el('div', { class: 'tf-graph' }, bar, graph));

    const current = () => shown(node, path);
    function draw() {
      const t = current();
      const c = graph.dataset.channel;
      const g = graph.getContext('2d');
      g.fillStyle = '#0c0d0f';
      g.fillRect(0, 0, 256, 101);
      g.fillStyle = '#1a1d21';
      for (let x = 0; x < 256; x += 32) g.fillRect(x, 0, 1, 101);
      for (let y = 0; y <= 100; y += 25) g.fillRect(0, y, 256, 1);
      // other channels, faint lines
      g.lineWidth = 1;
      for (const o of CHANNELS) {
        if (o === c) continue;
        g.strokeStyle = CH_COLOR[o];
        g.globalAlpha = 0.45;
        g.beginPath();
        for (let x = 0; x < 256; x++) {
          const y = valueToY(t[o][x]) + 0.5;
          if (x) g.lineTo(x + 0.5, y);
          else g.moveTo(0.5, y);
        }
        g.stroke();
      }
      g.globalAlpha = 1;
      // the selected channel: filled
      for (let x = 0; x < 256; x++) {
        const y = valueToY(t[c][x]);
        g.fillStyle = CH_COLOR[c];
        g.globalAlpha = 0.28;
        g.fillRect(x, y, 1, 101 - y);
        g.globalAlpha = 1;
        g.fillRect(x, y, 1, 1);
      }
      // bar: rgb, then rgb·a over black
      const bg = bar.getContext('2d');
      const img = bg.createImageData(256, 2);
      for (let x = 0; x < 256; x++) {
        const a = t.a[x] / 255;
        img.data.set([t.r[x], t.g[x], t.b[x], 255], 4 * x);
        img.data.set([Math.round(t.r[x] * a), Math.round(t.g[x] * a), Math.round(t.b[x] * a), 255], 4 * (256 + x));
      }
      bg.putImageData(img, 0, 0);
    }
    const cell = (e) => {
      const r = graph.getBoundingClientRect();
      const bx = graph.clientLeft;
      const by = graph.clientTop;
      const x = Math.floor(((e.clientX - r.left - bx) * 256) / graph.clientWidth);
      const y = Math.floor(((e.clientY - r.top - by) * 101) / graph.clientHeight);
      return [clamp(x, 0, 255), clamp(y, 0, 100)];
    };
    let last = null;
    const paintAt = (x, y) => {
      const c = graph.dataset.channel;
      const ed = editFor(path, node.kind);
      if (!ed[c]) ed[c] = node[c].slice();
      const [x0, y0] = last || [x, y];
      const n = Math.abs(x - x0);
      for (let i = 0; i <= n; i++) {
        const xi = n ? x0 + Math.sign(x - x0) * i : x;
        const yi = n ? Math.round(y0 + ((y - y0) * i) / n) : y;
        ed[c][xi] = yToValue(yi);
      }
      last = [x, y];
      readout.textContent = `entry ${x}: ${c} = ${ed[c][x]}`;
      draw();
    };
    graph.addEventListener('pointerdown', (e) => {
      if (e.button !== 0) return;
      e.preventDefault();
      graph.setPointerCapture(e.pointerId);
      tfunDragging = true;
      last = null;
      const [x, y] = cell(e);
      paintAt(x, y);
    });
    graph.addEventListener('pointermove', (e) => {
      const [x, y] = cell(e);
      if (tfunDragging && last) paintAt(x, y);
      else {
        const t = current();
        readout.textContent = `entry ${x}: ${t.r[x]} ${t.g[x]} ${t.b[x]} ${t.a[x]}`;
      }
    });
    const end = () => {
      if (!tfunDragging) return;
      tfunDragging = false;
      last = null;
      showError(errLine, '');
      if (tfunRenderWanted) renderTfun();
      else updatePendingNote();
    };
    graph.addEventListener('pointerup', end);
    graph.addEventListener('pointercancel', end);
    graph.addEventListener('pointerleave', () => {
      if (!tfunDragging) readout.textContent = '';
    });
    draw();
    return box;
  }

  $('#tfun-new').addEventListener('click', () => tcl(['tfun', 'new', $('#tfun-new-kind').value], { errorEl: '#tfun-error' }));
  $('#tfun-set-all').addEventListener('click', () => setPanel('', '#tfun-error'));
  $('#tfun-reset-all').addEventListener('click', () => resetPanel(''));

  // ------------------------------------------------------------------ Slices (§9.4)
  const sliceViews = [];
  let sliceCount = 0;
  function axisCount(axis) {
    const v = S && S.volumes && S.volumes[0];
    if (!v) return 0;
    return v.dims[{ x: 0, y: 1, z: 2 }[axis]];
  }
  function newSliceView(axis) {
    const w = $('#tpl-slice').content.firstElementChild.cloneNode(true);
    const n = ++sliceCount;
    w.id = `win-slice-${n}`;
    $('#desktop').append(w);
    wireWindow(w);
    const view = { n, w, axis, index: null, alpha: false, inFlight: false, again: false, url: null, loaded: null };
    sliceViews.push(view);
    $('.slice-axis', w).value = axis;
    $('.slice-axis', w).addEventListener('change', (e) => {
      view.axis = e.target.value;
      view.index = null;
      syncSlice(view);
    });
    $('.slice-alpha', w).addEventListener('change', (e) => {
      view.alpha = e.target.checked;
      fetchSlice(view);
    });
    $('.slice-zoom', w).addEventListener('change', () => zoomSlice(view));
    const range = $('.slice-range', w);
    const num = $('.slice-index', w);
    range.addEventListener('input', () => {
      view.index = Number(range.value);
      num.value = range.value;
      fetchSlice(view);
    });
    num.addEventListener('change', () => {
      if (num.value.trim() === '') return;
      const c = axisCount(view.axis);
      view.index = clamp(Math.round(Number(num.value)) || 1, 1, Math.max(1, c));
      syncSlice(view);
    });
    w.addEventListener('win-close', () => {
      const i = sliceViews.indexOf(view);
      if (i >= 0) sliceViews.splice(i, 1);
      if (view.url) URL.revokeObjectURL(view.url);
      w.remove();
    });
    openWindow(w);
    syncSlice(view);
    return view;
  }
  function zoomSlice(view) {
    const img = $('.slice-img', view.w);
    const z = Number($('.slice-zoom', view.w).value);
    if (img.naturalWidth) {
      img.style.width = `${img.naturalWidth * z}px`;
      img.style.height = `${img.naturalHeight * z}px`;
    }
  }
  /** Brings a view in line with the state: slider range, index, image. */
  function syncSlice(view) {
    const w = view.w;
    const c = axisCount(view.axis);
    const range = $('.slice-range', w);
    const num = $('.slice-index', w);
    $('.win-caption', w).textContent = `Slice ${view.axis.toUpperCase()}${view.index ? ` = ${view.index}` : ''}`;
    if (!c) {
      $('.slice-empty', w).textContent = 'No data volume loaded.';
      $('.slice-empty', w).hidden = false;
      $('.slice-img', w).hidden = true;
      range.disabled = true;
      num.disabled = true;
      $('.slice-count', w).textContent = '';
      return;
    }
    range.disabled = false;
    num.disabled = false;
    range.max = String(c);
    num.max = String(c);
    // The plane shown first is ⌊n/2⌋ (0-based), i.e. ⌊n/2⌋+1 on the 1-based slider (C-28 fixed).
    if (view.index === null || view.index > c) view.index = Math.floor(c / 2) + 1;
    range.value = String(view.index);
    num.value = String(view.index);
    $('.slice-count', w).textContent = `/ ${c}`;
    fetchSlice(view);
  }
  async function fetchSlice(view) {
    if (view.inFlight) {
      view.again = true;
      return;
    }
    if (!axisCount(view.axis) || !view.index) return;
    view.inFlight = true;
    const w = view.w;
    const want = { axis: view.axis, index: view.index, alpha: view.alpha ? 1 : 0, serial: S ? S.serial : 0 };
    $('.win-caption', w).textContent = `Slice ${want.axis.toUpperCase()} = ${want.index}`;
    try {
      const r = await fetch(api('/api/slice.png', want), { headers: HEADERS });
      if (r.ok) {
        const blob = await r.blob();
        const img = $('.slice-img', w);
        const url = URL.createObjectURL(blob);
        await new Promise((res) => {
          img.onload = res;
          img.onerror = res;
          img.src = url;
        });
        if (view.url) URL.revokeObjectURL(view.url);
        view.url = url;
        img.hidden = false;
        $('.slice-empty', w).hidden = true;
        img.dataset.axis = want.axis;
        img.dataset.index = String(want.index);
        img.dataset.alpha = String(want.alpha);
        img.dataset.serial = String(want.serial);
        zoomSlice(view);
        showError($('.slice-error', w), '');
      } else {
        const j = await r.json().catch(() => null);
        showError($('.slice-error', w), (j && j.error) || `HTTP ${r.status}`);
        $('.slice-img', w).hidden = true;
        $('.slice-empty', w).hidden = false;
        $('.slice-empty', w).textContent = 'No slice.';
      }
    } catch (e) {
      showError($('.slice-error', w), `slice: ${e.message || e}`);
    } finally {
      view.inFlight = false;
    }
    if (view.again) {
      view.again = false;
      fetchSlice(view);
    }
  }
  let sliceSerial = null;
  onState((s) => {
    if (s.serial === sliceSerial) return;
    sliceSerial = s.serial;
    for (const v of sliceViews) syncSlice(v);
  });

  // ------------------------------------------------------------------ Logger
  const logLines = [];
  const logTags = new Set();
  const MAX_LOG = 5000;
  const logEl = $('#log-lines');
  function logTag(line) {
    const m = /^\[([^\]]+)\]/.exec(line);
    return m ? m[1] : '';
  }
  function logMatches(l) {
    const f = $('#log-filter').value;
    const q = $('#log-search').value.trim().toLowerCase();
    if (f && l.tag !== f) return false;
    if (q && !l.line.toLowerCase().includes(q)) return false;
    return true;
  }
  function logNode(l) {
    const cls = /error|fail|panic/i.test(l.line) ? ' err' : /abort|warn/i.test(l.line) ? ' warn' : '';
    const d = el('div', { class: `log-line${cls}` });
    if (l.tag) {
      d.append(el('span', { class: 'tag', text: `[${l.tag}]` }), l.line.slice(l.tag.length + 2));
    } else d.textContent = l.line;
    return d;
  }
  function rebuildLog() {
    logEl.textContent = '';
    const frag = document.createDocumentFragment();
    for (const l of logLines) if (logMatches(l)) frag.append(logNode(l));
    logEl.append(frag);
    logCount();
    if ($('#log-follow').checked) logEl.scrollTop = logEl.scrollHeight;
  }
  function logCount() {
    $('#log-count').textContent = `${logEl.childElementCount} / ${logLines.length} lines`;
  }
  function onLog(ev) {
    const line = String(ev.line || '');
    const l = { line, tag: logTag(line) };
    logLines.push(l);
    if (l.tag && !logTags.has(l.tag)) {
      logTags.add(l.tag);
      const sel = $('#log-filter');
      const cur = sel.value;
      const opts = Array.from(logTags).sort((a, b) => a.localeCompare(b, undefined, { numeric: true }));
      sel.textContent = '';
      sel.append(el('option', { value: '', text: 'all' }));
      for (const t of opts) sel.append(el('option', { value: t, text: t }));
      sel.value = cur;
    }
    if (logLines.length > MAX_LOG) {
      logLines.splice(0, logLines.length - MAX_LOG);
      rebuildLog();
    } else if (logMatches(l)) {
      logEl.append(logNode(l));
      logCount();
      if ($('#log-follow').checked) logEl.scrollTop = logEl.scrollHeight;
    } else logCount();
    message('log', '', line);
  }
  $('#log-filter').addEventListener('change', rebuildLog);
  $('#log-search').addEventListener('input', rebuildLog);
  $('#log-clear').addEventListener('click', () => {
    logLines.length = 0;
    rebuildLog();
  });

  // ------------------------------------------------------------------ Console
  const conOut = $('#console-output');
  const conIn = $('#console-input');
  const history = [];
  let histPos = 0;
  let histDraft = '';
  /** Whether the text is a complete Tcl command (braces, brackets and quotes closed). */
  function complete(text) {
    let brace = 0;
    let bracket = 0;
    let quote = false;
    for (let i = 0; i < text.length; i++) {
      const c = text[i];
      if (c === '\\') {
        i++;
        continue;
      }
      if (brace > 0) {
        if (c === '{') brace++;
        else if (c === '}') brace--;
        continue;
      }
      if (quote) {
        if (c === '"') quote = false;
        else if (c === '[') bracket++;
        else if (c === ']' && bracket) bracket--;
        continue;
      }
      if (c === '{') brace++;
      else if (c === '"') quote = true;
      else if (c === '[') bracket++;
      else if (c === ']' && bracket) bracket--;
    }
    return brace === 0 && bracket === 0 && !quote && !/\\$/.test(text);
  }
  function conPrint(cls, text) {
    conOut.append(el('div', { class: cls, text }));
    conOut.scrollTop = conOut.scrollHeight;
  }
  function autoGrow() {
    conIn.style.height = 'auto';
    conIn.style.height = `${Math.min(conIn.scrollHeight, 120)}px`;
  }
  async function conRun() {
    const text = conIn.value;
    if (!text.trim()) {
      conPrint('in', '');
      conIn.value = '';
      return;
    }
    text.split('\n').forEach((l, i) => conPrint(i ? 'in cont' : 'in', l));
    history.push(text);
    histPos = history.length;
    conIn.value = '';
    autoGrow();
    $('#console-prompt').textContent = '%';
    conIn.disabled = true;
    try {
      const r = await tclScript(text, { source: 'console' });
      if (r.ok) {
        if (r.result !== undefined && r.result !== '') conPrint('out', r.result);
      } else conPrint('err', r.error);
      conOut.dataset.count = String(Number(conOut.dataset.count || 0) + 1);
    } finally {
      conIn.disabled = false;
      conIn.focus();
    }
  }
  conIn.addEventListener('keydown', (e) => {
    if (e.key === 'Enter' && !e.shiftKey) {
      if (complete(conIn.value)) {
        e.preventDefault();
        conRun();
      } else {
        $('#console-prompt').textContent = '>';
      }
    } else if (e.key === 'ArrowUp') {
      const before = conIn.value.slice(0, conIn.selectionStart);
      if (before.includes('\n') || !history.length) return;
      e.preventDefault();
      if (histPos === history.length) histDraft = conIn.value;
      histPos = Math.max(0, histPos - 1);
      conIn.value = history[histPos];
      autoGrow();
    } else if (e.key === 'ArrowDown') {
      const after = conIn.value.slice(conIn.selectionEnd);
      if (after.includes('\n') || histPos >= history.length) return;
      e.preventDefault();
      histPos++;
      conIn.value = histPos === history.length ? histDraft : history[histPos];
      autoGrow();
    }
  });
  conIn.addEventListener('input', autoGrow);
  $('#win-console').addEventListener('win-open', () => setTimeout(() => conIn.focus(), 0));
  $('#win-console .console-body').addEventListener('click', (e) => {
    if (!e.target.closest('textarea') && !window.getSelection().toString()) conIn.focus();
  });
  conPrint('out', 'VFleet Tcl console: the same session as the scripts, the REPL and every page. Try: help');

  // ------------------------------------------------------------------ start
  if (!TOKEN) message('error', 'gui', 'no access token in the URL: open the URL that vfleet --gui printed');
  setConn('', 'connecting…');
  fetchState();
  connect();
  window.addEventListener('resize', () => {
    for (const w of $$('.window:not([hidden])')) {
      const r = w.getBoundingClientRect();
      if (r.left > window.innerWidth - 60) w.style.left = `${Math.max(0, window.innerWidth - r.width - 10)}px`;
    }
  });
  // For tests and for the curious: the last state and the page's own bookkeeping.
  window.vfleet = {
    get state() { return S; },
    get serial() { return lastSerial; },
    pendingCommands: (key = '') => commandsFor(key),
    previewFrames: () => preview.frames,
    openWindow, showHelp, runAction,
  };
})();

// VFleet GUI: the Logger window: the log events' lines, filtered by source and text (and
// copied to the message area).
(() => {
  'use strict';

  const V = window.vfleet;
  const { $, el, message } = V;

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
    for (const l of logLines) {
      l.node = logMatches(l) ? logNode(l) : null;
      if (l.node) frag.append(l.node);
    }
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
    // Past MAX_LOG the oldest line goes, and its row with it (no rebuild of the list).
    while (logLines.length > MAX_LOG) {
      const old = logLines.shift();
      if (old.node && old.node.parentNode === logEl) old.node.remove();
    }
    if (logMatches(l)) {
      l.node = logNode(l);
      logEl.append(l.node);
      if ($('#log-follow').checked) logEl.scrollTop = logEl.scrollHeight;
    }
    logCount();
    message('log', '', line);
  }
  $('#log-filter').addEventListener('change', rebuildLog);
  $('#log-search').addEventListener('input', rebuildLog);
  $('#log-clear').addEventListener('click', () => {
    logLines.length = 0;
    rebuildLog();
  });

  Object.assign(V, { onLog });
})();

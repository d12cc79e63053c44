// VFleet GUI: the Tcl Console window: the same interpreter as scripts and the REPL, with
// continuation lines and a history.
(() => {
  'use strict';

  const V = window.vfleet;
  const { $, el, tclScript } = V;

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
})();

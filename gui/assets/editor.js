// VFleet GUI: the Transfer Function Editor (§10.2, §10.3): one panel per node, edits kept
// on the page until Set, and the tfun commands that Set sends.
(() => {
  'use strict';

  const V = window.vfleet;
  const { $, $$, el, fmt, clamp, onState, showError, tcl, tclSeq, fileDialog, showHelp } = V;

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
      const node = V.state && V.state.tfun ? nodeAt(V.state.tfun, path) : null;
      if (!node || node.kind !== e.kind) continue;
      const w = weightAt(V.state.tfun, path);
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
    const t = V.state && V.state.tfun;
    if (!t) {
      tree.append(el('div', { class: 'empty', text: V.state && V.state.volumes && V.state.volumes.length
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
    const n = V.state && V.state.tfun ? pendingCount('') : 0;
    const note = $('#tfun-pending');
    note.hidden = !n;
    note.textContent = `${n} change${n === 1 ? '' : 's'} not Set`;
    $('#tfun-set-all').disabled = !(V.state && V.state.tfun);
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
    const w = weightAt(V.state.tfun, path);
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
      // The grid has four columns: a three-field row gets a filler.
      if (names.length < 4) grid.append(el('span'));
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
    box.append(el('div', { class: 'field-row' }, swatch,
      el('label', { class: 'check small' }, inside, 'colour the inside of the block (off: the outside)')));
    const dims = V.state.volumes && V.state.volumes[0] ? V.state.volumes[0].dims : null;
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
    const vols = V.state.volumes || [];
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
  const pendingCommands = (key = '') => commandsFor(key);

  Object.assign(V, { pendingCommands });
})();

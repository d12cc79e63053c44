// VFleet GUI: the file browser (the Open and Save dialogs of the menus, the editor and the
// camera list: GET /api/files, paths relative to --root), the Open Data File options
// (load_data's format, raw layout, physical lengths), Free DataVolume and Free Size.
(() => {
  'use strict';

  const V = window.vfleet;
  const { $, $$, el, api, HEADERS, message, showError, tcl, openWindow, closeWindow } = V;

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
    $('#file-dir').title = V.state && V.state.root ? `${V.state.root}/${fileState.dir === '.' ? '' : fileState.dir}` : '';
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
  function openFree() {
    const sel = $('#free-volume');
    sel.textContent = '';
    for (const v of (V.state && V.state.volumes) || []) {
      sel.append(el('option', { value: v.index, text: `${v.index}: ${v.name} (${v.dims.join('×')})` }));
    }
    if (V.selectedVolume) sel.value = String(V.selectedVolume);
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
    if (V.state && V.state.size) {
      $('#size-w').value = V.state.size[0];
      $('#size-h').value = V.state.size[1];
    }
  });
  $('#size-ok').addEventListener('click', async () => {
    const r = await tcl(['resize_image', $('#size-w').value.trim(), $('#size-h').value.trim()], { errorEl: '#size-error' });
    if (r.ok) closeWindow($('#win-size'));
  });

  Object.assign(V, { fileDialog, loadOptions, openFree });
})();

// VFleet GUI: the main window: the data-volume list, the session panel, the image (zoom,
// the main error line), Tear Off Image, and the shift drag in the image.
(() => {
  'use strict';

  const V = window.vfleet;
  const { $, $$, el, api, HEADERS, fmt, onState, message, tcl, go } = V;

  // ------------------------------------------------------------------ main window: volumes, session
  V.selectedVolume = null; // 1-based: the volume clicked in the list (Free DataVolume's choice)
  onState((s) => {
    const list = $('#volume-list');
    list.textContent = '';
    const vols = s.volumes || [];
    if (!vols.length) list.append(el('li', { class: 'empty', text: 'No data loaded' }));
    if (V.selectedVolume && !vols.find((v) => v.index === V.selectedVolume)) V.selectedVolume = null;
    for (const v of vols) {
      const li = el('li', { dataset: { index: v.index }, title: `${v.path || ''}\n${v.description || ''}` },
        el('div', { class: 'vname', text: `${v.index}. ${v.name}` }),
        el('div', { class: 'vmeta', text: `${(v.dims || []).join(' × ')}${v.description ? `  ${v.description}` : ''}` }));
      if (v.index === V.selectedVolume) li.classList.add('selected');
      li.addEventListener('click', () => {
        V.selectedVolume = v.index;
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
        V.imageShown(); // the trackball's drag preview gives way to it
      };
      pre.onerror = () => message('error', 'gui', `cannot load image ${serial}`);
      pre.src = url;
    }
    $('#image-caption').textContent = `image ${im.serial} · ${im.width} × ${im.height} · ${fmt(im.render_ms, 4)} ms${im.aborted ? ' · aborted' : ''}`;
  });

  /** Shows the image at the zoom chosen (1×, 2×, 3×, or fitted to the area). */
  function applyZoom() {
    const z = $('#image-zoom').value;
    const w = mainImg.naturalWidth || (V.state && V.state.image && V.state.image.width) || 0;
    const h = mainImg.naturalHeight || (V.state && V.state.image && V.state.image.height) || 0;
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
    if (!V.state || !V.state.image) return;
    const im = V.state.image;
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
      if (!V.state || !V.state.image) return;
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

  Object.assign(V, { tearOff });
})();

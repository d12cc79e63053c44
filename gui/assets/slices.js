// VFleet GUI: the slice views (§9.4): windows made from the slice template, each showing
// GET /api/slice.png for its axis, index and alpha.
(() => {
  'use strict';

  const V = window.vfleet;
  const { $, api, HEADERS, clamp, onState, showError, openWindow, wireWindow } = V;

  // ------------------------------------------------------------------ Slices (§9.4)
  const sliceViews = [];
  let sliceCount = 0;
  function axisCount(axis) {
    const v = V.state && V.state.volumes && V.state.volumes[0];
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
    const want = { axis: view.axis, index: view.index, alpha: view.alpha ? 1 : 0, serial: V.state ? V.state.serial : 0 };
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

  Object.assign(V, { newSliceView });
})();

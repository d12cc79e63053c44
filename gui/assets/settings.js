// VFleet GUI: the Renderer Settings (set_control) and Quality Settings (set_quality)
// windows.
(() => {
  'use strict';

  const V = window.vfleet;
  const { $, $$, fmt, onState, tcl } = V;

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
      if (!r.ok && V.state) t.checked = !!V.state.controls[t.dataset.key];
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
})();

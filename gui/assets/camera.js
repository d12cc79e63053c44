// VFleet GUI: the Camera Controls window: the camera's fields (Set, Revert), dolly and
// twist, and the camera list.
(() => {
  'use strict';

  const V = window.vfleet;
  const { $, $$, el, fmt, onState, showError, tcl, tclSeq, fileDialog } = V;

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
    if (!V.state || !V.state.camera) return;
    if (camDirty && !force) return;
    const t = camTexts(V.state.camera);
    camShown = t;
    for (const k of ['from', 'at', 'up']) camFields[k].forEach((sel, i) => { $(sel).value = t[k][i]; });
    $('#cam-fovea').value = t.fovea;
    $('#cam-fovea-range').value = String(Math.round(V.state.camera.fovea));
    $('#cam-hither').value = t.hither;
    $('#cam-yon').value = t.yon;
    $('#cam-parallel').checked = t.parallel;
    $('#cam-perspective').checked = !t.parallel;
    setCamDirty(false);
    if (!dollyEdited) {
      const c = V.state.camera;
      const d = Math.hypot(c.at[0] - c.from[0], c.at[1] - c.from[1], c.at[2] - c.from[2]);
      $('#cam-dolly-amount').value = fmt(0.1 * d, 4);
    }
  }
  function fillCameraList() {
    const sel = $('#cam-list');
    const prev = sel.selectedIndex;
    sel.textContent = '';
    const list = (V.state && V.state.camera_list) || [];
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
    const n = ((V.state && V.state.camera_list) || []).length;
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
})();

// VFleet GUI: the trackball (§6.4): the sphere drawn turned by the orientation, the drag
// (rotate ANGLE X Y Z on release, then Go! if asked) and the live preview (/api/preview).
(() => {
  'use strict';

  const V = window.vfleet;
  const { $, api, HEADERS, fmt, clamp, onState, showError, tcl, go } = V;

  // ------------------------------------------------------------------ trackball (§6.4)
  const tb = $('#trackball');
  const tbc = tb.getContext('2d');
  const TB_R = 0.8;
  const previewImg = $('#preview-image');
  let trackballDragging = false;
  let hidePreviewOnImage = false; // hide the preview once the image rendered on release shows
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
    const m = (V.state && Array.isArray(V.state.orientation) && V.state.orientation.length === 9) ? V.state.orientation : IDENTITY;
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

  /** The main window shows a new image: the preview gives way to it once the drag is over. */
  function imageShown() {
    if (hidePreviewOnImage && !trackballDragging) {
      previewImg.hidden = true;
      hidePreviewOnImage = false;
    }
  }

  // The live preview: one request in flight, the latest rotation wins.
  const preview = { inFlight: false, wanted: null, generation: 0, frames: 0, t0: 0 };
  function previewSize() {
    const [W, H] = (V.state && V.state.size) || [300, 300];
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
      if ($('#live-preview').checked && V.state && V.state.image && dragRot.angle) {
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
  const previewFrames = () => preview.frames;

  Object.assign(V, { previewFrames, imageShown });
})();

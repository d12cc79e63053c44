// VFleet GUI: the menu bar, the actions its items (and the buttons standing for them)
// run, Go!, the keys (Ctrl+Enter, Esc), and the items enabled by the state.
(() => {
  'use strict';

  const V = window.vfleet;
  const { $, $$, onState, tcl, tclSeq, showError, abort, quit, openWindow, showHelp } = V;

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
        return V.fileDialog({
          title: 'Open Data File', ok: 'Open', kind: 'data', filter: 'data',
          run: (p) => {
            const opts = V.loadOptions();
            if (opts.error) {
              showError('#file-error', opts.error);
              return Promise.resolve({ ok: false });
            }
            return tcl(['load_data', ...opts.words, { path: p }], { errorEl: '#file-error' });
          },
        });
      case 'open-remote':
        return V.fileDialog({
          title: 'Open Remote Data File', ok: 'Open', filter: 'data', allowNew: true,
          run: (p) => tcl(['load_remote_data', { path: p }], { errorEl: '#file-error' }),
        });
      case 'free-data':
        return V.openFree();
      case 'open-tfun':
        return V.fileDialog({
          title: 'Open Transfer Function', ok: 'Open', filter: 'tfn',
          run: (p) => tcl(['load_tfun', { path: p }], { errorEl: '#file-error' }),
        });
      case 'edit-tfun':
        return openWindow('win-tfun');
      case 'save-tfun':
        return V.fileDialog({
          title: 'Save Transfer Function', ok: 'Save', filter: 'tfn', save: true, name: 'tfun.tfn',
          run: (p) => tcl(['save_tfun', { path: p }], { errorEl: '#file-error' }),
        });
      case 'save-image':
        // The chooser is the session's image type once a script or this dialog set one
        // (set_image_type); until then the file's extension picks the format.
        if (V.state && V.state.image_type) $('#file-image-format').value = V.state.image_type;
        return V.fileDialog({
          title: 'Save Image', ok: 'Save', filter: 'image', save: true, kind: 'image', name: 'image.tiff',
          run: (p) => {
            const chosen = $('#file-image-format').value;
            const cmds = [];
            if (V.state && V.state.image_type && V.state.image_type !== chosen) cmds.push(['set_image_type', chosen]);
            // After an aborted render save_image refuses the partial picture unless told
            // -partial: ask, as the command would.
            const img = V.state && V.state.image;
            if (img && img.aborted) {
              if (!window.confirm('The last render was aborted: its picture is partial. Save it anyway?')) return Promise.resolve(false);
              cmds.push(['save_image', { path: p }, '-partial']);
            } else cmds.push(['save_image', { path: p }]);
            return tclSeq(cmds, { errorEl: '#file-error' });
          },
        });
      case 'load-script':
        return V.fileDialog({
          title: 'Load Tcl Script', ok: 'Run', filter: 'tcl',
          run: (p) => tcl(['source', { path: p }], { errorEl: '#file-error' }),
        });
      case 'abort-script':
        return abort();
      case 'save-session':
        return V.fileDialog({
          title: 'Save Session as Script', ok: 'Save', filter: 'tcl', save: true, name: 'session.tcl',
          run: (p) => tcl(['save_session', { path: p }], { errorEl: '#file-error' }),
        });
      case 'quit':
        if (window.confirm('Quit VFleet? The renderers shut down and every page is disconnected.')) {
          quit();
        }
        return undefined;
      case 'go':
        return go();
      case 'abort-render':
        return abort();
      case 'win':
        return openWindow(`win-${args[0]}`);
      case 'slice':
        return V.newSliceView(args[0]);
      case 'tearoff':
        return V.tearOff();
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
      if (V.busy && !e.target.closest('#win-console')) abort();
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

  Object.assign(V, { runAction, go });
})();

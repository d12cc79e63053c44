// VFleet GUI: the start of the page, once every other file is loaded (index.html lists
// them in order): connect to the session and fetch the State.
(() => {
  'use strict';

  const V = window.vfleet;
  const { $$, TOKEN, message, setConn, fetchState, connect } = V;

  // ------------------------------------------------------------------ start
  if (!TOKEN) message('error', 'gui', 'no access token in the URL: open the URL that vfleet --gui printed');
  setConn('', 'connecting…');
  fetchState();
  connect();
  window.addEventListener('resize', () => {
    for (const w of $$('.window:not([hidden])')) {
      const r = w.getBoundingClientRect();
      if (r.left > window.innerWidth - 60) w.style.left = `${Math.max(0, window.innerWidth - r.width - 10)}px`;
    }
  });
  // window.vfleet (made in core.js, filled by every file) is also what tests read: state,
  // serial, pendingCommands(KEY), previewFrames(), openWindow, showHelp, runAction.
})();

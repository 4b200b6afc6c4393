// A classic script that runs before the page's module: if the module graph
// fails to load (pkg/ not built, a file missing), the status line says so.
// (No inline handler: the page's Content-Security-Policy allows none.)
window.addEventListener('error', (e) => {
  if (!(e.target instanceof HTMLScriptElement)) return;
  const status = document.getElementById('status');
  status.textContent = 'Could not load the page script or ../pkg/wheelrail.js: build it with scripts/serve.sh';
  status.classList.add('error');
}, true);

// Service worker of the calculator: after the first load the page works
// offline. It precaches the page's own files (listed, with a build id, in
// ../pkg/build-id.js, written by scripts/build-wasm.sh) in a cache named
// after the build, and drops older caches when a new build activates.
//
// Fetches go to the network first, so an online page is always current (also
// while www/ is being edited); the cache answers when the network does not.
// Only same-origin GET requests are handled; the page makes no others.
/* global WHEELRAIL_BUILD */
importScripts('../pkg/build-id.js');

const CACHE = `wheelrail-${WHEELRAIL_BUILD.id}`;

self.addEventListener('install', (event) => {
  event.waitUntil((async () => {
    const cache = await caches.open(CACHE);
    await cache.addAll(WHEELRAIL_BUILD.files);
    await self.skipWaiting();
  })());
});

self.addEventListener('activate', (event) => {
  event.waitUntil((async () => {
    for (const name of await caches.keys()) {
      if (name.startsWith('wheelrail-') && name !== CACHE) await caches.delete(name);
    }
    await self.clients.claim();
  })());
});

self.addEventListener('fetch', (event) => {
  const req = event.request;
  if (req.method !== 'GET' || new URL(req.url).origin !== self.location.origin) return;
  event.respondWith((async () => {
    const cache = await caches.open(CACHE);
    try {
      const res = await fetch(req);
      if (res.ok) await cache.put(req, res.clone());
      return res;
    } catch (err) {
      // Offline: the permalink's fragment and an ?embed=1 query do not change the file.
      const hit = await cache.match(req, { ignoreSearch: true });
      if (hit) return hit;
      throw err;
    }
  })());
});

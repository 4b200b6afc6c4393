// A small static file server for the documentation-site e2e test
// (tests/e2e/docsite.test.mjs): the headers are the test's to choose, as a
// real host's would be: a Content-Security-Policy, the .wasm MIME type (a host
// that serves it as application/octet-stream exercises the wasm-bindgen
// glue's fallback), no caching (each phase of the test sees what it set).
import { createServer } from 'node:http';
import { readFile, stat } from 'node:fs/promises';
import { extname, join, normalize, sep } from 'node:path';

const TYPES = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8', '.json': 'application/json', '.csv': 'text/csv; charset=utf-8',
  '.svg': 'image/svg+xml', '.png': 'image/png', '.ico': 'image/x-icon', '.txt': 'text/plain; charset=utf-8',
  '.woff2': 'font/woff2', '.xml': 'application/xml', '.wasm': 'application/wasm',
};

/**
 * Serves `root` on `bind` (a free port), its origin named `http://name:port`
 * (localhost and 127.0.0.1 are two origins to the browser). Options:
 *   only      top-level folders that may be served (others: 404), e.g. ['www', 'pkg']
 *   headers   extra response headers for every response (e.g. the CSP), or a function of the path
 *   wasmType  the Content-Type of .wasm files (settable later: server.wasmType = …)
 * Resolves to { origin, wasmType, requests, close() }; `requests` lists every path asked for.
 */
export async function serve(root, { bind = '127.0.0.1', name = bind, only = null, headers = {}, wasmType = 'application/wasm' } = {}) {
  const self = { origin: '', wasmType, requests: [] };
  const server = createServer(async (req, res) => {
    const path = decodeURIComponent(new URL(req.url, 'http://x').pathname);
    self.requests.push(path);
    const rel = normalize(path).replace(/^[/\\]+/, '');
    const top = rel.split(sep)[0];
    if (rel.startsWith('..') || (only && !only.includes(top))) return send(res, 404, 'not served here');
    let file = join(root, rel);
    try {
      if ((await stat(file)).isDirectory()) {
        if (!path.endsWith('/')) {
          res.writeHead(301, { Location: `${path}/` });
          return res.end();
        }
        file = join(file, 'index.html');
      }
      const body = await readFile(file);
      const ext = extname(file);
      const extra = typeof headers === 'function' ? headers(path) : headers;
      res.writeHead(200, {
        'Content-Type': ext === '.wasm' ? self.wasmType : (TYPES[ext] ?? 'application/octet-stream'),
        'Cache-Control': 'no-store',
        ...extra,
      });
      res.end(req.method === 'HEAD' ? undefined : body);
    } catch {
      send(res, 404, 'not found');
    }
  });
  await new Promise((ok, fail) => server.once('error', fail).listen(0, bind, ok));
  self.origin = `http://${name}:${server.address().port}`;
  self.close = () => new Promise((ok) => {
    server.closeAllConnections();
    server.close(ok);
  });
  return self;
}

function send(res, status, text) {
  res.writeHead(status, { 'Content-Type': 'text/plain; charset=utf-8', 'Cache-Control': 'no-store' });
  res.end(text);
}

// Builds the documentation site of tests/e2e/docsite.test.mjs with MkDocs
// (Material theme; installed into .tools/docsite-venv by scripts/setup.sh),
// and the strict Content-Security-Policy such a site sets.
import { execFile } from 'node:child_process';
import { createHash } from 'node:crypto';
import { cpSync, existsSync, mkdirSync, readdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { promisify } from 'node:util';

const here = dirname(fileURLToPath(import.meta.url));

/** The mkdocs executable of the venv that scripts/setup.sh makes. */
export function mkdocsPath(root) {
  return join(root, '.tools', 'docsite-venv', 'bin', 'mkdocs');
}

/**
 * Copies this folder's mkdocs.yml and docs/ to `work`/src with the two origins
 * in place of @DOCS@ and @CALC@, and builds the site into `work`/site.
 * Resolves to the site's folder.
 */
export async function buildSite(root, work, { docs, calc }) {
  const src = join(work, 'src');
  const site = join(work, 'site');
  rmSync(work, { recursive: true, force: true });
  mkdirSync(src, { recursive: true });
  cpSync(join(here, 'docs'), join(src, 'docs'), { recursive: true });
  cpSync(join(here, 'mkdocs.yml'), join(src, 'mkdocs.yml'));
  for (const f of [join(src, 'mkdocs.yml'), ...readdirSync(join(src, 'docs')).map((n) => join(src, 'docs', n))]) {
    writeFileSync(f, readFileSync(f, 'utf8').replaceAll('@DOCS@', docs).replaceAll('@CALC@', calc));
  }
  await promisify(execFile)(mkdocsPath(root), ['build', '--quiet', '--strict', '-f', join(src, 'mkdocs.yml'), '-d', site], {
    env: { ...process.env, NO_MKDOCS_2_WARNING: '1' },
    timeout: 60_000,
  });
  if (!existsSync(join(site, 'index.html'))) throw new Error(`mkdocs built no ${join(site, 'index.html')}`);
  return site;
}

/** The 'sha256-…' sources of every inline script (one that runs: no src, a JavaScript type) in the site's HTML. */
export function inlineScriptHashes(site) {
  const hashes = new Set();
  const walk = (dir) => {
    for (const e of readdirSync(dir, { withFileTypes: true })) {
      const p = join(dir, e.name);
      if (e.isDirectory()) walk(p);
      else if (e.name.endsWith('.html')) {
        for (const m of readFileSync(p, 'utf8').matchAll(/<script([^>]*)>([\s\S]*?)<\/script>/g)) {
          const attrs = m[1];
          if (/\ssrc=/.test(attrs)) continue;
          const type = attrs.match(/\stype="([^"]*)"/)?.[1];
          if (type && !/^(text|application)\/javascript$|^module$/.test(type)) continue;
          hashes.add(`'sha256-${createHash('sha256').update(m[2], 'utf8').digest('base64')}'`);
        }
      }
    }
  };
  walk(site);
  return [...hashes];
}

/**
 * The documentation site's policy: its own files, the inline scripts it
 * ships by hash, the calculator's script and frames from `calc`; no
 * 'unsafe-inline' or 'unsafe-eval' for scripts and no 'wasm-unsafe-eval'
 * (the calculator's wasm runs in its frame, under its own page's policy).
 */
export function strictCsp(site, calc) {
  return [
    "default-src 'self'",
    `script-src 'self' ${inlineScriptHashes(site).join(' ')} ${calc}`,
    "style-src 'self' 'unsafe-inline'",
    "img-src 'self' data:",
    "font-src 'self'",
    "connect-src 'self'",
    `frame-src ${calc}`,
    "worker-src 'self'",
    "object-src 'none'",
    "base-uri 'self'",
    "form-action 'self'",
    "frame-ancestors 'none'",
  ].join('; ');
}

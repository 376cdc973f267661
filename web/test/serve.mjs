// What the page's test and its benchmark share: a static server of web/dist (and of
// fixtures, under /fixtures/) on 127.0.0.1, and Debian's Chromium launched headless with the
// flags this machine needs (WebGL2 on SwiftShader; no background networking).
import { createServer } from "node:http";
import { readFile } from "node:fs/promises";
import { extname, join, normalize } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

const here = fileURLToPath(new URL(".", import.meta.url));
export const dist = join(here, "..", "dist");
export const fixtures = join(here, "fixtures");
/// Models written by Blender and gltfpack, the reader's fixtures.
export const writers = join(here, "..", "..", "crates", "pathfollow-io", "tests", "data", "writers");

const types = {
  ".html": "text/html",
  ".js": "text/javascript",
  ".wasm": "application/wasm",
  ".txt": "text/plain",
  ".obj": "text/plain",
};

/// Serves web/dist at /, the fixtures at /fixtures/, the writers' models at /writers/ and,
/// where `extra` names a folder, that folder at /extra/ (the benchmarks' made inputs);
/// resolves to the base URL and the server.
export async function serve(extra) {
  const roots = [
    ["/fixtures/", fixtures],
    ["/writers/", writers],
    ...(extra ? [["/extra/", extra]] : []),
  ];
  const server = createServer(async (req, res) => {
    const pathname = new URL(req.url, "http://x").pathname;
    const found = roots.find(([prefix]) => pathname.startsWith(prefix));
    const [root, file] = found
      ? [found[1], pathname.slice(found[0].length - 1)]
      : [dist, pathname === "/" ? "/index.html" : pathname];
    const full = normalize(join(root, file));
    if (!full.startsWith(root)) {
      res.writeHead(403).end();
      return;
    }
    try {
      const body = await readFile(full);
      res.writeHead(200, { "content-type": types[extname(full)] ?? "application/octet-stream" });
      res.end(body);
    } catch {
      res.writeHead(404).end("not found");
    }
  });
  await new Promise((resolve) => server.listen(0, "127.0.0.1", resolve));
  return { base: `http://127.0.0.1:${server.address().port}`, server };
}

/// Debian's chromium (or PATHFOLLOW_CHROMIUM), headless.
export function launch() {
  return chromium.launch({
    executablePath: process.env.PATHFOLLOW_CHROMIUM ?? "/usr/bin/chromium",
    args: [
      "--headless",
      "--no-sandbox",
      "--disable-gpu",
      "--disable-quic",
      "--no-first-run",
      "--disable-background-networking",
      "--disable-component-update",
      "--disable-sync",
      "--use-angle=swiftshader",
      "--enable-unsafe-swiftshader",
    ],
  });
}

// The web page's speed in headless Chromium (SwiftShader WebGL2, --disable-gpu): time from
// navigation to the first drawn frame, and frames a second at 1280x720 with the spiral
// over 6 s. Prints one JSON line. Run by bench/web.sh after `bash web/build.sh`.
import { createServer } from "node:http";
import { readFile } from "node:fs/promises";
import { extname, join, normalize } from "node:path";
import { fileURLToPath } from "node:url";
import { createRequire } from "node:module";

const require = createRequire(join(fileURLToPath(new URL(".", import.meta.url)), "..", "web", "package.json"));
const { chromium } = require("playwright-core");
const dist = join(fileURLToPath(new URL(".", import.meta.url)), "..", "web", "dist");
const types = { ".html": "text/html", ".js": "text/javascript", ".wasm": "application/wasm" };
const server = createServer(async (req, res) => {
  const pathname = new URL(req.url, "http://x").pathname;
  const file = normalize(join(dist, pathname === "/" ? "index.html" : pathname));
  try {
    const body = await readFile(file);
    res.writeHead(200, { "content-type": types[extname(file)] ?? "application/octet-stream" });
    res.end(body);
  } catch {
    res.writeHead(404).end();
  }
});
await new Promise((r) => server.listen(0, "127.0.0.1", r));
const browser = await chromium.launch({
  executablePath: process.env.PATHFOLLOW_CHROMIUM ?? "/usr/bin/chromium",
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--use-angle=swiftshader", "--enable-unsafe-swiftshader"],
});
const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
const t0 = Date.now();
await page.goto(`http://127.0.0.1:${server.address().port}/${process.env.PATHFOLLOW_QUERY ?? ""}`);
await page.waitForFunction(() => (window.pathfollowFrames ?? 0) >= 1, null, { timeout: 120000, polling: 10 });
const firstFrame = (Date.now() - t0) / 1000;
const f0 = await page.evaluate(() => window.pathfollowFrames);
const s0 = Date.now();
await page.waitForTimeout(6000);
const f1 = await page.evaluate(() => window.pathfollowFrames);
const fps = (f1 - f0) / ((Date.now() - s0) / 1000);
console.log(JSON.stringify({ first_frame_s: firstFrame, fps }));
await browser.close();
server.close();

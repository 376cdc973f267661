// The web page's speed in headless Chromium (SwiftShader WebGL2, --disable-gpu): time from
// navigation to the first drawn frame, and frames a second at 1280x720 with the spiral
// over 6 s. Prints one JSON line. Run by bench/web.sh after `bash web/build.sh`.
import { launch, serve } from "../web/test/serve.mjs";

const { base, server } = await serve();
const browser = await launch();
const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
const t0 = Date.now();
await page.goto(`${base}/${process.env.PATHFOLLOW_QUERY ?? ""}`);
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

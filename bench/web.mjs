// The web page's speed in headless Chromium (SwiftShader WebGL2, --disable-gpu) at
// 1280x720: for each scene, the time from navigation to the first frame (its `ui` run) and
// to its picture (the second frame's run, which waits for the first to be drawn), the time
// until a long path's analysis is in (`analysed_s`, off the frame in a worker), then frames
// a second over 6 s, the memory then (the JS heap and the WebAssembly memory) and the time
// of each of the viewer's frame phases (`window.pathfollowPhases`, milliseconds a frame).
// Prints one JSON line: { scene: { first_frame_s, first_picture_s, analysed_s, fps,
// js_heap_mb, wasm_mb, phases } }.
// Run by bench/web.sh after `bash web/build.sh`; PATHFOLLOW_BENCH_DIR is served at /extra/
// (the made inputs), PATHFOLLOW_SCENES is a JSON object { name: query }.
import { launch, serve } from "../web/test/serve.mjs";

const scenes = JSON.parse(process.env.PATHFOLLOW_SCENES ?? '{"spiral": ""}');
const { base, server } = await serve(process.env.PATHFOLLOW_BENCH_DIR);
const browser = await launch();
const results = {};
for (const [name, query] of Object.entries(scenes)) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  const t0 = Date.now();
  await page.goto(`${base}/${query}`);
  await page.waitForFunction(() => (window.pathfollowFrames ?? 0) >= 1, null, { timeout: 180000, polling: 10 });
  const firstFrame = (Date.now() - t0) / 1000;
  await page.waitForFunction(() => (window.pathfollowFrames ?? 0) >= 2, null, { timeout: 180000, polling: 10 });
  const firstPicture = (Date.now() - t0) / 1000;
  await page.waitForFunction(
    () => !document.getElementById("pathfollow-status").textContent.includes("analysing"),
    null,
    { timeout: 180000, polling: 50 },
  );
  const analysed = (Date.now() - t0) / 1000;
  // a second to settle, then 6 s counted
  await page.waitForTimeout(1000);
  const before = await page.evaluate(() => ({ frames: window.pathfollowFrames, phases: { ...(window.pathfollowPhases ?? {}) } }));
  const s0 = Date.now();
  await page.waitForTimeout(6000);
  const after = await page.evaluate(() => ({
    frames: window.pathfollowFrames,
    phases: { ...(window.pathfollowPhases ?? {}) },
    js: performance.memory?.usedJSHeapSize ?? 0,
    wasm: window.pathfollowMemory?.buffer.byteLength ?? 0,
  }));
  const frames = after.frames - before.frames;
  const phases = {};
  for (const [k, v] of Object.entries(after.phases)) {
    phases[k] = frames > 0 ? +((v - (before.phases[k] ?? 0)) / frames).toFixed(2) : null;
  }
  results[name] = {
    first_frame_s: firstFrame,
    first_picture_s: firstPicture,
    analysed_s: analysed,
    fps: frames / ((Date.now() - s0) / 1000),
    js_heap_mb: after.js / 2 ** 20,
    wasm_mb: after.wasm / 2 ** 20,
    phases,
  };
  await page.close();
}
console.log(JSON.stringify(results));
await browser.close();
server.close();

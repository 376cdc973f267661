// The web page's speed in headless Chromium (SwiftShader WebGL2, --disable-gpu) at
// 1280x720: for each scene, the time from navigation to the first frame (its `ui` run: the
// panels; the views start on the second) and to the first picture of the views (the third
// frame's run, which waits for the second to be drawn and shown), the time until a long
// path's analysis is in (`analysed_s`, off the frame in a worker), then frames a second over
// 10 s (one whole run of the object at the viewer's default speed, as the desktop's count:
// a big model's cost changes along the run), the memory then (the JS heap and the
// WebAssembly memory) and the time of each of the viewer's frame phases
// (`window.pathfollowPhases`, milliseconds a frame).
// Then, in a page of its own (the waits slow its frames), where SwiftShader's time goes:
// each draw, clear and blit of WebGL2 timed alone (a one-pixel read before and after it
// waits for the GPU), summed a frame by what it draws into (`gpu`: "window" is egui's pass
// over the whole canvas, "present" wgpu's copy of it to the canvas, "WxH" a target of that
// size: a 3D view, its layer, or the view's copy into the window).
// Prints one JSON line: { scene: { first_frame_s, first_picture_s, analysed_s, fps,
// js_heap_mb, wasm_mb, phases, gpu } }.
// Run by bench/web.sh after `bash web/build.sh`; PATHFOLLOW_BENCH_DIR is served at /extra/
// (the made inputs), PATHFOLLOW_SCENES is a JSON object { name: query }; with
// PATHFOLLOW_BENCH_GPU=0 the GPU's timing is left out (`gpu` is empty).
import { launch, serve } from "../web/test/serve.mjs";

/// Milliseconds a frame of the GPU's work, by what it draws into, in a new page of `query`:
/// 4 s of frames, once a long path's analysis is in, with every WebGL2 draw, clear and blit
/// waited for and timed.
async function gpuTimes(query) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  await page.addInitScript(() => {
    window.pathfollowGpu = { on: false, ms: {}, frames: new Set() };
    const P = WebGL2RenderingContext.prototype;
    const pixel = new Uint8Array(4);
    const wait = (gl) => {
      const read = gl.getParameter(gl.READ_FRAMEBUFFER_BINDING);
      const pack = gl.getParameter(gl.PIXEL_PACK_BUFFER_BINDING);
      gl.bindBuffer(gl.PIXEL_PACK_BUFFER, null);
      gl.bindFramebuffer(gl.READ_FRAMEBUFFER, null);
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
      gl.bindFramebuffer(gl.READ_FRAMEBUFFER, read);
      gl.bindBuffer(gl.PIXEL_PACK_BUFFER, pack);
    };
    for (const name of ["drawElements", "drawElementsInstanced", "drawArrays", "drawArraysInstanced", "blitFramebuffer", "clear", "clearBufferfv", "clearBufferfi"]) {
      const original = P[name];
      P[name] = function (...args) {
        const g = window.pathfollowGpu;
        if (!g.on) return original.apply(this, args);
        wait(this);
        const t0 = performance.now();
        const result = original.apply(this, args);
        wait(this);
        const ms = performance.now() - t0;
        const [, , w, h] = this.getParameter(this.VIEWPORT);
        const canvas = this.getParameter(this.DRAW_FRAMEBUFFER_BINDING) === null;
        const whole = w === this.drawingBufferWidth && h === this.drawingBufferHeight;
        const target = name === "blitFramebuffer" && canvas ? "present" : whole ? "window" : `${w}x${h}`;
        g.ms[target] = (g.ms[target] ?? 0) + ms;
        g.frames.add(window.pathfollowFrames);
        return result;
      };
    }
  });
  await page.goto(`${base}/${query}`);
  await page.waitForFunction(() => (window.pathfollowFrames ?? 0) >= 2, null, { timeout: 180000, polling: 10 });
  // after a long path's analysis, as the frame rate is measured (the worker takes a core)
  await page.waitForFunction(
    () => !document.getElementById("pathfollow-status").textContent.includes("analysing"),
    null,
    { timeout: 180000, polling: 50 },
  );
  await page.waitForTimeout(1000);
  await page.evaluate(() => { window.pathfollowGpu.on = true; });
  await page.waitForTimeout(4000);
  const gpu = await page.evaluate(() => {
    const g = window.pathfollowGpu;
    g.on = false;
    return { ms: g.ms, frames: g.frames.size };
  });
  await page.close();
  return Object.fromEntries(
    Object.entries(gpu.ms)
      .sort((a, b) => b[1] - a[1])
      .map(([k, v]) => [k, +(v / Math.max(gpu.frames, 1)).toFixed(2)]),
  );
}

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
  await page.waitForFunction(() => (window.pathfollowFrames ?? 0) >= 3, null, { timeout: 180000, polling: 10 });
  const firstPicture = (Date.now() - t0) / 1000;
  await page.waitForFunction(
    () => !document.getElementById("pathfollow-status").textContent.includes("analysing"),
    null,
    { timeout: 180000, polling: 50 },
  );
  const analysed = (Date.now() - t0) / 1000;
  // a second to settle, then a whole run counted
  await page.waitForTimeout(1000);
  const before = await page.evaluate(() => ({ frames: window.pathfollowFrames, phases: { ...(window.pathfollowPhases ?? {}) } }));
  const s0 = Date.now();
  await page.waitForTimeout(10000);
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
  results[name].gpu = process.env.PATHFOLLOW_BENCH_GPU === "0" ? {} : await gpuTimes(query);
}
console.log(JSON.stringify(results));
await browser.close();
server.close();

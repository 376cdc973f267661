// The page's analysis worker (crates/pathfollow-viewer/src/web/worker.rs): the same
// WebAssembly module as the page, asked for one path's analysis. Receives the path as a
// Float64Array and answers with the analysis as one, so the page draws while it works.
import init, { analyse } from "./pathfollow_web.js";

const ready = init();
self.onmessage = async (event) => {
  await ready;
  const out = analyse(event.data);
  self.postMessage(out, [out.buffer]);
};

//! # pathfollow-web
//!
//! The pathfollow viewer as a web page: this crate is only its WebAssembly entry point.
//! `bash web/build.sh` compiles it for `wasm32-unknown-unknown`, runs `wasm-bindgen` and
//! writes a static site to `web/dist/` (`index.html` holds the canvas `pathfollow-canvas`
//! and the status element `pathfollow-status`). The viewer itself is `pathfollow-viewer`,
//! the same code as the desktop window's. On other targets this crate is empty.

/// Starts the viewer when the module loads: panics go to the browser's console, and the
/// status element tells what happened.
#[cfg(target_arch = "wasm32")]
#[wasm_bindgen::prelude::wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
    // in the analysis worker (`analysis.js`) there is no page to start on
    if web_sys::window().is_none() {
        return;
    }
    wasm_bindgen_futures::spawn_local(async {
        if let Err(e) = pathfollow_viewer::web::start("pathfollow-canvas").await {
            web_sys::console::error_1(&e);
        }
    });
}

/// A long path's analysis, for the page's analysis worker (`web/analysis.js`): the path as
/// numbers in, the analysis as numbers out (`pathfollow_viewer::web::analyse`).
#[cfg(target_arch = "wasm32")]
#[wasm_bindgen::prelude::wasm_bindgen]
#[must_use]
pub fn analyse(path: &[f64]) -> Vec<f64> {
    pathfollow_viewer::web::analyse(path)
}

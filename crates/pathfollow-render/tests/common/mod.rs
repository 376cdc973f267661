//! Helpers shared by the renderer's tests.

use pathfollow_render::{Picture, Renderer, Scene, TargetUse};

/// A headless renderer; `None` (with a visible note) where the machine has no graphics
/// adapter, unless PATHFOLLOW_REQUIRE_RENDERER is set (CI), where that fails the test. The
/// command-line tests' `with_renderer` is the same rule for a `pathfollow` process.
pub(crate) fn renderer() -> Option<Renderer> {
    match Renderer::new() {
        Ok(r) => Some(r),
        Err(e) if std::env::var_os("PATHFOLLOW_REQUIRE_RENDERER").is_none() => {
            eprintln!("SKIPPED: no graphics adapter, the render tests did not run: {e}");
            None
        }
        Err(e) => panic!("a graphics adapter is required here: {e}"),
    }
}

/// `scene` drawn by `r` into a new `w x h` target, read back.
#[allow(dead_code, reason = "not every test file draws single pictures")]
pub(crate) fn picture(r: &mut Renderer, scene: &Scene, w: u32, h: u32) -> Picture {
    let mut target = r.target(w, h, TargetUse::Read).unwrap();
    r.draw(scene, &mut target).unwrap();
    target.read().unwrap()
}

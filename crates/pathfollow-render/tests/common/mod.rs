//! Helpers shared by the renderer's tests.

use pathfollow_render::Renderer;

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

//! The one font loader of every figure: a system sans-serif font registered
//! with plotters once per process; figures draw without text if none loads.

use std::sync::OnceLock;

use plotters::style::FontStyle;

/// System fonts tried, in order (nothing is downloaded). DejaVu comes with
/// Debian's fonts-dejavu-core.
const FONT_CANDIDATES: [&str; 4] = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/System/Library/Fonts/Supplemental/Arial.ttf",
];

/// Registers the first loadable candidate font as `sans-serif` (once per
/// process); true if one was, i.e. if figures can carry text.
pub fn register_system_font() -> bool {
    static LOADED: OnceLock<bool> = OnceLock::new();
    *LOADED.get_or_init(|| {
        FONT_CANDIDATES
            .iter()
            .any(|path| match std::fs::read(path) {
                Ok(bytes) => {
                    let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
                    plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).is_ok()
                }
                Err(_) => false,
            })
    })
}

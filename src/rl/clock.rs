//! Wall-clock seconds for the training log: `Instant` natively, `Date.now()` on wasm (where
//! `Instant::now` panics). Never used for anything that affects results.

/// Seconds since an arbitrary fixed origin.
#[cfg(not(target_arch = "wasm32"))]
pub(crate) fn now_s() -> f64 {
    use std::sync::OnceLock;
    use std::time::Instant;
    static ORIGIN: OnceLock<Instant> = OnceLock::new();
    ORIGIN.get_or_init(Instant::now).elapsed().as_secs_f64()
}

/// Seconds since the Unix epoch.
#[cfg(target_arch = "wasm32")]
pub(crate) fn now_s() -> f64 {
    js_sys::Date::now() / 1000.0
}

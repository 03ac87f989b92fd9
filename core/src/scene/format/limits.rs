//! The scene file's numeric limits, part of the format (docs/scene-format.md): `scene::build`
//! enforces them, and the JSON Schema (`snell schema`) states those a schema can say.

/// Largest image width or height, in pixels.
pub const MAX_SIDE: u32 = 1 << 16;
/// Largest `width × height` (2^26, e.g. 8192 × 8192).
pub const MAX_PIXELS: u64 = 1 << 26;
/// Largest samples per pixel (2^20).
pub const MAX_SPP: u32 = 1 << 20;
/// Largest `width × height × spp` (2^40 camera samples).
pub const MAX_SAMPLES: u64 = 1 << 40;
/// Largest `max_depth` (mirror/glossy/dielectric levels).
pub const MAX_DEPTH: u32 = 64;
/// Largest `grid_n` of a grid-shadowed parallelogram light (`grid_n²` shadow rays per point).
pub const MAX_GRID_N: u32 = 256;
/// Largest magnitude of any number in a scene.
pub const MAX_MAGNITUDE: f64 = 1e15;

//! snell: a ray tracer for "More Ray Tracing" (FCG ch. 13).

pub mod scene;

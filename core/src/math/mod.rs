//! Rays, t-intervals and floating-point error bookkeeping.

mod fp;
mod frame;
mod prefetch;
mod ray;

pub use fp::{gamma, next_float_down, next_float_up, offset_ray_origin};
pub use frame::Frame;
pub(crate) use prefetch::prefetch;
pub use ray::{Interval, Ray};

//! Primitives: what a BVH leaf holds. A closed enum of shapes ([`Shape`], dispatched by
//! `match`) with its material and object ids ([`Prim`]); instances of a shared definition under
//! an affine map ([`Instance`]: rays by `M⁻¹`, normals by `(M⁻¹)ᵀ`); CSG trees over solids
//! ([`Csg`]) on the interval-set algebra of [`intervals`]; and the small `Copy` hit record with
//! the path through nested instances and CSG ([`Hit`]). The BVH that holds them is
//! [`crate::accel`].

mod csg;
mod hit;
mod instance;
pub(crate) mod intervals;
mod prim;

pub(crate) use csg::{Csg, CsgNode};
pub use hit::{Hit, MAX_LEVELS};
pub(crate) use instance::Instance;
pub use prim::{Prim, Shape};

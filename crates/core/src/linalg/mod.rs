//! The floor of the core: dense stage kernels on flat column-major blocks
//! (with CPU-feature dispatch) and the stage shapes they are compiled for.
//! It knows nothing of QPs, OCPs or models.

pub(crate) mod dense;
pub(crate) mod kernels;
mod shape;

pub(crate) use shape::{specialise, ShapeFamily};
pub use shape::{RuntimeShape, ShapeVisitor, StageShape};

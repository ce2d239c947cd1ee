//! Stage shapes as compile-time constants: the solver loops (Riccati
//! recursion, KKT residuals, sensitivity chain) are compiled once per stage
//! shape `(NX, NU)` so every small loop unrolls for it. The shape is handed in
//! by the model type ([`StageShape`], which every generated model implements),
//! so the core knows no model: a solver built for a type picks, once, the
//! member of each function family compiled for that type's shape.

use std::marker::PhantomData;

/// A type that knows its stage shape `(NX, NU)` at compile time.
pub trait StageShape {
    /// Calls `visitor.visit::<NX, NU>()` with this type's shape (`0, 0`: not
    /// known at compile time, the dimensions read at run time).
    fn visit<V: ShapeVisitor>(visitor: V) -> V::Output;
}

/// Something done with a stage shape as constants (see [`StageShape::visit`]).
pub trait ShapeVisitor {
    /// What the visit returns.
    type Output;
    /// Does the work for the shape `(NX, NU)`.
    fn visit<const NX: usize, const NU: usize>(self) -> Self::Output;
}

/// The shape of data whose dimensions are known only at run time.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RuntimeShape;

impl StageShape for RuntimeShape {
    fn visit<V: ShapeVisitor>(visitor: V) -> V::Output {
        visitor.visit::<0, 0>()
    }
}

/// A function compiled once per stage shape: `at::<NX, NU>()` is the member
/// for `(NX, NU)`, `at::<0, 0>()` the one that reads the dimensions at run time.
pub(crate) trait ShapeFamily {
    /// The functions' pointer type.
    type Fn: Copy;
    /// The member compiled for `(NX, NU)`.
    fn at<const NX: usize, const NU: usize>() -> Self::Fn;
}

/// The member of family `F` for `S`'s shape if it is `(nx, nu)`, else the
/// run-time one (a type whose shape differs from the data's never gets loops
/// compiled for the wrong dimensions).
pub(crate) fn specialise<S: StageShape, F: ShapeFamily>(nx: usize, nu: usize) -> F::Fn {
    struct Pick<F> {
        nx: usize,
        nu: usize,
        family: PhantomData<F>,
    }
    impl<F: ShapeFamily> ShapeVisitor for Pick<F> {
        type Output = F::Fn;
        fn visit<const NX: usize, const NU: usize>(self) -> F::Fn {
            if (NX, NU) == (self.nx, self.nu) {
                F::at::<NX, NU>()
            } else {
                F::at::<0, 0>()
            }
        }
    }
    S::visit(Pick::<F> { nx, nu, family: PhantomData })
}

//! [`SteeringField`]: what a differential-drive law needs from a navigation function — φ̃, its
//! gradient and its Hessian at a workspace point — so that any navigation function (the
//! Koditschek–Rimon pull-back today, others later) can drive a unicycle.
//!
//! For a pull-back φ̃ = φ ∘ T, with G = ∇φ̃ = conj(T′)·g(T) (g = ∇φ on the sphere world, H_φ its
//! Hessian), the derivative of G along a direction δ is
//!
//! ```text
//! D_δ G = conj(T″ δ) g(T) + conj(T′) H_φ[T′ δ]
//! ```
//!
//! (the first term is the conformal lift's turning term Im(e^{iθ} T″/T′) in disguise); the
//! Hessian's columns are D_1 G and D_i G.

use crate::C64;
use crate::navigation::{PulledBack, Sym2};
use crate::transform::{EvalError, Transformation};

/// φ̃, ∇φ̃ and the Hessian of φ̃ at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FieldJet {
    pub phi: f64,
    /// ∇φ̃ as x + iy.
    pub grad: C64,
    pub hessian: Sym2,
}

/// A navigation function on a workspace, as a unicycle law uses it.
pub trait SteeringField {
    /// φ̃, ∇φ̃ and its Hessian at `x`; an error outside the workspace.
    fn steering(&self, x: C64) -> Result<FieldJet, EvalError>;
    /// The goal x_d (the unique minimum).
    fn goal(&self) -> C64;
    /// The distance from `x` to the nearest workspace boundary (setup only: may allocate).
    fn clearance(&self, x: C64) -> f64;
}

impl<T: Transformation + ?Sized> SteeringField for PulledBack<'_, T> {
    #[inline]
    fn steering(&self, x: C64) -> Result<FieldJet, EvalError> {
        let jet = self.map().eval2(x)?;
        let nav = self.sphere_function().jet(jet.w);
        let g = nav.grad;
        let column = |delta: C64| {
            (jet.d2w * delta).conj() * g + jet.dw.conj() * nav.hessian.apply(jet.dw * delta)
        };
        let (c1, c2) = (column(C64::new(1.0, 0.0)), column(C64::new(0.0, 1.0)));
        Ok(FieldJet {
            phi: nav.phi,
            grad: jet.dw.conj() * g,
            // Symmetric up to rounding: average the two off-diagonal entries.
            hessian: Sym2 {
                xx: c1.re,
                xy: 0.5 * (c1.im + c2.re),
                yy: c2.im,
            },
        })
    }

    fn goal(&self) -> C64 {
        PulledBack::goal(self)
    }

    fn clearance(&self, x: C64) -> f64 {
        let mut out = Vec::new();
        self.map().clearances(x, &mut out);
        out.into_iter().fold(f64::INFINITY, f64::min)
    }
}

//! Detection of non-finite integrand values.
//!
//! The `quadrature` rules replace NaN and ±∞ by 0, so a NaN-returning BRDF would pass an energy
//! test. Every evaluation the engine makes goes through a [`Trap`], which records the first
//! non-finite value with its direction; after the first, the trap stops calling the integrand.

use std::cell::Cell;

use glam::DVec3;

/// A non-finite integrand value and the direction where it occurred.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct NonFinite {
    /// The direction (unit vector, local frame) at which the integrand was evaluated.
    pub direction: DVec3,
    /// The value: NaN, +∞ or −∞.
    pub value: f64,
}

impl std::fmt::Display for NonFinite {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (t, p) = brdf::geometry::spherical_angles(self.direction);
        write!(
            f,
            "the integrand is {} at θ = {:.6}°, φ = {:.6}° (direction ({:.9}, {:.9}, {:.9}))",
            self.value,
            brdf::geometry::degrees(t),
            brdf::geometry::degrees(p),
            self.direction.x,
            self.direction.y,
            self.direction.z
        )
    }
}

/// Wraps an integrand for one single-threaded task: counts evaluations and traps the first
/// non-finite value.
pub(crate) struct Trap<'a, F: ?Sized> {
    f: &'a F,
    first: Cell<Option<NonFinite>>,
    evaluations: Cell<u64>,
}

impl<'a, F: Fn(DVec3) -> f64 + ?Sized> Trap<'a, F> {
    pub(crate) fn new(f: &'a F) -> Self {
        Trap { f, first: Cell::new(None), evaluations: Cell::new(0) }
    }

    /// The integrand at `w`, or 0 once a non-finite value was seen (the result is then
    /// discarded by the caller).
    #[inline]
    pub(crate) fn eval(&self, w: DVec3) -> f64 {
        if self.first.get().is_some() {
            return 0.0;
        }
        self.evaluations.set(self.evaluations.get() + 1);
        let v = (self.f)(w);
        if v.is_finite() {
            v
        } else {
            self.first.set(Some(NonFinite { direction: w, value: v }));
            0.0
        }
    }

    pub(crate) fn tripped(&self) -> Option<NonFinite> {
        self.first.get()
    }

    pub(crate) fn evaluations(&self) -> u64 {
        self.evaluations.get()
    }
}

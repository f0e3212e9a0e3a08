//! The direction variables a formula can use, with their definitions.

use std::f64::consts::PI;

use glam::DVec3;

use crate::geometry::{azimuth, reflect_about_normal};

/// A quantity computed from the pair of directions `(wi, wo)` (both unit vectors in the local
/// frame, normal +z, both pointing away from the surface).
///
/// The definitions, in the formula's own names:
///
/// | name | definition |
/// |---|---|
/// | `cos_theta_i`, `cos_theta_o` | `wi.z`, `wo.z` |
/// | `theta_i`, `theta_o` | polar angle from +z in [0, π]: `atan2(√(x²+y²), z)` |
/// | `phi_i`, `phi_o` | azimuth from +x towards +y in [0, 2π) |
/// | `wi_x`, `wi_y`, `wi_z`, `wo_x`, `wo_y`, `wo_z` | the Cartesian components |
/// | `cos_alpha` | `R·wi` with `R = (−wo.x, −wo.y, wo.z)` the mirror of `wo` about the normal |
/// | `cos_theta_h` | `n·h = h.z` with the half vector `h = (wi + wo)/‖wi + wo‖` |
/// | `cos_theta_d` | `wi·h` (= `wo·h`), the cosine of the "difference" angle |
///
/// `h` is undefined when `wi = −wo`; `cos_theta_h` and `cos_theta_d` are then NaN (this never
/// happens when both directions are above the horizon).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Variable {
    /// `wi.z`.
    CosThetaI,
    /// `wo.z`.
    CosThetaO,
    /// The polar angle of `wi`, in [0, π].
    ThetaI,
    /// The polar angle of `wo`, in [0, π].
    ThetaO,
    /// The azimuth of `wi`, in [0, 2π).
    PhiI,
    /// The azimuth of `wo`, in [0, 2π).
    PhiO,
    /// `wi.x`.
    WiX,
    /// `wi.y`.
    WiY,
    /// `wi.z` (the same as `cos_theta_i`).
    WiZ,
    /// `wo.x`.
    WoX,
    /// `wo.y`.
    WoY,
    /// `wo.z` (the same as `cos_theta_o`).
    WoZ,
    /// `R·wi`, R the mirror of `wo` about the normal.
    CosAlpha,
    /// `h.z`, h the normalized half vector of `wi` and `wo`.
    CosThetaH,
    /// `wi·h`.
    CosThetaD,
}

impl Variable {
    /// Every variable, in the order of the table above.
    pub const ALL: [Variable; 15] = [
        Variable::CosThetaI,
        Variable::CosThetaO,
        Variable::ThetaI,
        Variable::ThetaO,
        Variable::PhiI,
        Variable::PhiO,
        Variable::WiX,
        Variable::WiY,
        Variable::WiZ,
        Variable::WoX,
        Variable::WoY,
        Variable::WoZ,
        Variable::CosAlpha,
        Variable::CosThetaH,
        Variable::CosThetaD,
    ];

    /// The name used in formulas, e.g. `cos_theta_i`.
    pub const fn name(self) -> &'static str {
        match self {
            Variable::CosThetaI => "cos_theta_i",
            Variable::CosThetaO => "cos_theta_o",
            Variable::ThetaI => "theta_i",
            Variable::ThetaO => "theta_o",
            Variable::PhiI => "phi_i",
            Variable::PhiO => "phi_o",
            Variable::WiX => "wi_x",
            Variable::WiY => "wi_y",
            Variable::WiZ => "wi_z",
            Variable::WoX => "wo_x",
            Variable::WoY => "wo_y",
            Variable::WoZ => "wo_z",
            Variable::CosAlpha => "cos_alpha",
            Variable::CosThetaH => "cos_theta_h",
            Variable::CosThetaD => "cos_theta_d",
        }
    }

    /// Its definition in words, e.g. for a command's help text.
    pub const fn definition(self) -> &'static str {
        match self {
            Variable::CosThetaI => "cos θ of wi: wi.z",
            Variable::CosThetaO => "cos θ of wo: wo.z",
            Variable::ThetaI => "θ of wi in [0, π], from the normal +z",
            Variable::ThetaO => "θ of wo in [0, π], from the normal +z",
            Variable::PhiI => "φ of wi in [0, 2π), from +x towards +y",
            Variable::PhiO => "φ of wo in [0, 2π), from +x towards +y",
            Variable::WiX => "x component of wi",
            Variable::WiY => "y component of wi",
            Variable::WiZ => "z component of wi",
            Variable::WoX => "x component of wo",
            Variable::WoY => "y component of wo",
            Variable::WoZ => "z component of wo",
            Variable::CosAlpha => {
                "R·wi, R = (−wo.x, −wo.y, wo.z) the mirror of wo about the normal"
            }
            Variable::CosThetaH => "n·h = h.z, h = (wi + wo)/‖wi + wo‖ the half vector",
            Variable::CosThetaD => "wi·h, h the half vector",
        }
    }

    /// The variable called `name` in formulas.
    pub fn from_name(name: &str) -> Option<Variable> {
        Variable::ALL.into_iter().find(|v| v.name() == name)
    }

    /// True when the variable changes under a rotation of both directions about the normal:
    /// the azimuths and the x, y components. Every other variable is a function of `wi.z`,
    /// `wo.z` and `wi·wo` only, which such a rotation leaves unchanged.
    pub const fn depends_on_azimuth(self) -> bool {
        matches!(
            self,
            Variable::PhiI
                | Variable::PhiO
                | Variable::WiX
                | Variable::WiY
                | Variable::WoX
                | Variable::WoY
        )
    }

    /// True when computing the variable needs the half vector h.
    pub(crate) const fn needs_half_vector(self) -> bool {
        matches!(self, Variable::CosThetaH | Variable::CosThetaD)
    }

    /// The variable's value for the pair `(wi, wo)`; `h` is the normalized half vector (only
    /// read by the variables for which [`Variable::needs_half_vector`] is true).
    #[inline(always)]
    pub(crate) fn value(self, wi: DVec3, wo: DVec3, h: DVec3) -> f64 {
        match self {
            Variable::CosThetaI | Variable::WiZ => wi.z,
            Variable::CosThetaO | Variable::WoZ => wo.z,
            Variable::ThetaI => polar_angle(wi),
            Variable::ThetaO => polar_angle(wo),
            Variable::PhiI => azimuth(wi),
            Variable::PhiO => azimuth(wo),
            Variable::WiX => wi.x,
            Variable::WiY => wi.y,
            Variable::WoX => wo.x,
            Variable::WoY => wo.y,
            Variable::CosAlpha => reflect_about_normal(wo).dot(wi),
            Variable::CosThetaH => h.z,
            Variable::CosThetaD => wi.dot(h),
        }
    }
}

/// θ from +z, accurate at the pole and at the horizon (the same as
/// [`crate::geometry::spherical_angles`]).
#[inline]
fn polar_angle(w: DVec3) -> f64 {
    w.x.hypot(w.y).atan2(w.z)
}

/// The normalized half vector `(wi + wo)/‖wi + wo‖`, NaN when `wi = −wo`.
#[inline]
pub(crate) fn half_vector(wi: DVec3, wo: DVec3) -> DVec3 {
    let s = wi + wo;
    s / s.length()
}

/// The constant `pi`.
pub(crate) const PI_NAME: (&str, f64) = ("pi", PI);

impl std::fmt::Display for Variable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

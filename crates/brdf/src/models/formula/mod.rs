//! BRDFs and lobes written as formulas: [`FormulaExpr`] (a compiled expression over a pair of
//! directions and named parameters), [`BoundFormula`] (the same with its parameter values) and
//! [`Formula`] (the BRDF).
//!
//! A formula lets a user try a model from the command line without writing Rust:
//!
//! ```text
//! Formula(f: "(n+2)/(2*pi) * max(cos_alpha, 0)^n", params: {"n": 10})
//! ```
//!
//! # Variables
//!
//! Both directions are unit vectors of the local shading frame (normal +z, θ from +z, φ from
//! +x towards +y) and both point **away** from the surface: `wi` towards the light, `wo`
//! towards the viewer.
//!
//! | name | definition |
//! |---|---|
//! | `cos_theta_i`, `cos_theta_o` | cos θ of wi and wo: `wi.z`, `wo.z` |
//! | `theta_i`, `theta_o` | θ ∈ [0, π], computed as `atan2(√(x²+y²), z)` |
//! | `phi_i`, `phi_o` | φ ∈ [0, 2π) |
//! | `wi_x`, `wi_y`, `wi_z`, `wo_x`, `wo_y`, `wo_z` | Cartesian components |
//! | `cos_alpha` | `R·wi`, R = `(−wo.x, −wo.y, wo.z)` the mirror of wo about the normal (Phong's angle) |
//! | `cos_theta_h` | `n·h = h.z`, h = `(wi + wo)/‖wi + wo‖` the half vector (Blinn's angle) |
//! | `cos_theta_d` | `wi·h` (= `wo·h`), the "difference" angle of Rusinkiewicz's coordinates |
//! | `pi` | π |
//!
//! h is undefined when wi = −wo; `cos_theta_h` and `cos_theta_d` are NaN there (never for two
//! directions above the horizon). Any other name is a parameter, declared with its value.
//!
//! # Syntax
//!
//! Numbers `2`, `0.5`, `.5`, `1e-3`; operators `+ - * /` and `^` (also written `**`);
//! parentheses; function calls `f(a)` or `f(a, b)`. Division is always real division
//! (`(n+1)/2` is 5.5 for n = 10, `1/2` is 0.5): every number is an `f64`. `^` binds tighter
//! than the unary minus and groups to the right, as in mathematics: `-x^2` is −(x²),
//! `2^3^2` is 2⁹, `exp(-x^2/m^2)` is a Gaussian. `*` and `/` group to the left.
//!
//! Functions: `max(a, b)`, `min(a, b)`, `pow(a, b)` (= `a^b`), `sqrt`, `exp`, `ln`, `sin`,
//! `cos`, `tan`, `asin`, `acos`, `atan`, `atan2(y, x)`, `abs`. They are the `f64` functions of
//! the standard library, except that `max` and `min` return NaN when either argument is NaN
//! (`f64::max` would hide it). Nothing is clamped: `sqrt(-1)`, `ln(0)` or `1/0` give NaN or an
//! infinity, which [`FormulaExpr::eval`] and [`Formula`] return as they are.
//!
//! # Errors
//!
//! A formula that does not parse is a [`crate::BrdfError::Formula`] naming the character
//! position (1-based, counted in characters) and what was expected there, e.g.
//! `at character 12: expected a number, a name, `(` or a sign, found `*``. An unknown name is
//! reported with the closest known name and the lists of variables, functions and parameters.
//! Parameters that the formula does not use, names that clash with a variable or function,
//! and NaN or infinite parameter values are errors naming the parameter.
//!
//! # Speed
//!
//! Parsing resolves every name and folds constant subexpressions (with [`FormulaExpr::bind`],
//! the parameters too); evaluation runs a postfix program on a small stack array, computing each
//! direction variable the formula uses once, with no allocation and no string look-up. See the
//! `formula` benchmark of this crate for the cost per evaluation.
//!
//! # Why not an expression crate
//!
//! The expression crates on crates.io were tried first (evalexpr 13.1.0, exmex 0.21.0,
//! fasteval 0.2.4); each fails a requirement of this module:
//!
//! - `evalexpr` 13 is licensed AGPL-3.0-only, which this MIT OR Apache-2.0 project cannot take
//!   in; its errors carry no position; `1/2` is integer division unless one writes a custom
//!   numeric-types parameterization; variables are looked up by string in a context at each
//!   evaluation; and `2^3^2` is 64.
//! - `exmex` 0.21 (MIT/Apache) evaluates fast, but reads `-x^2` as (−x)² (so `exp(-x^2)` is
//!   e^(x²)), fails to parse `max(a, min(b, c))` and `pow(a+b, max(c, d))` ("parentheses
//!   mismatch"), splits names that start with a binary function (`max_n`), has no `1e-3`
//!   literals and no error positions.
//! - `fasteval` 0.2 (unmaintained since 2020) also reads `-2^2` as 4, lacks `exp`, and has no
//!   positions.
//!
//! The grammar here is small (a tokenizer, a recursive-descent parser of five rules and a
//! postfix evaluator), so it is written out and tested against closed forms.

mod expr;
mod functions;
mod lexer;
mod model;
mod parser;
mod program;
mod variables;

#[cfg(test)]
mod tests;

pub use expr::{BoundFormula, FormulaExpr};
pub use functions::function_names;
pub use model::Formula;
pub use variables::Variable;

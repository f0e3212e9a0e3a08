//! The operators and functions of the formula language and their floating-point meaning.

/// A function of one argument (the unary minus included).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Func1 {
    Neg,
    Sqrt,
    Exp,
    Ln,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Abs,
}

/// A function of two arguments (the binary operators included).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Func2 {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    Max,
    Min,
    Atan2,
}

impl Func1 {
    #[inline]
    pub(crate) fn apply(self, x: f64) -> f64 {
        match self {
            Func1::Neg => -x,
            Func1::Sqrt => x.sqrt(),
            Func1::Exp => x.exp(),
            Func1::Ln => x.ln(),
            Func1::Sin => x.sin(),
            Func1::Cos => x.cos(),
            Func1::Tan => x.tan(),
            Func1::Asin => x.asin(),
            Func1::Acos => x.acos(),
            Func1::Atan => x.atan(),
            Func1::Abs => x.abs(),
        }
    }
}

impl Func2 {
    #[inline]
    pub(crate) fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Func2::Add => a + b,
            Func2::Sub => a - b,
            Func2::Mul => a * b,
            Func2::Div => a / b,
            Func2::Pow => a.powf(b),
            Func2::Max => nan_propagating(a, b, f64::max),
            Func2::Min => nan_propagating(a, b, f64::min),
            Func2::Atan2 => a.atan2(b),
        }
    }
}

/// `f64::max` and `f64::min` return the other argument when one is NaN (IEEE maxNum); a
/// formula's NaN must reach the verifier instead of being clamped away, so `max` and `min`
/// return NaN when either argument is NaN.
#[inline]
fn nan_propagating(a: f64, b: f64, f: fn(f64, f64) -> f64) -> f64 {
    if a.is_nan() || b.is_nan() { f64::NAN } else { f(a, b) }
}

/// A named function of the language.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Function {
    Unary(Func1),
    Binary(Func2),
}

impl Function {
    /// The number of arguments.
    pub(crate) fn arity(self) -> usize {
        match self {
            Function::Unary(_) => 1,
            Function::Binary(_) => 2,
        }
    }
}

/// Every named function, with its name as written in formulas.
pub(crate) const FUNCTIONS: [(&str, Function); 14] = [
    ("max", Function::Binary(Func2::Max)),
    ("min", Function::Binary(Func2::Min)),
    ("pow", Function::Binary(Func2::Pow)),
    ("sqrt", Function::Unary(Func1::Sqrt)),
    ("exp", Function::Unary(Func1::Exp)),
    ("ln", Function::Unary(Func1::Ln)),
    ("sin", Function::Unary(Func1::Sin)),
    ("cos", Function::Unary(Func1::Cos)),
    ("tan", Function::Unary(Func1::Tan)),
    ("asin", Function::Unary(Func1::Asin)),
    ("acos", Function::Unary(Func1::Acos)),
    ("atan", Function::Unary(Func1::Atan)),
    ("atan2", Function::Binary(Func2::Atan2)),
    ("abs", Function::Unary(Func1::Abs)),
];

/// The names of the functions, in the order of the documentation.
pub fn function_names() -> impl Iterator<Item = &'static str> {
    FUNCTIONS.iter().map(|(name, _)| *name)
}

/// The function called `name`.
pub(crate) fn function(name: &str) -> Option<Function> {
    FUNCTIONS.iter().find(|(n, _)| *n == name).map(|(_, f)| *f)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn max_and_min_propagate_nan_in_either_argument() {
        for f in [Func2::Max, Func2::Min] {
            assert!(f.apply(f64::NAN, 0.0).is_nan());
            assert!(f.apply(0.0, f64::NAN).is_nan());
        }
        assert_eq!(Func2::Max.apply(-1.0, 0.0), 0.0);
        assert_eq!(Func2::Min.apply(-1.0, 0.0), -1.0);
        assert_eq!(Func2::Max.apply(f64::INFINITY, 0.0), f64::INFINITY);
    }

    #[test]
    fn division_is_real_division() {
        assert_eq!(Func2::Div.apply(1.0, 2.0), 0.5);
        assert_eq!(Func2::Div.apply(11.0, 2.0), 5.5);
    }
}

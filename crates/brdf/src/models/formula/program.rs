//! The compiled form of a formula: constants folded, then a postfix program run on a small
//! fixed-size stack, with the direction variables computed once per evaluation.

use glam::DVec3;

use super::functions::{Func1, Func2};
use super::parser::Node;
use super::variables::{Variable, half_vector};

/// One instruction of the postfix program.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Instr {
    Num(f64),
    Var(Variable),
    Param(u32),
    Unary(Func1),
    Binary(Func2),
    /// `Binary(f)` with a constant right operand, fused to save a push.
    BinaryConst(Func2, f64),
}

/// The largest evaluation stack a program may need (a formula with more than this many
/// operands pending at once is refused at compile time).
pub(crate) const MAX_STACK: usize = 64;

/// A compiled formula.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Program {
    code: Vec<Instr>,
    /// The direction variables the code reads, each once.
    variables: Vec<Variable>,
    needs_half_vector: bool,
    stack_depth: usize,
}

/// Replaces the parameters by `values` (when given) and evaluates every constant subtree.
/// Folding applies the same functions as the evaluation, so it changes no result.
pub(crate) fn fold(node: &Node, values: Option<&[f64]>) -> Node {
    match node {
        Node::Param(k) => match values {
            Some(v) => Node::Num(v[*k]),
            None => Node::Param(*k),
        },
        Node::Num(_) | Node::Var(_) => node.clone(),
        Node::Unary(f, a) => match fold(a, values) {
            Node::Num(x) => Node::Num(f.apply(x)),
            a => Node::Unary(*f, Box::new(a)),
        },
        Node::Binary(f, a, b) => match (fold(a, values), fold(b, values)) {
            (Node::Num(x), Node::Num(y)) => Node::Num(f.apply(x, y)),
            (a, b) => Node::Binary(*f, Box::new(a), Box::new(b)),
        },
    }
}

impl Program {
    /// Compiles a (folded) tree. `Err(depth)` when it needs more than [`MAX_STACK`] slots.
    pub(crate) fn compile(node: &Node) -> Result<Program, usize> {
        let mut code = Vec::new();
        let stack_depth = emit(node, &mut code);
        if stack_depth > MAX_STACK {
            return Err(stack_depth);
        }
        let mut variables: Vec<Variable> = code
            .iter()
            .filter_map(|i| if let Instr::Var(v) = i { Some(*v) } else { None })
            .collect();
        variables.sort();
        variables.dedup();
        let needs_half_vector = variables.iter().any(|v| v.needs_half_vector());
        Ok(Program { code, variables, needs_half_vector, stack_depth })
    }

    /// The direction variables the program reads, sorted, each once.
    pub(crate) fn variables(&self) -> &[Variable] {
        &self.variables
    }

    /// The value for the directions `(wi, wo)` and the parameter values `params` (read only by
    /// programs compiled without their values).
    #[inline]
    pub(crate) fn eval(&self, wi: DVec3, wo: DVec3, params: &[f64]) -> f64 {
        // A stack sized to the program: most formulas need a handful of slots, and a small
        // array costs nothing to set up.
        match self.stack_depth {
            0..=8 => self.run::<8>(wi, wo, params),
            9..=16 => self.run::<16>(wi, wo, params),
            _ => self.run::<MAX_STACK>(wi, wo, params),
        }
    }

    #[inline]
    fn run<const N: usize>(&self, wi: DVec3, wo: DVec3, params: &[f64]) -> f64 {
        let h = if self.needs_half_vector { half_vector(wi, wo) } else { DVec3::ZERO };
        let mut stack = [0.0_f64; N];
        let mut top = 0; // number of values on the stack
        for instr in &self.code {
            match *instr {
                Instr::Num(x) => {
                    stack[top] = x;
                    top += 1;
                }
                Instr::Var(v) => {
                    stack[top] = v.value(wi, wo, h);
                    top += 1;
                }
                Instr::Param(k) => {
                    stack[top] = params[k as usize];
                    top += 1;
                }
                Instr::Unary(f) => stack[top - 1] = f.apply(stack[top - 1]),
                Instr::Binary(f) => {
                    top -= 1;
                    stack[top - 1] = f.apply(stack[top - 1], stack[top]);
                }
                Instr::BinaryConst(f, y) => stack[top - 1] = f.apply(stack[top - 1], y),
            }
        }
        stack[0]
    }
}

/// Appends the postfix code of `node` and returns the stack depth it needs.
fn emit(node: &Node, code: &mut Vec<Instr>) -> usize {
    match node {
        Node::Num(x) => {
            code.push(Instr::Num(*x));
            1
        }
        Node::Var(v) => {
            code.push(Instr::Var(*v));
            1
        }
        Node::Param(k) => {
            code.push(Instr::Param(*k as u32));
            1
        }
        Node::Unary(f, a) => {
            let d = emit(a, code);
            code.push(Instr::Unary(*f));
            d
        }
        Node::Binary(f, a, b) => {
            let da = emit(a, code);
            if let Node::Num(y) = **b {
                code.push(Instr::BinaryConst(*f, y));
                return da;
            }
            let db = emit(b, code);
            code.push(Instr::Binary(*f));
            da.max(db + 1)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn num(x: f64) -> Box<Node> {
        Box::new(Node::Num(x))
    }

    #[test]
    fn constant_subtrees_fold_to_one_number() {
        let n = Node::Binary(
            Func2::Mul,
            Box::new(Node::Binary(Func2::Div, num(1.0), num(2.0))),
            Box::new(Node::Param(0)),
        );
        assert_eq!(fold(&n, Some(&[4.0])), Node::Num(2.0));
        let kept = fold(&n, None);
        assert!(matches!(kept, Node::Binary(Func2::Mul, ref a, _) if **a == Node::Num(0.5)));
    }

    #[test]
    fn stack_depth_counts_pending_operands() {
        // a + (b + (c + d)) needs four slots; ((a + b) + c) + d needs two.
        let v = |x| Box::new(Node::Var(x));
        let right = Node::Binary(
            Func2::Add,
            v(Variable::WiX),
            Box::new(Node::Binary(
                Func2::Add,
                v(Variable::WiY),
                Box::new(Node::Binary(Func2::Add, v(Variable::WiZ), v(Variable::WoX))),
            )),
        );
        assert_eq!(Program::compile(&right).unwrap().stack_depth, 4);
        let left = Node::Binary(
            Func2::Add,
            Box::new(Node::Binary(
                Func2::Add,
                Box::new(Node::Binary(Func2::Add, v(Variable::WiX), v(Variable::WiY))),
                v(Variable::WiZ),
            )),
            v(Variable::WoX),
        );
        assert_eq!(Program::compile(&left).unwrap().stack_depth, 2);
        let wi = DVec3::new(1.0, 2.0, 3.0);
        let wo = DVec3::new(4.0, 0.0, 0.0);
        assert_eq!(Program::compile(&right).unwrap().eval(wi, wo, &[]), 10.0);
        assert_eq!(Program::compile(&left).unwrap().eval(wi, wo, &[]), 10.0);
    }
}

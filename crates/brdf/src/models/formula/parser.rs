//! Recursive-descent parser: tokens → expression tree, with names resolved and every error
//! positioned.
//!
//! Grammar (lowest precedence first; `^` binds tighter than the unary minus and groups to the
//! right, as in mathematics and Python: `-x^2 = −(x²)`, `2^3^2 = 2^9`):
//!
//! ```text
//! expr  := term (('+' | '-') term)*
//! term  := unary (('*' | '/') unary)*
//! unary := ('-' | '+') unary | power
//! power := atom (('^' | '**') unary)?
//! atom  := number | name | function '(' expr (',' expr)* ')' | '(' expr ')'
//! ```

use super::functions::{FUNCTIONS, Func1, Func2, Function, function};
use super::lexer::{Kind, Token};
use super::variables::{PI_NAME, Variable};

/// A parsed formula.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Node {
    Num(f64),
    Var(Variable),
    /// The k-th declared parameter.
    Param(usize),
    Unary(Func1, Box<Node>),
    Binary(Func2, Box<Node>, Box<Node>),
}

/// A parse error: the 1-based character position and what is wrong there.
pub(crate) type ParseError = (usize, String);

/// Parentheses and unary signs nested deeper than this are refused (the parser recurses).
const MAX_DEPTH: usize = 200;

/// Parses the tokens of a formula whose parameters are `params`.
pub(crate) fn parse(tokens: &[Token<'_>], params: &[String]) -> Result<Node, ParseError> {
    if tokens.len() == 1 {
        return Err((1, "the formula is empty".to_string()));
    }
    let mut p = Parser { tokens, next: 0, params, depth: 0 };
    let node = p.expr()?;
    let t = p.peek();
    match t.kind {
        Kind::End => Ok(node),
        Kind::Close => Err((t.pos, "`)` has no matching `(`".to_string())),
        Kind::Comma => Err((t.pos, "`,` outside the arguments of a function".to_string())),
        _ => Err((
            t.pos,
            format!(
                "expected an operator (+ - * / ^) or the end of the formula, found {}",
                t.describe()
            ),
        )),
    }
}

struct Parser<'t, 'a> {
    tokens: &'t [Token<'a>],
    next: usize,
    params: &'t [String],
    depth: usize,
}

impl<'a> Parser<'_, 'a> {
    fn peek(&self) -> Token<'a> {
        self.tokens[self.next]
    }

    fn bump(&mut self) -> Token<'a> {
        let t = self.tokens[self.next];
        if t.kind != Kind::End {
            self.next += 1;
        }
        t
    }

    fn enter(&mut self, pos: usize) -> Result<(), ParseError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err((pos, format!("the formula nests deeper than {MAX_DEPTH} levels")));
        }
        Ok(())
    }

    fn expr(&mut self) -> Result<Node, ParseError> {
        let mut left = self.term()?;
        loop {
            let op = match self.peek().kind {
                Kind::Plus => Func2::Add,
                Kind::Minus => Func2::Sub,
                _ => return Ok(left),
            };
            self.bump();
            let right = self.term()?;
            left = Node::Binary(op, Box::new(left), Box::new(right));
        }
    }

    fn term(&mut self) -> Result<Node, ParseError> {
        let mut left = self.unary()?;
        loop {
            let op = match self.peek().kind {
                Kind::Star => Func2::Mul,
                Kind::Slash => Func2::Div,
                _ => return Ok(left),
            };
            self.bump();
            let right = self.unary()?;
            left = Node::Binary(op, Box::new(left), Box::new(right));
        }
    }

    fn unary(&mut self) -> Result<Node, ParseError> {
        let t = self.peek();
        match t.kind {
            Kind::Minus | Kind::Plus => {
                self.bump();
                self.enter(t.pos)?;
                let operand = self.unary()?;
                self.depth -= 1;
                Ok(if t.kind == Kind::Minus {
                    Node::Unary(Func1::Neg, Box::new(operand))
                } else {
                    operand
                })
            }
            _ => self.power(),
        }
    }

    fn power(&mut self) -> Result<Node, ParseError> {
        let base = self.atom()?;
        if self.peek().kind != Kind::Caret {
            return Ok(base);
        }
        let t = self.bump();
        self.enter(t.pos)?;
        let exponent = self.unary()?;
        self.depth -= 1;
        Ok(Node::Binary(Func2::Pow, Box::new(base), Box::new(exponent)))
    }

    fn atom(&mut self) -> Result<Node, ParseError> {
        let t = self.bump();
        match t.kind {
            Kind::Number(v) => Ok(Node::Num(v)),
            Kind::Open => {
                self.enter(t.pos)?;
                let inner = self.expr()?;
                self.depth -= 1;
                self.close(t, None)?;
                Ok(inner)
            }
            Kind::Name(name) => self.name(t, name),
            _ => Err((
                t.pos,
                format!("expected a number, a name, `(` or a sign, found {}", t.describe()),
            )),
        }
    }

    /// Expects the `)` that closes `open`, the `(` of a group or of the call of `function`.
    fn close(&mut self, open: Token<'a>, function: Option<&str>) -> Result<(), ParseError> {
        let t = self.bump();
        if t.kind == Kind::Close {
            return Ok(());
        }
        let (expected, of) = match function {
            None => ("an operator or `)`", String::new()),
            Some(name) => ("an operator, `,` or `)`", format!(" of `{name}`")),
        };
        Err((
            t.pos,
            format!(
                "expected {expected} to close the `(`{of} at character {}, found {}",
                open.pos,
                t.describe()
            ),
        ))
    }

    fn name(&mut self, t: Token<'a>, name: &str) -> Result<Node, ParseError> {
        if let Some(v) = Variable::from_name(name) {
            return Ok(Node::Var(v));
        }
        if name == PI_NAME.0 {
            return Ok(Node::Num(PI_NAME.1));
        }
        if let Some(k) = self.params.iter().position(|p| p == name) {
            return Ok(Node::Param(k));
        }
        let Some(f) = function(name) else {
            return Err((t.pos, unknown_name_message(name, self.params)));
        };
        let open = self.bump();
        if open.kind != Kind::Open {
            return Err((
                open.pos,
                format!("`{name}` is a function: expected `(` after it, found {}", open.describe()),
            ));
        }
        self.enter(open.pos)?;
        let mut args = vec![self.expr()?];
        while self.peek().kind == Kind::Comma {
            self.bump();
            args.push(self.expr()?);
        }
        self.depth -= 1;
        self.close(open, Some(name))?;
        if args.len() != f.arity() {
            let plural = if f.arity() == 1 { "argument" } else { "arguments" };
            return Err((
                t.pos,
                format!("`{name}` takes {} {plural}, found {}", f.arity(), args.len()),
            ));
        }
        let mut args = args.into_iter().map(Box::new);
        let first = args.next().expect("arity ≥ 1 was checked");
        Ok(match f {
            Function::Unary(f) => Node::Unary(f, first),
            Function::Binary(f) => {
                Node::Binary(f, first, args.next().expect("arity 2 was checked"))
            }
        })
    }
}

/// "unknown name `x` (did you mean `y`?); variables: …; constant: pi; functions: …;
/// parameters: …".
pub(crate) fn unknown_name_message(name: &str, params: &[String]) -> String {
    let suggestion = closest_known_name(name, params)
        .map(|s| format!(" (did you mean `{s}`?)"))
        .unwrap_or_default();
    let variables: Vec<&str> = Variable::ALL.iter().map(|v| v.name()).collect();
    let functions: Vec<&str> = FUNCTIONS.iter().map(|(n, _)| *n).collect();
    let params = if params.is_empty() {
        "none (declare it in `params`)".to_string()
    } else {
        params.join(", ")
    };
    format!(
        "unknown name `{name}`{suggestion}; variables: {}; constant: pi; functions: {}; \
         parameters: {params}",
        variables.join(", "),
        functions.join(", ")
    )
}

/// The known name closest to `name` in edit distance, when it is close enough to be a typo.
fn closest_known_name(name: &str, params: &[String]) -> Option<String> {
    let known = Variable::ALL
        .iter()
        .map(|v| v.name().to_string())
        .chain(std::iter::once(PI_NAME.0.to_string()))
        .chain(FUNCTIONS.iter().map(|(n, _)| n.to_string()))
        .chain(params.iter().cloned());
    let lower = name.to_ascii_lowercase();
    known
        .map(|k| (strsim::levenshtein(&lower, &k.to_ascii_lowercase()), k))
        .filter(|(d, k)| *d <= 2.max(k.len() / 4) && *d < k.len())
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k)
}

//! Splits a formula into tokens, each with its 1-based character position.

/// What a token is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Kind<'a> {
    Number(f64),
    Name(&'a str),
    Plus,
    Minus,
    Star,
    Slash,
    /// `^` or `**`.
    Caret,
    Open,
    Close,
    Comma,
    End,
}

/// A token and where it starts: the 1-based position of its first character (characters, not
/// bytes, so that positions match what a person counts).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Token<'a> {
    pub kind: Kind<'a>,
    pub pos: usize,
    pub text: &'a str,
}

impl Token<'_> {
    /// The token as an error message shows it: "`*`", "the name `x`", "the end of the formula".
    pub(crate) fn describe(&self) -> String {
        match self.kind {
            Kind::End => "the end of the formula".to_string(),
            Kind::Name(n) => format!("the name `{n}`"),
            Kind::Number(_) => format!("the number `{}`", self.text),
            _ => format!("`{}`", self.text),
        }
    }
}

/// A lexical error: the position and the message.
pub(crate) type LexError = (usize, String);

/// The tokens of `text`, ending with [`Kind::End`].
pub(crate) fn tokenize(text: &str) -> Result<Vec<Token<'_>>, LexError> {
    let mut tokens = Vec::new();
    // (byte offset, 1-based character position) of each character.
    let mut chars = text.char_indices().enumerate().map(|(k, (b, c))| (b, k + 1, c)).peekable();
    while let Some((start, pos, c)) = chars.next() {
        if c.is_whitespace() {
            continue;
        }
        let single = |kind| Token { kind, pos, text: &text[start..start + c.len_utf8()] };
        let token = match c {
            '+' => single(Kind::Plus),
            '-' => single(Kind::Minus),
            '/' => single(Kind::Slash),
            '^' => single(Kind::Caret),
            '(' => single(Kind::Open),
            ')' => single(Kind::Close),
            ',' => single(Kind::Comma),
            '*' => {
                if chars.next_if(|&(_, _, c)| c == '*').is_some() {
                    Token { kind: Kind::Caret, pos, text: &text[start..start + 2] }
                } else {
                    single(Kind::Star)
                }
            }
            c if c.is_ascii_digit() || c == '.' => {
                let len = number_length(&text[start..]);
                if len == 0 {
                    return Err((pos, "a lone `.` is not a number".to_string()));
                }
                let literal = &text[start..start + len];
                // The remaining characters of the literal are ASCII: skip them.
                for _ in 1..len {
                    chars.next();
                }
                if let Some(&(_, _, next)) = chars.peek()
                    && (next.is_ascii_alphanumeric() || next == '_' || next == '.')
                {
                    let mut end = start + len + next.len_utf8();
                    while let Some(&(b, _, c)) = chars.peek() {
                        if !(c.is_ascii_alphanumeric() || c == '_' || c == '.') {
                            break;
                        }
                        end = b + c.len_utf8();
                        chars.next();
                    }
                    return Err((
                        pos,
                        format!(
                            "malformed number `{}` (numbers are written 2, 0.5, .5, 1e-3; \
                             products need `*`)",
                            &text[start..end]
                        ),
                    ));
                }
                let value: f64 =
                    literal.parse().map_err(|_| (pos, format!("malformed number `{literal}`")))?;
                if !value.is_finite() {
                    return Err((pos, format!("the number `{literal}` is too large for f64")));
                }
                Token { kind: Kind::Number(value), pos, text: literal }
            }
            c if c.is_ascii_alphabetic() || c == '_' => {
                let mut end = start + 1;
                while let Some((b, _, c)) =
                    chars.next_if(|&(_, _, c)| c.is_ascii_alphanumeric() || c == '_')
                {
                    end = b + c.len_utf8();
                }
                let name = &text[start..end];
                Token { kind: Kind::Name(name), pos, text: name }
            }
            other => {
                return Err((
                    pos,
                    format!(
                        "unexpected character `{other}` (a formula has numbers, names, \
                         + - * / ^, parentheses and commas)"
                    ),
                ));
            }
        };
        tokens.push(token);
    }
    let end_pos = text.chars().count() + 1;
    tokens.push(Token { kind: Kind::End, pos: end_pos, text: "" });
    Ok(tokens)
}

/// The length in bytes of the number at the start of `s`: `digits [. digits*]` or
/// `. digits`, then an optional exponent `e[+-]digits`; 0 when `s` does not start with one.
fn number_length(s: &str) -> usize {
    let b = s.as_bytes();
    let digits = |mut i: usize| {
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        i
    };
    let int_end = digits(0);
    let mut end = int_end;
    if end < b.len() && b[end] == b'.' {
        let frac_end = digits(end + 1);
        if int_end == 0 && frac_end == end + 1 {
            return 0;
        }
        end = frac_end;
    }
    if end < b.len() && (b[end] == b'e' || b[end] == b'E') {
        let mut i = end + 1;
        if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
            i += 1;
        }
        let exp_end = digits(i);
        if exp_end > i {
            end = exp_end;
        }
    }
    end
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(text: &str) -> Vec<Kind<'_>> {
        tokenize(text).unwrap().into_iter().map(|t| t.kind).collect()
    }

    #[test]
    fn numbers_in_every_written_form() {
        for (text, value) in
            [("2", 2.0), ("2.", 2.0), ("0.5", 0.5), (".5", 0.5), ("1e-3", 1e-3), ("1.5E+2", 150.0)]
        {
            assert_eq!(kinds(text), [Kind::Number(value), Kind::End], "{text}");
        }
    }

    #[test]
    fn operators_names_and_positions() {
        let t = tokenize(" a**2 - max(b_1,c)").unwrap();
        let got: Vec<_> = t.iter().map(|t| (t.pos, t.text)).collect();
        assert_eq!(
            got,
            [
                (2, "a"),
                (3, "**"),
                (5, "2"),
                (7, "-"),
                (9, "max"),
                (12, "("),
                (13, "b_1"),
                (16, ","),
                (17, "c"),
                (18, ")"),
                (19, "")
            ]
        );
        assert_eq!(t[1].kind, Kind::Caret);
    }

    #[test]
    fn positions_count_characters_not_bytes() {
        // `θ` is two bytes in UTF-8 but one character.
        let e = tokenize("θ + 1").unwrap_err();
        assert_eq!(e.0, 1);
        let e = tokenize("1 + θ").unwrap_err();
        assert_eq!(e.0, 5);
        let t = tokenize("  \u{e9}").unwrap_err();
        assert_eq!(t.0, 3);
    }

    #[test]
    fn malformed_numbers_are_errors() {
        assert!(tokenize("2x").unwrap_err().1.contains("`2x`"));
        assert!(tokenize("1e").unwrap_err().1.contains("`1e`"));
        assert!(tokenize("1.2.3").unwrap_err().1.contains("`1.2.3`"));
        assert!(tokenize(". 5").unwrap_err().1.contains("lone"));
        assert!(tokenize("1e999").unwrap_err().1.contains("too large"));
    }
}

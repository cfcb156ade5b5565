//! Tokens of a Painter script.
//!
//! A script is a sequence of tokens separated by any run of whitespace; a newline is just
//! whitespace here (the parser uses the line numbers only to skip commands it does not
//! know and to report errors). A token is either a bare word (`pnt`, `824.00`, `-1`) or a
//! double-quoted string (`"Artists' Oils"`), which may hold spaces but not a line break.
//! CR, LF and CRLF each end one line. The lexer never fails on a bare word; the only
//! lexical error is an unterminated string.

/// What kind of token.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A bare word: an opcode, a keyword or a number.
    Word,
    /// A double-quoted string; the token's text is what lies between the quotes.
    Str,
}

/// One token with its position.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Token<'a> {
    /// Word or string.
    pub kind: Kind,
    /// The text (for strings, without the quotes).
    pub text: &'a str,
    /// 1-based line.
    pub line: u32,
    /// 1-based column of the token's first byte (the opening quote for strings).
    pub col: u32,
    /// Length of the token in the source, in bytes (quotes included).
    pub len: u32,
}

impl Token<'_> {
    /// Whether this is the bare word `w`.
    pub fn is_word(&self, w: &str) -> bool {
        self.kind == Kind::Word && self.text == w
    }

    /// Column just after the token.
    pub fn end_col(&self) -> u32 {
        self.col.saturating_add(self.len)
    }

    /// The token as the user wrote it, for messages.
    pub fn shown(&self) -> String {
        let t: String = self.text.chars().take(40).collect();
        let more = if t.len() < self.text.len() { "…" } else { "" };
        match self.kind {
            Kind::Word => format!("`{t}{more}`"),
            Kind::Str => format!("the string \"{t}{more}\""),
        }
    }
}

/// An unterminated string.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LexError {
    /// Line of the opening quote.
    pub line: u32,
    /// Column of the opening quote.
    pub col: u32,
}

/// Splits `src` into tokens. With `lenient`, an unterminated string runs to the end of
/// its line instead of being an error, and is returned in the second list.
pub fn tokenize(src: &str, lenient: bool) -> Result<(Vec<Token<'_>>, Vec<LexError>), LexError> {
    let bytes = src.as_bytes();
    let mut toks = Vec::new();
    let mut stepped_over = Vec::new();
    let (mut i, mut line, mut line_start) = (0usize, 1u32, 0usize);
    let col = |i: usize, line_start: usize| u32::try_from(i - line_start + 1).unwrap_or(u32::MAX);
    while i < bytes.len() {
        match bytes[i] {
            b'\r' => {
                i += 1;
                if bytes.get(i) == Some(&b'\n') {
                    i += 1;
                }
                line = line.saturating_add(1);
                line_start = i;
            }
            b'\n' => {
                i += 1;
                line = line.saturating_add(1);
                line_start = i;
            }
            b' ' | b'\t' | 0x0b | 0x0c => i += 1,
            b'"' => {
                let start = i;
                let body = i + 1;
                let mut j = body;
                while j < bytes.len() && !matches!(bytes[j], b'"' | b'\r' | b'\n') {
                    j += 1;
                }
                let closed = bytes.get(j) == Some(&b'"');
                if !closed {
                    let e = LexError {
                        line,
                        col: col(start, line_start),
                    };
                    if !lenient {
                        return Err(e);
                    }
                    stepped_over.push(e);
                }
                toks.push(Token {
                    kind: Kind::Str,
                    // Quotes and line breaks are ASCII, so these are char boundaries.
                    text: &src[body..j],
                    line,
                    col: col(start, line_start),
                    len: u32::try_from(j + usize::from(closed) - start).unwrap_or(u32::MAX),
                });
                i = j + usize::from(closed);
            }
            _ => {
                let start = i;
                while i < bytes.len()
                    && !matches!(bytes[i], b' ' | b'\t' | 0x0b | 0x0c | b'\r' | b'\n' | b'"')
                {
                    i += 1;
                }
                toks.push(Token {
                    kind: Kind::Word,
                    text: &src[start..i],
                    line,
                    col: col(start, line_start),
                    len: u32::try_from(i - start).unwrap_or(u32::MAX),
                });
            }
        }
    }
    Ok((toks, stepped_over))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_endings_and_columns() {
        let (t, _) = tokenize("a  b\r\nc\rd\n \"x y\" e", false).unwrap();
        let got: Vec<_> = t.iter().map(|t| (t.text, t.line, t.col)).collect();
        assert_eq!(
            got,
            [
                ("a", 1, 1),
                ("b", 1, 4),
                ("c", 2, 1),
                ("d", 3, 1),
                ("x y", 4, 2),
                ("e", 4, 8)
            ]
        );
        assert_eq!(t[4].kind, Kind::Str);
    }

    #[test]
    fn unterminated_string() {
        assert_eq!(
            tokenize("ok\n  \"abc\ndef", false),
            Err(LexError { line: 2, col: 3 })
        );
        let (t, w) = tokenize("ok\n  \"abc\ndef", true).unwrap();
        assert_eq!(w, [LexError { line: 2, col: 3 }]);
        assert_eq!(t[1].text, "abc");
        assert_eq!(t[2].text, "def");
    }
}

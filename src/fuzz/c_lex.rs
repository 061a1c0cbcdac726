//! A small C lexer for checking what the C export writes: translation phases 1–3 (the
//! trigraphs when asked, line splices, then tokens with comments dropped), with string
//! literals decoded to their bytes. Enough of C to tell whether a name stayed inside its
//! literal; not a compiler.

/// One token of C source.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CToken {
    /// An identifier or keyword.
    Ident(String),
    /// A string literal, decoded: the bytes it stands for (without the NUL C adds).
    Str(Vec<u8>),
    /// A character constant, decoded.
    Char(Vec<u8>),
    /// A preprocessing number (`12`, `1.5e-3f`, `0x1F`).
    Number(String),
    /// Any other character outside literals and comments (punctuators, `#`).
    Punct(char),
}

/// Phase 1's trigraphs, each with what it stands for.
const TRIGRAPHS: [(u8, u8); 9] = [
    (b'=', b'#'),
    (b'(', b'['),
    (b'/', b'\\'),
    (b')', b']'),
    (b'\'', b'^'),
    (b'<', b'{'),
    (b'!', b'|'),
    (b'>', b'}'),
    (b'-', b'~'),
];

/// The tokens of `text` as a compiler sees them, with trigraphs replaced when
/// `trigraphs` (C89 to C17 in strict modes, `-trigraphs`) or left alone (GNU modes, C23,
/// C++17). Errors say what a compiler would refuse: an unterminated comment or literal, a
/// line break inside a literal, a prefixed literal, a byte that is not ASCII.
pub fn c_tokens(text: &str, trigraphs: bool) -> Result<Vec<CToken>, String> {
    if !text.is_ascii() {
        return Err("the text is not ASCII".into());
    }
    let mut bytes: Vec<u8> = Vec::with_capacity(text.len());
    let raw = text.as_bytes();
    let mut i = 0;
    while i < raw.len() {
        let trigraph = (trigraphs && raw[i] == b'?' && raw.get(i + 1) == Some(&b'?'))
            .then(|| raw.get(i + 2))
            .flatten()
            .and_then(|c| TRIGRAPHS.iter().find(|t| t.0 == *c));
        if let Some(&(_, to)) = trigraph {
            bytes.push(to);
            i += 3;
            continue;
        }
        bytes.push(raw[i]);
        i += 1;
    }
    // Phase 2: a backslash at the end of a line joins it to the next.
    let mut spliced = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'\\' && bytes.get(i + 1) == Some(&b'\n') {
            i += 2;
            continue;
        }
        spliced.push(bytes[i]);
        i += 1;
    }
    tokens(&spliced)
}

fn tokens(s: &[u8]) -> Result<Vec<CToken>, String> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < s.len() {
        let c = s[i];
        if c.is_ascii_whitespace() {
            i += 1;
        } else if s[i..].starts_with(b"/*") {
            let end = find(&s[i + 2..], b"*/").ok_or("an unterminated comment")?;
            i += 2 + end + 2;
        } else if s[i..].starts_with(b"//") {
            i += find(&s[i..], b"\n").unwrap_or(s.len() - i);
        } else if c == b'"' || c == b'\'' {
            let (value, len) = literal(&s[i..])?;
            out.push(if c == b'"' {
                CToken::Str(value)
            } else {
                CToken::Char(value)
            });
            i += len;
        } else if c.is_ascii_alphabetic() || c == b'_' {
            let len = s[i..]
                .iter()
                .take_while(|b| b.is_ascii_alphanumeric() || **b == b'_')
                .count();
            if matches!(s.get(i + len), Some(b'"' | b'\'')) {
                return Err("a prefixed literal".into());
            }
            out.push(CToken::Ident(ascii(&s[i..i + len])));
            i += len;
        } else if c.is_ascii_digit() || (c == b'.' && s.get(i + 1).is_some_and(u8::is_ascii_digit))
        {
            let mut len = 1;
            while let Some(&b) = s.get(i + len) {
                let sign =
                    matches!(b, b'+' | b'-') && matches!(s[i + len - 1], b'e' | b'E' | b'p' | b'P');
                if b.is_ascii_alphanumeric() || b == b'_' || b == b'.' || sign {
                    len += 1;
                } else {
                    break;
                }
            }
            out.push(CToken::Number(ascii(&s[i..i + len])));
            i += len;
        } else {
            out.push(CToken::Punct(char::from(c)));
            i += 1;
        }
    }
    Ok(out)
}

fn ascii(b: &[u8]) -> String {
    b.iter().map(|&c| char::from(c)).collect()
}

fn find(s: &[u8], what: &[u8]) -> Option<usize> {
    s.windows(what.len()).position(|w| w == what)
}

/// A literal at the start of `s` (its quote first): its bytes and its length in `s`.
fn literal(s: &[u8]) -> Result<(Vec<u8>, usize), String> {
    let quote = s[0];
    let mut out = Vec::new();
    let mut i = 1;
    loop {
        let c = *s.get(i).ok_or("an unterminated literal")?;
        match c {
            b'\n' => return Err("a line break inside a literal".into()),
            c if c == quote => return Ok((out, i + 1)),
            b'\\' => {
                let e = *s.get(i + 1).ok_or("an unterminated literal")?;
                i += 2;
                let simple = match e {
                    b'n' => Some(b'\n'),
                    b't' => Some(b'\t'),
                    b'r' => Some(b'\r'),
                    b'a' => Some(7),
                    b'b' => Some(8),
                    b'f' => Some(12),
                    b'v' => Some(11),
                    b'\\' | b'\'' | b'"' | b'?' => Some(e),
                    _ => None,
                };
                if let Some(b) = simple {
                    out.push(b);
                } else if (b'0'..=b'7').contains(&e) {
                    let mut v = u32::from(e - b'0');
                    let mut n = 1;
                    while n < 3 && s.get(i).is_some_and(|d| (b'0'..=b'7').contains(d)) {
                        v = v * 8 + u32::from(s[i] - b'0');
                        i += 1;
                        n += 1;
                    }
                    out.push(u8::try_from(v).map_err(|_| "an octal escape past 255")?);
                } else if e == b'x' {
                    let mut v = 0u32;
                    let start = i;
                    while let Some(d) = s.get(i).and_then(|d| char::from(*d).to_digit(16)) {
                        v = v.saturating_mul(16).saturating_add(d);
                        i += 1;
                    }
                    if i == start {
                        return Err("\\x without digits".into());
                    }
                    out.push(u8::try_from(v).map_err(|_| "a hex escape past 255")?);
                } else {
                    return Err(format!("an unknown escape \\{}", char::from(e)));
                }
            }
            c => {
                out.push(c);
                i += 1;
            }
        }
    }
}

/// The string literals of the initialiser of `name` (`name … = { "a", "b" }`, or
/// `name … = "a"`), decoded; `None` when `name` is not initialised in `tokens`.
pub fn initialiser_strings(tokens: &[CToken], name: &str) -> Option<Vec<Vec<u8>>> {
    let at = tokens
        .iter()
        .position(|t| *t == CToken::Ident(name.to_string()))?;
    let rest = &tokens[at..];
    let eq = rest.iter().position(|t| *t == CToken::Punct('='))?;
    if rest[..eq].contains(&CToken::Punct(';')) {
        // A declaration without an initialiser: look for the definition after it.
        let next = at + eq;
        return initialiser_strings(&tokens[next..], name);
    }
    let mut out = Vec::new();
    for t in &rest[eq + 1..] {
        match t {
            CToken::Str(s) => out.push(s.clone()),
            CToken::Punct(';') => break,
            _ => {}
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn literals_decode_and_trigraphs_apply_only_when_asked() {
        let t = c_tokens(r#"x = "a\?\?/\"b\101\0017";"#, true).unwrap();
        assert_eq!(t[2], CToken::Str(b"a??/\"bA\x017".to_vec()));
        // The attack on an escaper that left '?' alone: the literal ends after ??/ .
        let attack = r#"s = "x??/\"; int pwn; //";"#;
        let on = c_tokens(attack, true).unwrap();
        assert!(on.contains(&CToken::Ident("pwn".into())), "{on:?}");
        let off = c_tokens(attack, false).unwrap();
        assert!(!off.contains(&CToken::Ident("pwn".into())), "{off:?}");
        assert!(c_tokens("/* open", false).is_err());
        assert!(c_tokens("\"a\nb\"", false).is_err());
        assert!(c_tokens("u8\"x\"", false).is_err());
    }

    #[test]
    fn comments_and_splices_are_dropped_and_numbers_kept_whole() {
        let t = c_tokens("a /* b */ c // d\ne\\\nf 1.5e-3f", false).unwrap();
        assert_eq!(
            t,
            [
                CToken::Ident("a".into()),
                CToken::Ident("c".into()),
                CToken::Ident("ef".into()),
                CToken::Number("1.5e-3f".into()),
            ]
        );
        let t = c_tokens("const char *const n[2] = {\"x\", \"y\"};", false).unwrap();
        assert_eq!(
            initialiser_strings(&t, "n"),
            Some(vec![b"x".to_vec(), b"y".to_vec()])
        );
    }
}

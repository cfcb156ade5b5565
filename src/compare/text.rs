//! Text from decoders made safe to print.

/// `s` with control and non-ASCII characters escaped (`\u{ff}`): decoder messages quote
/// bytes of the broken file (a PNG chunk type), which would garble the terminal.
pub(super) fn printable(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_graphic() || c == ' ' {
                c.to_string()
            } else {
                c.escape_unicode().to_string()
            }
        })
        .collect()
}

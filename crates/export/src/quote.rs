//! How an error message quotes an input value: whole when short, else a prefix and its length
//! (a 10 MB number in a DXF was echoed whole into a 10 MB stderr line).

use std::borrow::Cow;

/// Most characters of an input value an error message quotes.
pub const MAX_QUOTED_CHARS: usize = 64;

/// `value` as an error message quotes it: whole when it has at most [`MAX_QUOTED_CHARS`]
/// characters, else its first [`MAX_QUOTED_CHARS`] and how many bytes it had in all.
pub fn short(value: &str) -> Cow<'_, str> {
    match value.char_indices().nth(MAX_QUOTED_CHARS) {
        None => value.into(),
        Some((end, _)) => format!("{}… ({} bytes in all)", &value[..end], value.len()).into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_values_are_whole_long_ones_a_prefix_with_their_length() {
        assert_eq!(short("12.5"), "12.5");
        let exact = "x".repeat(MAX_QUOTED_CHARS);
        assert_eq!(short(&exact), exact);
        let long = "9".repeat(10_000_000);
        let q = short(&long);
        assert!(q.len() < 100, "{}", q.len());
        assert!(q.ends_with("… (10000000 bytes in all)"), "{q}");
        // Cut on a character boundary, never inside a multi-byte one.
        let wide = "µ".repeat(100);
        assert!(short(&wide).starts_with(&"µ".repeat(MAX_QUOTED_CHARS)));
    }
}

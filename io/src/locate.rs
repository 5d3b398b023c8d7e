//! Where in a text file an error is, for messages that name a line and a
//! column.

/// 1-based line and column (in characters) of a byte offset. An offset
/// inside a multi-byte character counts as that character, and one past
/// the end as the position after the last character, so no offset can
/// make the slice panic.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let mut end = offset.min(text.len());
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    let before = &text[..end];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// 1-based line of the first occurrence of `needle` in `text`.
pub fn line_of(text: &str, needle: &str) -> Option<usize> {
    text.find(needle)
        .map(|at| text[..at].matches('\n').count() + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `é` and `°` are two bytes each, so in `# température 20 °C` the
    /// `°` starts at byte 18 but is character 18 (counted by hand: `# temp`
    /// 6, `é` 1, `rature 20 ` 10); byte 19 is inside it.
    #[test]
    fn line_column_is_safe_inside_multi_byte_characters() {
        let text = "# température 20 °C\nx = 1\n";
        let degree = text.find('°').unwrap();
        assert_eq!(degree, 18, "`# temp` 6 + `é` 2 + `rature 20 ` 10");
        // Inside `°` counts as `°`: 17 characters before it on line 1.
        assert_eq!(line_column(text, degree + 1), (1, 18));
        let x = text.find('x').unwrap();
        assert_eq!(line_column(text, x), (2, 1));
        assert_eq!(line_column(text, text.len() + 5), (3, 1));
    }

    #[test]
    fn line_of_counts_from_one() {
        assert_eq!(line_of("a\nb\nc", "c"), Some(3));
        assert_eq!(line_of("a", "z"), None);
    }
}

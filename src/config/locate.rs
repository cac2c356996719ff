//! Finding the line of a dotted key path in YAML text.
//!
//! serde_yaml knows locations only while parsing; checks that need the graph
//! (labels, path adjacency, list lengths) run later on typed values. This
//! finds the line where a path such as `failure.predeployment[1]` is written
//! by searching for each key in turn after the previous one's position,
//! which is right for block and flow style alike in ordinary files.

/// The 1-based line of `path` (dotted keys, `[i]` indices ignored) in `text`.
pub fn line_of(text: &str, path: &str) -> Option<usize> {
    let mut pos = 0usize;
    let mut found = None;
    for seg in path.split('.') {
        let key = seg.split('[').next().unwrap_or(seg);
        if key.is_empty() {
            continue;
        }
        let at = find_key(&text[pos..], key)? + pos;
        found = Some(at);
        pos = at + key.len();
    }
    found.map(|at| text[..at].matches('\n').count() + 1)
}

/// Byte offset of `key` written as a mapping key (`key:` with a word boundary before).
fn find_key(text: &str, key: &str) -> Option<usize> {
    let bytes = text.as_bytes();
    let mut from = 0;
    while let Some(i) = text[from..].find(key) {
        let at = from + i;
        let before_ok = at == 0 || !is_word(bytes[at - 1]);
        let mut j = at + key.len();
        while j < bytes.len() && (bytes[j] == b' ' || bytes[j] == b'"' || bytes[j] == b'\'') {
            j += 1;
        }
        let after_ok = j < bytes.len() && bytes[j] == b':';
        if before_ok && after_ok && !in_comment(text, at) {
            return Some(at);
        }
        from = at + key.len();
    }
    None
}

fn is_word(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_' || b == b'.'
}

fn in_comment(text: &str, at: usize) -> bool {
    let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    text[line_start..at].contains('#')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_nested_keys_in_block_and_flow_style() {
        let y = "name: x\nrobots:\n  count: 2\n  start: 1\ntarget: {start: uniform}\nfailure: {predeployment: [0.1, 2]}\n";
        assert_eq!(line_of(y, "robots.start"), Some(4));
        assert_eq!(line_of(y, "target.start"), Some(5));
        assert_eq!(line_of(y, "failure.predeployment[1]"), Some(6));
        assert_eq!(line_of(y, "algorithm"), None);
    }

    #[test]
    fn ignores_keys_in_comments_and_longer_words() {
        let y = "# robots: 3\nrobots_extra: 1\nrobots: {count: 3}\n";
        assert_eq!(line_of(y, "robots.count"), Some(3));
    }
}

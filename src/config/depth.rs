//! A cheap guard against deeply nested YAML, run before the YAML parser.
//!
//! The parser's cost grows with the square of the nesting depth (a 200 KB
//! file of `[[[[...` took over 30 s to be rejected), while a real experiment
//! nests a handful of levels. [`check`] scans the text once, in linear time,
//! and refuses anything deeper than [`MAX_DEPTH`] with the line and column
//! where the limit was passed.
//!
//! The scan counts flow brackets (`[`, `{`) outside quoted scalars and
//! comments, plus block nesting: the stack of indentation levels and the
//! `- ` entries that open a nested sequence on one line. It is a bound, not a
//! parser: it may count a level the YAML parser would not (a block scalar's
//! deeper lines), never fewer than the parser nests.

/// The deepest nesting an experiment (or graph, or `--set` value) may have.
pub const MAX_DEPTH: usize = 64;

/// Where the text first nests deeper than `max`: `(line, column, depth)`, 1-based.
pub fn too_deep(text: &str, max: usize) -> Option<(usize, usize, usize)> {
    let mut flow = 0usize; // open brackets
    let mut quote: Option<char> = None;
    let mut indents: Vec<usize> = Vec::new(); // block collections, by indentation
    for (l, line) in text.lines().enumerate() {
        let bytes = line.as_bytes();
        let mut i = 0;
        if flow == 0 && quote.is_none() {
            let indent = bytes.iter().take_while(|&&b| b == b' ').count();
            let rest = line[indent..].trim_start();
            if rest.is_empty() || rest.starts_with('#') {
                continue;
            }
            while indents.last().is_some_and(|&top| top >= indent) {
                indents.pop();
            }
            indents.push(indent);
            i = indent;
            // `- - - x`: each dash opens a sequence one level deeper
            loop {
                if indents.len() > max {
                    return Some((l + 1, i + 1, indents.len()));
                }
                if !(i + 1 < bytes.len() && bytes[i] == b'-' && bytes[i + 1] == b' ') {
                    break;
                }
                indents.push(i + 1);
                i += 2;
                while i < bytes.len() && bytes[i] == b' ' {
                    i += 1;
                }
            }
        }
        let mut prev = b' '; // the last non-space byte before `i` on this line
        while i < bytes.len() {
            let b = bytes[i];
            match quote {
                Some('"') if b == b'\\' => i += 1,
                Some(q) if b == q as u8 => quote = None,
                Some(_) => {}
                None => match b {
                    b'#' if i == 0 || bytes[i - 1] == b' ' || bytes[i - 1] == b'\t' => break,
                    b'"' | b'\'' if matches!(prev, b' ' | b':' | b'-' | b'[' | b'{' | b',') => {
                        quote = Some(b as char)
                    }
                    b'[' | b'{' => {
                        flow += 1;
                        let depth = flow + indents.len();
                        if depth > max {
                            return Some((l + 1, i + 1, depth));
                        }
                    }
                    b']' | b'}' => flow = flow.saturating_sub(1),
                    _ => {}
                },
            }
            if b != b' ' {
                prev = b;
            }
            i += 1;
        }
    }
    None
}

/// Refuses text nested deeper than [`MAX_DEPTH`]: `Err((line, column, message))`.
pub fn check(text: &str) -> Result<(), (usize, usize, String)> {
    match too_deep(text, MAX_DEPTH) {
        None => Ok(()),
        Some((line, column, depth)) => Err((
            line,
            column,
            format!(
                "nested {depth} levels deep here (brackets or indentation); at most {MAX_DEPTH} are allowed, and an experiment needs only a few"
            ),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ordinary_files_pass_and_deep_ones_are_located() {
        let ok = "graph: {nodes: [1, 2], edges: [[1, 2]]}\nrobots:\n  count: 2\n  start: [1, 1]\nname: \"a [ b\" # [[[[\nx: it's [fine]\n";
        assert_eq!(too_deep(ok, 4), None);
        let deep = format!("a: {}{}\n", "[".repeat(70), "]".repeat(70));
        let (line, col, depth) = too_deep(&deep, MAX_DEPTH).unwrap();
        assert_eq!((line, col, depth), (1, 67, 65));
        let block: String = (0..70).map(|i| format!("{}- \n", " ".repeat(i))).collect();
        assert_eq!(too_deep(&block, MAX_DEPTH).map(|t| t.0), Some(64));
        let dashes = format!("x:\n  {}1\n", "- ".repeat(80));
        assert!(too_deep(&dashes, MAX_DEPTH).is_some());
        assert!(check(&deep).unwrap_err().2.contains("at most 64"));
    }

    #[test]
    fn a_megabyte_of_brackets_is_refused_at_once() {
        let text = format!("x: {}", "[".repeat(1 << 20));
        let t0 = std::time::Instant::now();
        assert!(too_deep(&text, MAX_DEPTH).is_some());
        // a guard against a quadratic scan (seconds), not a timing (a busy
        // CI machine runs the suite in parallel)
        assert!(t0.elapsed().as_secs() < 2);
    }
}

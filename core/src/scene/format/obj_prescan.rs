//! The check of an OBJ file's text before `tobj` parses it (`mesh::load_obj`): every vertex and
//! face line, so that an error names its line, and the triangle count, so that a file with too
//! many is refused before anything is allocated for them.

/// Checks the vertex and face lines of `text` before the parser sees it, so an error names its
/// line, and counts triangles so a file with more than `max_triangles` is refused before
/// anything is allocated for them. Two passes: the vertex count first, since a positive face
/// index may name a vertex defined further down.
pub(super) fn prescan(text: &str, max_triangles: usize) -> Result<(), String> {
    check(text, max_triangles, lines, Words::of, is_vertex_line)
}

/// [`prescan`] with the text split into lines by `lines_of` and lines into words by
/// `words_of`, which must split as `str::lines` and `str::split_whitespace` do, and vertex
/// lines told by `is_vertex` (whether the first word is `v`); the tests run it with the
/// standard library's splitting as the reference.
#[inline(always)]
fn check<'t, L, W>(
    text: &'t str,
    max_triangles: usize,
    lines_of: impl Fn(&'t str) -> L,
    words_of: impl Fn(&'t str) -> W,
    is_vertex: impl Fn(&str) -> bool,
) -> Result<(), String>
where
    L: Iterator<Item = &'t str>,
    W: Iterator<Item = &'t str>,
{
    let vertices = lines_of(text).filter(|l| is_vertex(l)).count() as i64;
    let mut seen = 0i64;
    let mut triangles = 0usize;
    for (n, line) in lines_of(text).enumerate() {
        let at = |what: String| format!("line {}: {what}", n + 1);
        let mut words = words_of(line);
        match words.next() {
            Some("v") => {
                seen += 1;
                // The first three words, those that parse (as `filter_map` would keep them).
                let (mut xyz, mut parsed) = ([0f32; 3], 0);
                for w in words.take(3) {
                    if let Ok(x) = w.parse::<f32>() {
                        xyz[parsed] = x;
                        parsed += 1;
                    }
                }
                if parsed < 3 {
                    return Err(at(format!(
                        "a vertex needs three numbers, not {:?}",
                        line.trim()
                    )));
                }
                if xyz.iter().any(|x| !x.is_finite()) {
                    return Err(at("a vertex is not finite in 32-bit floats".to_owned()));
                }
            }
            Some("f") => {
                let mut corners = 0usize;
                for w in words {
                    corners += 1;
                    let index = w.split('/').next().unwrap_or("");
                    let resolved = match index.parse::<i64>() {
                        Ok(i) if i > 0 => i,
                        Ok(i) if i < 0 => seen + 1 + i,
                        _ => 0,
                    };
                    if resolved < 1 || resolved > vertices {
                        return Err(at(format!(
                            "face vertex {w:?} does not name one of the {vertices} vertices"
                        )));
                    }
                }
                if corners < 3 {
                    return Err(at(format!(
                        "a face needs at least 3 vertices, not {corners}"
                    )));
                }
                triangles += corners - 2;
                if triangles > max_triangles {
                    return Err(at(format!(
                        "more than {max_triangles} triangles, the most one OBJ file may hold"
                    )));
                }
            }
            _ => {}
        }
    }
    Ok(())
}

/// The lines of `text`, as `str::lines` gives them (split at `\n`, a `\r` before it dropped,
/// no empty last line after a final `\n`), found by a plain byte loop, which for lines as short
/// as an OBJ file's costs a third of `lines`'s search.
fn lines(text: &str) -> impl Iterator<Item = &str> {
    let mut rest = text;
    std::iter::from_fn(move || {
        if rest.is_empty() {
            return None;
        }
        Some(match rest.bytes().position(|b| b == b'\n') {
            Some(end) => {
                // `\n` is one byte, so both slices start and end on characters.
                let line = &rest[..end];
                rest = &rest[end + 1..];
                line.strip_suffix('\r').unwrap_or(line)
            }
            None => std::mem::take(&mut rest),
        })
    })
}

/// Whether the first word of an OBJ line is `v` (`split_whitespace().next() == Some("v")`,
/// without scanning the rest of the line).
fn is_vertex_line(line: &str) -> bool {
    line.trim_start()
        .strip_prefix('v')
        .is_some_and(|rest| rest.chars().next().is_none_or(char::is_whitespace))
}

/// The words of a line, as `str::split_whitespace` gives them: byte by byte for an ASCII line
/// (nearly every line of an OBJ file), by `split_whitespace` itself for any other.
enum Words<'a> {
    /// What is left of an ASCII line.
    Ascii(&'a str),
    Unicode(std::str::SplitWhitespace<'a>),
}

impl<'a> Words<'a> {
    fn of(line: &'a str) -> Self {
        if line.is_ascii() {
            Words::Ascii(line)
        } else {
            Words::Unicode(line.split_whitespace())
        }
    }
}

/// `char::is_whitespace` of an ASCII byte: tab, line feed, vertical tab, form feed, carriage
/// return and space.
fn is_ascii_space(b: u8) -> bool {
    matches!(b, b'\t' | b'\n' | 0x0B | 0x0C | b'\r' | b' ')
}

impl<'a> Iterator for Words<'a> {
    type Item = &'a str;

    fn next(&mut self) -> Option<&'a str> {
        match self {
            Words::Ascii(rest) => {
                let start = rest.bytes().position(|b| !is_ascii_space(b))?;
                let word = &rest[start..];
                let end = word.bytes().position(is_ascii_space).unwrap_or(word.len());
                // Slicing at any byte is safe here: every byte of an ASCII line is a character.
                let (word, tail) = word.split_at(end);
                *rest = tail;
                Some(word)
            }
            Words::Unicode(it) => it.next(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The check with `str::lines` and `str::split_whitespace`: the splitting the fast
    /// splitters must reproduce.
    fn prescan_reference(text: &str, max_triangles: usize) -> Result<(), String> {
        let first_is_v = |l: &str| l.split_whitespace().next() == Some("v");
        check(
            text,
            max_triangles,
            str::lines,
            str::split_whitespace,
            first_is_v,
        )
    }

    /// Random OBJ-like texts, line by line: whole good lines (vertices, faces with positive,
    /// negative and slashed indices, polygons, other keywords) and lines drawn from a small
    /// alphabet of the tokens that matter (keywords, good and bad numbers and indices, the
    /// ASCII whitespace `char::is_whitespace` accepts, ASCII control bytes it does not,
    /// non-ASCII spaces and letters), ended by `\n`, `\r\n` or nothing: the prescan gives the
    /// reference's answer, error message and line included, on every one. Every kind of answer
    /// is common (counted below), so each branch of the check is compared.
    #[test]
    fn the_prescan_answers_as_the_reference_does() {
        const GOOD: &[&str] = &[
            "v 0 0 0",
            "v 1 0 0",
            "v 0 1 0",
            "v\t0.5 1e3 -1",
            "f 1 2 3",
            "f -1 -2 -3",
            "f 1 2 3 4",
            "f 1/1 2//2 3/3/3",
            "vn 0 0 1",
            "# a comment",
            "",
        ];
        const PIECES: &[&str] = &[
            "v",
            "f",
            "vn",
            "fv",
            "#",
            "g x",
            " ",
            "  ",
            "\t",
            "\x0B",
            "\x0C",
            "\r",
            "\x00",
            "\x1F",
            "\x7F",
            "\u{a0}",
            "\u{2003}",
            "\u{85}",
            "é",
            "0",
            "1",
            "2",
            "3",
            "-1",
            "-2",
            "-4",
            "7",
            "0.5",
            "1e3",
            "1e39",
            "inf",
            "nan",
            "x",
            "1/2",
            "2//3",
            "3/1/1",
            "/",
            "+2",
            "00",
            "9999999999999999999999",
        ];
        const ENDS: &[&str] = &["\n", "\n", "\r\n", "\n\n", "\r"];
        let mut rng = crate::sampling::SampleRng::new(11, 0, 0);
        // Accepted, and refused by each of the five messages.
        let mut kinds = [0u32; 6];
        let mut faces_accepted = 0;
        let messages = [
            "needs three numbers",
            "not finite",
            "does not name",
            "at least 3",
            "more than",
        ];
        for case in 0..20_000 {
            // Most texts start with a few vertices, so that faces can name them.
            let mut text =
                "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"[..8 * rng.below(5) as usize].to_owned();
            for line in 0..1 + rng.below(12) {
                if line > 0 {
                    text.push_str(ENDS[rng.below(ENDS.len() as u32) as usize]);
                }
                if rng.below(10) < 7 {
                    text.push_str(GOOD[rng.below(GOOD.len() as u32) as usize]);
                    continue;
                }
                text.push_str(["v ", "f ", "v 0 0 ", "f 1 2 ", ""][rng.below(5) as usize]);
                for _ in 0..1 + rng.below(6) {
                    text.push_str(PIECES[rng.below(PIECES.len() as u32) as usize]);
                    if rng.below(3) > 0 {
                        text.push(' ');
                    }
                }
            }
            let max = 1 + rng.below(6) as usize;
            let want = prescan_reference(&text, max);
            assert_eq!(prescan(&text, max), want, "case {case}: {text:?}");
            let kind = match &want {
                Ok(()) => 0,
                Err(e) => {
                    1 + messages
                        .iter()
                        .position(|m| e.contains(m))
                        .expect("a known message")
                }
            };
            kinds[kind] += 1;
            let faces = text.lines().any(|l| l.trim_start().starts_with("f "));
            faces_accepted += u32::from(want.is_ok() && faces);
        }
        // Seed 11: 3 657 accepted (1 422 of them with faces), then 4 678, 231, 10 330, 434 and
        // 670 refused by the messages in turn.
        assert!(
            kinds.iter().all(|&k| k >= 200) && faces_accepted >= 1_000,
            "accepted, then by message: {kinds:?}; {faces_accepted} accepted with faces"
        );
    }

    /// The lines are `str::lines`'s, line endings and empty lines included.
    #[test]
    fn lines_are_str_lines() {
        for text in [
            "",
            "\n",
            "\n\n",
            "a",
            "a\n",
            "a\r",
            "a\r\n",
            "\r\n\r\n",
            "a\r\rb\n",
            "é\nß\r\n",
            "a\n\nb",
            "\ra\n",
            "v 1 2 3\r\nf 1 2 3",
        ] {
            assert_eq!(
                lines(text).collect::<Vec<_>>(),
                text.lines().collect::<Vec<_>>(),
                "{text:?}"
            );
        }
    }

    /// The words of ASCII lines are `split_whitespace`'s, and a vertex line is one whose first
    /// word is `v`, whichever ASCII byte stands between the words (or in them); also with
    /// non-ASCII spaces.
    #[test]
    fn ascii_words_are_split_whitespaces() {
        let others = ['\u{a0}', '\u{85}', '\u{3000}', 'é'];
        for c in (0u8..128).map(char::from).chain(others) {
            let line = format!("{c}a{c}{c}bc {c}d\t{c}");
            let want: Vec<&str> = line.split_whitespace().collect();
            assert_eq!(Words::of(&line).collect::<Vec<_>>(), want, "{line:?}");
            for l in [
                format!("{c}v{c}1"),
                format!("v{c}"),
                format!("{c}v"),
                format!("v{c}x"),
            ] {
                let want = l.split_whitespace().next() == Some("v");
                assert_eq!(is_vertex_line(&l), want, "{l:?}");
            }
        }
    }
}

//! Helpers shared by the integration tests that read the documents (`mod common;`).

/// The ```json fenced blocks of a Markdown text, with the line each starts on.
pub fn json_blocks(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut current: Option<(usize, String)> = None;
    for (i, line) in text.lines().enumerate() {
        let fence = line.trim_start().starts_with("```");
        match current.take() {
            None if fence && line.trim() == "```json" => current = Some((i + 1, String::new())),
            None => {}
            Some(block) if fence => out.push(block),
            Some((start, mut body)) => {
                body.push_str(line);
                body.push('\n');
                current = Some((start, body));
            }
        }
    }
    assert!(current.is_none(), "an unclosed ```json block");
    out
}

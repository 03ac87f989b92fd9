//! JUnit XML reports (`--junit FILE`), the format CI systems (GitHub Actions, GitLab, Jenkins)
//! read: one `<testsuite>` per command, one `<testcase>` per case or scene, a `<failure>`
//! carrying the figures that decided (statistic, p, α, note), the run's provenance as
//! `<properties>`. A small escaped writer: the format needs four elements.

use crate::provenance::Provenance;
use snell_core::output::write_atomically;
use std::fmt::Write as _;
use std::path::Path;

/// One test case of the report.
#[derive(Debug, Clone, PartialEq)]
pub struct TestCase {
    pub(crate) name: String,
    /// JUnit's class name: the case's area, or the command for a scene.
    pub(crate) classname: String,
    pub(crate) time_s: f64,
    /// `Some(message)` when the case failed.
    pub failure: Option<String>,
    /// `Some(message)` when the case could not be run (JUnit's `<error>`).
    pub(crate) error: Option<String>,
    /// `Some(reason)` when the case was not checked (JUnit's `<skipped>`).
    pub(crate) skipped: Option<String>,
}

impl TestCase {
    pub fn new(name: &str, classname: &str, time_s: f64) -> TestCase {
        TestCase {
            name: name.to_string(),
            classname: classname.to_string(),
            time_s,
            failure: None,
            error: None,
            skipped: None,
        }
    }
}

/// The XML text of one suite named `name`.
pub fn to_xml(name: &str, prov: &Provenance, cases: &[TestCase]) -> String {
    let count = |f: fn(&TestCase) -> bool| cases.iter().filter(|c| f(c)).count();
    let failures = count(|c| c.failure.is_some());
    let errors = count(|c| c.error.is_some());
    let skipped = count(|c| c.skipped.is_some());
    let time: f64 = cases.iter().map(|c| c.time_s).sum();
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        s,
        "<testsuites name=\"snell\" tests=\"{}\" failures=\"{failures}\" errors=\"{errors}\" skipped=\"{skipped}\" time=\"{time:.3}\">",
        cases.len()
    );
    let _ = writeln!(
        s,
        "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{failures}\" errors=\"{errors}\" skipped=\"{skipped}\" time=\"{time:.3}\" hostname=\"{}\">",
        esc(name),
        cases.len(),
        esc(&prov.host)
    );
    s.push_str("    <properties>\n");
    for (k, v) in prov.pairs() {
        let _ = writeln!(
            s,
            "      <property name=\"{}\" value=\"{}\"/>",
            esc(k),
            esc(&v)
        );
    }
    s.push_str("    </properties>\n");
    for c in cases {
        let _ = write!(
            s,
            "    <testcase name=\"{}\" classname=\"{}\" time=\"{:.3}\"",
            esc(&c.name),
            esc(&c.classname),
            c.time_s
        );
        let inner: Vec<(&str, &String)> = [
            ("failure", c.failure.as_ref()),
            ("error", c.error.as_ref()),
            ("skipped", c.skipped.as_ref()),
        ]
        .into_iter()
        .filter_map(|(t, m)| Some((t, m?)))
        .collect();
        if inner.is_empty() {
            s.push_str("/>\n");
            continue;
        }
        s.push_str(">\n");
        for (tag, msg) in inner {
            let _ = writeln!(
                s,
                "      <{tag} message=\"{}\">{}</{tag}>",
                esc(msg),
                esc(msg)
            );
        }
        s.push_str("    </testcase>\n");
    }
    s.push_str("  </testsuite>\n</testsuites>\n");
    s
}

/// Write the report atomically.
pub fn write(
    path: &Path,
    name: &str,
    prov: &Provenance,
    cases: &[TestCase],
) -> Result<(), crate::Error> {
    let xml = to_xml(name, prov, cases);
    write_atomically(path, |w| std::io::Write::write_all(w, xml.as_bytes())).map_err(|e| {
        crate::Error::Input(format!("cannot write JUnit report {}: {e}", path.display()))
    })
}

/// XML-escape text for an attribute or element; characters XML 1.0 cannot hold (controls other
/// than tab, newline, carriage return) become U+FFFD.
pub(crate) fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            '\n' => o.push_str("&#10;"),
            '\r' => o.push_str("&#13;"),
            '\t' => o.push_str("&#9;"),
            c if (c as u32) < 0x20 || c == '\u{FFFE}' || c == '\u{FFFF}' => o.push('\u{FFFD}'),
            c => o.push(c),
        }
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    fn prov() -> Provenance {
        let mut p = Provenance::of_this_process("0.1.0", "deadbeef");
        p.command_line = vec![
            "snell".into(),
            "validate".into(),
            "--only".into(),
            "a&b".into(),
        ];
        p.host = "h<1>".into();
        p
    }

    #[test]
    fn counts_failures_errors_and_skips_and_escapes_every_text() {
        let mut bad = TestCase::new("fresnel.\"x\"", "fresnel", 0.25);
        bad.failure = Some("z = 5 < p & α\u{1}".into());
        let mut err = TestCase::new("s", "fixtures", 0.0);
        err.error = Some("cannot load".into());
        let ok = TestCase::new("beer.slab", "beer", 1.0);
        let x = to_xml("validate", &prov(), &[bad, err, ok]);
        assert!(x.contains("tests=\"3\" failures=\"1\" errors=\"1\" skipped=\"0\" time=\"1.250\""));
        assert!(x.contains("name=\"fresnel.&quot;x&quot;\""));
        assert!(x.contains("<failure message=\"z = 5 &lt; p &amp; α\u{FFFD}\">"));
        assert!(x.contains("<error message=\"cannot load\">"));
        assert!(x.contains("<testcase name=\"beer.slab\" classname=\"beer\" time=\"1.000\"/>"));
        assert!(
            x.contains("<property name=\"command_line\" value=\"snell validate --only a&amp;b\"/>")
        );
        assert!(x.contains("hostname=\"h&lt;1&gt;\""));
    }
}

//! `--html`: one self-contained page (no external resources) with the results table, inline-SVG
//! log–log convergence plots, and image panels (render, oracle, signed difference) embedded as
//! base64 PNGs.

use super::case::Panel;
use super::report::{Report, num};
use crate::junit::esc;
use crate::plot::svg_plot;
use snell_core::output::{WriteError, write_atomically};
use std::fmt::Write as _;
use std::path::Path;

/// Write the page atomically.
pub fn write_html(report: &Report, path: &Path) -> Result<(), WriteError> {
    let page = page(report);
    write_atomically(path, |w| std::io::Write::write_all(w, page.as_bytes()))
}

/// The whole page.
pub fn page(r: &Report) -> String {
    let mut s = String::new();
    let sm = &r.summary;
    let _ = write!(
        s,
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>snell validate</title>\
         <style>body{{font-family:sans-serif;margin:1.5em}}table{{border-collapse:collapse;font-size:13px}}\
         td,th{{border:1px solid #ccc;padding:2px 6px;text-align:right}}td.l,th.l{{text-align:left}}\
         .pass{{color:#070}}.fail{{color:#b00;font-weight:bold}}figure{{display:inline-block;margin:6px}}\
         figcaption{{font-size:12px}}img{{image-rendering:pixelated;width:192px;border:1px solid #999}}</style>\
         </head><body><h1>snell validate</h1><p>snell {} · profile <b>{}</b> · seed {} · {:.1} s · \
         <b class=\"{}\">{} passed, {} failed</b> of {} · family α = {}</p>",
        esc(&r.snell_version),
        esc(&r.profile),
        r.seed,
        r.duration_s,
        if sm.failed == 0 { "pass" } else { "fail" },
        sm.passed,
        sm.failed,
        sm.total,
        sm.family_alpha
    );
    if let Some(m) = &r.provenance.mutant {
        let _ = write!(
            s,
            "<p class=fail>Mutant <code>{}</code> injected: this is a report of a deliberately broken tracer.</p>",
            esc(m)
        );
    }
    s.push_str("<details><summary>Provenance</summary><table>");
    for (k, v) in r.provenance.pairs() {
        let _ = write!(
            s,
            "<tr><th class=l>{}</th><td class=l>{}</td></tr>",
            esc(k),
            esc(&v)
        );
    }
    s.push_str("</table></details>");
    s.push_str(
        "<table><tr><th class=l>case</th><th class=l>area</th><th>oracle</th><th>estimate</th>\
         <th>stderr</th><th class=l>test</th><th>statistic</th><th>p</th><th>α</th>\
         <th>verdict</th><th>samples</th><th>time</th><th class=l>note</th></tr>",
    );
    for c in &r.cases {
        let _ = write!(
            s,
            "<tr><td class=l>{}</td><td class=l>{}</td><td>{}</td><td>{}</td><td>{}</td>\
             <td class=l>{}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"{}\">{}</td>\
             <td>{}</td><td>{:.2}s</td><td class=l>{}</td></tr>",
            esc(&c.id),
            esc(&c.area),
            num(c.oracle),
            num(c.estimate),
            num(c.stderr),
            esc(&c.test),
            num(c.statistic),
            num(c.p_value),
            num(c.alpha),
            if c.pass { "pass" } else { "fail" },
            if c.pass { "PASS" } else { "FAIL" },
            c.samples,
            c.time_s,
            esc(&c.note)
        );
    }
    s.push_str("</table>");
    let plots: Vec<_> = r.cases.iter().filter_map(|c| c.plot.as_ref()).collect();
    if !plots.is_empty() {
        s.push_str("<h2>Convergence</h2>");
        for p in plots {
            let _ = write!(s, "<figure>{}</figure>", svg_plot(p));
        }
    }
    let panels: Vec<_> = r
        .cases
        .iter()
        .flat_map(|c| c.panels.iter().map(move |p| (c, p)))
        .collect();
    if !panels.is_empty() {
        s.push_str("<h2>Images</h2>");
        for (c, p) in panels {
            let _ = write!(s, "<h3>{} — {}</h3>", esc(&c.id), esc(&p.title));
            s.push_str(&panel_html(p));
        }
    }
    s.push_str("</body></html>\n");
    s
}

/// Render, oracle and difference images side by side.
fn panel_html(p: &Panel) -> String {
    let n = (p.width * p.height) as usize;
    let max = p
        .render
        .iter()
        .chain(&p.oracle)
        .fold(0.0f64, |m, v| m.max(*v))
        .max(1e-12);
    let grey = |v: &[f64]| -> Vec<u8> {
        v.iter()
            .flat_map(|x| {
                let g = (x / max).clamp(0.0, 1.0).powf(1.0 / 2.2) * 255.0;
                [g as u8; 3]
            })
            .collect()
    };
    let diff: Vec<f64> = (0..n).map(|k| p.render[k] - p.oracle[k]).collect();
    let dmax = diff.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-12);
    let signed: Vec<u8> = diff
        .iter()
        .flat_map(|d| {
            let t = (d / dmax).clamp(-1.0, 1.0);
            let (r, b) = if t > 0.0 {
                (1.0, 1.0 - t)
            } else {
                (1.0 + t, 1.0)
            };
            let g = 1.0 - t.abs();
            [(r * 255.0) as u8, (g * 255.0) as u8, (b * 255.0) as u8]
        })
        .collect();
    let fig = |rgb: Vec<u8>, cap: String| {
        format!(
            "<figure><img alt=\"{}\" src=\"data:image/png;base64,{}\"><figcaption>{}</figcaption></figure>",
            esc(&cap),
            base64(&png_bytes(p.width, p.height, rgb)),
            esc(&cap)
        )
    };
    [
        fig(grey(&p.render), "render".into()),
        fig(grey(&p.oracle), "oracle".into()),
        fig(
            signed,
            format!("render − oracle (red +, blue −; ±{})", num(dmax)),
        ),
    ]
    .concat()
}

fn png_bytes(w: u32, h: u32, rgb: Vec<u8>) -> Vec<u8> {
    let img = image::RgbImage::from_raw(w, h, rgb).expect("panel size");
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png)
        .expect("PNG encodes in memory");
    out.into_inner()
}

/// Standard base64 (RFC 4648 §4) with padding.
pub(crate) fn base64(data: &[u8]) -> String {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(data.len().div_ceil(3) * 4);
    for c in data.chunks(3) {
        let b = [c[0], *c.get(1).unwrap_or(&0), *c.get(2).unwrap_or(&0)];
        let v = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for k in 0..4 {
            if k <= c.len() {
                s.push(T[(v >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc_4648_test_vectors() {
        for (i, o) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(i.as_bytes()), o);
        }
    }
}

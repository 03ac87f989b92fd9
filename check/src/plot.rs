//! The one SVG plotter: log–log plots of measured points, fitted lines and curves, used by the
//! validation report's HTML page (convergence rates) and by `snell bench error` (RMSE against
//! time). Hand-written: a few dozen lines of SVG text, where `plotters` would add a drawing
//! stack for the same output.

use crate::junit::esc;
use std::fmt::Write as _;

/// A log–log plot: measured points and fitted lines.
#[derive(Debug, Clone, Default)]
pub(crate) struct Plot {
    pub(crate) title: String,
    pub(crate) x_label: String,
    pub(crate) y_label: String,
    pub(crate) series: Vec<Series>,
}

#[derive(Debug, Clone)]
pub(crate) struct Series {
    pub(crate) name: String,
    /// `(x, y)`, both positive.
    pub(crate) points: Vec<(f64, f64)>,
    /// `log y = intercept + slope · log x` (natural logs).
    pub(crate) fit: Option<(f64, f64)>,
    /// Join the points with a line (a measured curve rather than a scatter).
    pub(crate) joined: bool,
}

/// A log–log SVG plot (an `<svg>` element, [`WIDTH`] × [`HEIGHT`]) with decade grid lines,
/// points, fitted lines and, for joined series, the polyline through the points.
pub(crate) fn svg_plot(p: &Plot) -> String {
    svg_at(p, None)
}

/// Plots side by side in one standalone SVG document.
pub(crate) fn svg_row(plots: &[Plot]) -> String {
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{HEIGHT}\">\n",
        WIDTH * plots.len() as f64
    );
    for (k, p) in plots.iter().enumerate() {
        s.push_str(&svg_at(p, Some(k as f64 * WIDTH)));
        s.push('\n');
    }
    s.push_str("</svg>\n");
    s
}

/// Width and height of one plot.
pub(crate) const WIDTH: f64 = 420.0;
pub(crate) const HEIGHT: f64 = 300.0;

/// One plot; `x` places it inside an enclosing SVG (nested `<svg x=…>`).
fn svg_at(p: &Plot, x: Option<f64>) -> String {
    let (w, h, m) = (WIDTH, HEIGHT, 50.0);
    let pts = p.series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in pts {
        x0 = x0.min(x.log10());
        x1 = x1.max(x.log10());
        y0 = y0.min(y.log10());
        y1 = y1.max(y.log10());
    }
    let (x0, x1) = (x0.floor(), x1.ceil().max(x0.floor() + 1.0));
    let (y0, y1) = (y0.floor(), y1.ceil().max(y0.floor() + 1.0));
    let sx = |lx: f64| m + (lx - x0) / (x1 - x0) * (w - 1.5 * m);
    let sy = |ly: f64| h - m - (ly - y0) / (y1 - y0) * (h - 1.6 * m);
    let mut s = String::new();
    let place = x.map_or(String::new(), |x| format!(" x=\"{x}\""));
    let _ = write!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\"{place} width=\"{w}\" height=\"{h}\" \
         font-size=\"11\"><rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>\
         <text x=\"{}\" y=\"16\" text-anchor=\"middle\">{}</text>",
        w / 2.0,
        esc(&p.title)
    );
    for d in (x0 as i32)..=(x1 as i32) {
        let x = sx(d as f64);
        let _ = write!(
            s,
            "<line x1=\"{x}\" y1=\"{}\" x2=\"{x}\" y2=\"{}\" stroke=\"#ddd\"/>\
             <text x=\"{x}\" y=\"{}\" text-anchor=\"middle\">1e{d}</text>",
            sy(y0),
            sy(y1),
            sy(y0) + 14.0
        );
    }
    for d in (y0 as i32)..=(y1 as i32) {
        let y = sy(d as f64);
        let _ = write!(
            s,
            "<line x1=\"{}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" stroke=\"#ddd\"/>\
             <text x=\"{}\" y=\"{}\" text-anchor=\"end\">1e{d}</text>",
            sx(x0),
            sx(x1),
            sx(x0) - 4.0,
            y + 4.0
        );
    }
    let _ = write!(
        s,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\
         <text x=\"12\" y=\"{}\" transform=\"rotate(-90 12 {})\" text-anchor=\"middle\">{}</text>",
        w / 2.0,
        h - 8.0,
        esc(&p.x_label),
        h / 2.0,
        h / 2.0,
        esc(&p.y_label)
    );
    const COLOURS: [&str; 5] = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"];
    for (k, se) in p.series.iter().enumerate() {
        let col = COLOURS[k % COLOURS.len()];
        for &(x, y) in &se.points {
            let _ = write!(
                s,
                "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3\" fill=\"{col}\"/>",
                sx(x.log10()),
                sy(y.log10())
            );
        }
        if se.joined && se.points.len() > 1 {
            let line: Vec<String> = se
                .points
                .iter()
                .map(|&(x, y)| format!("{:.1},{:.1}", sx(x.log10()), sy(y.log10())))
                .collect();
            let _ = write!(
                s,
                "<polyline fill=\"none\" stroke=\"{col}\" points=\"{}\"/>",
                line.join(" ")
            );
        }
        if let Some((a, b)) = se.fit {
            let xa = se.points.first().map_or(1.0, |p| p.0);
            let xb = se.points.last().map_or(10.0, |p| p.0);
            let ly = |x: f64| (a + b * x.ln()) / std::f64::consts::LN_10;
            let _ = write!(
                s,
                "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"{col}\"/>",
                sx(xa.log10()),
                sy(ly(xa)),
                sx(xb.log10()),
                sy(ly(xb))
            );
        }
        let _ = write!(
            s,
            "<text x=\"{}\" y=\"{}\" fill=\"{col}\">{}</text>",
            m + 10.0,
            m + 14.0 * k as f64,
            esc(&se.name)
        );
    }
    s.push_str("</svg>");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plot(joined: bool) -> Plot {
        Plot {
            title: "a <b>".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            series: vec![Series {
                name: "s".into(),
                points: vec![(1.0, 10.0), (10.0, 1.0), (100.0, 0.1)],
                fit: None,
                joined,
            }],
        }
    }

    #[test]
    fn a_plot_has_its_points_escaped_title_and_decade_grid() {
        let s = svg_plot(&plot(false));
        assert_eq!(s.matches("<circle").count(), 3);
        assert!(s.contains("a &lt;b&gt;"));
        assert!(s.contains(">1e0<") && s.contains(">1e2<") && s.contains(">1e-1<"));
        assert!(!s.contains("<polyline"));
        assert!(svg_plot(&plot(true)).contains("<polyline"));
    }

    #[test]
    fn a_row_places_each_plot_beside_the_last() {
        let s = svg_row(&[plot(true), plot(true)]);
        assert!(s.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"840\""));
        assert!(s.contains(" x=\"0\" ") && s.contains(" x=\"420\" "));
        assert!(s.ends_with("</svg>\n"));
    }
}

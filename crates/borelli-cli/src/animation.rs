//! A stick-figure animation as one self-contained animated SVG (SMIL `<animate>` on line endpoints),
//! looping, with a time label, grid, axes and ground drawn. A planar model is drawn in its XY plane; a
//! 3D model as a sagittal (x–y) and a frontal (z–y) projection side by side, at one scale.
//!
//! Without SMIL support a viewer shows the first frame.

use std::fmt::Write as _;

use borelli_core::spatial::Vec3;

/// The stick figure an animation draws (the library's, under the name the commands use).
use borelli_io::tools::stick_figure::StickFigure;

/// An animation: a skeleton and the anchor positions at each time.
pub struct Animation<'a> {
    pub title: String,
    pub skeleton: &'a StickFigure,
    /// Times, s, increasing.
    pub time: Vec<f64>,
    /// Anchor positions per frame (same length as `time`).
    pub frames: Vec<Vec<Vec3>>,
    /// Draw one XY view (planar model) or sagittal and frontal views.
    pub planar: bool,
}

#[derive(Clone, Copy)]
enum View {
    Sagittal,
    Frontal,
}

impl View {
    fn horizontal(self, p: &Vec3) -> f64 {
        match self {
            View::Sagittal => p.x,
            View::Frontal => p.z,
        }
    }
    fn label(self) -> (&'static str, &'static str) {
        match self {
            View::Sagittal => ("x (m)", "sagittal plane (x–y)"),
            View::Frontal => (
                "z (m), +z to the right",
                "frontal plane (z–y), seen from behind",
            ),
        }
    }
}

const PANEL: f64 = 520.0;
const PLOT_MARGIN_LEFT: f64 = 70.0;
const PLOT_MARGIN_RIGHT: f64 = 20.0;
const PLOT_TOP: f64 = 80.0;
const PLOT_BOTTOM_MARGIN: f64 = 60.0;
/// Seconds the last frame is held before the loop restarts.
const HOLD_S: f64 = 1.0;

const BONE: &str = "#1f4e99";
const MUSCLE: &str = "#d62728";
const TRACE: &str = "#7f9fcf";

/// A round step near `span / 8`: 1, 2 or 5 times a power of ten.
fn tick_step(span: f64) -> f64 {
    let raw = span / 8.0;
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * p)
}

fn fmt_px(v: f64) -> String {
    let s = format!("{v:.1}");
    s.strip_suffix(".0").map(str::to_string).unwrap_or(s)
}

/// Renders the animation as an SVG document.
pub fn render_svg(anim: &Animation) -> String {
    let views: Vec<View> = if anim.planar {
        vec![View::Sagittal]
    } else {
        vec![View::Sagittal, View::Frontal]
    };
    let sk = anim.skeleton;
    // Bounds over every frame, with the origin and (when drawn) the floor in view.
    let all = || anim.frames.iter().flat_map(|f| f.iter());
    let mut y_lo = all().map(|p| p.y).fold(0.0f64, f64::min);
    let mut y_hi = all().map(|p| p.y).fold(0.0f64, f64::max);
    let h_bounds: Vec<(f64, f64)> = views
        .iter()
        .map(|v| {
            let lo = all().map(|p| v.horizontal(p)).fold(0.0f64, f64::min);
            let hi = all().map(|p| v.horizontal(p)).fold(0.0f64, f64::max);
            (lo, hi)
        })
        .collect();
    let span = h_bounds
        .iter()
        .map(|(lo, hi)| hi - lo)
        .fold(y_hi - y_lo, f64::max)
        .max(1e-3)
        * 1.1;
    let mid_y = 0.5 * (y_lo + y_hi);
    y_lo = mid_y - 0.5 * span;
    y_hi = mid_y + 0.5 * span;
    let plot_px = PANEL - PLOT_MARGIN_LEFT - PLOT_MARGIN_RIGHT;
    let scale = plot_px / span;
    let width = PANEL * views.len() as f64;
    let height = PLOT_TOP + plot_px + PLOT_BOTTOM_MARGIN;

    let t0 = anim.time.first().copied().unwrap_or(0.0);
    let t_end = anim.time.last().copied().unwrap_or(0.0);
    let total = (t_end - t0) + HOLD_S;
    let key_times = {
        let mut k: Vec<String> = anim
            .time
            .iter()
            .map(|t| format!("{:.5}", (t - t0) / total))
            .collect();
        k.push("1".into());
        k.join(";")
    };
    let dur = format!("{total:.3}s");

    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif">"#,
        w = fmt_px(width),
        h = fmt_px(height)
    );
    let _ = writeln!(svg, r#"<rect width="100%" height="100%" fill="white"/>"#);
    // Sans-serif glyphs average about 0.55 em: shrink a long title to fit.
    let title_size = (0.95 * width / (0.55 * anim.title.chars().count() as f64)).min(18.0);
    let _ = writeln!(
        svg,
        r#"<text x="{}" y="28" font-size="{}" text-anchor="middle">{}</text>"#,
        fmt_px(width / 2.0),
        fmt_px(title_size),
        escape(&anim.title)
    );
    // Legend.
    let _ = writeln!(
        svg,
        r#"<g font-size="13"><line x1="{x0}" y1="48" x2="{x1}" y2="48" stroke="{BONE}" stroke-width="4"/><text x="{tx}" y="52">segments</text>"#,
        x0 = fmt_px(width - 230.0),
        x1 = fmt_px(width - 205.0),
        tx = fmt_px(width - 198.0)
    );
    if !sk.muscles.is_empty() {
        let _ = write!(
            svg,
            r#"<line x1="{x0}" y1="48" x2="{x1}" y2="48" stroke="{MUSCLE}" stroke-width="2.5"/><text x="{tx}" y="52">muscles</text>"#,
            x0 = fmt_px(width - 120.0),
            x1 = fmt_px(width - 95.0),
            tx = fmt_px(width - 88.0)
        );
    }
    let _ = writeln!(svg, "</g>");
    // Time label: one text per frame, shown during its frame.
    let _ = writeln!(svg, r#"<g font-size="15">"#);
    let n = anim.time.len();
    for (k, t) in anim.time.iter().enumerate() {
        let start = (t - t0) / total;
        let end = if k + 1 < n {
            (anim.time[k + 1] - t0) / total
        } else {
            1.0
        };
        let (values, times) = match (k == 0, k + 1 == n) {
            (true, true) => ("visible".to_string(), "0".to_string()),
            (true, false) => ("visible;hidden".into(), format!("0;{end:.5}")),
            (false, true) => ("hidden;visible".into(), format!("0;{start:.5}")),
            (false, false) => (
                "hidden;visible;hidden".into(),
                format!("0;{start:.5};{end:.5}"),
            ),
        };
        let _ = writeln!(
            svg,
            r#"<text x="16" y="52" visibility="{vis}">t = {t:.2} s<animate attributeName="visibility" dur="{dur}" repeatCount="indefinite" calcMode="discrete" keyTimes="{times}" values="{values}"/></text>"#,
            vis = if k == 0 { "visible" } else { "hidden" },
        );
    }
    let _ = writeln!(svg, "</g>");

    for (panel, (view, (h_lo, h_hi))) in views.iter().zip(&h_bounds).enumerate() {
        let left = panel as f64 * PANEL + PLOT_MARGIN_LEFT;
        let mid_h = 0.5 * (h_lo + h_hi);
        let h0 = mid_h - 0.5 * span;
        let px = |h: f64| left + (h - h0) * scale;
        let py = |v: f64| PLOT_TOP + (y_hi - v) * scale;
        let (h_label, title) = view.label();
        let bottom = PLOT_TOP + plot_px;
        if !anim.planar {
            let _ = writeln!(
                svg,
                r#"<text x="{}" y="72" font-size="14" text-anchor="middle">{title}</text>"#,
                fmt_px(left + plot_px / 2.0)
            );
        }
        // Frame, grid and tick labels.
        let _ = writeln!(svg, r##"<g stroke="#e3e3e3" stroke-width="1">"##);
        let step = tick_step(span);
        let mut ticks = Vec::new();
        let mut v = (h0 / step).ceil() * step;
        while v <= h0 + span + 1e-12 {
            let _ = writeln!(
                svg,
                r#"<line x1="{x}" y1="{PLOT_TOP}" x2="{x}" y2="{b}"/>"#,
                x = fmt_px(px(v)),
                b = fmt_px(bottom)
            );
            ticks.push((px(v), bottom + 18.0, v, "middle"));
            v += step;
        }
        let mut v = (y_lo / step).ceil() * step;
        while v <= y_hi + 1e-12 {
            let _ = writeln!(
                svg,
                r#"<line x1="{l}" y1="{y}" x2="{r}" y2="{y}"/>"#,
                l = fmt_px(left),
                r = fmt_px(left + plot_px),
                y = fmt_px(py(v))
            );
            ticks.push((left - 6.0, py(v) + 4.0, v, "end"));
            v += step;
        }
        let _ = writeln!(svg, "</g>");
        // Axes through the origin.
        let _ = writeln!(
            svg,
            r##"<g stroke="#888" stroke-width="1.2"><line x1="{l}" y1="{y0}" x2="{r}" y2="{y0}"/><line x1="{x0}" y1="{t}" x2="{x0}" y2="{b}"/></g>"##,
            l = fmt_px(left),
            r = fmt_px(left + plot_px),
            y0 = fmt_px(py(0.0)),
            x0 = fmt_px(px(0.0)),
            t = fmt_px(PLOT_TOP),
            b = fmt_px(bottom)
        );
        let _ = writeln!(
            svg,
            r##"<rect x="{l}" y="{PLOT_TOP}" width="{w}" height="{w}" fill="none" stroke="#555"/>"##,
            l = fmt_px(left),
            w = fmt_px(plot_px)
        );
        let _ = writeln!(svg, r##"<g font-size="12" fill="#333">"##);
        for (x, y, v, anchor) in ticks {
            let label = if v.abs() < step * 1e-6 { 0.0 } else { v };
            let _ = writeln!(
                svg,
                r#"<text x="{}" y="{}" text-anchor="{anchor}">{}</text>"#,
                fmt_px(x),
                fmt_px(y),
                trim_number(label, step)
            );
        }
        let _ = writeln!(svg, "</g>");
        let _ = writeln!(
            svg,
            r#"<text x="{}" y="{}" font-size="14" text-anchor="middle">{h_label}</text>"#,
            fmt_px(left + plot_px / 2.0),
            fmt_px(bottom + 42.0)
        );
        let _ = writeln!(
            svg,
            r#"<text x="{x}" y="{y}" font-size="14" text-anchor="middle" transform="rotate(-90 {x} {y})">y (m)</text>"#,
            x = fmt_px(left - 48.0),
            y = fmt_px(PLOT_TOP + plot_px / 2.0)
        );
        // Ground.
        let _ = writeln!(svg, r##"<g stroke="#444" stroke-width="1.5" fill="none">"##);
        if sk.floor {
            let y = py(0.0);
            let _ = writeln!(
                svg,
                r#"<line x1="{l}" y1="{y}" x2="{r}" y2="{y}" stroke-width="2.5"/>"#,
                l = fmt_px(left),
                r = fmt_px(left + plot_px),
                y = fmt_px(y)
            );
            let mut x = left + 8.0;
            while x < left + plot_px {
                let _ = writeln!(
                    svg,
                    r#"<line x1="{a}" y1="{y}" x2="{b}" y2="{y2}"/>"#,
                    a = fmt_px(x),
                    b = fmt_px(x - 8.0),
                    y = fmt_px(y),
                    y2 = fmt_px(y + 8.0)
                );
                x += 14.0;
            }
        }
        for &i in &sk.fixed {
            let p = anim.frames[0][i];
            let (x, y) = (px(view.horizontal(&p)), py(p.y));
            let _ = writeln!(
                svg,
                r##"<path d="M{x0} {y0} L{x1} {y1} L{x2} {y1} Z" fill="#ddd"/>"##,
                x0 = fmt_px(x),
                y0 = fmt_px(y),
                x1 = fmt_px(x - 11.0),
                x2 = fmt_px(x + 11.0),
                y1 = fmt_px(y + 16.0)
            );
            for k in 0..4 {
                let a = x - 12.0 + 7.0 * k as f64;
                let _ = writeln!(
                    svg,
                    r#"<line x1="{a}" y1="{y}" x2="{b}" y2="{y2}"/>"#,
                    a = fmt_px(a + 6.0),
                    b = fmt_px(a),
                    y = fmt_px(y + 16.0),
                    y2 = fmt_px(y + 22.0)
                );
            }
        }
        let _ = writeln!(svg, "</g>");
        // Path traced by the end point.
        if let Some(i) = sk.trace {
            let pts: Vec<String> = anim
                .frames
                .iter()
                .map(|f| {
                    format!(
                        "{},{}",
                        fmt_px(px(view.horizontal(&f[i]))),
                        fmt_px(py(f[i].y))
                    )
                })
                .collect();
            let _ = writeln!(
                svg,
                r#"<polyline points="{}" fill="none" stroke="{TRACE}" stroke-width="1.2" stroke-dasharray="4 3"/>"#,
                pts.join(" ")
            );
        }
        // Moving parts.
        let line = |svg: &mut String, a: usize, b: usize, colour: &str, width: f64| {
            let coord = |f: &Vec<Vec3>, i: usize, horizontal: bool| {
                if horizontal {
                    px(view.horizontal(&f[i]))
                } else {
                    py(f[i].y)
                }
            };
            let series = |i: usize, horizontal: bool| {
                let mut v: Vec<String> = anim
                    .frames
                    .iter()
                    .map(|f| fmt_px(coord(f, i, horizontal)))
                    .collect();
                v.push(v.last().cloned().unwrap_or_default());
                v.join(";")
            };
            let f0 = &anim.frames[0];
            let _ = write!(
                svg,
                r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{colour}" stroke-width="{width}" stroke-linecap="round">"#,
                fmt_px(coord(f0, a, true)),
                fmt_px(coord(f0, a, false)),
                fmt_px(coord(f0, b, true)),
                fmt_px(coord(f0, b, false)),
            );
            for (attr, i, h) in [
                ("x1", a, true),
                ("y1", a, false),
                ("x2", b, true),
                ("y2", b, false),
            ] {
                let _ = write!(
                    svg,
                    r#"<animate attributeName="{attr}" dur="{dur}" repeatCount="indefinite" keyTimes="{key_times}" values="{}"/>"#,
                    series(i, h)
                );
            }
            let _ = writeln!(svg, "</line>");
        };
        for &(a, b) in &sk.bones {
            line(&mut svg, a, b, BONE, 5.0);
        }
        for path in &sk.muscles {
            for w in path.windows(2) {
                line(&mut svg, w[0], w[1], MUSCLE, 2.5);
            }
        }
        for &i in &sk.joints {
            let f0 = &anim.frames[0];
            let cx: Vec<String> = anim
                .frames
                .iter()
                .map(|f| fmt_px(px(view.horizontal(&f[i]))))
                .collect();
            let cy: Vec<String> = anim.frames.iter().map(|f| fmt_px(py(f[i].y))).collect();
            let last = |v: &Vec<String>| v.last().cloned().unwrap_or_default();
            let _ = writeln!(
                svg,
                r#"<circle cx="{}" cy="{}" r="4.5" fill="white" stroke="{BONE}" stroke-width="2"><animate attributeName="cx" dur="{dur}" repeatCount="indefinite" keyTimes="{key_times}" values="{};{}"/><animate attributeName="cy" dur="{dur}" repeatCount="indefinite" keyTimes="{key_times}" values="{};{}"/></circle>"#,
                fmt_px(px(view.horizontal(&f0[i]))),
                fmt_px(py(f0[i].y)),
                cx.join(";"),
                last(&cx),
                cy.join(";"),
                last(&cy),
            );
        }
    }
    svg.push_str("</svg>\n");
    svg
}

/// A tick label with as many decimals as the step needs.
fn trim_number(v: f64, step: f64) -> String {
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    format!("{v:.decimals$}")
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_steps_are_round() {
        assert_eq!(tick_step(1.2), 0.2);
        assert_eq!(tick_step(1.6), 0.2);
        assert_eq!(tick_step(0.5), 0.1);
        assert_eq!(tick_step(3.0), 0.5);
        assert_eq!(tick_step(10.0), 2.0);
    }
}

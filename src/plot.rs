//! The paper's figures as PNG and SVG, drawn with `plotters`.
//!
//! Text in the PNGs is rendered with plotters' `ab_glyph` backend from a
//! vendored DejaVu Sans (assets/fonts, Bitstream Vera licence), so no
//! system font library or font file is needed at run time; the SVGs carry
//! text as `<text>` elements.
//!
//! One figure per paper figure, each from columns of the recorded results:
//! DG frequencies (Figs. w0, w1, frequency, frequency_last), DG active
//! powers (P0, P1, power, power_last), the attack signals (Figs.
//! frequency_attack_figure, power_attack_figure, d_w4) and the detection
//! signal omega_rx_14 against omega_hat_14 (Fig. detection_figure). A
//! figure whose columns were not recorded is skipped and reported.

use mgfmu_master::observer::Recorder;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Once;

static FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn register_font() {
    REGISTER.call_once(|| {
        // The vendored font is a valid TrueType file (checked by a test).
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// One panel: the columns matching `pattern`, times `scale`.
#[derive(Debug, Clone)]
pub struct Panel {
    pub patterns: Vec<String>,
    pub y_label: String,
    pub scale: f64,
}

#[derive(Debug, Clone)]
pub struct Figure {
    /// File stem: `<stem>.png`, `<stem>.svg`.
    pub stem: String,
    pub title: String,
    pub panels: Vec<Panel>,
}

fn panel(patterns: &[&str], y_label: &str, scale: f64) -> Panel {
    Panel { patterns: patterns.iter().map(|s| s.to_string()).collect(), y_label: y_label.into(), scale }
}

/// The paper's four kinds of figure, for the reference system's names.
pub fn paper_figures(case: &str) -> Vec<Figure> {
    vec![
        Figure {
            stem: "frequencies".into(),
            title: format!("{case}: DG frequencies"),
            panels: vec![panel(&["plant.dg[*].omega"], "omega (rad/s)", 1.0)],
        },
        Figure {
            stem: "powers".into(),
            title: format!("{case}: DG active powers"),
            panels: vec![panel(&["plant.dg[*].P"], "P (kW)", 1e-3)],
        },
        Figure {
            stem: "attack".into(),
            title: format!("{case}: attack signals d_omega and d_P"),
            panels: vec![
                panel(&["attack.lti.omega.d[*]"], "d_omega (rad/s)", 1.0),
                panel(&["attack.lti.mP_P.d[*]"], "d_P (rad/s)", 1.0),
            ],
        },
        Figure {
            stem: "detection".into(),
            title: format!("{case}: omega_rx_14 (received) vs omega_hat_14 (Pi estimate)"),
            panels: vec![panel(&["attack.rx[1,4].omega", "controller.rx[1,4].omega_hat"], "rad/s", 1.0)],
        },
    ]
}

const COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

type Series<'a> = Vec<(&'a str, &'a [f64])>;

fn series<'a>(rec: &'a Recorder, p: &Panel) -> Series<'a> {
    let mut out: Series = Vec::new();
    for pat in &p.patterns {
        for (n, d) in rec.matching(pat) {
            if !out.iter().any(|(m, _)| *m == n) {
                out.push((n, d));
            }
        }
    }
    out
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, fig: &Figure, rec: &Recorder) -> Result<(), String> {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    root.fill(&WHITE).map_err(e)?;
    let (t0, t1) = match (rec.time.first(), rec.time.last()) {
        (Some(&a), Some(&b)) if b > a => (a, b),
        _ => return Err("fewer than two rows".into()),
    };
    let root = root.titled(&fig.title, ("sans-serif", 22)).map_err(e)?;
    let areas = root.split_evenly((fig.panels.len(), 1));
    for (area, p) in areas.into_iter().zip(&fig.panels) {
        let s = series(rec, p);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for (_, d) in &s {
            for &v in d.iter() {
                let v = v * p.scale;
                if v.is_finite() {
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
        }
        if !lo.is_finite() {
            (lo, hi) = (-1.0, 1.0);
        }
        let pad = if hi - lo > 1e-12 * hi.abs().max(1.0) { 0.06 * (hi - lo) } else { 0.5 * hi.abs().max(1e-3) };
        let mut chart = ChartBuilder::on(&area)
            .margin(12)
            .x_label_area_size(38)
            .y_label_area_size(70)
            .build_cartesian_2d(t0..t1, (lo - pad)..(hi + pad))
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc(&p.y_label)
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 15))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(e)?;
        for (k, (name, d)) in s.iter().enumerate() {
            let color = COLORS[k % COLORS.len()];
            let pts = rec.time.iter().zip(d.iter()).map(|(&t, &v)| (t, v * p.scale)).filter(|(_, v)| v.is_finite());
            chart
                .draw_series(LineSeries::new(pts, color.stroke_width(2)))
                .map_err(e)?
                .label(*name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font(("sans-serif", 13))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(e)?;
    }
    root.present().map_err(e)
}

/// Draw the figures that have data into `dir`, as PNG and SVG. Returns the
/// files written and, for each figure skipped, why.
pub fn write_figures(figures: &[Figure], rec: &Recorder, dir: &Path) -> Result<(Vec<PathBuf>, Vec<String>), String> {
    register_font();
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let mut written = Vec::new();
    let mut skipped = Vec::new();
    for fig in figures {
        let missing: Vec<&str> = fig
            .panels
            .iter()
            .flat_map(|p| &p.patterns)
            .filter(|pat| rec.matching(pat).is_empty())
            .map(String::as_str)
            .collect();
        if !missing.is_empty() {
            skipped.push(format!("{}: no recorded column matches {}", fig.stem, missing.join(", ")));
            continue;
        }
        let size = (1100, 360 * fig.panels.len() as u32 + 40);
        let png = dir.join(format!("{}.png", fig.stem));
        draw(BitMapBackend::new(&png, size).into_drawing_area(), fig, rec)
            .map_err(|m| format!("{}: {m}", png.display()))?;
        written.push(png);
        let svg = dir.join(format!("{}.svg", fig.stem));
        draw(SVGBackend::new(&svg, size).into_drawing_area(), fig, rec)
            .map_err(|m| format!("{}: {m}", svg.display()))?;
        written.push(svg);
    }
    Ok((written, skipped))
}

#[cfg(test)]
mod tests {
    use super::*;
    use mgfmu_master::observer::Observer;

    #[test]
    fn figures_are_written_and_missing_columns_reported() {
        let mut rec = Recorder::default();
        rec.start(&["plant.dg[1].omega".into(), "plant.dg[2].omega".into()]).unwrap();
        for k in 0..50 {
            let t = k as f64 * 0.1;
            rec.row(t, &[314.0 - t, 314.0 + (t * 3.0).sin()]).unwrap();
        }
        let dir = tempfile::tempdir().unwrap();
        let (written, skipped) = write_figures(&paper_figures("test"), &rec, dir.path()).unwrap();
        assert_eq!(written.len(), 2, "{written:?}");
        assert_eq!(skipped.len(), 3, "{skipped:?}");
        let png = std::fs::read(dir.path().join("frequencies.png")).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        let svg = std::fs::read_to_string(dir.path().join("frequencies.svg")).unwrap();
        assert!(svg.contains("<svg") && svg.contains("plant.dg[2].omega") && svg.contains("time (s)"));
        // Text was rasterised: the PNG has more than two colours' worth of data.
        assert!(png.len() > 10_000, "{}", png.len());
    }
}

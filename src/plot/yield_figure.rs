//! The yielded region as a picture (the seed paper's Figure 3): $|\tau|/\tau_y$ in the plane
//! through the sphere's axis, coloured on a log scale from 0.1 (blue, unyielded) through 1 to 10
//! (red, yielded), the yield surface $|\tau| = \tau_y$ as a black line, the unyielded caps on the
//! sphere filled grey (in the legend only where the grid resolves some), and the sphere white. Lengths are in diameters from the centre.

use super::contour::level_line;
use super::slice::{YieldSlice, CAP};
use crate::io::DrawResult;
use plotters::coord::Shift;
use plotters::prelude::*;

/// The picture's window and labels.
pub struct Frame {
    /// Half-widths of the window across and along the motion [m].
    pub half_width: [f64; 2],
    pub diameter: f64,
    pub title: String,
    /// The grid axes' names, `[across, along]`, and the motion's sign along the second.
    pub axis_names: [&'static str; 2],
}

const CAP_COLOUR: RGBColor = RGBColor(140, 140, 140);
/// The colour map's ends and middle: log₁₀(|τ|/τ_y) = −1, 0⁻, 0⁺, 1.
const MAP: [(f64, [f64; 3]); 4] = [
    (-1.0, [49.0, 54.0, 149.0]),
    (0.0, [224.0, 243.0, 248.0]),
    (0.0, [254.0, 224.0, 144.0]),
    (1.0, [165.0, 0.0, 38.0]),
];

/// The colour of $|\tau|/\tau_y$ = `ratio`.
fn colour(ratio: f64) -> RGBColor {
    let t = ratio.max(1e-300).log10().clamp(-1.0, 1.0);
    let (a, b) = if ratio > 1.0 {
        (MAP[2], MAP[3])
    } else {
        (MAP[0], MAP[1])
    };
    let w = (t - a.0) / (b.0 - a.0);
    let c = |k: usize| (a.1[k] + w * (b.1[k] - a.1[k])).round() as u8;
    RGBColor(c(0), c(1), c(2))
}

/// The interval `[lo, hi]` clipped to `[-w, w]`, if any of it is left.
fn clipped(lo: f64, hi: f64, w: f64) -> Option<(f64, f64)> {
    let (lo, hi) = (lo.max(-w), hi.min(w));
    (hi > lo).then_some((lo, hi))
}

/// Draws the slice into `area`: the map on the left, its colour bar on the right.
pub fn draw_yield_slice<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    slice: &YieldSlice,
    frame: &Frame,
) -> DrawResult<()> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| format!("{e:?}");
    let d = frame.diameter;
    let bar_width = 120;
    let (map_area, bar_area) = area.split_horizontally(area.dim_in_pixel().0 - bar_width);
    let map_area = map_area
        .titled(&frame.title, ("sans-serif", 18))
        .map_err(e)?;
    // Equal scales: the window is widened along one axis to the plotting area's aspect.
    let (margin, x_labels, y_labels) = (12, 45, 60);
    let (width, height) = map_area.dim_in_pixel();
    let pixels = [
        width.saturating_sub(y_labels + 2 * margin).max(1) as f64,
        height.saturating_sub(x_labels + 2 * margin).max(1) as f64,
    ];
    let [mut wx, mut wz] = frame.half_width.map(|w| w / d);
    if wx / wz < pixels[0] / pixels[1] {
        wx = wz * pixels[0] / pixels[1];
    } else {
        wz = wx * pixels[1] / pixels[0];
    }
    let mut chart = ChartBuilder::on(&map_area)
        .margin(margin)
        .x_label_area_size(x_labels)
        .y_label_area_size(y_labels)
        .build_cartesian_2d(-wx..wx, -wz..wz)
        .map_err(e)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(format!("({0} − {0}ₚ)/d", frame.axis_names[0]))
        .y_desc(format!("({0} − {0}ₚ)/d", frame.axis_names[1]))
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(e)?;
    let nh = slice.centres[0].len();
    let cell = |n: usize| {
        let (h, m) = (n % nh, n / nh);
        let x = clipped(slice.edges[0][h] / d, slice.edges[0][h + 1] / d, wx)?;
        let z = clipped(slice.edges[1][m] / d, slice.edges[1][m + 1] / d, wz)?;
        Some([(x.0, z.0), (x.1, z.1)])
    };
    let cells = |cap: bool| {
        (0..slice.ratio.len())
            .filter(move |&n| (slice.region[n] == CAP) == cap)
            .filter_map(move |n| cell(n).map(|corners| (n, corners)))
    };
    chart
        .draw_series(cells(false).map(|(n, c)| Rectangle::new(c, colour(slice.ratio[n]).filled())))
        .map_err(e)?;
    let caps = chart
        .draw_series(cells(true).map(|(_, c)| Rectangle::new(c, CAP_COLOUR.filled())))
        .map_err(e)?;
    if cells(true).next().is_some() {
        caps.label("unyielded caps")
            .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 14, y + 5)], CAP_COLOUR.filled()));
    }
    let scaled: [Vec<f64>; 2] =
        std::array::from_fn(|p| slice.centres[p].iter().map(|c| c / d).collect());
    let inside = |p: &(f64, f64)| p.0.abs() <= wx && p.1.abs() <= wz;
    let surface: Vec<[(f64, f64); 2]> = level_line(&scaled[0], &scaled[1], &slice.ratio, 1.0)
        .into_iter()
        .filter(|[p, q]| inside(p) && inside(q))
        .collect();
    chart
        .draw_series(
            surface
                .iter()
                .map(|s| PathElement::new(s.to_vec(), BLACK.stroke_width(2))),
        )
        .map_err(e)?
        .label("yield surface |τ| = τ_y")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 14, y)], BLACK.stroke_width(2)));
    let r = slice.radius / d;
    let outline: Vec<(f64, f64)> = (0..=180)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 180.0;
            (r * a.cos(), r * a.sin())
        })
        .collect();
    chart
        .draw_series([Polygon::new(outline.clone(), WHITE.filled())])
        .map_err(e)?;
    chart
        .draw_series([PathElement::new(outline, BLACK.stroke_width(1))])
        .map_err(e)?
        .label("sphere")
        .legend(|(x, y)| Circle::new((x + 7, y), 5, BLACK.stroke_width(1)));
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(e)?;
    draw_colour_bar(&bar_area)
}

/// The colour bar: log₁₀(|τ|/τ_y) from −1 to 1, labelled in |τ|/τ_y.
fn draw_colour_bar<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>) -> DrawResult<()> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| format!("{e:?}");
    let mut bar = ChartBuilder::on(area)
        .margin_top(42)
        .margin_bottom(57)
        .margin_right(12)
        .y_label_area_size(0)
        .right_y_label_area_size(55)
        .build_cartesian_2d(0.0..1.0, -1.0..1.0)
        .map_err(e)?;
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(5)
        .y_label_formatter(&|v: &f64| {
            let ratio = 10f64.powf(*v);
            if ratio < 1.0 {
                format!("{ratio:.1}")
            } else {
                format!("{ratio:.0}")
            }
        })
        .y_desc("|τ|/τ_y")
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(e)?;
    let strips = 200;
    bar.draw_series((0..strips).map(|k| {
        let lo = -1.0 + 2.0 * k as f64 / strips as f64;
        let hi = lo + 2.0 / strips as f64;
        let mid = 10f64.powf(0.5 * (lo + hi));
        Rectangle::new([(0.0, lo), (1.0, hi)], colour(mid).filled())
    }))
    .map_err(e)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_colour_map_is_blue_below_the_yield_stress_and_red_above() {
        let RGBColor(r, _, b) = colour(0.1);
        assert!(b > r);
        let RGBColor(r, _, b) = colour(10.0);
        assert!(r > b);
        // Continuous on each side, clamped beyond the decade.
        assert_eq!(colour(0.01), colour(0.1));
        assert_eq!(colour(100.0), colour(10.0));
        assert_eq!(colour(1.0), RGBColor(224, 243, 248));
    }
}

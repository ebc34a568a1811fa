//! The fit's figures, each as SVG and PNG next to the JSON:
//!
//! * `NAME_parity`: predicted against simulated terminal velocity and drag coefficient
//!   (log–log, with the line of equality and ±20 %), for the fitted law and the published ones;
//! * `NAME_drag` (drag laws): $C_d$ against $\mathrm{Re}^*$, the simulated rows, the fitted law
//!   at each row's own (Bi, n), and the curves of the fitted and published laws in a Newtonian
//!   fluid (Bi = 0, n = 1).
//!
//! Both are written by `io::write_figure` (bundled font, atomic files).

use super::drag_law::{Balance, DragLaw};
use super::error::FitError;
use super::fluid::{Fluid, Groups};
use super::model::{predict_with, Model, Prediction};
use super::published::correlations;
use super::report::beside;
use super::rows::{Observation, Row};
use crate::io::{write_figure, DrawResult};
use plotters::coord::{CoordTranslate, Shift};
use plotters::prelude::*;
use std::ops::Range;
use std::path::{Path, PathBuf};

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

/// Points of one law on a parity panel.
struct Series {
    label: String,
    points: Vec<(f64, f64)>,
}

/// Observed and predicted $U$ and $C_d$ of `rows` under `law`'s predictions.
fn parity_points(rows: &[&Row], predictions: &[Option<Prediction>]) -> [Vec<(f64, f64)>; 2] {
    let mut velocity = Vec::new();
    let mut cd = Vec::new();
    for (row, prediction) in rows.iter().zip(predictions) {
        match (row.observation, prediction) {
            (
                Observation::Settles { velocity: u, .. },
                Some(Prediction::Settling(Balance::Settles { velocity: p, .. })),
            ) => {
                velocity.push((u, *p));
                let cd_of = |v: f64| {
                    2.0 * row.weight
                        / (row.sphere.fluid.density
                            * v
                            * v
                            * std::f64::consts::PI
                            * row.sphere.diameter.powi(2)
                            / 4.0)
                };
                cd.push((cd_of(u), cd_of(*p)));
            }
            (Observation::Towed { velocity: u, drag }, Some(Prediction::Drag(f))) => {
                let scale = 0.5
                    * row.sphere.fluid.density
                    * u
                    * u
                    * std::f64::consts::PI
                    * row.sphere.diameter.powi(2)
                    / 4.0;
                cd.push((drag / scale, f / scale));
            }
            _ => {}
        }
    }
    [velocity, cd]
}

fn log_range(values: impl Iterator<Item = f64>) -> Range<f64> {
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for v in values.filter(|v| v.is_finite() && *v > 0.0) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo.is_nan() || lo >= hi {
        let centre = if lo.is_finite() { lo } else { 1.0 };
        return centre / 2.0..centre * 2.0;
    }
    lo / 1.5..hi * 1.5
}

/// A log axis's tick label: plain between 0.01 and 10⁴, else `1e-5`.
fn tick(v: &f64) -> String {
    if (1e-2..1e4).contains(&v.abs()) {
        let text = format!("{v:.3}");
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:.0e}")
    }
}

fn draw_parity<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    quantity: &str,
    series: &[Series],
) -> DrawResult<()> {
    let range = log_range(
        series
            .iter()
            .flat_map(|s| s.points.iter().flat_map(|&(a, b)| [a, b])),
    );
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| format!("{e:?}");
    let mut chart = ChartBuilder::on(area)
        .caption(
            format!("{quantity}: predicted against simulated"),
            ("sans-serif", 20),
        )
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(range.clone().log_scale(), range.clone().log_scale())
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc(format!("simulated {quantity}"))
        .y_desc(format!("predicted {quantity}"))
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(e)?;
    let (lo, hi) = (range.start, range.end);
    chart
        .draw_series(LineSeries::new([(lo, lo), (hi, hi)], BLACK.stroke_width(1)))
        .map_err(e)?
        .label("equality")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 16, y)], BLACK));
    for factor in [0.8, 1.2] {
        let grey = RGBColor(150, 150, 150);
        let line = chart
            .draw_series(LineSeries::new(
                [(lo, lo * factor), (hi, hi * factor)],
                grey.stroke_width(1),
            ))
            .map_err(e)?;
        if factor > 1.0 {
            line.label("±20 %")
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], grey));
        }
    }
    for (i, s) in series.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        let style = if i == 0 {
            colour.filled()
        } else {
            colour.stroke_width(1)
        };
        chart
            .draw_series(s.points.iter().map(move |&p| Circle::new(p, 4, style)))
            .map_err(e)?
            .label(s.label.clone())
            .legend(move |(x, y)| Circle::new((x + 8, y), 4, style));
    }
    legend(&mut chart, SeriesLabelPosition::UpperLeft)
}

/// The legend box at `position`.
fn legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
) -> DrawResult<()> {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(|e| format!("{e:?}"))
}

/// The two parity panels side by side.
fn parity_figure<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    velocity: &[Series],
    cd: &[Series],
) -> DrawResult<()> {
    let (left, right) = area.split_horizontally(area.dim_in_pixel().0 / 2);
    draw_parity(&left, "U_t [m/s]", velocity)?;
    draw_parity(&right, "C_d", cd)
}

/// A curve $C_d(\mathrm{Re}^*)$ of a law in a Newtonian fluid.
fn newtonian_curve(law: &dyn DragLaw, theta: &[f64], range: &Range<f64>) -> Vec<(f64, f64)> {
    let count = 200;
    (0..=count)
        .map(|k| {
            let re = range.start * (range.end / range.start).powf(k as f64 / count as f64);
            let g = Groups {
                re,
                re_star: re,
                bi: 0.0,
                n: 1.0,
                y: 0.0,
                phi: 0.0,
            };
            (re, law.drag_coefficient(&g, theta))
        })
        .filter(|(_, cd)| cd.is_finite() && *cd > 0.0)
        .collect()
}

/// Observed $(\mathrm{Re}^*, C_d)$ of the rows that moved, and the fitted law's $C_d$ there.
fn drag_points(rows: &[&Row], law: &dyn DragLaw, theta: &[f64]) -> [Vec<(f64, f64)>; 2] {
    let mut observed = Vec::new();
    let mut fitted = Vec::new();
    for row in rows {
        let Some(u) = row.velocity() else { continue };
        let fluid: Fluid = row.sphere.fluid;
        let g = fluid.groups(
            u,
            row.sphere.diameter,
            row.sphere.yield_number,
            row.sphere.volume_fraction,
        );
        let force = match row.observation {
            Observation::Towed { drag, .. } => drag,
            _ => row.weight,
        };
        let cd = force
            / (0.5 * fluid.density * u * u * std::f64::consts::PI * row.sphere.diameter.powi(2)
                / 4.0);
        observed.push((g.re_star, cd));
        fitted.push((g.re_star, law.drag_coefficient(&g, theta)));
    }
    [observed, fitted]
}

fn draw_drag<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    model: &dyn Model,
    law: &dyn DragLaw,
    rows: &[&Row],
    theta: &[f64],
) -> DrawResult<()> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| format!("{e:?}");
    let [observed, fitted] = drag_points(rows, law, theta);
    let x_range = log_range(observed.iter().map(|p| p.0));
    let mut curves = vec![(
        format!("{} (fitted)", model.name()),
        newtonian_curve(law, theta, &x_range),
    )];
    for c in correlations() {
        curves.push((c.name.to_string(), newtonian_curve(&c, &[], &x_range)));
    }
    let y_range = log_range(
        observed
            .iter()
            .chain(&fitted)
            .map(|p| p.1)
            .chain(curves.iter().flat_map(|(_, c)| c.iter().map(|p| p.1))),
    );
    let mut chart = ChartBuilder::on(area)
        .caption(
            "C_d against Re* (curves: Bi = 0, n = 1)",
            ("sans-serif", 20),
        )
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(x_range.log_scale(), y_range.log_scale())
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("Re* = ρU²/(τ_y + K(U/d)^n)")
        .y_desc("C_d")
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(e)?;
    for (i, (label, curve)) in curves.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        chart
            .draw_series(LineSeries::new(
                curve.iter().copied(),
                colour.stroke_width(2),
            ))
            .map_err(e)?
            .label(label.clone())
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], colour.stroke_width(2)));
    }
    chart
        .draw_series(observed.iter().map(|&p| Circle::new(p, 4, BLACK.filled())))
        .map_err(e)?
        .label("simulated")
        .legend(|(x, y)| Circle::new((x + 8, y), 4, BLACK.filled()));
    let colour = COLOURS[0];
    chart
        .draw_series(
            fitted
                .iter()
                .map(move |&p| Circle::new(p, 6, colour.stroke_width(1))),
        )
        .map_err(e)?
        .label("fitted, at each row's Bi and n")
        .legend(move |(x, y)| Circle::new((x + 8, y), 6, colour.stroke_width(1)));
    legend(&mut chart, SeriesLabelPosition::UpperRight)
}

/// Writes the parity plot and, for a drag law, the drag plot, at `stem`_parity and `stem`_drag.
pub fn write_plots(
    stem: &Path,
    model: &dyn Model,
    rows: &[&Row],
    theta: &[f64],
    compare: bool,
) -> Result<Vec<PathBuf>, FitError> {
    let fitted: Vec<Option<Prediction>> =
        rows.iter().map(|r| Some(model.predict(r, theta))).collect();
    let [u, cd] = parity_points(rows, &fitted);
    let mut velocity_series = vec![Series {
        label: format!("{} (fitted)", model.name()),
        points: u,
    }];
    let mut cd_series = vec![Series {
        label: format!("{} (fitted)", model.name()),
        points: cd,
    }];
    if compare && model.drag_law().is_some() {
        for c in correlations() {
            let predictions: Vec<Option<Prediction>> = rows
                .iter()
                .map(|r| {
                    (!c.newtonian_only || r.sphere.fluid.is_newtonian())
                        .then(|| predict_with(&c, r, &[]))
                })
                .collect();
            let [u, cd] = parity_points(rows, &predictions);
            velocity_series.push(Series {
                label: c.name.into(),
                points: u,
            });
            cd_series.push(Series {
                label: c.name.into(),
                points: cd,
            });
        }
    }
    let mut written = write_figure(
        &beside(stem, "_parity"),
        (1300, 620),
        |area| parity_figure(area, &velocity_series, &cd_series),
        |area| parity_figure(area, &velocity_series, &cd_series),
    )?;
    if let Some(law) = model.drag_law() {
        written.extend(write_figure(
            &beside(stem, "_drag"),
            (900, 650),
            |area| draw_drag(area, model, law, rows, theta),
            |area| draw_drag(area, model, law, rows, theta),
        )?);
    }
    Ok(written)
}

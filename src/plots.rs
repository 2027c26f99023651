//! The plots of `dob simulate`, as PNG and SVG (plotters): the tracking error per joint, the
//! disturbance against each observer's estimate and the estimation error, and the torque, all
//! controllers of a scenario on one figure per quantity, one panel per joint.
//!
//! Text in PNGs is drawn with the DejaVu Sans font embedded from `assets/fonts/` (see its
//! licence file there), never with a system font lookup, which an offline machine or CI may
//! not have. SVGs name the font family and leave the drawing of text to the viewer.

use crate::error::CliError;
use dob_design::robot::{JointKind, Robot};
use dob_design::sim::{ControllerKind, Outcome, Sample};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

const FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

/// Pixels of one panel (one joint) and of the figure's width.
const PANEL_HEIGHT: u32 = 260;
const WIDTH: u32 = 1200;

/// Pixels to the right of each panel for its legend, which then hides no data (the end of a
/// run, where final errors are, included).
const LEGEND_WIDTH: u32 = 170;

/// At most this many points per line: a plot cannot show more, and the SVGs stay small.
const MAX_POINTS: usize = 1500;

/// The error plot is logarithmic: this many decades below its largest value at most.
const DECADES: f64 = 9.0;

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The embedded font is a valid TTF; if it were not, text would be missing from the
        // PNGs but nothing else would fail.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT);
    });
}

fn color(kind: ControllerKind) -> RGBColor {
    match kind {
        ControllerKind::Dob => RGBColor(31, 119, 180),
        ControllerKind::DobStage1 => RGBColor(255, 127, 14),
        ControllerKind::Ctc => RGBColor(214, 39, 40),
        ControllerKind::Ndo => RGBColor(44, 160, 44),
        ControllerKind::Exosystem => RGBColor(148, 103, 189),
    }
}

/// One line of a panel.
struct Line {
    label: String,
    color: RGBColor,
    width: u32,
    points: Vec<(f64, f64)>,
}

/// One joint's panel.
struct Panel {
    title: String,
    y_label: String,
    lines: Vec<Line>,
}

/// A figure: its title, panels, whether the y values are log₁₀ of the quantity, and the
/// settling time marked on every panel.
struct Figure {
    title: String,
    panels: Vec<Panel>,
    log: bool,
    settle: f64,
}

/// Every `stride`-th point of `values` over the samples' times, and the last one (where the
/// final error is), so that at most [`MAX_POINTS`] + 1 remain.
fn thinned(times: &[f64], values: impl Fn(usize) -> Option<f64>) -> Vec<(f64, f64)> {
    let stride = times.len().div_ceil(MAX_POINTS).max(1);
    let last = times.len().checked_sub(1).filter(|k| k % stride != 0);
    (0..times.len())
        .step_by(stride)
        .chain(last)
        .filter_map(|k| values(k).filter(|v| v.is_finite()).map(|v| (times[k], v)))
        .collect()
}

/// Per joint: the unit of a position and of a torque.
struct Units {
    position: &'static str,
    torque: &'static str,
}

fn units(robot: &Robot) -> Vec<Units> {
    robot
        .joints
        .iter()
        .map(|j| match j.kind {
            JointKind::Prismatic => Units {
                position: "m",
                torque: "N",
            },
            JointKind::Revolute { .. } => Units {
                position: "rad",
                torque: "N·m",
            },
        })
        .collect()
}

/// The three figures of a comparison.
fn figures(outcomes: &[Outcome], robot: &Robot, settle: f64) -> Vec<(String, Figure)> {
    let units = units(robot);
    let joint = |i: usize| format!("joint {} ({})", i + 1, robot.joints[i].name);
    let times = |o: &Outcome| o.run.samples.iter().map(|s| s.t).collect::<Vec<f64>>();
    // One controller's line, in its colour, of `value` at each (thinned) sample.
    let line = |o: &Outcome, label: String, value: &dyn Fn(&Sample) -> Option<f64>| Line {
        label,
        color: color(o.kind),
        width: 2,
        points: thinned(&times(o), |k| value(&o.run.samples[k])),
    };
    let log = |e: f64| (e > 0.0).then(|| e.log10());
    let observed = || {
        outcomes
            .iter()
            .filter(|o| o.run.samples.iter().any(|s| s.tau_d_hat.is_some()))
    };
    let n = robot.dof();
    let error_panels = (0..n)
        .map(|i| Panel {
            title: joint(i),
            y_label: format!("|q − q_d| ({}), log scale", units[i].position),
            lines: outcomes
                .iter()
                .map(|o| {
                    line(o, o.kind.name().to_string(), &|s| {
                        log((s.q[i] - s.q_ref[i]).abs())
                    })
                })
                .collect(),
        })
        .collect();
    let disturbance_panels = (0..n)
        .map(|i| {
            let mut lines: Vec<Line> = observed()
                .map(|o| {
                    line(o, format!("τ̂d, {}", o.kind.name()), &|s| {
                        s.tau_d_hat.as_ref().map(|hat| hat[i])
                    })
                })
                .collect();
            if let Some(first) = outcomes.first() {
                let samples = &first.run.samples;
                lines.insert(
                    0,
                    Line {
                        label: format!("τd, true ({} run)", first.kind.name()),
                        color: BLACK,
                        width: 1,
                        points: thinned(&times(first), |k| Some(samples[k].tau_d[i])),
                    },
                );
            }
            Panel {
                title: joint(i),
                y_label: format!("τd ({})", units[i].torque),
                lines,
            }
        })
        .collect();
    let estimation_panels = (0..n)
        .map(|i| Panel {
            title: joint(i),
            y_label: format!("|τd − τ̂d| ({}), log scale", units[i].torque),
            lines: observed()
                .map(|o| {
                    line(o, o.kind.name().to_string(), &|s| {
                        let hat = s.tau_d_hat.as_ref()?;
                        log((s.tau_d[i] - hat[i]).abs())
                    })
                })
                .collect(),
        })
        .collect();
    let torque_panels = (0..n)
        .map(|i| Panel {
            title: joint(i),
            y_label: format!("τ ({})", units[i].torque),
            lines: outcomes
                .iter()
                .map(|o| line(o, o.kind.name().to_string(), &|s| Some(s.tau[i])))
                .collect(),
        })
        .collect();
    vec![
        (
            "tracking_error".to_string(),
            Figure {
                title: format!("{}: tracking error per joint", robot.name),
                panels: error_panels,
                log: true,
                settle,
            },
        ),
        (
            "disturbance".to_string(),
            Figure {
                title: format!(
                    "{}: disturbance τd (relative to the model) and its estimates",
                    robot.name
                ),
                panels: disturbance_panels,
                log: false,
                settle,
            },
        ),
        (
            "estimation_error".to_string(),
            Figure {
                title: format!("{}: disturbance estimation error per joint", robot.name),
                panels: estimation_panels,
                log: true,
                settle,
            },
        ),
        (
            "torque".to_string(),
            Figure {
                title: format!("{}: applied torque per joint", robot.name),
                panels: torque_panels,
                log: false,
                settle,
            },
        ),
    ]
}

/// The y range of a panel: its data with 5 % room, at most [`DECADES`] for a log plot.
/// The largest |y| a plot's range reaches.
const PLOTTABLE: f64 = 1e12;

fn y_range(panel: &Panel, log: bool) -> (f64, f64) {
    let values = panel
        .lines
        .iter()
        .flat_map(|l| l.points.iter().map(|p| p.1));
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !(lo.is_finite() && hi.is_finite()) {
        return (-1.0, 1.0);
    }
    // A run that diverged (a reference far outside R, say) is drawn at the edge of a range
    // plotters can still map to pixels: its tick arithmetic overflows near f64::MAX.
    let (lo, hi) = (
        lo.clamp(-PLOTTABLE, PLOTTABLE),
        hi.clamp(-PLOTTABLE, PLOTTABLE),
    );
    let lo = if log { lo.max(hi - DECADES) } else { lo };
    // At least a few units in the last place of the values, or the range is empty in f64 (a
    // constant line far from zero) and plotters' tick arithmetic overflows.
    let floor = if log { 0.1 } else { 1e-9 };
    let pad = ((hi - lo) * 0.05)
        .max(floor)
        .max(hi.abs().max(lo.abs()) * 1e-12);
    (lo - pad, hi + pad)
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    figure: &Figure,
    duration: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let root = root.titled(&figure.title, (FAMILY, 26))?;
    let areas = root.split_evenly((figure.panels.len(), 1));
    for (area, panel) in areas.iter().zip(&figure.panels) {
        let (width, _) = area.dim_in_pixel();
        let (plot, legend) = area.split_horizontally(width.saturating_sub(LEGEND_WIDTH));
        let (lo, hi) = y_range(panel, figure.log);
        let mut chart = ChartBuilder::on(&plot)
            .caption(&panel.title, (FAMILY, 18))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(90)
            .build_cartesian_2d(0.0..duration, lo..hi)?;
        let log = figure.log;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc(&panel.y_label)
            .label_style((FAMILY, 14))
            .axis_desc_style((FAMILY, 15))
            .y_label_formatter(&|v| {
                if log {
                    format!("{:.0e}", 10f64.powf(*v))
                } else {
                    format!("{v:.3}")
                }
            })
            .draw()?;
        chart.draw_series(LineSeries::new(
            [(figure.settle, lo), (figure.settle, hi)],
            BLACK.mix(0.3).stroke_width(1),
        ))?;
        // The last line is drawn on top: the lines come in the scenario's order, the design's
        // controller first, and it is the one a reader looks for. A point outside the y range
        // (on a log scale, more than DECADES below the panel's largest value) is drawn at its
        // edge, since plotters does not clip a line to its chart; and each segment is drawn
        // alone, since a wide polyline's mitred joins overshoot far beyond a sharp turn, which
        // noisy data has at every sample.
        for line in panel.lines.iter().rev() {
            let style = line.color.stroke_width(line.width);
            let points: Vec<(f64, f64)> = line
                .points
                .iter()
                .map(|&(t, y)| (t, y.clamp(lo, hi)))
                .collect();
            chart.draw_series(
                points
                    .windows(2)
                    .map(|pair| PathElement::new(pair.to_vec(), style)),
            )?;
        }
        // The legend, in the scenario's order, beside the panel, from the top of its plot.
        for (k, line) in panel.lines.iter().enumerate() {
            let y = 45 + 22 * k as i32;
            let style = line.color.stroke_width(line.width.max(2));
            legend.draw(&PathElement::new(vec![(4, y), (26, y)], style))?;
            legend.draw(&Text::new(
                line.label.clone(),
                (32, y - 8),
                (FAMILY, 14).into_font().color(&BLACK),
            ))?;
        }
    }
    root.present()
}

/// Writes every figure of the comparison to DIR as NAME.png and NAME.svg.
pub fn draw_all(
    dir: &Path,
    outcomes: &[Outcome],
    robot: &Robot,
    settle: f64,
) -> Result<(), CliError> {
    register_font();
    // At least the settling time, whose line every panel draws: a run that diverged stops
    // early, and a point far outside the x range overflows plotters' pixel arithmetic.
    let duration = outcomes
        .iter()
        .filter_map(|o| o.run.samples.last().map(|s| s.t))
        .fold(0.0, f64::max)
        .max(settle)
        .max(f64::MIN_POSITIVE);
    for (name, figure) in figures(outcomes, robot, settle) {
        let height = PANEL_HEIGHT * figure.panels.len() as u32 + 50;
        let png = dir.join(format!("{name}.png"));
        let svg = dir.join(format!("{name}.svg"));
        let fail = |path: &Path, e: String| {
            CliError::new(format!("{}: cannot draw the plot ({e})", path.display()))
        };
        draw(
            BitMapBackend::new(&png, (WIDTH, height)).into_drawing_area(),
            &figure,
            duration,
        )
        .map_err(|e| fail(&png, e.to_string()))?;
        draw(
            SVGBackend::new(&svg, (WIDTH, height)).into_drawing_area(),
            &figure,
            duration,
        )
        .map_err(|e| fail(&svg, e.to_string()))?;
    }
    Ok(())
}

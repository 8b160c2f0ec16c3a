//! The paper's Section 5 figures, redrawn from the library as SVG files.
//!
//! ```text
//! cargo run --release -p hexapose-tools --example plot_paper                     # docs/figures/*.svg
//! cargo run --release -p hexapose-tools --example plot_paper -- --out /tmp/figs  # somewhere else
//! ```
//!
//! Options:
//! - `--out DIR`: the folder to write into (default `docs/figures` at the repository root, from
//!   whichever folder it is run; created when missing);
//! - `--points N`: points per curve, at least 20 (default 600).
//!
//! The maneuver is the paper's: E_f = [0, 5, 0]° to E_a = [5, 18, 10]°, legs 1, 2, 3 and 6 on the
//! ground at Table 3's angles, on the paper's period T = 1.98889 s (A = 8 s⁻³, T_a = 0.3 s). The
//! "uniform speed" baselines run on the same period. Axes are in the paper's units (degrees,
//! centimetres, seconds), and each axis says which.
//!
//! Files written:
//! - `fig3_attitude_rate.svg`: attitude rates, uniform speed (trapezoidal, linear) against the
//!   smooth S-curve;
//! - `fig4_attitude_acceleration.svg`: the same for the attitude accelerations;
//! - `fig5_joint_angles.svg`: joint angles of support legs 2, 3 and 6 inside their limit bands;
//! - `fig6_joint_rates.svg`: their joint rates, with the rate-limit band and Table 2's V_e;
//! - `fig7_follower_foot.svg`: follower leg 1's foot position, velocity and acceleration;
//! - `stability_margin.svg`: the centre-of-pressure margin over time against the threshold;
//! - `support_polygon.svg`: the support polygon and the pressure-centre track, from above;
//! - `closed_loop_rates.svg`: the simulated robot in closed loop (`hexapose::sim`, the data of
//!   `examples/compare_methods.rs`): target against measured attitude rate for each method.
//!
//! `docs/figures/frames.svg` (the conventions diagram) is drawn by hand; this example leaves it
//! alone.

use std::error::Error;
use std::iter::once;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use hexapose::profile::AnyProfile;
use hexapose::robot::PAPER_TABLE2_RATE_LIMITS_DEG_S;
use hexapose::sim::{self, Experiment};
use hexapose::stability::{pressure_centre, BodyMotion};
use hexapose::{
    Attitude, AttitudeTrajectory, LegRole, Linear, PaperSCurve, PeriodChoice, PlanRequest,
    PlanSample, PlannerConfig, PosturePlan, PosturePlanner, Profile, SwingShape, Trapezoidal,
};
use nalgebra::Vector3;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

type Plan = PosturePlan<f64, 6, AnyProfile<f64>>;
type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
type Res<T = ()> = Result<T, Box<dyn Error>>;

/// The files this example writes, in order.
const FIGURES: [&str; 8] = [
    "fig3_attitude_rate.svg",
    "fig4_attitude_acceleration.svg",
    "fig5_joint_angles.svg",
    "fig6_joint_rates.svg",
    "fig7_follower_foot.svg",
    "stability_margin.svg",
    "support_polygon.svg",
    "closed_loop_rates.svg",
];

/// The support legs the paper plots (1-based).
const SUPPORT_LEGS: [usize; 3] = [2, 3, 6];
/// The follower leg (1-based).
const FOLLOWER: usize = 1;

const FONT: &str = "sans-serif";
// One colour per axis (yaw / pitch / roll, x / y / z, θ1 / θ2 / θ3).
const AXIS: [RGBColor; 3] = [
    RGBColor(31, 119, 180),
    RGBColor(230, 120, 10),
    RGBColor(44, 160, 44),
];
const BLUE: RGBColor = RGBColor(31, 119, 180);
const ORANGE: RGBColor = RGBColor(230, 120, 10);
const GREEN: RGBColor = RGBColor(44, 160, 44);
const RED: RGBColor = RGBColor(200, 30, 30);
const GREY: RGBColor = RGBColor(110, 110, 110);
const DARK: RGBColor = RGBColor(40, 40, 40);
const ALLOWED: RGBColor = RGBColor(60, 170, 90);
const BEYOND: RGBColor = RGBColor(220, 60, 60);

struct Args {
    out: PathBuf,
    points: usize,
}

fn parse_args(argv: &[String]) -> Result<Args, String> {
    let mut args = Args {
        // This example lives in the tools/ member; the figures belong to the repository root.
        out: Path::new(env!("CARGO_MANIFEST_DIR"))
            .parent()
            .expect("tools/ is inside the repository")
            .join("docs")
            .join("figures"),
        points: 600,
    };
    let mut it = argv.iter();
    while let Some(flag) = it.next() {
        let mut value = |name: &str| {
            it.next()
                .cloned()
                .ok_or_else(|| format!("{name} needs a value"))
        };
        match flag.as_str() {
            "--out" => args.out = PathBuf::from(value("--out")?),
            "--points" => {
                let v = value("--points")?;
                args.points = v
                    .trim()
                    .parse()
                    .ok()
                    .filter(|n| (20..=100_000).contains(n))
                    .ok_or_else(|| {
                        format!("--points: expected a whole number from 20 to 100000, got {v:?}")
                    })?;
            }
            "--help" | "-h" => return Err("usage: plot_paper [--out DIR] [--points N]".into()),
            other => return Err(format!("unknown argument {other:?} (try --help)")),
        }
    }
    Ok(args)
}

// ---------------------------------------------------------------------------------------------
// The data: the paper's maneuver under three time laws on one period.

struct Data {
    period: f64,
    request: PlanRequest<f64, 6>,
    config: PlannerConfig<f64, 6>,
    smooth: Plan,
    trapezoidal: Plan,
    linear: Plan,
    points: usize,
}

impl Data {
    fn new(points: usize) -> Result<Self, String> {
        let period = AnyProfile::<f64>::paper().duration();
        let request = PlanRequest::paper_section5();
        let config = PlannerConfig::paper();
        let plan = |profile: Result<AnyProfile<f64>, hexapose::Error>| {
            let profile = profile.map_err(|e| e.to_string())?;
            PosturePlanner::new(PlannerConfig { profile, ..config })
                .plan(&request)
                .map_err(|e| format!("cannot plan the {} method: {e}", profile.name()))
        };
        Ok(Data {
            period,
            request,
            config,
            smooth: plan(Ok(AnyProfile::paper()))?,
            trapezoidal: plan(AnyProfile::trapezoidal(period))?,
            linear: plan(AnyProfile::linear(period))?,
            points,
        })
    }

    /// Times over `[0, T]` with every profile knot twice (just before and at it), so that jumps
    /// draw as vertical steps.
    fn times(&self, plan: &Plan) -> Vec<f64> {
        let k = plan.period() / plan.profile().duration();
        let knots: Vec<f64> = plan
            .profile()
            .knots()
            .as_slice()
            .iter()
            .map(|t| t * k)
            .collect();
        grid(0.0, plan.period(), self.points, &knots)
    }

    fn samples(&self, plan: &Plan) -> Res<Vec<PlanSample<f64, 6>>> {
        let mut out = Vec::new();
        for t in self.times(plan) {
            out.push(plan.sample(t)?);
        }
        Ok(out)
    }
}

/// `n + 1` uniform times over `[t0, t1]` plus, for each knot inside, the knot and a time just
/// before it.
fn grid(t0: f64, t1: f64, n: usize, knots: &[f64]) -> Vec<f64> {
    let mut ts: Vec<f64> = (0..=n)
        .map(|k| t0 + (t1 - t0) * k as f64 / n as f64)
        .collect();
    for &k in knots {
        if k >= t0 && k <= t1 {
            ts.push(k);
            if k - 1e-9 >= t0 {
                ts.push(k - 1e-9);
            }
        }
    }
    ts.sort_by(f64::total_cmp);
    ts.dedup();
    ts
}

// ---------------------------------------------------------------------------------------------
// A small plotting layer: panels of curves, bands and markers, and a legend strip per figure.

#[derive(Clone, Copy, PartialEq)]
enum Dash {
    Solid,
    Dashed,
    Dotted,
}

struct Curve {
    color: RGBColor,
    dash: Dash,
    width: u32,
    points: Vec<(f64, f64)>,
}

impl Curve {
    fn new(color: RGBColor, dash: Dash, points: Vec<(f64, f64)>) -> Self {
        Curve {
            color,
            dash,
            width: 2,
            points,
        }
    }
}

/// A horizontal band `[from, to]` in y, clipped to the panel.
struct Band {
    from: f64,
    to: f64,
    color: RGBColor,
    alpha: f64,
}

/// A point with an optional text beside it.
struct Marker {
    at: (f64, f64),
    color: RGBColor,
    /// Circle radius in pixels; 0 draws only the text.
    radius: u32,
    filled: bool,
    text: String,
    offset: (i32, i32),
}

impl Marker {
    /// A dot of radius 5 with a text to its right.
    fn dot(at: (f64, f64), color: RGBColor, filled: bool, text: impl Into<String>) -> Self {
        Marker {
            at,
            color,
            radius: 5,
            filled,
            text: text.into(),
            offset: (10, 0),
        }
    }

    /// Only a text, `offset` pixels from `at`.
    fn text(at: (f64, f64), text: impl Into<String>, offset: (i32, i32)) -> Self {
        Marker {
            at,
            color: DARK,
            radius: 0,
            filled: false,
            text: text.into(),
            offset,
        }
    }
}

/// A vertical arrow at `x` from `from` to `to` (an impulse).
struct Arrow {
    x: f64,
    from: f64,
    to: f64,
    color: RGBColor,
}

#[derive(Default)]
struct Panel {
    caption: String,
    x_desc: String,
    y_desc: String,
    x: (f64, f64),
    y: (f64, f64),
    bands: Vec<Band>,
    polygons: Vec<(Vec<(f64, f64)>, RGBColor)>,
    curves: Vec<Curve>,
    arrows: Vec<Arrow>,
    markers: Vec<Marker>,
}

fn style(color: RGBColor, width: u32) -> ShapeStyle {
    ShapeStyle {
        color: color.to_rgba(),
        filled: false,
        stroke_width: width,
    }
}

/// A tick label without trailing zeros or a negative zero.
fn tick(v: &f64) -> String {
    format!("{}", (v * 1e6).round() / 1e6 + 0.0)
}

fn draw_panel(area: &Area<'_>, p: &Panel) -> Res {
    let mut chart = ChartBuilder::on(area)
        .caption(&p.caption, (FONT, 17))
        .margin(8)
        .margin_right(22)
        .x_label_area_size(46)
        .y_label_area_size(66)
        .build_cartesian_2d(p.x.0..p.x.1, p.y.0..p.y.1)?;
    for b in &p.bands {
        let (lo, hi) = (b.from.max(p.y.0), b.to.min(p.y.1));
        if lo < hi {
            chart.draw_series(once(Rectangle::new(
                [(p.x.0, lo), (p.x.1, hi)],
                b.color.mix(b.alpha).filled(),
            )))?;
        }
    }
    for (pts, color) in &p.polygons {
        chart.draw_series(once(Polygon::new(pts.clone(), color.mix(0.18).filled())))?;
    }
    chart
        .configure_mesh()
        .x_desc(p.x_desc.as_str())
        .y_desc(p.y_desc.as_str())
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 15))
        .max_light_lines(1)
        .light_line_style(RGBColor(242, 242, 242))
        .bold_line_style(RGBColor(215, 215, 215))
        .draw()?;
    for (pts, color) in &p.polygons {
        let mut closed = pts.clone();
        closed.extend(pts.first().copied());
        chart.draw_series(once(PathElement::new(closed, style(*color, 2))))?;
    }
    for c in &p.curves {
        let s = style(c.color, c.width);
        match c.dash {
            Dash::Solid => chart.draw_series(LineSeries::new(c.points.clone(), s))?,
            Dash::Dashed => chart.draw_series(DashedLineSeries::new(c.points.clone(), 9, 6, s))?,
            Dash::Dotted => chart.draw_series(DashedLineSeries::new(c.points.clone(), 2, 5, s))?,
        };
    }
    for a in &p.arrows {
        let s = style(a.color, 2);
        chart.draw_series(once(PathElement::new(vec![(a.x, a.from), (a.x, a.to)], s)))?;
        let dir = if a.to > a.from { 1 } else { -1 };
        chart.draw_series(once(
            EmptyElement::at((a.x, a.to))
                + Polygon::new(
                    vec![(0, 0), (-6, 13 * dir), (6, 13 * dir)],
                    a.color.filled(),
                ),
        ))?;
    }
    for m in &p.markers {
        let text = Text::new(
            m.text.clone(),
            m.offset,
            TextStyle::from((FONT, 14).into_font())
                .color(&DARK)
                .pos(Pos::new(HPos::Left, VPos::Center)),
        );
        if m.radius == 0 {
            chart.draw_series(once(EmptyElement::at(m.at) + text))?;
        } else {
            let shape = if m.filled {
                m.color.filled()
            } else {
                style(m.color, 2)
            };
            chart.draw_series(once(
                EmptyElement::at(m.at) + Circle::new((0, 0), m.radius, shape) + text,
            ))?;
        }
    }
    Ok(())
}

/// One entry of a figure's legend strip.
enum Key {
    Line(RGBColor, Dash, String),
    Swatch(RGBColor, f64, String),
    Dot(RGBColor, String),
}

impl Key {
    fn label(&self) -> &str {
        match self {
            Key::Line(_, _, s) | Key::Swatch(_, _, s) | Key::Dot(_, s) => s,
        }
    }
}

fn line(color: RGBColor, dash: Dash, label: impl Into<String>) -> Key {
    Key::Line(color, dash, label.into())
}

fn swatch(color: RGBColor, alpha: f64, label: impl Into<String>) -> Key {
    Key::Swatch(color, alpha, label.into())
}

/// Rough width of a label in pixels at 14 px (the SVG viewer lays out the real text).
fn text_width(s: &str) -> i32 {
    (s.chars().count() as f64 * 6.9) as i32
}

const KEY_ROW: i32 = 24;

fn key_rows(keys: &[Key], width: i32) -> i32 {
    let mut rows = 1;
    let mut x = 12;
    for k in keys {
        let w = 40 + text_width(k.label()) + 26;
        if x + w > width - 12 && x > 12 {
            rows += 1;
            x = 12;
        }
        x += w;
    }
    rows
}

fn draw_keys(area: &Area<'_>, keys: &[Key]) -> Res {
    let width = area.dim_in_pixel().0 as i32;
    let (mut x, mut y) = (12, KEY_ROW / 2);
    let font = TextStyle::from((FONT, 14).into_font())
        .color(&DARK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for k in keys {
        let w = 40 + text_width(k.label()) + 26;
        if x + w > width - 12 && x > 12 {
            x = 12;
            y += KEY_ROW;
        }
        let text_x = match k {
            Key::Line(c, d, _) => {
                let s = style(*c, 2);
                let pts = vec![(x, y), (x + 32, y)];
                match d {
                    Dash::Solid => area.draw(&PathElement::new(pts, s))?,
                    Dash::Dashed => area.draw(&DashedPathElement::new(pts, 7, 4, s))?,
                    Dash::Dotted => area.draw(&DashedPathElement::new(pts, 2, 4, s))?,
                }
                x + 40
            }
            Key::Dot(c, _) => {
                area.draw(&Circle::new((x + 16, y), 3, style(*c, 2)))?;
                x + 40
            }
            Key::Swatch(c, alpha, _) => {
                area.draw(&Rectangle::new(
                    [(x, y - 7), (x + 32, y + 7)],
                    c.mix(*alpha).filled(),
                ))?;
                x + 40
            }
        };
        area.draw(&Text::new(k.label().to_string(), (text_x, y), font.clone()))?;
        x = text_x + text_width(k.label()) + 26;
    }
    Ok(())
}

/// A figure: a title, a grid of panels and a legend strip.
fn figure(
    path: &Path,
    size: (u32, u32),
    title: &str,
    grid: (usize, usize),
    panels: &[Panel],
    keys: &[Key],
) -> Res {
    let root = SVGBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE)?;
    let body = root.titled(title, (FONT, 21))?;
    let rows = key_rows(keys, size.0 as i32);
    let h = body.dim_in_pixel().1 as i32;
    let (plots, strip) = body.split_vertically(h - rows * KEY_ROW - 8);
    for (area, panel) in plots.split_evenly(grid).iter().zip(panels) {
        draw_panel(area, panel)?;
    }
    draw_keys(&strip, keys)?;
    root.present()?;
    Ok(())
}

/// `(lo, hi)` of some values, padded by `pad` of the span on both sides (and never empty).
fn range(values: impl IntoIterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() || !hi.is_finite() {
        return (-1.0, 1.0);
    }
    let span = (hi - lo).max(1e-6 * (1.0 + hi.abs()));
    (lo - pad * span, hi + pad * span)
}

fn deg(x: f64) -> f64 {
    x.to_degrees()
}

fn cm(v: &Vector3<f64>) -> [f64; 3] {
    [v.x * 100.0, v.y * 100.0, v.z * 100.0]
}

// ---------------------------------------------------------------------------------------------
// The figures.

const AXES: [&str; 3] = ["yaw α", "pitch β", "roll γ"];

/// Figures 3 and 4: the attitude time laws, from the profiles alone.
fn attitude_figures(data: &Data, rate_path: &Path, acc_path: &Path) -> Res {
    let t = data.period;
    let (from, to) = (data.request.from, data.request.to);
    let smooth = AttitudeTrajectory::new(from, to, PaperSCurve::new(8.0, 0.3)?)?;
    let trap = AttitudeTrajectory::new(from, to, Trapezoidal::new(t, 0.25)?)?;
    let linear = AttitudeTrajectory::new(from, to, Linear::new(t)?)?;
    let x = (-0.1, t + 0.1);
    let knots = |p: &dyn Fn() -> Vec<f64>| grid(x.0, x.1, data.points, &p());
    let ts_smooth = knots(&|| smooth.profile().knots().as_slice().to_vec());
    let ts_trap = knots(&|| trap.profile().knots().as_slice().to_vec());
    let ts_lin = knots(&|| linear.profile().knots().as_slice().to_vec());

    type Pick = fn(&hexapose::profile::AttitudeSample<f64>) -> Attitude<f64>;
    let curves = |ts: &[f64], f: &dyn Fn(f64) -> Attitude<f64>, dash: Dash| -> Vec<Curve> {
        (0..3)
            .map(|axis| {
                let pts = ts.iter().map(|&t| (t, f(t).to_degrees()[axis])).collect();
                Curve::new(AXIS[axis], dash, pts)
            })
            .collect()
    };
    let period_note = format!("T = {t:.5} s");
    for (path, pick, what, unit, fig) in [
        (
            rate_path,
            (|s| s.rate) as Pick,
            "attitude rate",
            "°/s",
            "Fig. 3",
        ),
        (
            acc_path,
            (|s| s.acceleration) as Pick,
            "attitude acceleration",
            "°/s²",
            "Fig. 4",
        ),
    ] {
        let mut left = curves(&ts_trap, &|t| pick(&trap.sample(t)), Dash::Solid);
        let is_rate = what == "attitude rate";
        if is_rate {
            left.extend(curves(&ts_lin, &|t| pick(&linear.sample(t)), Dash::Dashed));
        }
        let right = curves(&ts_smooth, &|t| pick(&smooth.sample(t)), Dash::Solid);
        let y = range(
            left.iter()
                .chain(&right)
                .flat_map(|c| c.points.iter().map(|p| p.1))
                .chain(once(0.0)),
            0.12,
        );
        let mut a = Panel {
            caption: format!("(a) uniform speed: trapezoidal (f = 0.25) and linear, {period_note}"),
            x_desc: "t (s)".into(),
            y_desc: format!("{what} ({unit})"),
            x,
            y,
            curves: left,
            ..Panel::default()
        };
        if !is_rate {
            // The linear profile's rate steps at both ends: its acceleration is an impulse there
            // and zero in between.
            a.curves
                .push(Curve::new(GREY, Dash::Dashed, vec![(0.0, 0.0), (t, 0.0)]));
            a.arrows.push(Arrow {
                x: 0.0,
                from: 0.0,
                to: y.1 * 0.93,
                color: GREY,
            });
            a.arrows.push(Arrow {
                x: t,
                from: 0.0,
                to: y.0 * 0.93,
                color: GREY,
            });
            a.markers.push(Marker::text(
                (0.0, y.1 * 0.8),
                "linear: impulse at t = 0",
                (8, 0),
            ));
            a.markers.push(Marker::text(
                (t, y.0 * 0.8),
                "linear: impulse at t = T",
                (-180, 0),
            ));
        }
        let b = Panel {
            caption: format!(
                "(b) smooth: the paper's S-curve, A = 8 s⁻³, T_a = 0.3 s, {period_note}"
            ),
            x_desc: "t (s)".into(),
            y_desc: format!("{what} ({unit})"),
            x,
            y,
            curves: right,
            ..Panel::default()
        };
        let mut keys: Vec<Key> = (0..3)
            .map(|i| line(AXIS[i], Dash::Solid, AXES[i]))
            .collect();
        keys.push(line(
            DARK,
            Dash::Solid,
            "trapezoidal in (a), S-curve in (b)",
        ));
        if is_rate {
            keys.push(line(DARK, Dash::Dashed, "linear in (a)"));
        } else {
            keys.push(line(
                GREY,
                Dash::Dashed,
                "linear in (a): zero between the impulses",
            ));
        }
        figure(
            path,
            (1400, 560),
            &format!(
                "{fig}: {what} of E_f = [0, 5, 0]° → E_a = [5, 18, 10]°, uniform speed against smooth"
            ),
            (1, 2),
            &[a, b],
            &keys,
        )?;
    }
    Ok(())
}

const JOINTS: [&str; 3] = ["θ1 (coxa)", "θ2 (femur)", "θ3 (tibia)"];

/// Figures 5 and 6: the support legs' joint angles and rates.
fn joint_figures(data: &Data, angle_path: &Path, rate_path: &Path) -> Res {
    let plan = &data.smooth;
    let samples = data.samples(plan)?;
    let robot = plan.robot();
    let ve = PAPER_TABLE2_RATE_LIMITS_DEG_S;
    let x = (0.0, plan.period());
    let mut angles = Vec::new();
    let mut rates = Vec::new();
    for &leg in &SUPPORT_LEGS {
        let i = leg - 1;
        if plan.roles()[i] != LegRole::Support {
            return Err(format!("leg {leg} is not a support leg in this plan").into());
        }
        let limits = robot.legs()[i].limits();
        for (j, joint) in JOINTS.iter().enumerate() {
            let lim = [limits.coxa, limits.femur, limits.tibia][j];
            let (lo, hi) = (deg(lim.min), deg(lim.max));
            let q: Vec<(f64, f64)> = samples
                .iter()
                .map(|s| (s.time, deg(s.legs[i].joints[j])))
                .collect();
            let span = hi - lo;
            let y = (lo - 0.12 * span, hi + 0.12 * span);
            let (q0, q1) = (q[0].1 + 0.0, q[q.len() - 1].1 + 0.0);
            angles.push(Panel {
                caption: format!("leg {leg} · {joint}: {q0:.1}° → {q1:.1}°"),
                x_desc: "t (s)".into(),
                y_desc: format!("θ{} (°)", j + 1),
                x,
                y,
                bands: vec![
                    Band {
                        from: lo,
                        to: hi,
                        color: ALLOWED,
                        alpha: 0.16,
                    },
                    Band {
                        from: y.0,
                        to: lo,
                        color: BEYOND,
                        alpha: 0.16,
                    },
                    Band {
                        from: hi,
                        to: y.1,
                        color: BEYOND,
                        alpha: 0.16,
                    },
                ],
                curves: vec![Curve::new(BLUE, Dash::Solid, q)],
                ..Panel::default()
            });

            let r: Vec<(f64, f64)> = samples
                .iter()
                .map(|s| (s.time, deg(s.legs[i].rates[j])))
                .collect();
            let peak = r.iter().fold(0.0f64, |m, p| m.max(p.1.abs()));
            let top = 1.25 * peak.max(ve[j]);
            let limit = deg(lim.max_rate);
            rates.push(Panel {
                caption: format!("leg {leg} · {joint}: peak |θ̇{}| = {peak:.1}°/s", j + 1),
                x_desc: "t (s)".into(),
                y_desc: format!("θ̇{} (°/s)", j + 1),
                x,
                y: (-top, top),
                bands: vec![Band {
                    from: -limit,
                    to: limit,
                    color: ALLOWED,
                    alpha: 0.12,
                }],
                curves: vec![
                    Curve::new(RED, Dash::Dashed, vec![(x.0, ve[j]), (x.1, ve[j])]),
                    Curve::new(RED, Dash::Dashed, vec![(x.0, -ve[j]), (x.1, -ve[j])]),
                    Curve::new(GREY, Dash::Solid, vec![(x.0, 0.0), (x.1, 0.0)]),
                    Curve::new(BLUE, Dash::Solid, r),
                ],
                ..Panel::default()
            });
            if let Some(c) = rates.last_mut().and_then(|p| p.curves.get_mut(2)) {
                c.width = 1;
            }
        }
    }
    let title_tail = format!(
        "support legs 2, 3 and 6, smooth adjustment on T = {:.5} s",
        plan.period()
    );
    figure(
        angle_path,
        (1400, 1040),
        &format!("Fig. 5: joint angles of the {title_tail}"),
        (3, 3),
        &angles,
        &[
            line(BLUE, Dash::Solid, "joint angle"),
            swatch(ALLOWED, 0.16, "inside the joint limits (Table 2)"),
            swatch(BEYOND, 0.16, "beyond a limit"),
        ],
    )?;
    let limit = robot.legs()[SUPPORT_LEGS[0] - 1].limits().coxa.max_rate;
    let band_text = format!(
        "allowed |θ̇| ≤ {:.0}°/s (the preset's servo limit; the band runs far beyond the plot)",
        deg(limit)
    );
    figure(
        rate_path,
        (1400, 1040),
        &format!("Fig. 6: joint rates of the {title_tail}"),
        (3, 3),
        &rates,
        &[
            line(BLUE, Dash::Solid, "joint rate"),
            swatch(ALLOWED, 0.12, band_text),
            line(
                RED,
                Dash::Dashed,
                "Table 2's V_e = 5, 20, 15 °/s for θ1, θ2, θ3 (the paper's comparison)",
            ),
        ],
    )?;
    Ok(())
}

/// Figure 7: the follower foot.
fn follower_figure(data: &Data, path: &Path) -> Res {
    let plan = &data.smooth;
    let i = FOLLOWER - 1;
    let mut pos = [Vec::new(), Vec::new(), Vec::new()];
    let mut vel = [Vec::new(), Vec::new(), Vec::new()];
    let mut acc = [Vec::new(), Vec::new(), Vec::new()];
    for t in data.times(plan) {
        let f = plan
            .follower_foot(i, t)
            .ok_or_else(|| format!("leg {FOLLOWER} is not a follower in this plan"))?;
        for (out, v) in [
            (&mut pos, cm(&f.position)),
            (&mut vel, cm(&f.velocity)),
            (&mut acc, cm(&f.acceleration)),
        ] {
            for k in 0..3 {
                out[k].push((t, v[k]));
            }
        }
    }
    let x = (0.0, plan.period());
    let panel = |caption: &str, y_desc: &str, series: [Vec<(f64, f64)>; 3]| {
        let y = range(series.iter().flatten().map(|p| p.1), 0.08);
        Panel {
            caption: caption.into(),
            x_desc: "t (s)".into(),
            y_desc: y_desc.into(),
            x,
            y,
            curves: series
                .into_iter()
                .enumerate()
                .map(|(k, pts)| Curve::new(AXIS[k], Dash::Solid, pts))
                .collect(),
            ..Panel::default()
        }
    };
    let to = plan.footholds()[i]
        .map(|p| cm(&p))
        .ok_or("the follower has no foothold")?;
    let from = cm(&plan.stance().feet[i]);
    figure(
        path,
        (1500, 540),
        &format!(
            "Fig. 7: follower leg {FOLLOWER}'s foot in W, from [{:.1}, {:.1}, {:.1}] to [{:.1}, {:.1}, {:.1}] cm ({} swing, {:.0} cm lift)",
            from[0], from[1], from[2], to[0], to[1], to[2],
            match data.config.swing_shape {
                SwingShape::Quintic => "quintic",
                SwingShape::Septic => "septic",
            },
            data.config.swing_height * 100.0
        ),
        (1, 3),
        &[
            panel(
                "(a) position (the paper's landing point: [-18.8, 10.46, -10.96] cm)",
                "position (cm)",
                pos,
            ),
            panel("(b) velocity", "velocity (cm/s)", vel),
            panel("(c) acceleration", "acceleration (cm/s²)", acc),
        ],
        &[
            line(AXIS[0], Dash::Solid, "x (right)"),
            line(AXIS[1], Dash::Solid, "y (forward)"),
            line(AXIS[2], Dash::Solid, "z (up)"),
        ],
    )
}

/// The margin at rest along a plan's path: no inertial term.
fn static_margin(data: &Data, plan: &Plan, s: &PlanSample<f64, 6>) -> Res<f64> {
    let motion = BodyMotion::at_rest(s.attitude.matrix());
    let p = pressure_centre(
        plan.ground(),
        &data.config.mass,
        &motion,
        data.config.gravity,
    )?;
    Ok(plan.support_polygon().margin(&p))
}

/// The centre of pressure with the inertial term, in the ground plane's coordinates (cm).
fn pressure_track(data: &Data, plan: &Plan, times: &[f64]) -> Res<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    for &t in times {
        let s = plan.sample(t)?;
        let motion = BodyMotion {
            rotation: s.attitude.matrix(),
            position: Vector3::zeros(),
            omega: s.attitude.angular_velocity(&s.attitude_rates),
            omega_dot: s
                .attitude
                .angular_acceleration(&s.attitude_rates, &s.attitude_accelerations),
            acceleration: Vector3::zeros(),
        };
        let p = pressure_centre(
            plan.ground(),
            &data.config.mass,
            &motion,
            data.config.gravity,
        )?;
        let q = plan.support_polygon().to_plane(&p);
        out.push((q.x * 100.0, q.y * 100.0));
    }
    Ok(out)
}

fn margin_figure(data: &Data, path: &Path) -> Res {
    let x = (0.0, data.period);
    let rest = static_margin(data, &data.smooth, &data.smooth.sample(0.0)?)? * 100.0;
    let mut curves = vec![Curve::new(
        GREY,
        Dash::Dotted,
        vec![(x.0, rest), (x.1, rest)],
    )];
    for (plan, color, dash) in [
        (&data.linear, GREEN, Dash::Dotted),
        (&data.trapezoidal, ORANGE, Dash::Dashed),
        (&data.smooth, BLUE, Dash::Solid),
    ] {
        let pts = data
            .samples(plan)?
            .iter()
            .map(|s| (s.time, s.margin * 100.0))
            .collect();
        let mut c = Curve::new(color, dash, pts);
        if dash == Dash::Dotted {
            c.width = 3;
        }
        curves.push(c);
    }
    let zoom_y = range(
        curves.iter().flat_map(|c| c.points.iter().map(|p| p.1)),
        0.15,
    );
    let threshold = data.config.stability_threshold * 100.0;
    let level = |y: f64| Curve::new(RED, Dash::Dashed, vec![(x.0, y), (x.1, y)]);
    let full_curves: Vec<Curve> = curves
        .iter()
        .map(|c| Curve {
            points: c.points.clone(),
            ..*c
        })
        .chain(once(level(threshold)))
        .collect();
    let r = data.smooth.report();
    let full = Panel {
        caption: format!(
            "(a) against the {threshold:.0} cm threshold: smooth minimum {:.2} cm at t = {:.2} s",
            r.min_margin * 100.0,
            r.min_margin_time
        ),
        x_desc: "t (s)".into(),
        y_desc: "stability margin (cm)".into(),
        x,
        y: (0.0, zoom_y.1.max(threshold) * 1.12),
        curves: full_curves,
        ..Panel::default()
    };
    let zoom = Panel {
        caption: "(b) zoomed: only the inertial term moves the margin".into(),
        x_desc: "t (s)".into(),
        y_desc: "stability margin (cm)".into(),
        x,
        y: zoom_y,
        curves,
        ..Panel::default()
    };
    figure(
        path,
        (1400, 600),
        "Centre-of-pressure stability margin over the adjustment (support legs 2, 3, 6; T = 1.98889 s)",
        (1, 2),
        &[full, zoom],
        &[
            line(BLUE, Dash::Solid, "smooth (S-curve)"),
            line(ORANGE, Dash::Dashed, "trapezoidal"),
            line(GREEN, Dash::Dotted, "linear (its impulses at t = 0 and T not drawn)"),
            line(GREY, Dash::Dotted, "at rest (no inertial term)"),
            line(RED, Dash::Dashed, "threshold"),
        ],
    )
}

/// Ranges around a data box, padded so that one unit is as long in x as in y on a plot area
/// of `px` pixels.
fn equal_aspect(x: (f64, f64), y: (f64, f64), px: (f64, f64)) -> ((f64, f64), (f64, f64)) {
    let scale = ((x.1 - x.0) / px.0).max((y.1 - y.0) / px.1);
    let (cx, cy) = ((x.0 + x.1) / 2.0, (y.0 + y.1) / 2.0);
    (
        (cx - scale * px.0 / 2.0, cx + scale * px.0 / 2.0),
        (cy - scale * px.1 / 2.0, cy + scale * px.1 / 2.0),
    )
}

fn polygon_figure(data: &Data, path: &Path) -> Res {
    let plan = &data.smooth;
    let poly = plan.support_polygon();
    let plane = |p: &Vector3<f64>| {
        let q = poly.to_plane(p);
        (q.x * 100.0, q.y * 100.0)
    };
    let hull: Vec<(f64, f64)> = poly
        .vertices()
        .iter()
        .map(|v| (v.x * 100.0, v.y * 100.0))
        .collect();
    let at_rest = pressure_centre(
        plan.ground(),
        &data.config.mass,
        &BodyMotion::at_rest(data.request.from.matrix()),
        data.config.gravity,
    )?;
    let rest = plane(&at_rest);
    let mut markers = Vec::new();
    for (i, role) in plan.roles().iter().enumerate() {
        if *role == LegRole::Support {
            let text = format!("leg {} (support)", i + 1);
            markers.push(Marker::dot(plane(&plan.stance().feet[i]), BLUE, true, text));
        }
    }
    let i = FOLLOWER - 1;
    let land = plan.footholds()[i]
        .map(|p| plane(&p))
        .ok_or("the follower has no foothold")?;
    let swing: Vec<(f64, f64)> = data
        .times(plan)
        .iter()
        .filter_map(|&t| plan.follower_foot(i, t))
        .map(|f| plane(&f.position))
        .collect();
    let start = plane(&plan.stance().feet[i]);
    markers.push(Marker::dot(
        start,
        ORANGE,
        false,
        format!("leg {FOLLOWER} lifts"),
    ));
    markers.push(Marker::dot(
        land,
        ORANGE,
        true,
        format!("leg {FOLLOWER} lands"),
    ));
    markers.push(Marker::dot(rest, DARK, true, "CoP (track in b)"));

    // Both panels share the figure: about 700 × 700 px each, less labels and captions.
    let size = (1500u32, 800u32);
    let px = (
        f64::from(size.0) / 2.0 - 66.0 - 30.0,
        f64::from(size.1) - 210.0,
    );
    let all = hull.iter().chain(&swing);
    let (x0, x1) = range(all.clone().map(|p| p.0), 0.08);
    let (x, y) = equal_aspect(
        (x0, x1 + 6.0), // room for the labels on the right
        range(all.map(|p| p.1), 0.08),
        px,
    );
    let overview = Panel {
        caption: "(a) support feet in the ground plane (u ≈ x right, v ≈ y forward)".into(),
        x_desc: "u (cm)".into(),
        y_desc: "v (cm)".into(),
        x,
        y,
        polygons: vec![(hull, BLUE)],
        curves: vec![Curve::new(ORANGE, Dash::Dotted, swing)],
        markers,
        ..Panel::default()
    };

    // The track moves by fractions of a millimetre: show it relative to the CoP at rest.
    let mm = |track: Vec<(f64, f64)>| -> Vec<(f64, f64)> {
        track
            .into_iter()
            .map(|(u, v)| ((u - rest.0) * 10.0, (v - rest.1) * 10.0))
            .collect()
    };
    let smooth = mm(pressure_track(data, plan, &data.times(plan))?);
    let even = grid(0.0, data.trapezoidal.period(), 40, &[]);
    let trap = mm(pressure_track(data, &data.trapezoidal, &even)?);
    let all = smooth.iter().chain(&trap).chain(once(&(0.0, 0.0)));
    let (x, y) = equal_aspect(
        range(all.clone().map(|p| p.0), 0.15),
        range(all.map(|p| p.1), 0.15),
        px,
    );
    // The trapezoidal law as circles at even times (every 40th of T): they bunch where the
    // centre of pressure rests and thin out where it jumps.
    let mut zoom_markers: Vec<Marker> = trap
        .iter()
        .map(|&p| Marker {
            radius: 3,
            ..Marker::dot(p, ORANGE, false, "")
        })
        .collect();
    zoom_markers.push(Marker::dot((0.0, 0.0), DARK, true, "at rest (t = 0 and T)"));
    let zoom = Panel {
        caption: "(b) centre of pressure relative to its place at rest: the inertial term".into(),
        x_desc: "Δu (mm)".into(),
        y_desc: "Δv (mm)".into(),
        x,
        y,
        curves: vec![Curve::new(DARK, Dash::Solid, smooth)],
        markers: zoom_markers,
        ..Panel::default()
    };
    figure(
        path,
        size,
        "Support polygon (legs 2, 3, 6) and the centre-of-pressure track, seen from above",
        (1, 2),
        &[overview, zoom],
        &[
            swatch(BLUE, 0.18, "support polygon"),
            line(ORANGE, Dash::Dotted, "follower foot's swing (projected)"),
            line(DARK, Dash::Solid, "CoP, smooth (S-curve)"),
            Key::Dot(
                ORANGE,
                "CoP, trapezoidal, every T/40 (it jumps between three places)".into(),
            ),
        ],
    )
}

/// The closed-loop simulation: for each method on the paper's period, the plan's attitude rates
/// (at each IMU reading's timestamp) against the rates the simulated IMU measured.
fn closed_loop_figure(data: &Data, path: &Path) -> Res {
    let t = data.period;
    let methods = [
        ("linear", AnyProfile::linear(t)?, PeriodChoice::Natural),
        (
            "trapezoidal",
            AnyProfile::trapezoidal(t)?,
            PeriodChoice::Natural,
        ),
        (
            "smooth (paper S-curve)",
            AnyProfile::paper(),
            PeriodChoice::Natural,
        ),
        (
            "jerk-limited",
            AnyProfile::jerk_limited(1.0, 4.0, 20.0)?,
            PeriodChoice::Fixed(t),
        ),
    ];
    let experiment = Experiment::default();
    let mut panels = Vec::new();
    let mut all = Vec::new();
    for (name, profile, period) in methods {
        let plan = PosturePlanner::new(PlannerConfig {
            profile,
            period,
            ..data.config
        })
        .plan(&data.request)?;
        let run = sim::run(&plan, &experiment)?;
        let step = (run.trace.len() / data.points.max(1)).max(1);
        let pts: Vec<_> = run.trace.iter().filter(|p| p.new_reading).collect();
        let mut curves = Vec::new();
        for axis in 0..3 {
            let target: Vec<(f64, f64)> = run
                .trace
                .iter()
                .step_by(step)
                .map(|p| (p.time, p.target_rates.to_degrees()[axis]))
                .collect();
            let measured: Vec<(f64, f64)> = pts
                .iter()
                .map(|p| (p.imu_time, p.imu_rates.to_degrees()[axis]))
                .collect();
            all.extend(target.iter().chain(&measured).map(|p| p.1));
            curves.push(Curve::new(DARK, Dash::Dashed, target));
            let mut m = Curve::new(AXIS[axis], Dash::Solid, measured);
            m.width = 1;
            curves.push(m);
        }
        panels.push(Panel {
            caption: format!("{name}, T = {:.5} s", plan.period()),
            x_desc: "t (s)".into(),
            y_desc: "attitude rate (°/s)".into(),
            x: (0.0, t + experiment.settle_time),
            curves,
            ..Panel::default()
        });
    }
    let y = range(all, 0.08);
    for p in &mut panels {
        p.y = y;
    }
    let mut keys: Vec<Key> = (0..3)
        .map(|i| {
            line(
                AXIS[i],
                Dash::Solid,
                format!("{}: measured by the simulated IMU", AXES[i]),
            )
        })
        .collect();
    keys.push(line(DARK, Dash::Dashed, "target (the plan's Euler rates)"));
    figure(
        path,
        (1400, 900),
        "Closed loop on the simulated robot (hexapose::sim, 500 Hz): target against measured attitude rate",
        (2, 2),
        &panels,
        &keys,
    )
}

fn run() -> Result<Vec<PathBuf>, String> {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let args = parse_args(&argv)?;
    std::fs::create_dir_all(&args.out)
        .map_err(|e| format!("cannot create {}: {e}", args.out.display()))?;
    let data = Data::new(args.points)?;
    let paths: Vec<PathBuf> = FIGURES.iter().map(|f| args.out.join(f)).collect();
    let fail = |e: Box<dyn Error>| format!("cannot draw the figures: {e}");
    attitude_figures(&data, &paths[0], &paths[1]).map_err(fail)?;
    joint_figures(&data, &paths[2], &paths[3]).map_err(fail)?;
    follower_figure(&data, &paths[4]).map_err(fail)?;
    margin_figure(&data, &paths[5]).map_err(fail)?;
    polygon_figure(&data, &paths[6]).map_err(fail)?;
    closed_loop_figure(&data, &paths[7]).map_err(fail)?;
    Ok(paths)
}

fn main() -> ExitCode {
    match run() {
        Ok(paths) => {
            for p in paths {
                println!("wrote {}", p.display());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

//! The physics runs as SVG figures: the measured centre of pressure against the planner's on
//! the support polygon, and the attitude rates, for each method of the `table5` example.
//!
//! ```text
//! cargo run --release -p hexapose-physics --example figures                  # docs/figures/
//! cargo run --release -p hexapose-physics --example figures -- --out /tmp/f   # elsewhere
//! ```
//!
//! Files written:
//! - `physics_cop.svg`: (a) the support polygon of legs 2, 3 and 6 in the ground plane with the
//!   planner's and the measured CoP track of the S-curve run while the three support feet alone
//!   carry the robot; (b) the two tracks enlarged; (c) the distance between the two over time
//!   for each method (every fourth control step);
//! - `physics_rates.svg`: for each method (columns) and axis (rows), the plan's Euler rate at
//!   each IMU reading's timestamp against the rate the reading's gyro gives.
//!
//! The runs are those of `table5` (closed loop at 500 Hz, 1 s of settling, 1 s watched).

use std::error::Error;
use std::path::PathBuf;
use std::process::ExitCode;

use hexapose::control::ControllerConfig;
use hexapose::{AnyProfile, PeriodChoice, PlanRequest, PlannerConfig, PosturePlanner};
use hexapose_physics::{run, Drive, PhysicsConfig, PhysicsRun, RunOptions};
use plotters::prelude::*;

type Res<T = ()> = Result<T, Box<dyn Error>>;

const COLOURS: [RGBColor; 4] = [
    RGBColor(200, 40, 40),
    RGBColor(230, 140, 20),
    RGBColor(30, 90, 200),
    RGBColor(30, 150, 60),
];

fn main() -> ExitCode {
    match figures() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn figures() -> Res {
    let mut out = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../docs/figures");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--out" => out = PathBuf::from(args.next().ok_or("--out needs a folder")?),
            other => {
                return Err(
                    format!("unknown argument {other:?} (usage: figures [--out DIR])").into(),
                )
            }
        }
    }
    std::fs::create_dir_all(&out)?;
    let request = PlanRequest::<f64, 6>::paper_section5();
    let smooth = PosturePlanner::new(PlannerConfig::paper()).plan(&request)?;
    let period = smooth.period();
    let methods = [
        ("linear", AnyProfile::linear(period)?, PeriodChoice::Natural),
        (
            "trapezoidal",
            AnyProfile::trapezoidal(period)?,
            PeriodChoice::Natural,
        ),
        ("S-curve", AnyProfile::paper(), PeriodChoice::Natural),
        (
            "jerk-limited",
            AnyProfile::jerk_limited(1.0, 4.0, 20.0)?,
            PeriodChoice::Fixed(period),
        ),
    ];
    let mut runs: Vec<(&str, PhysicsRun<6>)> = Vec::new();
    for (name, profile, choice) in methods {
        let cfg = PlannerConfig {
            profile,
            period: choice,
            ..PlannerConfig::paper()
        };
        let plan = PosturePlanner::new(cfg).plan(&request)?;
        let r = run(
            &plan,
            PhysicsConfig::hobby_hexapod(),
            &RunOptions::table5(),
            Drive::ClosedLoop(ControllerConfig::default()),
        )?;
        runs.push((name, r));
    }

    // The centre of pressure.
    let path = out.join("physics_cop.svg");
    {
        let root = SVGBackend::new(&path, (1800, 620)).into_drawing_area();
        root.fill(&WHITE)?;
        let (left, rest) = root.split_horizontally(600);
        let (middle, right) = rest.split_horizontally(600);
        let poly = smooth.support_polygon();
        let to_cm = |p: &hexapose::nalgebra::Vector3<f64>| {
            let q = poly.to_plane(p);
            (q.x * 100.0, q.y * 100.0)
        };
        let mut hull: Vec<(f64, f64)> = poly
            .vertices()
            .iter()
            .map(|v| (v.x * 100.0, v.y * 100.0))
            .collect();
        if let Some(&first) = hull.first() {
            hull.push(first);
        }
        let s_run = &runs[2].1;
        let support: Vec<_> = s_run
            .trace
            .iter()
            .filter(|p| p.support_only && p.time <= period)
            .step_by(4)
            .collect();
        let predicted: Vec<(f64, f64)> = support.iter().map(|p| to_cm(&p.predicted_cop)).collect();
        let measured: Vec<(f64, f64)> = support
            .iter()
            .filter_map(|p| p.measured_cop.as_ref().map(to_cm))
            .collect();
        let mut chart = ChartBuilder::on(&left)
            .caption(
                "(a) support polygon (legs 2, 3, 6), S-curve run",
                ("sans-serif", 20),
            )
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(-22.0..12.0, -15.0..17.0)?;
        chart
            .configure_mesh()
            .x_desc("u in the ground plane (cm)")
            .y_desc("v (cm)")
            .draw()?;
        chart
            .draw_series(LineSeries::new(hull, BLACK.stroke_width(2)))?
            .label("support polygon")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
        chart
            .draw_series(
                measured
                    .iter()
                    .map(|&p| Circle::new(p, 2, COLOURS[0].filled())),
            )?
            .label("CoP from contact forces")
            .legend(|(x, y)| Circle::new((x + 10, y), 3, COLOURS[0].filled()));
        chart
            .draw_series(
                predicted
                    .iter()
                    .map(|&p| Circle::new(p, 2, COLOURS[2].filled())),
            )?
            .label("planner's CoP")
            .legend(|(x, y)| Circle::new((x + 10, y), 3, COLOURS[2].filled()));
        chart
            .configure_series_labels()
            .background_style(WHITE)
            .border_style(BLACK)
            .draw()?;

        // (b) the same tracks in mm, relative to the planner's CoP at the start.
        let origin = predicted.first().copied().unwrap_or((0.0, 0.0));
        let rel = |v: &[(f64, f64)]| -> Vec<(f64, f64)> {
            v.iter()
                .map(|&(u, w)| ((u - origin.0) * 10.0, (w - origin.1) * 10.0))
                .collect()
        };
        let (pr, mr) = (rel(&predicted), rel(&measured));
        let mut chart = ChartBuilder::on(&middle)
            .caption(
                "(b) the same tracks, mm from the planner's CoP at the start",
                ("sans-serif", 20),
            )
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(-8.0..8.0, -8.0..8.0)?;
        chart
            .configure_mesh()
            .x_desc("Δu (mm)")
            .y_desc("Δv (mm)")
            .draw()?;
        chart.draw_series(mr.iter().map(|&p| Circle::new(p, 2, COLOURS[0].filled())))?;
        chart.draw_series(pr.iter().map(|&p| Circle::new(p, 2, COLOURS[2].filled())))?;

        let mut chart = ChartBuilder::on(&right)
            .caption(
                "(c) |measured − planned CoP|, support feet alone carrying",
                ("sans-serif", 20),
            )
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..period, 0.0..8.0)?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc("distance (mm)")
            .draw()?;
        for (k, (name, r)) in runs.iter().enumerate() {
            let c = COLOURS[k];
            let pts: Vec<(f64, f64)> = r
                .trace
                .iter()
                .filter(|p| p.time <= period && p.support_only)
                .step_by(4)
                .filter_map(|p| {
                    p.measured_cop
                        .map(|m| (p.time, ((m - p.predicted_cop).norm() * 1e3).min(8.0)))
                })
                .collect();
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 1, c.filled())))?
                .label(*name)
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, c.filled()));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE)
            .border_style(BLACK)
            .draw()?;
        root.present()?;
    }

    // The attitude rates.
    let path = out.join("physics_rates.svg");
    {
        let root = SVGBackend::new(&path, (1600, 900)).into_drawing_area();
        root.fill(&WHITE)?;
        let cells = root.split_evenly((3, 4));
        for (k, (name, r)) in runs.iter().enumerate() {
            for axis in 0..3 {
                let area = &cells[axis * 4 + k];
                let axis_name = ["yaw", "pitch", "roll"][axis];
                let readings: Vec<_> = r
                    .trace
                    .iter()
                    .filter(|p| p.new_reading && p.imu_time >= 0.0)
                    .collect();
                let target: Vec<(f64, f64)> = readings
                    .iter()
                    .map(|p| {
                        (
                            p.imu_time,
                            p.imu_target_rates.to_vector()[axis].to_degrees(),
                        )
                    })
                    .collect();
                let measured: Vec<(f64, f64)> = readings
                    .iter()
                    .map(|p| (p.imu_time, p.imu_rates.to_vector()[axis].to_degrees()))
                    .collect();
                let t_end = r.trace.last().map_or(period, |p| p.time);
                let mut chart = ChartBuilder::on(area)
                    .caption(format!("{name}: {axis_name}"), ("sans-serif", 16))
                    .margin(8)
                    .x_label_area_size(30)
                    .y_label_area_size(40)
                    .build_cartesian_2d(0.0..t_end, -6.0..14.0)?;
                chart
                    .configure_mesh()
                    .x_desc("t (s)")
                    .y_desc("rate (°/s)")
                    .draw()?;
                chart
                    .draw_series(LineSeries::new(target, BLACK.stroke_width(2)))?
                    .label("plan")
                    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
                chart
                    .draw_series(LineSeries::new(
                        measured.into_iter().map(|(t, v)| (t, v.clamp(-6.0, 14.0))),
                        COLOURS[k],
                    ))?
                    .label("IMU gyro")
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], COLOURS[k]));
                if k == 0 && axis == 0 {
                    chart
                        .configure_series_labels()
                        .background_style(WHITE)
                        .border_style(BLACK)
                        .draw()?;
                }
            }
        }
        root.present()?;
    }
    println!(
        "wrote {} and physics_rates.svg",
        out.join("physics_cop.svg").display()
    );
    Ok(())
}

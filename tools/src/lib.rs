//! The parts of hexapose that need heavy dependencies, as a workspace member that is never
//! published and that a plain `cargo test` at the repository root does not build:
//!
//! - `benches/`: criterion benches, and the peer report against `k`, `rsruckig` and `s_curve`
//!   (`cargo bench -p hexapose-tools --bench peers`);
//! - `tests/`: the checks that those peers solve the same problems as hexapose (`k_peer`) and
//!   that the jerk-limited profile is time-optimal against `rsruckig` (`rsruckig`), the run
//!   of the figures example (`plot_paper`), the viewer's server over HTTP (`viewer_http`) and
//!   the viewer in headless Chromium (`viewer_browser`, with `--features browser`);
//! - `examples/plot_paper.rs`: the paper's figures as SVG into `docs/figures/`
//!   (`cargo run --release -p hexapose-tools --example plot_paper`);
//! - [`viewer`] and `src/bin/viewer.rs`: a local web page that plans with hexapose as you move
//!   its sliders and shows the plan in 3D
//!   (`cargo run --release -p hexapose-tools --bin viewer`).

#![forbid(unsafe_code)]

pub mod viewer;

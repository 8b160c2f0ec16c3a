//! The plan viewer: serves a page that shows hexapose's plans in 3D, planned by the crate as you
//! move the sliders.
//!
//! ```text
//! cargo run --release -p hexapose-tools --bin viewer                 # http://127.0.0.1:8080/
//! cargo run --release -p hexapose-tools --bin viewer -- --port 0     # any free port
//! cargo run --release -p hexapose-tools --bin viewer -- --bind 0.0.0.0 --port 8080
//! ```
//!
//! It binds to loopback (127.0.0.1) unless `--bind` names another address, prints the page's
//! address and serves until interrupted.

use std::process::ExitCode;

use hexapose_tools::viewer::Viewer;

const USAGE: &str =
    "usage: viewer [--port N] [--bind ADDR]   (defaults: port 8080, bind 127.0.0.1)";

fn parse(argv: &[String]) -> Result<String, String> {
    let mut port: u16 = 8080;
    let mut bind = String::from("127.0.0.1");
    let mut it = argv.iter();
    while let Some(flag) = it.next() {
        match flag.as_str() {
            "--port" => {
                let v = it.next().ok_or("--port needs a value")?;
                port = v
                    .parse()
                    .map_err(|_| format!("--port: expected 0 to 65535, got {v:?}"))?;
            }
            "--bind" => {
                let v = it.next().ok_or("--bind needs a value")?;
                let ip: std::net::IpAddr = v
                    .parse()
                    .map_err(|_| format!("--bind: expected an IP address, got {v:?}"))?;
                bind = ip.to_string();
            }
            "--help" | "-h" => return Err(USAGE.into()),
            other => return Err(format!("unknown argument {other:?}\n{USAGE}")),
        }
    }
    Ok(if bind.contains(':') {
        format!("[{bind}]:{port}")
    } else {
        format!("{bind}:{port}")
    })
}

fn main() -> ExitCode {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let addr = match parse(&argv) {
        Ok(a) => a,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::FAILURE;
        }
    };
    match Viewer::start(&addr) {
        Ok(viewer) => {
            println!("hexapose viewer at {}  (Ctrl-C to stop)", viewer.url());
            viewer.wait();
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

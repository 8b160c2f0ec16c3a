//! The `paper_maneuver` example's output contract: the CSV format that other tools
//! read, the table's key figures, and clean failures on bad arguments.

mod example_support;

fn run(args: &[&str]) -> (bool, String, String) {
    example_support::run("paper_maneuver", args)
}

#[test]
fn csv_contract() {
    let (ok, out, err) = run(&["--format", "csv"]);
    assert!(ok, "{err}");
    let mut comments = std::collections::HashMap::new();
    let mut lines = out.lines().peekable();
    while let Some(l) = lines.peek() {
        let Some(rest) = l.strip_prefix("# ") else {
            break;
        };
        let (k, v) = rest.split_once(": ").expect("# key: value");
        comments.insert(k.to_string(), v.to_string());
        lines.next();
    }
    let period: f64 = comments["period_s"].parse().expect("number");
    assert!((period - 1.988_888_889).abs() < 1e-6);
    assert_eq!(comments["leg1"], "follower");
    for l in ["leg2", "leg3", "leg6"] {
        assert_eq!(comments[l], "support");
    }
    for l in ["leg4", "leg5"] {
        assert_eq!(comments[l], "air");
    }
    let margin: f64 = comments["min_margin_m"].parse().expect("number");
    assert!((0.0453..0.0464).contains(&margin), "{margin}");

    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let mut want = vec![
        "t",
        "yaw",
        "pitch",
        "roll",
        "yaw_rate",
        "pitch_rate",
        "roll_rate",
    ]
    .into_iter()
    .map(String::from)
    .collect::<Vec<_>>();
    for p in ["q", "dq"] {
        for i in 1..=6 {
            for j in 1..=3 {
                want.push(format!("leg{i}_{p}{j}"));
            }
        }
    }
    // The body origin, after the last joint column.
    for name in ["x", "y", "z", "x_rate", "y_rate", "z_rate"] {
        want.push(name.into());
    }
    assert_eq!(header, want);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().expect("number")).collect())
        .collect();
    assert_eq!(rows.len(), 200); // t = 0, 0.01, ..., 1.98 and T
    assert!(rows.iter().all(|r| r.len() == want.len()));
    assert_eq!(rows[0][0], 0.0);
    assert!((rows.last().expect("rows")[0] - period).abs() < 1e-6);
    // At least 6 decimals, in degrees: leg 2's final angles are docs/model.md#support-leg-judgement's.
    let last = rows.last().expect("rows");
    let col = |name: &str| want.iter().position(|w| w == name).expect("column");
    assert!((last[col("leg2_q1")] - -6.155).abs() < 1e-3);
    assert!((last[col("leg6_q3")] - -123.519).abs() < 1e-3);
    assert!((last[col("pitch")] - 18.0).abs() < 1e-6);
    // Every number in a data row has at least 6 decimal places.
    let data_row = out
        .lines()
        .find(|l| !l.starts_with('#') && !l.starts_with("t,"))
        .expect("row");
    for x in data_row.split(',') {
        let decimals = x.split('.').nth(1).map_or(0, str::len);
        assert!(decimals >= 6, "{x} in {data_row}");
    }
}

/// `--translate` moves the body origin (cm) on the paper's path: the position columns run from
/// zero to the translation, their rates are zero at both ends, and the table prints c_a.
#[test]
fn the_translation_reaches_the_position_columns_and_the_table() {
    let (ok, out, err) = run(&[
        "--format",
        "csv",
        "--translate",
        "0.5,-0.4,1.5",
        "--rate",
        "50",
    ]);
    assert!(ok, "{err}");
    let mut lines = out.lines().skip_while(|l| l.starts_with('#'));
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).expect("column");
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().expect("number")).collect())
        .collect();
    let (first, last) = (&rows[0], rows.last().expect("rows"));
    for (name, want) in [("x", 0.5), ("y", -0.4), ("z", 1.5)] {
        assert_eq!(first[col(name)], 0.0);
        assert!(
            (last[col(name)] - want).abs() < 1e-6,
            "{name}: {}",
            last[col(name)]
        );
    }
    for name in ["x_rate", "y_rate", "z_rate"] {
        assert!(first[col(name)].abs() < 1e-9 && last[col(name)].abs() < 1e-9);
    }
    // Halfway in s the body is halfway: z follows the same s as the pitch.
    let mid = rows
        .iter()
        .min_by(|a, b| {
            let f = |r: &Vec<f64>| (r[col("pitch")] - 11.5).abs();
            f(a).total_cmp(&f(b))
        })
        .expect("rows");
    let s = (mid[col("pitch")] - 5.0) / 13.0;
    assert!(
        (mid[col("z")] - 1.5 * s).abs() < 1e-5,
        "{} at s = {s}",
        mid[col("z")]
    );
    let (ok, table, err) = run(&["--translate", "0.5,-0.4,1.5"]);
    assert!(ok, "{err}");
    assert!(table.contains("c_a = [0.50, -0.40, 1.50] cm"), "{table}");
    // Without it, the columns are there and zero.
    let (ok, out, _) = run(&["--format", "csv", "--rate", "10"]);
    assert!(ok);
    let row = out.lines().last().expect("row");
    assert!(
        row.ends_with(",0.000000,0.000000,0.000000,0.000000,0.000000,0.000000"),
        "{row}"
    );
    let (ok, _, err) = run(&["--translate", "0,0,-1"]);
    assert!(
        !ok && err.contains("leg 4"),
        "lowering onto leg 4's raised foot: {err}"
    );
}

#[test]
fn table_reports_the_key_figures() {
    let (ok, out, err) = run(&[]);
    assert!(ok, "{err}");
    for needle in [
        "leg 1: follower",
        "leg 2: support",
        "period T = 1.98889 s",
        "foothold",
        "V_e",
        "stability margin: static 4.63 cm",
    ] {
        assert!(out.contains(needle), "missing {needle:?} in\n{out}");
    }
}

/// The joint table's headers sit over their columns: each label ends where its values end (it
/// was one right-aligned string, its labels adrift of the numbers below them).
#[test]
fn the_joint_table_headers_sit_over_their_columns() {
    for rate in ["10", "50"] {
        let (ok, out, err) = run(&["--rate", rate]);
        assert!(ok, "{err}");
        // Legs 1, 2, 3 and 6 move; 4 and 5 are in the air.
        assert_eq!(example_support::assert_joint_table_aligned(&out), 4);
    }
}

#[test]
fn other_methods_and_json_run() {
    for m in ["jerk-limited", "trapezoidal", "linear"] {
        let (ok, out, err) = run(&["--method", m, "--format", "csv", "--rate", "20"]);
        assert!(ok, "{m}: {err}");
        assert!(
            out.contains("# period_s: 1.98888"),
            "{m}: same period as the paper's"
        );
    }
    let (ok, out, err) = run(&["--format", "json", "--rate", "5"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("valid JSON");
    assert_eq!(v["roles"][0], "follower");
}

#[test]
fn bad_arguments_fail_cleanly() {
    for args in [
        &["--to", "1,2"][..],
        &["--to", "nan,0,0"],
        &["--period", "-1"],
        &["--method", "teleport"],
        &["--leg", "9=0,0,0"],
        &["--grounded", "1,2,x"],
        &["--to", "0,85,0"],
        &["--frobnicate"],
    ] {
        let (ok, out, err) = run(args);
        assert!(!ok, "{args:?} should fail");
        assert!(out.is_empty(), "{args:?} printed {out}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("error: "), "{err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

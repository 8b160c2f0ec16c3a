//! Robot descriptions from arbitrary bytes through every serde_json entry point: a robot that
//! loads from a str loads identically from a reader (which hands the keys over as owned
//! strings) and from a `serde_json::Value` (owned keys again, numbers already parsed), and
//! `Robot::from_json_str` gives it too; one that is refused is refused from a reader, and a
//! `Value` of it loads exactly when the text the `Value` writes does (a `Value` keeps only the
//! last of duplicate keys, which the text form refuses). What loads serialises, as JSON and as
//! TOML, and loads back equal. For f64 and f32, 6 and 4 legs.
#![no_main]

use hexapose::Robot;
use hexapose_fuzz::{note, printable, Float};
use libfuzzer_sys::fuzz_target;
use serde::de::DeserializeOwned;
use serde::Serialize;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    check::<f64, 6>(text);
    check::<f32, 6>(text);
    check::<f64, 4>(text);
});

fn check<T: Float + Serialize + DeserializeOwned, const N: usize>(text: &str) {
    let from_str = serde_json::from_str::<Robot<T, N>>(text);
    let from_reader = serde_json::from_reader::<_, Robot<T, N>>(text.as_bytes());
    let value = serde_json::from_str::<serde_json::Value>(text);
    match from_str {
        Ok(robot) => {
            note!("loaded {robot:?}");
            let r = from_reader.expect("from_reader refused what from_str loads");
            assert_eq!(r, robot, "from_reader loads another robot");
            let v = value.expect("a robot that loads is a JSON value");
            let v = serde_json::from_value::<Robot<T, N>>(v)
                .expect("from_value refused what from_str loads");
            assert_eq!(v, robot, "from_value loads another robot");
            let loaded =
                Robot::<T, N>::from_json_str(text).expect("from_json_str refused what serde loads");
            assert_eq!(loaded, robot, "from_json_str loads another robot");
            let json = serde_json::to_string(&robot).expect("a robot serialises");
            let back: Robot<T, N> = serde_json::from_str(&json).expect("its JSON loads back");
            assert_eq!(back, robot, "JSON round trip");
            let back: Robot<T, N> =
                serde_json::from_reader(json.as_bytes()).expect("and from a reader");
            assert_eq!(back, robot, "JSON round trip from a reader");
            let toml_text = toml::to_string(&robot).expect("as TOML");
            let back: Robot<T, N> = toml::from_str(&toml_text).expect("its TOML loads back");
            assert_eq!(back, robot, "TOML round trip");
        }
        Err(e) => {
            printable(&e);
            if let Ok(r) = from_reader {
                panic!("from_reader loads what from_str refuses ({e}): {r:?}");
            }
            // A `Value` keeps the last of duplicate keys, which the text form refuses, so it
            // is compared with the text it writes, not with the input.
            if let Ok(v) = value {
                let text = v.to_string();
                let from_text = serde_json::from_str::<Robot<T, N>>(&text);
                match (serde_json::from_value::<Robot<T, N>>(v), from_text) {
                    (Ok(a), Ok(b)) => assert_eq!(a, b, "from_value and from_str of its text"),
                    (Err(a), Err(_)) => printable(&a),
                    (a, b) => panic!("from_value {a:?} but from_str of the value's text {b:?}"),
                }
            }
        }
    }
}

//! The shape of a robot file: every missing, unknown or mistyped field at once, each with its
//! path (features `json` and `toml`).
//!
//! serde stops at the first field it cannot place, and a file written by hand often has several
//! such mistakes. So when serde refuses a description, the loaders parse the text into the
//! format's own value tree, walk it against the description's schema here, and report every
//! shape problem as a [`ShapeProblem`], with the paths [`RobotReport`](super::RobotReport) uses
//! (`legs[3].limits.tibia.max_rate`). serde stays the judge of what is accepted: this walk only
//! explains a refusal, so a gap in it can make a message less precise but can never refuse a
//! valid file or accept an invalid one.
//!
//! The schema mirrors the serde form of `RobotSpec` field for field, including serde's
//! alternative forms and the degree-named twin of each angle (`min_deg` for `min`, exactly one
//! of the two); the tests check that every preset passes it in both formats.

use std::format;
use std::string::String;
use std::vec::Vec;

/// One problem with the shape of a robot file: where it is, and what is wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShapeProblem {
    /// The path into the file, such as `legs[2].limits.femur.max_rate` (0-based leg index).
    pub path: String,
    /// What is wrong, such as `missing` or `expected a number, found a string`.
    pub message: String,
}

impl core::fmt::Display for ShapeProblem {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "{}: {}", self.path, self.message)
    }
}

/// A format-neutral view of a parsed value: just what the schema needs to tell apart.
pub(crate) enum Node<'a> {
    Number,
    Text(&'a str),
    List(Vec<Node<'a>>),
    Table(Vec<(&'a str, Node<'a>)>),
    /// Anything else, by its name in messages ("a boolean", "null", "a date-time").
    Other(&'static str),
}

impl Node<'_> {
    fn kind(&self) -> &'static str {
        match self {
            Node::Number => "a number",
            Node::Text(_) => "a string",
            Node::List(_) => "a list",
            Node::Table(_) => "a table",
            Node::Other(k) => k,
        }
    }
}

#[cfg(feature = "json")]
impl<'a> From<&'a serde_json::Value> for Node<'a> {
    fn from(v: &'a serde_json::Value) -> Self {
        use serde_json::Value;
        match v {
            Value::Number(_) => Node::Number,
            Value::String(s) => Node::Text(s),
            Value::Array(a) => Node::List(a.iter().map(Node::from).collect()),
            Value::Object(m) => {
                Node::Table(m.iter().map(|(k, v)| (k.as_str(), v.into())).collect())
            }
            Value::Bool(_) => Node::Other("a boolean"),
            Value::Null => Node::Other("null"),
        }
    }
}

#[cfg(feature = "toml")]
impl<'a> From<&'a toml::Value> for Node<'a> {
    fn from(v: &'a toml::Value) -> Self {
        use toml::Value;
        match v {
            Value::Integer(_) | Value::Float(_) => Node::Number,
            Value::String(s) => Node::Text(s),
            Value::Array(a) => Node::List(a.iter().map(Node::from).collect()),
            Value::Table(t) => Node::from(t),
            Value::Boolean(_) => Node::Other("a boolean"),
            Value::Datetime(_) => Node::Other("a date-time"),
        }
    }
}

#[cfg(feature = "toml")]
impl<'a> From<&'a toml::Table> for Node<'a> {
    fn from(t: &'a toml::Table) -> Self {
        Node::Table(t.iter().map(|(k, v)| (k.as_str(), v.into())).collect())
    }
}

/// A field of a table in the schema: its name, its degree-named twin for an angle (the file may
/// give either, not both), whether it must be there (an optional one may be absent or null),
/// and its shape.
struct Field {
    name: &'static str,
    deg: Option<&'static str>,
    required: bool,
    shape: Shape,
}

enum Shape {
    Number,
    /// A list of exactly this many numbers.
    Numbers(usize),
    /// One of these strings (a unit enum variant).
    OneOf(&'static [&'static str]),
    Table(&'static [Field]),
    /// The list of legs, as many as the robot has.
    Legs,
}

const fn req(name: &'static str, shape: Shape) -> Field {
    Field {
        name,
        deg: None,
        required: true,
        shape,
    }
}

/// A required angle: radians under `name`, or degrees under `deg`.
const fn angle(name: &'static str, deg: &'static str) -> Field {
    Field {
        name,
        deg: Some(deg),
        required: true,
        shape: Shape::Number,
    }
}

const JOINT: &[Field] = &[
    angle("min", "min_deg"),
    angle("max", "max_deg"),
    angle("max_rate", "max_rate_deg_s"),
    Field {
        name: "max_acceleration",
        deg: Some("max_acceleration_deg_s2"),
        required: false,
        shape: Shape::Number,
    },
];

const THREE_JOINTS: &[Field] = &[
    req("coxa", Shape::Table(JOINT)),
    req("femur", Shape::Table(JOINT)),
    req("tibia", Shape::Table(JOINT)),
];

const LINKS: &[Field] = &[
    req("coxa", Shape::Number),
    req("femur", Shape::Number),
    req("tibia", Shape::Number),
];

const fn optional(name: &'static str, deg: Option<&'static str>, shape: Shape) -> Field {
    Field {
        name,
        deg,
        required: false,
        shape,
    }
}

const ZERO: &[Field] = &[
    optional("offset", Some("offset_deg"), Shape::Number),
    optional("direction", None, Shape::Number),
];

const THREE_ZEROS: &[Field] = &[
    optional("coxa", None, Shape::Table(ZERO)),
    optional("femur", None, Shape::Table(ZERO)),
    optional("tibia", None, Shape::Table(ZERO)),
];

const LEG: &[Field] = &[
    req("mount", Shape::Numbers(3)),
    angle("mount_yaw", "mount_yaw_deg"),
    req("side", Shape::OneOf(&["left", "right"])),
    req("links", Shape::Table(LINKS)),
    req("limits", Shape::Table(THREE_JOINTS)),
    optional("zeros", None, Shape::Table(THREE_ZEROS)),
];

const ROOT: &[Field] = &[req("legs", Shape::Legs)];

/// Every shape problem of a robot description with `legs` legs: in the schema's order, each
/// table's unknown fields after its known ones.
///
/// The forms serde also accepts are accepted here: a struct written as a list of its fields in
/// order (`links = [0.06, 0.07, 0.13]`), and a unit variant written as a one-key table
/// (`{"left": null}`). The loaders use this only to explain a description serde refused, so a
/// form it misses can make a message less precise, never refuse a valid file.
pub(crate) fn shape_problems(root: &Node<'_>, legs: usize) -> Vec<ShapeProblem> {
    let mut out = Vec::new();
    check(&mut out, root, "", &Shape::Table(ROOT), legs);
    out
}

fn report(out: &mut Vec<ShapeProblem>, path: &str, message: String) {
    out.push(ShapeProblem {
        path: if path.is_empty() {
            "the description".into()
        } else {
            path.into()
        },
        message,
    });
}

fn child(path: &str, name: &str) -> String {
    if path.is_empty() {
        name.into()
    } else {
        format!("{path}.{name}")
    }
}

fn check(out: &mut Vec<ShapeProblem>, node: &Node<'_>, path: &str, shape: &Shape, legs: usize) {
    match shape {
        Shape::Number => {
            if !matches!(node, Node::Number) {
                report(
                    out,
                    path,
                    format!("expected a number, found {}", node.kind()),
                );
            }
        }
        Shape::Numbers(n) => match node {
            Node::List(items) => {
                if items.len() != *n {
                    report(
                        out,
                        path,
                        format!("expected {n} numbers, found {} items", items.len()),
                    );
                }
                for (k, item) in items.iter().enumerate() {
                    check(out, item, &format!("{path}[{k}]"), &Shape::Number, legs);
                }
            }
            other => report(
                out,
                path,
                format!("expected a list of {n} numbers, found {}", other.kind()),
            ),
        },
        Shape::OneOf(options) => match node {
            Node::Text(s) if options.contains(s) => {}
            Node::Table(f) if f.len() == 1 && options.contains(&f[0].0) => {}
            other => {
                let expected: Vec<String> = options.iter().map(|o| format!("\"{o}\"")).collect();
                let found = match other {
                    Node::Text(s) => format!("\"{s}\""),
                    o => o.kind().into(),
                };
                report(
                    out,
                    path,
                    format!("expected {}, found {found}", expected.join(" or ")),
                );
            }
        },
        Shape::Legs => match node {
            Node::List(items) => {
                if items.len() != legs {
                    report(
                        out,
                        path,
                        format!("expected exactly {legs} legs, found {}", items.len()),
                    );
                }
                for (i, leg) in items.iter().enumerate() {
                    check(out, leg, &format!("{path}[{i}]"), &Shape::Table(LEG), legs);
                }
            }
            other => report(
                out,
                path,
                format!("expected a list of legs, found {}", other.kind()),
            ),
        },
        Shape::Table(schema) => match node {
            Node::Table(fields) => {
                for f in schema.iter() {
                    table_field(out, fields, path, f, legs);
                }
                for (key, _) in fields {
                    let known = |f: &Field| f.name == *key || f.deg == Some(*key);
                    if !schema.iter().any(known) {
                        let message = match schema {
                            [only] => format!("unknown field; expected only `{}`", only.name),
                            _ => {
                                let names: Vec<&str> = schema
                                    .iter()
                                    .flat_map(|f| core::iter::once(f.name).chain(f.deg))
                                    .collect();
                                format!("unknown field; expected one of {}", names.join(", "))
                            }
                        };
                        report(out, &child(path, key), message);
                    }
                }
            }
            // serde's other form of a struct: its fields in order, trailing optional ones
            // left out.
            Node::List(items) => {
                let required = schema.iter().filter(|f| f.required).count();
                if items.len() < required || items.len() > schema.len() {
                    let names: Vec<&str> = schema.iter().map(|f| f.name).collect();
                    let count = if required == schema.len() {
                        format!("{required}")
                    } else {
                        format!("{required} to {}", schema.len())
                    };
                    report(
                        out,
                        path,
                        format!(
                            "expected a table, or a list of {count} values ({}), found a list of {}",
                            names.join(", "),
                            items.len()
                        ),
                    );
                    return;
                }
                for (f, item) in schema.iter().zip(items) {
                    check(out, item, &child(path, f.name), &f.shape, legs);
                }
            }
            other => report(
                out,
                path,
                format!("expected a table, found {}", other.kind()),
            ),
        },
    }
}

/// Checks field `f` of a table: present once (in radians or, for an angle, in degrees), or
/// absent when optional, and of the right shape.
fn table_field(
    out: &mut Vec<ShapeProblem>,
    fields: &[(&str, Node<'_>)],
    path: &str,
    f: &Field,
    legs: usize,
) {
    // An optional field may also be written as null (JSON's form of `None`), which counts as
    // not given.
    let given = |name: &str| {
        fields
            .iter()
            .find(|(k, _)| *k == name)
            .map(|(_, v)| v)
            .filter(|v| f.required || !matches!(v, Node::Other("null")))
    };
    let here = child(path, f.name);
    let rad = given(f.name);
    let deg = f.deg.and_then(|d| given(d).map(|v| (d, v)));
    if let Some(v) = rad {
        check(out, v, &here, &f.shape, legs);
    }
    if let Some((d, v)) = deg {
        check(out, v, &child(path, d), &f.shape, legs);
    }
    match (rad, deg) {
        (Some(_), Some((d, _))) => report(
            out,
            &here,
            format!(
                "given twice, as `{}` (radians) and `{d}` (degrees); keep one",
                f.name
            ),
        ),
        (None, None) if f.required => match f.deg {
            Some(d) => report(
                out,
                &here,
                format!("missing; give `{}` in radians or `{d}` in degrees", f.name),
            ),
            None => report(out, &here, "missing".into()),
        },
        _ => {}
    }
}

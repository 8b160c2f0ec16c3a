//! The shape of a robot file, checked before its values: every missing, unknown or mistyped
//! field at once, each with its path (features `json` and `toml`).
//!
//! A parser deserialising straight into [`RobotSpec`](super::RobotSpec) stops at the first field
//! it cannot place. A file written by hand often has several such mistakes, so the loaders parse
//! the text into the format's own value tree first, walk it against the description's schema
//! here, and report every shape problem as a [`ShapeProblem`] with the same paths as
//! [`RobotReport`](super::RobotReport) uses (`legs[3].limits.tibia.max_rate`). Only a file whose
//! shape is right goes on to the value checks of [`RobotSpec::validate_all`](super::RobotSpec::validate_all).
//!
//! The schema below mirrors the serde form of `RobotSpec` field for field; the tests check that
//! every preset, serialised to either format, passes it, and that a file it passes deserialises.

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

/// A field of a table in the schema: its name, whether it must be there (an optional one may be
/// absent or null), and its shape.
struct Field {
    name: &'static str,
    required: bool,
    shape: Shape,
}

enum Shape {
    Number,
    /// A list of exactly this many numbers.
    Numbers(usize),
    /// One of these strings.
    OneOf(&'static [&'static str]),
    Table(&'static [Field]),
}

const fn req(name: &'static str, shape: Shape) -> Field {
    Field {
        name,
        required: true,
        shape,
    }
}

const JOINT: &[Field] = &[
    req("min", Shape::Number),
    req("max", Shape::Number),
    req("max_rate", Shape::Number),
    Field {
        name: "max_acceleration",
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

const LEG: &[Field] = &[
    req("mount", Shape::Numbers(3)),
    req("mount_yaw", Shape::Number),
    req("side", Shape::OneOf(&["left", "right"])),
    req("links", Shape::Table(LINKS)),
    req("limits", Shape::Table(THREE_JOINTS)),
];

/// Every shape problem of a robot description with `legs` legs: in the schema's order, each
/// table's unknown fields after its known ones.
pub(crate) fn shape_problems(root: &Node<'_>, legs: usize) -> Vec<ShapeProblem> {
    let mut out = Vec::new();
    let Some(fields) = table(&mut out, root, "the description") else {
        return out;
    };
    match fields.iter().find(|(k, _)| *k == "legs") {
        None => report(&mut out, "legs", "missing".into()),
        Some((_, Node::List(items))) => {
            if items.len() != legs {
                report(
                    &mut out,
                    "legs",
                    format!("expected exactly {legs} legs, found {}", items.len()),
                );
            }
            for (i, leg) in items.iter().enumerate() {
                check(&mut out, leg, &format!("legs[{i}]"), &Shape::Table(LEG));
            }
        }
        Some((_, other)) => report(
            &mut out,
            "legs",
            format!("expected a list of legs, found {}", other.kind()),
        ),
    }
    for (key, _) in fields {
        if *key != "legs" {
            report(&mut out, key, "unknown field; expected only `legs`".into());
        }
    }
    out
}

fn report(out: &mut Vec<ShapeProblem>, path: &str, message: String) {
    out.push(ShapeProblem {
        path: path.into(),
        message,
    });
}

fn table<'n, 'a>(
    out: &mut Vec<ShapeProblem>,
    node: &'n Node<'a>,
    path: &str,
) -> Option<&'n [(&'a str, Node<'a>)]> {
    match node {
        Node::Table(fields) => Some(fields),
        other => {
            report(
                out,
                path,
                format!("expected a table, found {}", other.kind()),
            );
            None
        }
    }
}

fn check(out: &mut Vec<ShapeProblem>, node: &Node<'_>, path: &str, shape: &Shape) {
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
                    check(out, item, &format!("{path}[{k}]"), &Shape::Number);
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
        Shape::Table(schema) => {
            let Some(fields) = table(out, node, path) else {
                return;
            };
            for f in schema.iter() {
                let here = format!("{path}.{}", f.name);
                match fields.iter().find(|(k, _)| *k == f.name) {
                    // An optional field may also be written as null (JSON's form of `None`).
                    Some((_, Node::Other("null"))) if !f.required => {}
                    Some((_, v)) => check(out, v, &here, &f.shape),
                    None if f.required => report(out, &here, "missing".into()),
                    None => {}
                }
            }
            for (key, _) in fields {
                if !schema.iter().any(|f| f.name == *key) {
                    let names: Vec<&str> = schema.iter().map(|f| f.name).collect();
                    report(
                        out,
                        &format!("{path}.{key}"),
                        format!("unknown field; expected one of {}", names.join(", ")),
                    );
                }
            }
        }
    }
}

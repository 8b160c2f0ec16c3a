#![doc = include_str!("../docs/model.md")]

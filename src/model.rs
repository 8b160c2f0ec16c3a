//! The model placeholder.

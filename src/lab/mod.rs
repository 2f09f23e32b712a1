//! Lab code, compiled only with the `lab` feature (the tests, examples and fuzz targets turn it
//! on): generators of the numerical hard cases, the fuzz targets' helpers, and
//! the CPU traversal's visit counts.

pub mod fuzzing;
pub mod hardcases;
pub mod visit_counts;

//! Lab code, compiled only with the `lab` feature (the tests, examples and fuzz targets turn it
//! on): generators of the numerical hard cases and the fuzz targets' helpers.

pub mod fuzzing;
pub mod hardcases;

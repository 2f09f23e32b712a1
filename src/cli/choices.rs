//! The plain choices (src/choices.rs) as clap values: their names and help from the one table
//! the scene reader also reads.

use crate::choices::{Accel, BackendChoice, CpuPath, PipelineChoice, Precision, ShadowPattern, TriangleTest};
use clap::builder::PossibleValue;

macro_rules! value_enum {
    ($($t:ty),*) => {$(
        impl clap::ValueEnum for $t {
            fn value_variants<'a>() -> &'a [Self] {
                <$t>::ALL
            }

            fn to_possible_value(&self) -> Option<PossibleValue> {
                let value = PossibleValue::new(self.name());
                Some(if self.help().is_empty() { value } else { value.help(self.help()) })
            }
        }
    )*};
}

value_enum!(Accel, BackendChoice, CpuPath, PipelineChoice, Precision, ShadowPattern, TriangleTest);

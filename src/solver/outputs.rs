//! Outputs laid out by a typed struct, not by list position.
//!
//! [`outputs!`](crate::outputs) declares a solver's output specs and a struct
//! with one `Option<f64>` field per output, in the same order, from one list:
//! a solver fills the struct by field name, and `values()` gives the vector
//! aligned with the specs (the results columns). A missing or misspelt field
//! is a compile error.

/// Declare a solver's outputs: `outputs! { struct Outputs in OUTPUTS { NAME:
/// SPEC, … } }` defines `static OUTPUTS: &[OutputSpec]` (the specs, in order)
/// and `struct Outputs { NAME: Option<f64>, … }` with `values()`. Each field
/// is named as its output (`T_peak`); a spec whose `name` is other text fails
/// the build.
#[macro_export]
macro_rules! outputs {
    (
        $(#[$meta:meta])*
        $vis:vis struct $ty:ident in $specs:ident {
            $($field:ident : $spec:expr),* $(,)?
        }
    ) => {
        $(#[$meta])*
        #[allow(non_snake_case)]
        #[derive(Debug, Clone, Copy, Default, PartialEq)]
        $vis struct $ty {
            $(pub $field: Option<f64>,)*
        }

        static $specs: &[$crate::solver::OutputSpec] = &[$($spec),*];

        const _: () = {
            $(assert!(
                $crate::solver::same_text(stringify!($field), $crate::solver::literal(&($spec).name)),
                concat!("output field `", stringify!($field), "` and its spec's name differ")
            );)*
        };

        impl $ty {
            /// The field names, in spec order.
            #[allow(dead_code)]
            pub const NAMES: &'static [&'static str] = &[$(stringify!($field)),*];

            /// The values aligned with the output specs (SI; `None` where
            /// an output does not apply).
            pub fn values(self) -> Vec<Option<f64>> {
                vec![$(self.$field),*]
            }
        }
    };
}

//! Stages that later issues build. They are in the plan (so `gbm2d status` shows them) but never
//! run: the executor reports them as not implemented and writes nothing for them.

use crate::error::{Error, Result};
use crate::pipeline::cache::Outputs;
use crate::pipeline::stage::{Context, Stage};

macro_rules! pending {
    ($($ty:ident, $name:expr, $issue:expr;)*) => {$(
        #[doc = concat!("The ", $name, " stage (", $issue, ").")]
        pub struct $ty;
        impl Stage for $ty {
            const NAME: &'static str = $name;
            const VERSION: u32 = 0;
            fn run(_: &Context) -> Result<Outputs> {
                Err(Error::NotImplemented { stage: $name, issue: $issue })
            }
        }
    )*};
}

pending! {
    Report, "report", "issue 7";
}

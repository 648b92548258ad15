//! The master library: loading and checking systems, running them, the
//! coupling algorithms, failures that name what failed.

mod allocations;
mod federation;
mod master;

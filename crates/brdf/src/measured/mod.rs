//! Measured BRDFs: readers (and, for MERL, a writer) of the common measurement formats, and
//! the conversions they need.
//!
//! - [`merl`]: the MERL database's `.binary` files, a [`Brdf`](crate::Brdf) of their own
//!   ([`Merl`](merl::Merl)) on Rusinkiewicz's half/difference angles ([`rusinkiewicz`]).
//!
//! Every reader returns a [`BrdfError`](crate::BrdfError) naming the file and the line or byte
//! offset at fault, and never panics, whatever the bytes.

pub mod merl;
pub mod rusinkiewicz;

pub use merl::Merl;

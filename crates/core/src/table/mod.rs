//! Plain tables, for every layer: [`csv`] reads numeric CSV files (a
//! header, then rows of finite numbers: measured profiles, comfort
//! records), [`input`] reads a user's input file (regular files of bounded
//! size only), [`text`] renders aligned text tables (every table the CLI
//! prints). A leaf: it uses nothing else of the crate.

pub mod csv;
pub mod input;
pub mod text;

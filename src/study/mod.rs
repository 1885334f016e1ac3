//! Studies: whole analyses as one command.

pub mod thesis;

//! imucheck's integration tests: one binary, one module per concern.

mod oracle;
mod oracle_units;

//! Workspace tests, by topic. They read only `hands/` and `objects/` and use fixed seeds.

mod cli_quality;
mod objects;
mod shared_data;

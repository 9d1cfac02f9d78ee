//! Workspace tests, by topic. They read only `hands/` and `objects/` and use fixed seeds.

mod cli_plan;
mod cli_quality;
mod hands;
mod objects;
mod shared_collision;
mod shared_data;
mod shared_hands;
mod shared_planner;

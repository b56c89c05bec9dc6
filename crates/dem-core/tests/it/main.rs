//! dem-core's integration tests: physics against analytic results, properties against
//! brute force, bad input against the exact error.

mod bad_input;
mod bonds;
mod cohesion;
mod common;
mod energy;
mod equilibrium;
mod hertz_mindlin;
mod impact;
mod incline;
mod mesh_walls;
mod properties;
mod rolling;
mod sliding;
mod strength_reduction;
mod threads;
mod time_step;

//! Overtake: a Frenet-frame sampling-based racing planner whose cost weights are chosen by a
//! reinforcement-learning agent, with a multi-car simulator, for the browser and the command line.
//!
//! Module dependencies point one way: `geometry` ← `track` ← (planner, sim, rl) ← `web` / the CLI.
//! Units are SI throughout (m, s, rad, m/s, m/s²).

pub mod dynamics;
pub mod fuzz_entry;
pub mod geometry;
pub mod history;
pub mod planner;
pub mod results;
pub mod rl;
pub mod rng;
pub mod sim;
pub mod track;
pub mod vehicle;
pub mod view;

#[cfg(target_arch = "wasm32")]
pub mod web;

//! Set-ups shared by several benchmarks and tests (not benchmarks themselves, not in
//! [`crate::benchmarks::all`]): the unresolved coupled box of seed sections 4.2.1-4.2.2.3
//! ([`unresolved_scene`]) and the free resolved sphere settling from rest
//! ([`free_settling`]), and the resolved benchmarks' scenes built and stepped to a steady
//! state through the scene driver ([`resolved_scene`]). Import them as `proppant_validation::setups::free_settling`.

pub mod free_settling;
pub mod resolved_scene;
pub mod unresolved_scene;

//! Parachute opening loads: "Effect of Suspension Line Elasticity on Parachute Loads".

pub mod linear;
pub mod two_body;

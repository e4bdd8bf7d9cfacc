//! Solar deflection of thin-walled booms: "Solar Deflection of Thin-Walled
//! Cylindrical, Extendible Structures" and its erratum (σ, not α).

pub mod solar;

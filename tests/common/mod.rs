pub mod corpus;
pub mod gen;
pub mod plan;
pub mod reference;
pub mod rng;
pub mod sbcl;

pub mod corpus;
pub mod gen;
pub mod plan;
pub mod reference;
pub mod sbcl;

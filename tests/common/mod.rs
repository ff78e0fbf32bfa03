pub mod gen;
pub mod reference;
pub mod sbcl;

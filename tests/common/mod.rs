pub mod gen;
pub mod reference;

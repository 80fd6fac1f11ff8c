//! The vehicle side of the tire: what a multibody model needs each step to
//! drive the tires. The contact of a toroidal tire with a flat road
//! (`contact`), MuJoCo's state arrays read and written (`multibody`), the
//! rigid rolling contact of the benchmark bicycle (`rolling`), and the
//! wheels of a bike stepped together (`wheels`).

pub mod contact;
pub mod multibody;
pub mod rolling;
pub mod wheels;

//! The vehicle side of the tire: what a multibody model needs each step to
//! drive the tires. The contact of a toroidal tire with a flat road
//! (`contact`), MuJoCo's state arrays read and written (`multibody`), the
//! rigid rolling contact of the benchmark bicycle (`rolling`), the wheels
//! on that contact stepped together (`wheels`), the virtual rider (`rider`),
//! and a whole bike's forces on its tires, one call per step (`bike`).

pub mod bike;
pub mod contact;
pub mod multibody;
pub mod rider;
pub mod rolling;
pub mod wheels;

//! Vectors, quaternions and matrices generic over the scalar (glam's names).

mod mat3;
mod quat;
mod vec3;

pub use mat3::Mat3;
pub use quat::Quat;
pub use vec3::Vec3;

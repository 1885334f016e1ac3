//! Three-component vectors of lanes: `V3 { x, y, z }` with each component an `F64v`.

use crate::F64v;
use std::ops::{Add, Mul, Neg, Sub};

#[derive(Clone, Copy, Debug)]
pub struct V3 {
    pub x: F64v,
    pub y: F64v,
    pub z: F64v,
}

impl V3 {
    #[inline(always)]
    pub fn new(x: F64v, y: F64v, z: F64v) -> Self {
        Self { x, y, z }
    }
    #[inline(always)]
    pub fn splat(v: [f64; 3]) -> Self {
        Self::new(F64v::splat(v[0]), F64v::splat(v[1]), F64v::splat(v[2]))
    }
    #[inline(always)]
    pub fn dot(self, o: V3) -> F64v {
        self.x.mul_add(o.x, self.y.mul_add(o.y, self.z * o.z))
    }
    #[inline(always)]
    pub fn cross(self, o: V3) -> V3 {
        V3::new(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }
    #[inline(always)]
    pub fn norm2(self) -> F64v {
        self.dot(self)
    }
    #[inline(always)]
    pub fn norm(self) -> F64v {
        self.norm2().sqrt()
    }
    #[inline(always)]
    pub fn scale(self, s: F64v) -> V3 {
        V3::new(self.x * s, self.y * s, self.z * s)
    }
    /// `self + o * s`, fused.
    #[inline(always)]
    pub fn add_scaled(self, o: V3, s: F64v) -> V3 {
        V3::new(
            o.x.mul_add(s, self.x),
            o.y.mul_add(s, self.y),
            o.z.mul_add(s, self.z),
        )
    }
    /// One plain array per lane (the inverse of [`Self::lane`]).
    #[inline]
    pub fn from_lanes(lanes: [[f64; 3]; crate::LANES]) -> Self {
        Self::new(
            F64v::new(lanes.map(|x| x[0])),
            F64v::new(lanes.map(|x| x[1])),
            F64v::new(lanes.map(|x| x[2])),
        )
    }
    /// Lane `i` as a plain array.
    #[inline]
    pub fn lane(self, i: usize) -> [f64; 3] {
        [
            self.x.to_array()[i],
            self.y.to_array()[i],
            self.z.to_array()[i],
        ]
    }
    /// Per-lane choice: where `mask` is set take `self`, else `other`.
    #[inline(always)]
    pub fn select(mask: F64v, a: V3, b: V3) -> V3 {
        V3::new(
            mask.select(a.x, b.x),
            mask.select(a.y, b.y),
            mask.select(a.z, b.z),
        )
    }
}

impl Add for V3 {
    type Output = V3;
    #[inline(always)]
    fn add(self, o: V3) -> V3 {
        V3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}
impl Sub for V3 {
    type Output = V3;
    #[inline(always)]
    fn sub(self, o: V3) -> V3 {
        V3::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}
impl Neg for V3 {
    type Output = V3;
    #[inline(always)]
    fn neg(self) -> V3 {
        V3::new(-self.x, -self.y, -self.z)
    }
}
impl Mul<F64v> for V3 {
    type Output = V3;
    #[inline(always)]
    fn mul(self, s: F64v) -> V3 {
        self.scale(s)
    }
}

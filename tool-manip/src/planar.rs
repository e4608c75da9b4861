//! Planar vectors (m or N) and the rotation R(θ): written once, used by the mechanics'
//! consumers, the plant, the MPC's command and the estimator.

/// A planar vector (m or N).
pub type Vec2 = [f64; 2];

pub fn add(a: Vec2, b: Vec2) -> Vec2 {
    [a[0] + b[0], a[1] + b[1]]
}

pub fn sub(a: Vec2, b: Vec2) -> Vec2 {
    [a[0] - b[0], a[1] - b[1]]
}

pub fn scale(k: f64, a: Vec2) -> Vec2 {
    [k * a[0], k * a[1]]
}

pub fn dot(a: Vec2, b: Vec2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// 2D cross product a × b = a_x b_y − a_y b_x (MODEL.md §2.1).
pub fn cross(a: Vec2, b: Vec2) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

pub fn norm(a: Vec2) -> f64 {
    a[0].hypot(a[1])
}

/// z × a: a rotated by +90°. d/dθ (R(θ) r) = perp(R(θ) r).
pub fn perp(a: Vec2) -> Vec2 {
    [-a[1], a[0]]
}

/// R(θ) a.
pub fn rotate(theta_rad: f64, a: Vec2) -> Vec2 {
    let (s, c) = theta_rad.sin_cos();
    [c * a[0] - s * a[1], s * a[0] + c * a[1]]
}

//! The six sections of a scenario, each declared once by [`section!`]: the resolved struct (with
//! its P0 default), the partial "patch" read from TOML and overrides, and the key table all come
//! from the same field list, so they cannot drift apart.

use std::f64::consts::{FRAC_PI_2, PI, SQRT_2};

use serde::{Deserialize, Serialize};

use super::keys::KeyDoc;

/// Collects every floating-point number of a field under its dotted key (for the NaN check).
pub(crate) trait Numbers {
    fn push_numbers(&self, key: &'static str, out: &mut Vec<(&'static str, f64)>);
}

impl Numbers for f64 {
    fn push_numbers(&self, key: &'static str, out: &mut Vec<(&'static str, f64)>) {
        out.push((key, *self));
    }
}

impl Numbers for [f64; 2] {
    fn push_numbers(&self, key: &'static str, out: &mut Vec<(&'static str, f64)>) {
        out.extend(self.iter().map(|&value| (key, value)));
    }
}

impl Numbers for usize {
    fn push_numbers(&self, _key: &'static str, _out: &mut Vec<(&'static str, f64)>) {}
}

/// Declares a section: `Name, Patch, "toml_name" [, base] { /// meaning \n field: Type = P0, "unit"; ... }`.
/// The optional `base` adds the `base = "id"` key of sections that have a catalogue.
macro_rules! section {
    (
        $(#[doc = $section_doc:literal])*
        $name:ident, $patch:ident, $section:literal $(, $base:ident)? {
            $( #[doc = $doc:literal] $field:ident : $ty:ty = $default:expr, $unit:literal; )+
        }
    ) => {
        $(#[doc = $section_doc])*
        #[derive(Clone, Debug, PartialEq, Serialize)]
        pub struct $name {
            $( #[doc = $doc] pub $field: $ty, )+
        }

        impl Default for $name {
            /// The canonical scenario P0 (MODEL.md §2.8).
            fn default() -> Self {
                Self { $( $field: $default, )+ }
            }
        }

        impl $name {
            /// TOML name of the section.
            pub const NAME: &'static str = $section;

            /// Dotted key, unit and meaning of every field, in declaration order.
            pub const KEYS: &'static [KeyDoc] = &[
                $( KeyDoc::new(concat!($section, ".", stringify!($field)), $unit, $doc), )+
            ];

            pub(crate) fn push_numbers(&self, out: &mut Vec<(&'static str, f64)>) {
                $( Numbers::push_numbers(
                    &self.$field, concat!($section, ".", stringify!($field)), out); )+
            }
        }

        /// A partial section as written in TOML or an override: absent fields keep their value.
        #[derive(Clone, Debug, Default, Deserialize)]
        #[serde(deny_unknown_fields, expecting = "a table of keys")]
        pub(crate) struct $patch {
            $( pub(crate) $base: Option<String>, )?
            $( pub(crate) $field: Option<$ty>, )+
        }

        impl $patch {
            pub(crate) fn apply_fields(&self, section: &mut $name) {
                $( if let Some(value) = &self.$field { section.$field = *value; } )+
            }
        }
    };
}

section! {
    /// The object: a rectangle pivoting about its bottom-left corner A (MODEL.md §2.2).
    ObjectSection, ObjectPatch, "object", base {
        /// w: width along the bottom edge (A → bottom-right corner)
        width_m: f64 = 0.10, "m";
        /// h: height (B = (w, h) in Σ_O is the vertex the tool pushes)
        height_m: f64 = 0.15, "m";
        /// m_O: object mass
        mass_kg: f64 = 0.30, "kg";
        /// c: COM in Σ_O from the pivot A; set to the centre (w/2, h/2) whenever width_m or height_m is given without com_m
        com_m: [f64; 2] = [0.05, 0.075], "m";
        /// ρ: tangent of the half-angle of the vertex cone (4) at B (1 for a rectangle)
        vertex_rho: f64 = 1.0, "1";
        /// p_A: pivot corner A in Σ_W (y_A = floor height)
        pivot_m: [f64; 2] = [0.0, 0.0], "m";
    }
}

section! {
    /// The tool: a rigid stick whose tip plane P touches the vertex B (MODEL.md §2.2, R4).
    ToolSection, ToolPatch, "tool", base {
        /// m_T: tool mass
        mass_kg: f64 = 0.05, "kg";
        /// s: grasp centre S in Σ_T (origin at the contact point c, y_T = normal of P into the object)
        grasp_m: [f64; 2] = [0.0, -0.20], "m";
        /// t: tool COM T in Σ_T
        com_m: [f64; 2] = [0.0, -0.15], "m";
        /// γ_T: angle of Σ_T relative to Σ_G at zero in-grasp slip (the bevel angle for T2)
        gamma_rad: f64 = 0.0, "rad";
        /// μ_B: friction between the tip plane P and the vertex B
        mu: f64 = 0.4, "1";
        /// t_w: width of the tip plane P (plant polygon, how far B may slide along P)
        tip_width_m: f64 = 0.010, "m";
        /// L_T: tool length along its axis (plant polygon)
        length_m: f64 = 0.30, "m";
        /// ℓ_C: gripper pad length along the tool axis (C1, C2 at S ∓ ℓ_C/2; no effect on the TO)
        pad_length_m: f64 = 0.02, "m";
    }
}

section! {
    /// The floor under the pivot A.
    FloorSection, FloorPatch, "floor", base {
        /// μ_A: floor friction at the pivot A
        mu: f64 = 0.5, "1";
    }
}

section! {
    /// The gripper's hold on the tool (MODEL.md §2.3, §2.6 R7, §2.13).
    GraspSection, GraspPatch, "grasp" {
        /// θ_S: in-grasp rotation, a parameter constant over a horizon (0 offline, measured online)
        theta_s_rad: f64 = 0.0, "rad";
        /// u_max: bound on |u_x| and |u_y| (pad friction square μ_C·2F_N/√2 = 15/√2)
        u_max_n: f64 = 15.0 / SQRT_2, "N";
        /// m_G,max: grasp moment bound, E6 becomes −m_G,max ≤ E6 ≤ m_G,max (0 = the paper's zero-moment grasp)
        moment_max_nm: f64 = 0.0, "N·m";
    }
}

section! {
    /// The trajectory optimisation (5): horizon, boundary conditions, rates and weights (§2.7-2.8).
    TaskSection, TaskPatch, "task" {
        /// N: number of knot intervals (knots k = 0..N; the plan lasts N·knot_period_s)
        knots: usize = 160, "1";
        /// θ_O,g: goal object angle in (0, π/2] (π/3 = 60°); defaults to the object's recommended goal when `object` names a catalogue entry
        // PI/3 (as `math.pi/3` in Python), 1 ulp below FRAC_PI_3: equals 60f64.to_radians(), so O1 reproduces P0.
        goal_theta_o_rad: f64 = PI / 3.0, "rad";
        /// θ_T,s: start tool angle (θ_O,0 = 0, so δ_0 = θ_T,s must lie in G1 [π/2+κ, π−κ]); π/2 + 10°
        start_theta_t_rad: f64 = FRAC_PI_2 + 10f64.to_radians(), "rad";
        /// Δ_O: rate bound |θ_O,k+1 − θ_O,k| ≤ Δ_O (R8)
        rate_theta_o_rad: f64 = 0.0075, "rad/knot";
        /// Δ_T: rate bound |θ_T,k+1 − θ_T,k| ≤ Δ_T (R8)
        rate_theta_t_rad: f64 = 0.03, "rad/knot";
        /// q_O: tracking weight of (θ_O,k − θ_O,g)², k = 1..N
        q_o: f64 = 100.0, "1/rad²";
        /// r: force weight, R = r·I₂ on ‖u_k‖², k = 0..N (must be positive definite)
        r: f64 = 0.01, "1/N²";
        /// duration of one knot interval (160 × 1.25 s = 200 s)
        knot_period_s: f64 = 1.25, "s";
    }
}

section! {
    /// Bounds of the sets 𝒳 and ℱ (MODEL.md §2.7).
    BoundsSection, BoundsPatch, "bounds" {
        /// F_max: bound on |f_Ax|, |f_t|, f_Ay and f_n
        f_max_n: f64 = 50.0, "N";
        /// f_n,min: minimum normal force at B (keeps the contact, R9)
        f_n_min_n: f64 = 0.5, "N";
        /// κ: supporting-line margin, G1: δ = θ_T − θ_O ∈ [π/2+κ, π−κ], in (0, π/4); 10°
        kappa_rad: f64 = 10f64.to_radians(), "rad";
        /// θ_O ∈ [−margin, θ_O,g + margin]
        theta_o_margin_rad: f64 = 0.05, "rad";
    }
}

impl ObjectPatch {
    /// Applies the fields and keeps the COM meaningful: a new size without a COM means "centred".
    pub(crate) fn apply(&self, section: &mut ObjectSection) {
        self.apply_fields(section);
        let resized = self.width_m.is_some() || self.height_m.is_some();
        if resized && self.com_m.is_none() {
            section.com_m = [section.width_m / 2.0, section.height_m / 2.0];
        }
    }
}

//! Contact candidates of one step (MODEL.md §3.2 "Contacts"): vertex–floor and vertex–edge
//! pairs within the detection tolerance, each with its signed gap φ, unit normal and the
//! linearised normal and tangential rows J_n, J_t over Δq.
//!
//! Conventions of a contact between a *vertex body* (owning the vertex) and an *edge body*
//! (the floor or the other polygon):
//! * the normal n points from the edge body into the vertex body, so φ + J_n Δq ≥ 0 is
//!   "no penetration" and the normal force on the vertex body is +f_n n;
//! * the tangent is t = n rotated by −90° (as x_T is y_T rotated by −90°, MODEL.md §2.2), and
//!   the tangential force on the vertex body is f_t t; the edge body receives the opposite;
//! * J_n Δq = n·(Δp_vertex − Δp_edge point), with the edge point a material point of the edge
//!   body at the closest point (the floor does not move).

use super::geometry::{
    arm, directional_row, dot, norm, scale, sub, Polygon, Vec2, POLYGON_VERTICES,
};
use super::state::{Body, PlantState, NQ};

/// Which features touch. Vertex and edge numbers are those of [`Polygon::object`] and
/// the tool polygon (object vertex 0 = A, 2 = B; tool vertices 0, 1 = the ends of the tip face,
/// tool edge 0 = the tip face in P).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ContactPair {
    /// An object vertex on the floor (μ_A).
    FloorObject { vertex: usize },
    /// A tool vertex on the floor (μ_B).
    FloorTool { vertex: usize },
    /// A vertex of `vertex_body` against edge `edge` of the other body (μ_B).
    ToolObject {
        vertex_body: Body,
        vertex: usize,
        edge: usize,
    },
}

impl ContactPair {
    /// Whether this is a tool–object contact (the one whose loss is the paper's failure).
    pub fn is_tool_object(&self) -> bool {
        matches!(self, Self::ToolObject { .. })
    }
}

/// One linearised contact candidate.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Contact {
    pub pair: ContactPair,
    pub mu: f64,
    /// Signed gap φ (m), negative when penetrating.
    pub gap_m: f64,
    /// The vertex, in Σ_W, at the start of the step.
    pub point_world_m: Vec2,
    /// Unit normal in Σ_W, from the edge body into the vertex body.
    pub normal: Vec2,
    /// Row J_n over Δq (m per unit Δq).
    pub jn: [f64; NQ],
    /// Row J_t over Δq, along t = n rotated by −90°.
    pub jt: [f64; NQ],
}

/// Tangent of a contact normal: n rotated by −90°.
pub(crate) fn tangent(normal: Vec2) -> Vec2 {
    [normal[1], -normal[0]]
}

/// Everything contact detection needs that does not change from step to step.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ContactGeometry {
    pub object: Polygon,
    pub tool: Polygon,
    pub floor_height_m: f64,
    pub floor_mu: f64,
    pub tool_mu: f64,
    pub tolerance_m: f64,
}

/// The closest boundary feature of a convex polygon to a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Closest {
    /// Signed distance: > 0 outside, < 0 inside (penetration depth).
    pub gap_m: f64,
    /// Closest point on the boundary.
    pub point: Vec2,
    /// Unit normal from the polygon towards the query point (outward).
    pub normal: Vec2,
    pub edge: usize,
}

/// Signed distance from `p` to the boundary of a convex CCW polygon given in Σ_W.
///
/// Outside, the closest feature may be a vertex; the normal is then along the separation,
/// which is the correct linearisation of the gap around a rounded corner (a box corner sliding
/// off the 10 mm tip face must be free to drop past the tool's corner). Ties go to the lowest
/// edge index, so detection is deterministic.
pub(crate) fn closest_on_polygon(p: Vec2, poly: &[Vec2; POLYGON_VERTICES]) -> Closest {
    let mut inside = true;
    let mut best_line = (f64::NEG_INFINITY, 0usize, [0.0, 0.0]);
    let mut best_segment = (f64::INFINITY, 0usize, [0.0, 0.0]);
    for i in 0..POLYGON_VERTICES {
        let a = poly[i];
        let d = sub(poly[(i + 1) % POLYGON_VERTICES], a);
        let length = norm(d);
        let outward = scale(1.0 / length, [d[1], -d[0]]);
        let line_gap = dot(outward, sub(p, a));
        if line_gap > 0.0 {
            inside = false;
        }
        if line_gap > best_line.0 {
            best_line = (line_gap, i, outward);
        }
        let t = (dot(sub(p, a), d) / (length * length)).clamp(0.0, 1.0);
        let foot = [a[0] + t * d[0], a[1] + t * d[1]];
        let distance = norm(sub(p, foot));
        if distance < best_segment.0 {
            best_segment = (distance, i, foot);
        }
    }
    if inside {
        let (gap, edge, normal) = best_line;
        return Closest {
            gap_m: gap,
            point: sub(p, scale(gap, normal)),
            normal,
            edge,
        };
    }
    let (distance, edge, point) = best_segment;
    let normal = if distance > 1e-12 {
        scale(1.0 / distance, sub(p, point))
    } else {
        // On the boundary: the edge's own outward normal.
        let d = sub(poly[(edge + 1) % POLYGON_VERTICES], poly[edge]);
        scale(1.0 / norm(d), [d[1], -d[0]])
    };
    Closest {
        gap_m: distance,
        point,
        normal,
        edge,
    }
}

/// Rebuilds the contact lists at `state` (MODEL.md §3.2): every object and tool vertex against
/// the floor, every object vertex against the tool, every tool vertex against the object (16
/// pairs). Pairs whose gap is below the tolerance go to `near` (the program's contacts), the
/// rest to `far`, which the driver checks against the step it took (see
/// `Plant::promote_overrun_contacts`). Reuses the vectors' allocations.
pub(crate) fn detect(
    geometry: &ContactGeometry,
    state: &PlantState,
    near: &mut Vec<Contact>,
    far: &mut Vec<Contact>,
) {
    near.clear();
    far.clear();
    let mut sort = |contact: Contact| {
        if contact.gap_m < geometry.tolerance_m {
            near.push(contact);
        } else {
            far.push(contact);
        }
    };
    let object_pose = state.object();
    let tool_pose = state.tool();
    let object_world = geometry.object.world(object_pose);
    let tool_world = geometry.tool.world(tool_pose);
    for (vertex, &p) in object_world.iter().enumerate() {
        let pair = ContactPair::FloorObject { vertex };
        sort(floor_contact(geometry, pair, Body::Object, object_pose, p));
    }
    for (vertex, &p) in tool_world.iter().enumerate() {
        let pair = ContactPair::FloorTool { vertex };
        sort(floor_contact(geometry, pair, Body::Tool, tool_pose, p));
    }
    let bodies = [
        (Body::Object, &object_world, Body::Tool, &tool_world),
        (Body::Tool, &tool_world, Body::Object, &object_world),
    ];
    for (vertex_body, vertices, edge_body, edges) in bodies {
        for (vertex, &p) in vertices.iter().enumerate() {
            let closest = closest_on_polygon(p, edges);
            let pair = ContactPair::ToolObject {
                vertex_body,
                vertex,
                edge: closest.edge,
            };
            let mu = geometry.tool_mu;
            sort(body_contact(
                state,
                pair,
                mu,
                vertex_body,
                edge_body,
                p,
                &closest,
            ));
        }
    }
}

fn floor_contact(
    geometry: &ContactGeometry,
    pair: ContactPair,
    body: Body,
    pose: [f64; 3],
    p: Vec2,
) -> Contact {
    let normal = [0.0, 1.0];
    let mu = match body {
        Body::Object => geometry.floor_mu,
        Body::Tool => geometry.tool_mu,
    };
    let mut contact = Contact {
        pair,
        mu,
        gap_m: p[1] - geometry.floor_height_m,
        point_world_m: p,
        normal,
        jn: [0.0; NQ],
        jt: [0.0; NQ],
    };
    add_point_rows(&mut contact, body.offset(), arm(pose, p), 1.0);
    contact
}

fn body_contact(
    state: &PlantState,
    pair: ContactPair,
    mu: f64,
    vertex_body: Body,
    edge_body: Body,
    p: Vec2,
    closest: &Closest,
) -> Contact {
    let mut contact = Contact {
        pair,
        mu,
        gap_m: closest.gap_m,
        point_world_m: p,
        normal: closest.normal,
        jn: [0.0; NQ],
        jt: [0.0; NQ],
    };
    let vertex_arm = arm(state.body(vertex_body), p);
    let edge_arm = arm(state.body(edge_body), closest.point);
    add_point_rows(&mut contact, vertex_body.offset(), vertex_arm, 1.0);
    add_point_rows(&mut contact, edge_body.offset(), edge_arm, -1.0);
    contact
}

/// Adds `sign ·(n, t)·∂p/∂q_b` of the material point at `point_arm` of the body at `offset`.
fn add_point_rows(contact: &mut Contact, offset: usize, point_arm: Vec2, sign: f64) {
    let n_row = directional_row(contact.normal, point_arm);
    let t_row = directional_row(tangent(contact.normal), point_arm);
    for k in 0..3 {
        contact.jn[offset + k] += sign * n_row[k];
        contact.jt[offset + k] += sign * t_row[k];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::state::{OBJECT, TOOL};

    const SQUARE: [Vec2; 4] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];

    #[test]
    fn signed_distance_to_a_square() {
        let c = closest_on_polygon([0.5, -0.2], &SQUARE);
        assert!((c.gap_m - 0.2).abs() < 1e-15 && c.edge == 0 && c.normal == [0.0, -1.0]);
        let c = closest_on_polygon([0.9, 0.5], &SQUARE);
        assert!((c.gap_m + 0.1).abs() < 1e-15 && c.edge == 1 && c.normal == [1.0, 0.0]);
        // Corner region: the normal points from the corner to the point.
        let c = closest_on_polygon([1.3, 1.4], &SQUARE);
        assert!((c.gap_m - 0.5).abs() < 1e-15);
        assert!((c.normal[0] - 0.6).abs() < 1e-15 && (c.normal[1] - 0.8).abs() < 1e-15);
    }

    /// The rows are the derivative of the gap: compare J_n Δq with a finite difference of φ
    /// for a vertex on the tool's tip face.
    #[test]
    fn normal_row_is_the_gap_derivative() {
        let geometry = ContactGeometry {
            object: Polygon::object(0.1, 0.15),
            tool: Polygon::tool(&crate::tool::ToolGeometry::t1()).unwrap(),
            floor_height_m: 0.0,
            floor_mu: 0.5,
            tool_mu: 0.4,
            tolerance_m: 0.004,
        };
        let mut state = PlantState { q: [0.0; NQ] };
        state.set_block(OBJECT, [0.0, 0.0, 0.05]);
        let b = crate::plant::geometry::to_world(state.object(), [0.1, 0.15]);
        let theta_t = 0.05 + 1.75;
        let c =
            crate::plant::geometry::add(b, crate::plant::geometry::rotate(theta_t, [0.001, 0.002]));
        state.set_block(TOOL, [c[0], c[1], theta_t]);
        let (mut contacts, mut far) = (Vec::new(), Vec::new());
        detect(&geometry, &state, &mut contacts, &mut far);
        assert_eq!(contacts.len() + far.len(), 16);
        let at_b = contacts
            .iter()
            .find(|k| {
                k.pair
                    == ContactPair::ToolObject {
                        vertex_body: Body::Object,
                        vertex: 2,
                        edge: 0,
                    }
            })
            .expect("B against the tip face");
        let dq = [0.0, 0.0, 0.0, 2e-7, -1e-7, 3e-7, 1e-7, 2e-7, -4e-7];
        let mut moved = state;
        for (q, d) in moved.q.iter_mut().zip(dq) {
            *q += d;
        }
        let b_moved = crate::plant::geometry::to_world(moved.object(), [0.1, 0.15]);
        let closest = closest_on_polygon(b_moved, &geometry.tool.world(moved.tool()));
        let predicted: f64 = at_b.gap_m + at_b.jn.iter().zip(dq).map(|(j, d)| j * d).sum::<f64>();
        assert!(
            (closest.gap_m - predicted).abs() < 1e-12,
            "{} {}",
            closest.gap_m,
            predicted
        );
    }
}

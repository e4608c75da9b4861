//! The catalogue of MODEL.md §3.8 (12 objects, 4 tools, 5 floors), shipped as `catalog.toml`
//! inside the crate and parsed once.

use std::sync::OnceLock;

use serde::{Deserialize, Serialize};

use super::error::ScenarioError;
use super::sections::{FloorPatch, ObjectPatch, ToolPatch};

/// A catalogue object: a rectangle pivoting about its bottom-left corner.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CatalogObject {
    pub id: String,
    pub name: String,
    pub width_m: f64,
    pub height_m: f64,
    /// Extent along z; unused by the planar model.
    pub depth_m: f64,
    pub mass_kg: f64,
    /// COM in Σ_O from the pivot A.
    pub com_m: [f64; 2],
    /// Recommended goal θ_O,g, used when a scenario names the object and sets no goal.
    pub goal_theta_o_rad: f64,
    pub note: String,
}

impl CatalogObject {
    /// c_x/h: the least floor friction μ_A that lets a horizontal push at B start the pivot (§4-1).
    pub fn min_floor_mu_to_start(&self) -> f64 {
        self.com_m[0] / self.height_m
    }

    /// The scenario fields this entry defines (every catalogue object is a rectangle, ρ = 1).
    pub(crate) fn patch(&self) -> ObjectPatch {
        ObjectPatch {
            width_m: Some(self.width_m),
            height_m: Some(self.height_m),
            mass_kg: Some(self.mass_kg),
            com_m: Some(self.com_m),
            vertex_rho: Some(1.0),
            ..ObjectPatch::default()
        }
    }
}

/// A catalogue tool, with its geometry already expressed in Σ_T.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CatalogTool {
    pub id: String,
    pub name: String,
    pub mass_kg: f64,
    /// μ_B.
    pub mu: f64,
    /// Bevel β of the tip plane against the axis normal (γ_T = β).
    pub bevel_rad: f64,
    /// s in Σ_T.
    pub grasp_m: [f64; 2],
    /// t in Σ_T.
    pub com_m: [f64; 2],
    pub gamma_rad: f64,
    pub tip_width_m: f64,
    pub length_m: f64,
}

impl CatalogTool {
    /// The scenario fields this entry defines (the pad length belongs to the gripper: kept).
    pub(crate) fn patch(&self) -> ToolPatch {
        ToolPatch {
            mass_kg: Some(self.mass_kg),
            grasp_m: Some(self.grasp_m),
            com_m: Some(self.com_m),
            gamma_rad: Some(self.gamma_rad),
            mu: Some(self.mu),
            tip_width_m: Some(self.tip_width_m),
            length_m: Some(self.length_m),
            ..ToolPatch::default()
        }
    }
}

/// A catalogue floor.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CatalogFloor {
    pub id: String,
    pub name: String,
    /// μ_A.
    pub mu: f64,
}

impl CatalogFloor {
    pub(crate) fn patch(&self) -> FloorPatch {
        FloorPatch {
            mu: Some(self.mu),
            ..FloorPatch::default()
        }
    }
}

/// The whole catalogue.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Catalog {
    pub objects: Vec<CatalogObject>,
    pub tools: Vec<CatalogTool>,
    pub floors: Vec<CatalogFloor>,
}

/// The catalogue, parsed from the embedded `catalog.toml` on first use.
pub fn catalog() -> &'static Catalog {
    static CATALOG: OnceLock<Catalog> = OnceLock::new();
    CATALOG.get_or_init(|| {
        // Crate data, not user input; the tests parse it, so this cannot fail in a release.
        parse(include_str!("catalog.toml")).expect("embedded catalog.toml is valid")
    })
}

/// The 12 objects O1..O12.
pub fn objects() -> &'static [CatalogObject] {
    &catalog().objects
}

/// The 4 tools T1..T4.
pub fn tools() -> &'static [CatalogTool] {
    &catalog().tools
}

/// The 5 floors S1..S5.
pub fn floors() -> &'static [CatalogFloor] {
    &catalog().floors
}

/// The object with this id (case-insensitive), or an error listing the valid ids.
pub fn object(id: &str) -> Result<&'static CatalogObject, ScenarioError> {
    find("object", objects(), id, |o| &o.id)
}

/// The tool with this id (case-insensitive), or an error listing the valid ids.
pub fn tool(id: &str) -> Result<&'static CatalogTool, ScenarioError> {
    find("tool", tools(), id, |t| &t.id)
}

/// The floor with this id (case-insensitive), or an error listing the valid ids.
pub fn floor(id: &str) -> Result<&'static CatalogFloor, ScenarioError> {
    find("floor", floors(), id, |s| &s.id)
}

fn find<T>(
    kind: &'static str,
    entries: &'static [T],
    id: &str,
    id_of: impl Fn(&T) -> &String,
) -> Result<&'static T, ScenarioError> {
    let wanted = id.trim();
    entries
        .iter()
        .find(|entry| id_of(entry).eq_ignore_ascii_case(wanted))
        .ok_or_else(|| ScenarioError::UnknownCatalogEntry {
            kind,
            id: id.to_owned(),
            valid: entries.iter().map(|entry| id_of(entry).clone()).collect(),
        })
}

// ---- the file format ------------------------------------------------------------------------

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CatalogFile {
    object: Vec<ObjectRow>,
    tool: Vec<ToolRow>,
    floor: Vec<FloorRow>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectRow {
    id: String,
    name: String,
    width_m: f64,
    height_m: f64,
    depth_m: f64,
    mass_kg: f64,
    com_m: Option<[f64; 2]>,
    goal_theta_o_deg: f64,
    #[serde(default)]
    note: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ToolRow {
    id: String,
    name: String,
    mass_kg: f64,
    mu: f64,
    bevel_deg: f64,
    grasp_distance_m: f64,
    com_distance_m: f64,
    tip_width_m: f64,
    length_m: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FloorRow {
    id: String,
    name: String,
    mu: f64,
}

fn parse(text: &str) -> Result<Catalog, toml::de::Error> {
    let file: CatalogFile = toml::from_str(text)?;
    Ok(Catalog {
        objects: file.object.into_iter().map(ObjectRow::into_entry).collect(),
        tools: file.tool.into_iter().map(ToolRow::into_entry).collect(),
        floors: file
            .floor
            .into_iter()
            .map(|row| CatalogFloor {
                id: row.id,
                name: row.name,
                mu: row.mu,
            })
            .collect(),
    })
}

impl ObjectRow {
    fn into_entry(self) -> CatalogObject {
        let centre = [self.width_m / 2.0, self.height_m / 2.0];
        CatalogObject {
            com_m: self.com_m.unwrap_or(centre),
            goal_theta_o_rad: self.goal_theta_o_deg.to_radians(),
            id: self.id,
            name: self.name,
            width_m: self.width_m,
            height_m: self.height_m,
            depth_m: self.depth_m,
            mass_kg: self.mass_kg,
            note: self.note,
        }
    }
}

impl ToolRow {
    /// Bevelled straight stick: axis a = (−sin β, −cos β), s = d_S·a, t = d_T·a, γ_T = β.
    fn into_entry(self) -> CatalogTool {
        let bevel_rad = self.bevel_deg.to_radians();
        let axis = [-bevel_rad.sin(), -bevel_rad.cos()];
        CatalogTool {
            grasp_m: along(axis, self.grasp_distance_m),
            com_m: along(axis, self.com_distance_m),
            bevel_rad,
            gamma_rad: bevel_rad,
            id: self.id,
            name: self.name,
            mass_kg: self.mass_kg,
            mu: self.mu,
            tip_width_m: self.tip_width_m,
            length_m: self.length_m,
        }
    }
}

/// d·a; adding 0.0 turns −0.0 into 0.0 so flat tools print as `0.0`.
fn along(axis: [f64; 2], distance_m: f64) -> [f64; 2] {
    [distance_m * axis[0] + 0.0, distance_m * axis[1] + 0.0]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn catalogue_parses_with_counts_12_4_5() {
        let parsed = parse(include_str!("catalog.toml")).unwrap();
        assert_eq!(parsed.objects.len(), 12);
        assert_eq!(parsed.tools.len(), 4);
        assert_eq!(parsed.floors.len(), 5);
        assert_eq!(objects().len(), 12);
        assert_eq!(tools().len(), 4);
        assert_eq!(floors().len(), 5);
    }

    #[test]
    fn ids_are_in_order_and_unique() {
        let ids: Vec<&str> = objects().iter().map(|o| o.id.as_str()).collect();
        let expected: Vec<String> = (1..=12).map(|i| format!("O{i}")).collect();
        assert_eq!(ids, expected);
        let ids: Vec<&str> = tools().iter().map(|t| t.id.as_str()).collect();
        assert_eq!(ids, ["T1", "T2", "T3", "T4"]);
        let ids: Vec<&str> = floors().iter().map(|s| s.id.as_str()).collect();
        assert_eq!(ids, ["S1", "S2", "S3", "S4", "S5"]);
    }

    #[test]
    fn spot_values_match_model_md() {
        let o7 = object("O7").unwrap();
        assert_eq!((o7.width_m, o7.height_m, o7.mass_kg), (0.03, 0.22, 0.5));
        assert_eq!(o7.com_m, [0.015, 0.11]);
        assert_eq!(object("O11").unwrap().com_m, [0.035, 0.045]);
        assert_eq!(object("O12").unwrap().com_m, [0.035, 0.06]);
        assert!(close(
            object("O1").unwrap().goal_theta_o_rad,
            60f64.to_radians(),
            1e-15
        ));
        assert!(close(
            object("O4").unwrap().goal_theta_o_rad,
            30f64.to_radians(),
            1e-15
        ));
        assert_eq!(floor("S4").unwrap().mu, 0.9);
        assert_eq!(floor("S1").unwrap().mu, 0.35);
    }

    #[test]
    fn tool_geometry_matches_model_md() {
        let t1 = tool("T1").unwrap();
        assert_eq!(
            (t1.grasp_m, t1.com_m, t1.gamma_rad),
            ([0.0, -0.20], [0.0, -0.15], 0.0)
        );
        let t2 = tool("T2").unwrap();
        assert!(close(t2.grasp_m[0], -0.0347, 1e-4) && close(t2.grasp_m[1], -0.1970, 1e-4));
        assert!(close(t2.com_m[0], -0.15 * 10f64.to_radians().sin(), 1e-15));
        assert!(close(t2.gamma_rad, 10f64.to_radians(), 1e-15));
        assert_eq!((t2.mu, t2.mass_kg, t2.tip_width_m), (0.6, 0.05, 0.010));
        let t3 = tool("T3").unwrap();
        assert_eq!(
            (t3.grasp_m, t3.com_m, t3.mass_kg, t3.mu),
            ([0.0, -0.10], [0.0, -0.10], 0.03, 0.4)
        );
        let t4 = tool("T4").unwrap();
        assert_eq!(
            (t4.grasp_m, t4.com_m, t4.mass_kg, t4.mu),
            ([0.0, -0.15], [0.0, -0.10], 0.08, 0.8)
        );
        assert_eq!(t4.tip_width_m, 0.040);
    }

    #[test]
    fn start_friction_column_matches_model_md() {
        let table = [
            0.33, 0.33, 0.35, 0.19, 0.50, 0.14, 0.07, 0.28, 0.25, 0.33, 0.35, 0.23,
        ];
        for (o, expected) in objects().iter().zip(table) {
            assert!(
                close(o.min_floor_mu_to_start(), expected, 0.005 + 1e-9),
                "{}",
                o.id
            );
        }
    }

    #[test]
    fn lookup_is_case_insensitive_and_lists_valid_ids() {
        assert_eq!(object("o3").unwrap().id, "O3");
        let err = tool("T9").unwrap_err();
        let text = err.to_string();
        assert!(
            text.contains("T9") && text.contains("T1, T2, T3, T4"),
            "{text}"
        );
        assert!(matches!(
            err,
            ScenarioError::UnknownCatalogEntry { kind: "tool", .. }
        ));
    }
}

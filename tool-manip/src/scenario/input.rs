//! The TOML shape of a scenario (every field optional, catalogue names allowed), resolving it
//! onto a base scenario, and `key=value` overrides, which are turned into the same shape so that
//! files and overrides share one code path and one set of field names.

use std::fmt;
use std::marker::PhantomData;

use serde::de::{self, MapAccess, Visitor};
use serde::{Deserialize, Deserializer};

use super::catalog;
use super::error::ScenarioError;
use super::keys::SECTIONS;
use super::sections::{
    BoundsPatch, FloorPatch, FloorSection, GraspPatch, ObjectPatch, ObjectSection, TaskPatch,
    ToolPatch, ToolSection,
};
use super::{GoalOrigin, Scenario};

/// A scenario as written: each section may be missing, partial, or (object, tool, floor) a
/// catalogue id.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ScenarioInput {
    object: Option<Entry<ObjectPatch>>,
    tool: Option<Entry<ToolPatch>>,
    floor: Option<Entry<FloorPatch>>,
    grasp: Option<GraspPatch>,
    task: Option<TaskPatch>,
    bounds: Option<BoundsPatch>,
}

/// `object = "O3"` or `[object] ...` (which may contain `base = "O3"`).
#[derive(Debug)]
enum Entry<P> {
    Named(String),
    Table(P),
}

impl<'de, P: Deserialize<'de>> Deserialize<'de> for Entry<P> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(EntryVisitor(PhantomData))
    }
}

struct EntryVisitor<P>(PhantomData<P>);

impl<'de, P: Deserialize<'de>> Visitor<'de> for EntryVisitor<P> {
    type Value = Entry<P>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a catalogue id such as \"O3\" or a table of fields")
    }

    fn visit_str<E: de::Error>(self, id: &str) -> Result<Self::Value, E> {
        Ok(Entry::Named(id.to_owned()))
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
        // Deserialising through the same map keeps toml's spans for unknown fields.
        P::deserialize(de::value::MapAccessDeserializer::new(map)).map(Entry::Table)
    }
}

/// A patch of a section that has a catalogue.
trait EntryPatch: Sized {
    type Section;
    fn base(&self) -> Option<&str>;
    fn from_catalogue(id: &str) -> Result<Self, ScenarioError>;
    fn apply_to(&self, section: &mut Self::Section);
}

impl EntryPatch for ObjectPatch {
    type Section = ObjectSection;
    fn base(&self) -> Option<&str> {
        self.base.as_deref()
    }
    fn from_catalogue(id: &str) -> Result<Self, ScenarioError> {
        Ok(catalog::object(id)?.patch())
    }
    fn apply_to(&self, section: &mut ObjectSection) {
        self.apply(section);
    }
}

impl EntryPatch for ToolPatch {
    type Section = ToolSection;
    fn base(&self) -> Option<&str> {
        self.base.as_deref()
    }
    fn from_catalogue(id: &str) -> Result<Self, ScenarioError> {
        Ok(catalog::tool(id)?.patch())
    }
    fn apply_to(&self, section: &mut ToolSection) {
        self.apply_fields(section);
    }
}

impl EntryPatch for FloorPatch {
    type Section = FloorSection;
    fn base(&self) -> Option<&str> {
        self.base.as_deref()
    }
    fn from_catalogue(id: &str) -> Result<Self, ScenarioError> {
        Ok(catalog::floor(id)?.patch())
    }
    fn apply_to(&self, section: &mut FloorSection) {
        self.apply_fields(section);
    }
}

/// Applies the catalogue entry (if named), then the explicit fields; returns the entry's id.
fn resolve_entry<P: EntryPatch>(
    entry: Option<Entry<P>>,
    section: &mut P::Section,
) -> Result<Option<String>, ScenarioError> {
    let (id, patch) = match entry {
        None => return Ok(None),
        Some(Entry::Named(id)) => (Some(id), None),
        Some(Entry::Table(patch)) => (patch.base().map(str::to_owned), Some(patch)),
    };
    if let Some(id) = &id {
        P::from_catalogue(id)?.apply_to(section);
    }
    if let Some(patch) = &patch {
        patch.apply_to(section);
    }
    Ok(id)
}

impl ScenarioInput {
    /// The scenario `base` with this input applied; `base` is P0 for files and the current
    /// scenario for overrides. Nothing is applied when an error is returned.
    pub(crate) fn resolve_onto(self, base: &Scenario) -> Result<Scenario, ScenarioError> {
        let mut out = base.clone();
        let object_id = resolve_entry(self.object, &mut out.object)?;
        resolve_entry(self.tool, &mut out.tool)?;
        resolve_entry(self.floor, &mut out.floor)?;
        if let Some(patch) = &self.grasp {
            patch.apply_fields(&mut out.grasp);
        }
        if let Some(patch) = &self.bounds {
            patch.apply_fields(&mut out.bounds);
        }
        let goal_given = self
            .task
            .as_ref()
            .is_some_and(|task| task.goal_theta_o_rad.is_some());
        if let Some(patch) = &self.task {
            patch.apply_fields(&mut out.task);
        }
        resolve_goal(&mut out, object_id.as_deref(), goal_given)?;
        Ok(out)
    }
}

/// An explicit goal always wins; otherwise a newly chosen catalogue object brings its
/// recommended goal, unless an earlier input had set the goal explicitly.
fn resolve_goal(
    out: &mut Scenario,
    object_id: Option<&str>,
    goal_given: bool,
) -> Result<(), ScenarioError> {
    if goal_given {
        out.goal_origin = GoalOrigin::Explicit;
    } else if let (Some(id), GoalOrigin::Implied) = (object_id, out.goal_origin) {
        out.task.goal_theta_o_rad = catalog::object(id)?.goal_theta_o_rad;
    }
    Ok(())
}

// ---- overrides ------------------------------------------------------------------------------

/// Parses `section.field=value` (or `section=value`) into a one-key [`ScenarioInput`].
pub(crate) fn override_input(spec: &str) -> Result<ScenarioInput, ScenarioError> {
    let bad = |source: Option<toml::de::Error>| ScenarioError::BadOverride {
        spec: spec.to_owned(),
        source: source.map(Box::new),
    };
    let (key, raw) = spec.split_once('=').ok_or_else(|| bad(None))?;
    let (section, field) = check_key(key.trim())?;
    let value = parse_value(raw.trim()).map_err(|e| bad(Some(e)))?;
    toml::Value::Table(nest(section, field, value))
        .try_into()
        .map_err(|err: toml::de::Error| bad(Some(err)))
}

/// Splits a dotted key and checks it against the key table.
fn check_key(key: &str) -> Result<(&str, Option<&str>), ScenarioError> {
    let (section_name, field) = match key.split_once('.') {
        Some((section, field)) => (section, Some(field)),
        None => (key, None),
    };
    let Some(section) = SECTIONS.iter().find(|s| s.name == section_name) else {
        return Err(ScenarioError::UnknownKey {
            key: key.to_owned(),
            valid: SECTIONS.iter().map(|s| s.name.to_owned()).collect(),
        });
    };
    let valid = section.valid_keys();
    if field.is_some() && !valid.iter().any(|k| k == key) {
        return Err(ScenarioError::UnknownKey {
            key: key.to_owned(),
            valid,
        });
    }
    Ok((section_name, field))
}

/// A TOML value; a bare word such as `O3` (quotes eaten by the shell) is taken as a string.
fn parse_value(raw: &str) -> Result<toml::Value, toml::de::Error> {
    match toml::Value::deserialize(toml::de::ValueDeserializer::new(raw)) {
        Ok(value) => Ok(value),
        Err(_) if is_bare_word(raw) => Ok(toml::Value::String(raw.to_owned())),
        Err(err) => Err(err),
    }
}

fn is_bare_word(raw: &str) -> bool {
    raw.starts_with(|c: char| c.is_ascii_alphabetic())
        && raw
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

fn nest(section: &str, field: Option<&str>, value: toml::Value) -> toml::Table {
    let inner = match field {
        Some(field) => toml::Value::Table(toml::Table::from_iter([(field.to_owned(), value)])),
        None => value,
    };
    toml::Table::from_iter([(section.to_owned(), inner)])
}

//! A strict reader for the project's own CSV files (no quoting): every row must have the
//! header's field count, and each value is looked up by column name, so errors can name the
//! file, the line and the column.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::error::AnimationError;

pub(crate) struct Table {
    path: PathBuf,
    columns: HashMap<String, usize>,
    /// (1-based line number, fields).
    rows: Vec<(usize, Vec<String>)>,
}

/// One row with its line number, for error messages.
pub(crate) struct Row<'a> {
    table: &'a Table,
    line: usize,
    fields: &'a [String],
}

impl Table {
    pub fn read(path: &Path) -> Result<Self, AnimationError> {
        let text = std::fs::read_to_string(path).map_err(|source| AnimationError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(path, &text)
    }

    pub fn parse(path: &Path, text: &str) -> Result<Self, AnimationError> {
        let mut lines = text.lines();
        let header = lines
            .next()
            .filter(|h| !h.trim().is_empty())
            .ok_or_else(|| AnimationError::invalid(path, Some(1), "the file is empty".into()))?;
        let columns: HashMap<String, usize> = header
            .split(',')
            .enumerate()
            .map(|(i, name)| (name.trim().to_owned(), i))
            .collect();
        let width = header.split(',').count();
        let mut rows = Vec::new();
        for (i, line) in lines.enumerate() {
            let number = i + 2;
            let fields: Vec<String> = line.split(',').map(str::to_owned).collect();
            if fields.len() != width {
                return Err(AnimationError::invalid(
                    path,
                    Some(number),
                    format!(
                        "{} fields where the header has {width} (truncated row?)",
                        fields.len()
                    ),
                ));
            }
            rows.push((number, fields));
        }
        if !text.ends_with('\n') && !rows.is_empty() {
            // Every writer ends the file with a newline: a missing one means a cut-off write.
            let line = rows.len() + 1;
            return Err(AnimationError::invalid(
                path,
                Some(line),
                "the last row has no line end (truncated file?)".into(),
            ));
        }
        if rows.is_empty() {
            return Err(AnimationError::invalid(
                path,
                None,
                "no data rows after the header".into(),
            ));
        }
        Ok(Self {
            path: path.to_path_buf(),
            columns,
            rows,
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Fails naming the first of `names` that the header lacks.
    pub fn require(&self, names: &[&str]) -> Result<(), AnimationError> {
        match names.iter().find(|n| !self.columns.contains_key(**n)) {
            Some(n) => Err(AnimationError::invalid(
                &self.path,
                Some(1),
                format!(
                    "the header has no column `{n}` (written by an older tool-manip? re-run it)"
                ),
            )),
            None => Ok(()),
        }
    }

    pub fn rows(&self) -> impl Iterator<Item = Row<'_>> {
        self.rows.iter().map(move |(line, fields)| Row {
            table: self,
            line: *line,
            fields,
        })
    }
}

impl Row<'_> {
    pub fn line(&self) -> usize {
        self.line
    }

    pub fn error(&self, reason: String) -> AnimationError {
        AnimationError::invalid(&self.table.path, Some(self.line), reason)
    }

    fn text(&self, name: &str) -> Result<&str, AnimationError> {
        let i = *self
            .table
            .columns
            .get(name)
            .ok_or_else(|| self.error(format!("no column `{name}`")))?;
        Ok(self.fields[i].trim())
    }

    /// A number that may be NaN (e.g. no estimate yet).
    pub fn number(&self, name: &str) -> Result<f64, AnimationError> {
        let text = self.text(name)?;
        text.parse::<f64>()
            .map_err(|_| self.error(format!("{name} = `{text}` is not a number")))
    }

    /// A number that must be finite.
    pub fn finite(&self, name: &str) -> Result<f64, AnimationError> {
        let value = self.number(name)?;
        if value.is_finite() {
            Ok(value)
        } else {
            Err(self.error(format!("{name} is {value}, expected a finite number")))
        }
    }

    pub fn flag(&self, name: &str) -> Result<bool, AnimationError> {
        match self.text(name)? {
            "true" => Ok(true),
            "false" => Ok(false),
            other => Err(self.error(format!("{name} = `{other}`, expected true or false"))),
        }
    }

    pub fn string(&self, name: &str) -> Result<String, AnimationError> {
        self.text(name).map(str::to_owned)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Table, AnimationError> {
        Table::parse(Path::new("x.csv"), text)
    }

    #[test]
    fn short_rows_and_cut_files_name_the_line() {
        let e = parse("a,b\n1,2\n3\n").err().unwrap().to_string();
        assert_eq!(
            e,
            "x.csv line 3: 1 fields where the header has 2 (truncated row?)"
        );
        let e = parse("a,b\n1,2\n3,4").err().unwrap().to_string();
        assert!(
            e.starts_with("x.csv line 3: the last row has no line end"),
            "{e}"
        );
        assert!(parse("").is_err());
        assert!(parse("a,b\n").is_err());
    }

    #[test]
    fn values_are_checked_by_column() {
        let t = parse("a,b,c\n1.5,NaN,true\n").unwrap();
        let row = t.rows().next().unwrap();
        assert_eq!(row.finite("a").unwrap(), 1.5);
        assert!(row.number("b").unwrap().is_nan());
        assert_eq!(
            row.finite("b").err().unwrap().to_string(),
            "x.csv line 2: b is NaN, expected a finite number"
        );
        assert!(row.flag("c").unwrap());
        assert!(t.require(&["a", "zz"]).is_err());
    }
}

//! Every required field a file lacks, at once: serde stops at the first missing field and, for
//! the top level, points at line 1, column 1. This walks the parsed document first and lists
//! each table's missing fields with the line where the table starts.

use std::fmt;

/// The two spellings of a scenario or mission file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// TOML, the usual one.
    Toml,
    /// JSON of the same shape.
    Json,
}

impl Format {
    /// The format a file name says: `.json` is JSON, anything else TOML.
    pub fn of(path: &std::path::Path) -> Format {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("json") => Format::Json,
            _ => Format::Toml,
        }
    }
}

/// The fields a file must have: `(table, fields)`, where the table is `""` for the top level
/// or a top-level key, whose value is checked as a table or as each table of an array.
pub type Required = [(&'static str, &'static [&'static str])];

/// One table's missing fields.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Missing {
    /// The table as a file names it: `top level`, `radio`, `robots[1]`.
    pub table: String,
    /// Where the table starts, from 1 (TOML only; none for the top level).
    pub line: Option<usize>,
    /// The fields it lacks, in the order required.
    pub fields: Vec<&'static str>,
}

/// The missing fields of every table that lacks some, in the file's order.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub struct MissingFields(pub Vec<Missing>);

impl fmt::Display for MissingFields {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, m) in self.0.iter().enumerate() {
            let sep = if k == 0 { "" } else { "; " };
            let line = m.line.map(|l| format!(" (line {l})")).unwrap_or_default();
            write!(f, "{sep}{}{line}: missing {}", m.table, m.fields.join(", "))?;
        }
        Ok(())
    }
}

/// A document reduced to what the check needs: its tables, their keys and lines.
enum Node {
    Table(Option<usize>, Vec<(String, Node)>),
    Array(Vec<Node>),
    Other,
}

impl Node {
    fn toml(
        value: &toml::de::DeValue<'_>,
        line: Option<usize>,
        lines: &impl Fn(usize) -> usize,
    ) -> Node {
        match value {
            toml::de::DeValue::Table(t) => Node::Table(
                line,
                t.iter()
                    .map(|(k, v)| {
                        let at = Some(lines(v.span().start));
                        (k.get_ref().to_string(), Node::toml(v.get_ref(), at, lines))
                    })
                    .collect(),
            ),
            toml::de::DeValue::Array(a) => Node::Array(
                a.iter()
                    .map(|v| Node::toml(v.get_ref(), Some(lines(v.span().start)), lines))
                    .collect(),
            ),
            _ => Node::Other,
        }
    }

    fn json(value: &serde_json::Value) -> Node {
        match value {
            serde_json::Value::Object(o) => Node::Table(
                None,
                o.iter().map(|(k, v)| (k.clone(), Node::json(v))).collect(),
            ),
            serde_json::Value::Array(a) => Node::Array(a.iter().map(Node::json).collect()),
            _ => Node::Other,
        }
    }

    fn get(&self, key: &str) -> Option<&Node> {
        match self {
            Node::Table(_, entries) => entries.iter().find(|(k, _)| k == key).map(|(_, v)| v),
            _ => None,
        }
    }
}

/// When serde's `error` on `text` (JSON or TOML) is a missing field, every missing field;
/// none for other errors, which serde's message explains better (an unknown field names the
/// fields expected, so a typo is seen as a typo rather than as a missing field).
pub fn all_missing(
    error: &str,
    text: &str,
    format: Format,
    required: &Required,
) -> Option<MissingFields> {
    if !error.contains("missing field `") {
        return None;
    }
    match format {
        Format::Json => check_json(text, required),
        Format::Toml => check_toml(text, required),
    }
    .err()
}

/// The required fields missing from a TOML document; `Ok` too when it does not parse (serde
/// then says why).
pub fn check_toml(text: &str, required: &Required) -> Result<(), MissingFields> {
    let Ok(root) = toml::de::DeTable::parse(text) else {
        return Ok(());
    };
    let line = |offset: usize| text[..offset.min(text.len())].matches('\n').count() + 1;
    let table = toml::de::DeValue::Table(root.into_inner());
    check(&Node::toml(&table, None, &line), required)
}

/// The required fields missing from a JSON document; `Ok` too when it does not parse.
pub fn check_json(text: &str, required: &Required) -> Result<(), MissingFields> {
    match serde_json::from_str::<serde_json::Value>(text) {
        Ok(value) => check(&Node::json(&value), required),
        Err(_) => Ok(()),
    }
}

/// Whether `required` lists exactly the fields serde requires of `T`: `full`, a TOML document
/// with every required field and no other, parses, and without any one of them serde says
/// that one is missing. `text` gives each required field's text in `full`. For the tests of a
/// file format, which keep its list and its serde type in step.
pub fn matches_serde<T: serde::de::DeserializeOwned>(
    required: &Required,
    full: &str,
    text: impl Fn(&str) -> &'static str,
) -> Result<(), String> {
    toml::from_str::<T>(full).map_err(|e| format!("the full document: {e}"))?;
    for field in required.iter().flat_map(|(_, fields)| fields.iter()) {
        match toml::from_str::<T>(&full.replace(text(field), "")) {
            Err(e) if e.to_string().contains(&format!("missing field `{field}`")) => {}
            other => return Err(format!("without {field}: {other:?}", other = other.err())),
        }
    }
    Ok(())
}

fn check(root: &Node, required: &Required) -> Result<(), MissingFields> {
    let mut missing = Vec::new();
    for &(key, fields) in required {
        let tables: Vec<(String, &Node)> = match (key, root.get(key)) {
            ("", _) => vec![("top level".to_string(), root)],
            (_, Some(Node::Array(items))) => items
                .iter()
                .enumerate()
                .map(|(i, item)| (format!("{key}[{i}]"), item))
                .collect(),
            (_, Some(table)) => vec![(key.to_string(), table)],
            (_, None) => Vec::new(),
        };
        for (name, node) in tables {
            if let Node::Table(line, _) = node {
                let absent: Vec<&'static str> = fields
                    .iter()
                    .copied()
                    .filter(|f| node.get(f).is_none())
                    .collect();
                if !absent.is_empty() {
                    missing.push(Missing {
                        table: name,
                        line: *line,
                        fields: absent,
                    });
                }
            }
        }
    }
    missing.sort_by_key(|m| m.line);
    if missing.is_empty() {
        Ok(())
    } else {
        Err(MissingFields(missing))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const REQUIRED: &Required = &[
        ("", &["a", "robots"]),
        ("robots", &["path"]),
        ("radio", &["power"]),
    ];

    #[test]
    fn every_missing_field_is_listed_with_its_tables_line() {
        let text =
            "name = 1\n\n[radio]\nseed = 2\n\n[[robots]]\npath = 1\n\n[[robots]]\nspeed = 3\n";
        let e = check_toml(text, REQUIRED).expect_err("fields are missing");
        assert_eq!(
            e.to_string(),
            "top level: missing a; radio (line 3): missing power; robots[1] (line 9): missing path"
        );
        let json = r#"{"a": 1, "robots": [{"path": 1}, {}]}"#;
        assert_eq!(
            check_json(json, REQUIRED)
                .expect_err("a path is missing")
                .to_string(),
            "robots[1]: missing path"
        );
        assert!(check_toml("a = 1\nrobots = [{path = 2}]\n", REQUIRED).is_ok());
        // What does not parse is left to serde.
        assert!(check_toml("a = [", REQUIRED).is_ok() && check_json("{", REQUIRED).is_ok());
    }
}

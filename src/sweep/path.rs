//! Paths into a scene's TOML value tree, as a user writes them in a sweep file:
//! `particles[0].volume_fraction`, `fluid.mean_velocity[0]`, `walls[0].fractal_dimension`.

use crate::{Error, Result};
use std::fmt;

/// One step of a path: a table key or an array index.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Segment {
    Key(String),
    Index(usize),
}

/// A parsed path (`a.b[0].c`), never empty, always starting with a key.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldPath {
    text: String,
    segments: Vec<Segment>,
}

impl fmt::Display for FieldPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

const PATH_ALLOWED: &str = "a path into the scene such as `particles[0].volume_fraction` \
     or `fluid.mean_velocity[0]`: keys of letters, digits, `_` and `-` joined by `.`, \
     array indices as `[k]`";

impl FieldPath {
    /// Parse `text`; `field` names where it was written (for the message).
    pub fn parse(text: &str, field: &str) -> Result<FieldPath> {
        let bad = || Error::invalid(field, format!("{text:?}"), PATH_ALLOWED);
        let mut segments = Vec::new();
        let bytes = text.as_bytes();
        let mut i = 0;
        let key_char = |c: u8| c.is_ascii_alphanumeric() || c == b'_' || c == b'-';
        while i < bytes.len() {
            if bytes[i] == b'[' {
                let close = text[i..].find(']').ok_or_else(bad)? + i;
                let digits = &text[i + 1..close];
                if digits.is_empty() || !digits.bytes().all(|c| c.is_ascii_digit()) {
                    return Err(bad());
                }
                let index: usize = digits.parse().map_err(|_| bad())?;
                if segments.is_empty() {
                    return Err(bad());
                }
                segments.push(Segment::Index(index));
                i = close + 1;
            } else {
                if !segments.is_empty() {
                    if bytes[i] != b'.' {
                        return Err(bad());
                    }
                    i += 1;
                }
                let start = i;
                while i < bytes.len() && key_char(bytes[i]) {
                    i += 1;
                }
                if i == start {
                    return Err(bad());
                }
                segments.push(Segment::Key(text[start..i].to_string()));
            }
        }
        if segments.is_empty() {
            return Err(bad());
        }
        Ok(FieldPath {
            text: text.to_string(),
            segments,
        })
    }

    /// The path as written.
    pub fn as_str(&self) -> &str {
        &self.text
    }

    /// The value at this path, if there is one.
    pub fn get<'a>(&self, root: &'a toml::Value) -> Option<&'a toml::Value> {
        let mut node = root;
        for s in &self.segments {
            node = match s {
                Segment::Key(k) => node.as_table()?.get(k)?,
                Segment::Index(i) => node.as_array()?.get(*i)?,
            };
        }
        Some(node)
    }

    /// Set the value at this path in `root`. A missing last key (or a missing table on the
    /// way, when the next step is a key) is created; an index must exist. An integer put
    /// where the base holds a float becomes a float. `field` names the path's origin.
    pub fn set(&self, root: &mut toml::Value, value: toml::Value, field: &str) -> Result<()> {
        let mut node = root;
        let mut walked = String::new();
        let last = self.segments.len() - 1;
        for (n, s) in self.segments.iter().enumerate() {
            let here = if walked.is_empty() {
                "the scene".to_string()
            } else {
                format!("`{walked}`")
            };
            let kind = type_name(node);
            node = match s {
                Segment::Key(k) => {
                    let Some(table) = node.as_table_mut() else {
                        return Err(Error::invalid(
                            field,
                            &self.text,
                            format!("a path through tables: {here} is {kind}, not a table"),
                        ));
                    };
                    if !table.contains_key(k) {
                        match self.segments.get(n + 1) {
                            None => {
                                table.insert(k.clone(), value);
                                return Ok(());
                            }
                            Some(Segment::Key(_)) => {
                                table.insert(k.clone(), toml::Value::Table(toml::Table::new()));
                            }
                            Some(Segment::Index(_)) => {
                                return Err(Error::invalid(
                                    field,
                                    &self.text,
                                    format!(
                                        "a path into the base scene: {here} has no key `{k}` to index"
                                    ),
                                ));
                            }
                        }
                    }
                    if walked.is_empty() {
                        walked = k.clone();
                    } else {
                        walked = format!("{walked}.{k}");
                    }
                    match table.get_mut(k) {
                        Some(v) => v,
                        None => return Err(Error::invalid(field, &self.text, PATH_ALLOWED)),
                    }
                }
                Segment::Index(i) => {
                    let Some(array) = node.as_array_mut() else {
                        return Err(Error::invalid(
                            field,
                            &self.text,
                            format!("a path through arrays: {here} is {kind}, not an array"),
                        ));
                    };
                    let len = array.len();
                    if *i >= len {
                        let allowed = if len == 0 {
                            format!("an index into {here}, which is empty in the base scene")
                        } else {
                            format!(
                                "an index into {here} in 0..={} (the base scene's entries)",
                                len - 1
                            )
                        };
                        return Err(Error::invalid(field, &self.text, allowed));
                    }
                    walked = format!("{walked}[{i}]");
                    &mut array[*i]
                }
            };
            if n == last {
                let coerced = match (&*node, value) {
                    (toml::Value::Float(_), toml::Value::Integer(k)) => {
                        toml::Value::Float(k as f64)
                    }
                    (_, v) => v,
                };
                *node = coerced;
                return Ok(());
            }
        }
        Ok(())
    }
}

/// "a float", "a table", ... for messages.
pub fn type_name(v: &toml::Value) -> &'static str {
    match v {
        toml::Value::String(_) => "a string",
        toml::Value::Integer(_) => "an integer",
        toml::Value::Float(_) => "a float",
        toml::Value::Boolean(_) => "a boolean",
        toml::Value::Datetime(_) => "a date-time",
        toml::Value::Array(_) => "an array",
        toml::Value::Table(_) => "a table",
    }
}

/// A value as a cell of `cases.csv` and a piece of a case name: floats in Rust's shortest
/// round-trip form, strings bare, arrays joined by `,`.
pub fn show(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Integer(k) => k.to_string(),
        toml::Value::Float(x) => format!("{x}"),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::Datetime(d) => d.to_string(),
        toml::Value::Array(a) => a.iter().map(show).collect::<Vec<_>>().join(","),
        toml::Value::Table(t) => t
            .iter()
            .map(|(k, v)| format!("{k}:{}", show(v)))
            .collect::<Vec<_>>()
            .join(","),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tree() -> toml::Value {
        toml::from_str(
            "[fluid]\nmean_velocity = [0.1, 0.0, 0.0]\n[[particles]]\nseed = 1\nvolume_fraction = 0.1\n",
        )
        .unwrap()
    }

    #[test]
    fn parses_and_sets_keys_and_indices() {
        let mut t = tree();
        let p = FieldPath::parse("fluid.mean_velocity[0]", "f").unwrap();
        p.set(&mut t, toml::Value::Integer(2), "f").unwrap();
        assert_eq!(p.get(&t), Some(&toml::Value::Float(2.0)));
        let q = FieldPath::parse("particles[0].volume_fraction", "f").unwrap();
        q.set(&mut t, toml::Value::Float(0.2), "f").unwrap();
        assert_eq!(q.get(&t), Some(&toml::Value::Float(0.2)));
        // a missing key and a missing table on the way are created
        let r = FieldPath::parse("dem.contact_model", "f").unwrap();
        r.set(&mut t, toml::Value::String("x".into()), "f").unwrap();
        assert_eq!(r.get(&t).and_then(|v| v.as_str()), Some("x"));
    }

    #[test]
    fn refuses_bad_syntax_and_out_of_range_indices() {
        for bad in [
            "", "[0]", "a..b", "a[", "a[x]", "a[0]b", ".a", "a b", "a.[0]",
        ] {
            assert!(FieldPath::parse(bad, "f").is_err(), "{bad:?}");
        }
        let mut t = tree();
        let p = FieldPath::parse("particles[3].seed", "f").unwrap();
        let e = p
            .set(&mut t, toml::Value::Integer(1), "f")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("particles[3].seed") && e.contains("0..=0"),
            "{e}"
        );
        let q = FieldPath::parse("fluid.mean_velocity.x", "f").unwrap();
        let e = q
            .set(&mut t, toml::Value::Integer(1), "f")
            .unwrap_err()
            .to_string();
        assert!(e.contains("not a table"), "{e}");
    }
}

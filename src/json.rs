//! Reading JSON documents, with the path of the first problem
//! (`assessment.criteria.bands.bands[1].from_kmh`): what a user needs to fix
//! a file, a link or a field.
//!
//! Natively (and in the browser's worker) the path comes from
//! `serde_path_to_error`, which wraps every deserializer and so doubles the
//! code of every document type. The browser's page module cannot carry that
//! much code, so there [`tracked`] finds the path another way, and only when
//! a document is refused: it lays the document out one value per line and
//! reads the path off the line the parser stopped at. The two give the
//! same path (tested natively against each other).

use serde::de::DeserializeOwned;

/// A JSON problem: where (`.` for the whole document) and what.
#[derive(Debug, Clone, PartialEq)]
pub struct JsonError {
    /// JSON path of the problem.
    pub path: String,
    /// The parser's message.
    pub message: String,
}

/// The `schema_version` of a versioned file (track, coefficient set,
/// deviations), read before the rest so that a file of another version is
/// refused as such rather than by its first unknown field.
pub fn schema_version(text: &str) -> Result<u32, String> {
    #[derive(serde::Deserialize)]
    struct Version {
        schema_version: u32,
    }
    serde_json::from_str::<Version>(text)
        .map(|v| v.schema_version)
        .map_err(|e| e.to_string())
}

/// Checks a versioned file's `schema_version` ([`schema_version`]) against
/// the `expected` one before the rest is read: `unreadable` builds the
/// module's error for a missing or unreadable version, `other` the one for a
/// file of another version (found, expected).
pub fn version_is<E>(
    text: &str,
    expected: u32,
    unreadable: impl FnOnce(String) -> E,
    other: impl FnOnce(u32, u32) -> E,
) -> Result<(), E> {
    let found = schema_version(text).map_err(unreadable)?;
    if found == expected {
        Ok(())
    } else {
        Err(other(found, expected))
    }
}

/// Reads `text`, naming the path of the first problem.
pub fn tracked<T: DeserializeOwned>(text: &str) -> Result<T, JsonError> {
    #[cfg(all(target_arch = "wasm32", not(feature = "worker")))]
    {
        by_lines(text)
    }
    #[cfg(not(all(target_arch = "wasm32", not(feature = "worker"))))]
    {
        let de = &mut serde_json::Deserializer::from_str(text);
        serde_path_to_error::deserialize(de).map_err(|e| JsonError {
            path: e.path().to_string(),
            message: e.into_inner().to_string(),
        })
    }
}

/// Reads a document wheelrail writes itself (a shipped coefficient set,
/// track or criteria document, a fit made in the worker): as [`tracked`].
pub fn document<T: DeserializeOwned>(text: &str) -> Result<T, JsonError> {
    tracked(text)
}

/// [`tracked`] without `serde_path_to_error`: on a refusal, the document is
/// laid out one value per line ([`one_value_per_line`]) and read again, and
/// the path is the line's (see [`path_at_line`]).
pub fn by_lines<T: DeserializeOwned>(text: &str) -> Result<T, JsonError> {
    let message = |e: &serde_json::Error| {
        let m = e.to_string();
        m.rfind(" at line ")
            .map_or(m.clone(), |i| m[..i].to_string())
    };
    match serde_json::from_str(text) {
        Ok(v) => Ok(v),
        Err(e) => {
            let whole = JsonError {
                path: ".".into(),
                message: message(&e),
            };
            // Not JSON at all: no path to give. (Checked over the whole
            // text, with no value built.)
            if serde_json::from_str::<serde::de::IgnoredAny>(text).is_err() {
                return Err(whole);
            }
            let laid_out = one_value_per_line(text);
            match serde_json::from_str::<T>(&laid_out) {
                Ok(v) => Ok(v),
                Err(e) => Err(JsonError {
                    path: path_at_line(&laid_out, e.line()),
                    message: message(&e),
                }),
            }
        }
    }
}

/// Valid JSON `text` laid out as `serde_json::to_string_pretty` lays it
/// out, without indentation: one member or element per line, containers
/// opened at the end of a line and closed on a line of their own, empty
/// ones (`{}`, `[]`) whole. Strings, numbers and the order of members are
/// kept as written, so it reads as `text` does.
pub fn one_value_per_line(text: &str) -> String {
    let mut out = String::with_capacity(2 * text.len());
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' => {
                out.push(c);
                let mut escaped = false;
                for c in chars.by_ref() {
                    out.push(c);
                    match c {
                        _ if escaped => escaped = false,
                        '\\' => escaped = true,
                        '"' => break,
                        _ => {}
                    }
                }
            }
            '{' | '[' => {
                out.push(c);
                while chars.next_if(|c| c.is_ascii_whitespace()).is_some() {}
                match chars.peek() {
                    Some(&e @ ('}' | ']')) => {
                        out.push(e);
                        chars.next();
                    }
                    _ => out.push('\n'),
                }
            }
            '}' | ']' => {
                out.push('\n');
                out.push(c);
            }
            ',' => out.push_str(",\n"),
            ':' => out.push_str(": "),
            c if c.is_ascii_whitespace() => {}
            c => out.push(c),
        }
    }
    out
}

/// The JSON path of the value on (1-based) line `line` of `pretty`, a
/// document laid out as [`one_value_per_line`] (or
/// `serde_json::to_string_pretty`) lays it out: one member or element per
/// line, containers opened at the end of a line and closed on a line of
/// their own. A line that closes a container gives the container's
/// path; `.` for the whole document.
pub fn path_at_line(pretty: &str, line: usize) -> String {
    // Each open container: its path, and for an array the next index.
    let mut stack: Vec<(String, Option<usize>)> = Vec::new();
    for (i, raw) in pretty.lines().enumerate() {
        let t = raw.trim();
        let here = i + 1 == line;
        if t.starts_with('}') || t.starts_with(']') {
            let closed = stack.pop();
            if here {
                return closed.map_or(".".into(), |(p, _)| display(&p));
            }
            continue;
        }
        let parent = stack.last().map(|(p, _)| p.clone());
        // This line's member name or element index.
        let (name, rest) = match stack.last_mut() {
            None => (String::new(), t),
            Some((_, Some(next))) => {
                let n = format!("[{next}]");
                *next += 1;
                (n, t)
            }
            Some((_, None)) => match member_key(t) {
                Some((k, rest)) => (k, rest),
                None => (String::new(), t),
            },
        };
        let path = match (&parent, name.starts_with('[')) {
            (None, _) => name,
            (Some(p), true) => format!("{p}{name}"),
            (Some(p), false) if p.is_empty() => name,
            (Some(p), false) => format!("{p}.{name}"),
        };
        if here {
            return display(&path);
        }
        let rest = rest.trim_end_matches(',');
        if rest.ends_with('{') {
            stack.push((path, None));
        } else if rest.ends_with('[') {
            stack.push((path, Some(0)));
        }
    }
    ".".into()
}

fn display(path: &str) -> String {
    if path.is_empty() {
        ".".into()
    } else {
        path.to_string()
    }
}

/// `"key": rest` → (key, rest); the key unescaped as serde_json wrote it.
fn member_key(t: &str) -> Option<(String, &str)> {
    let body = t.strip_prefix('"')?;
    let mut escaped = false;
    for (i, c) in body.char_indices() {
        match c {
            '\\' if !escaped => escaped = true,
            '"' if !escaped => {
                let key: String = serde_json::from_str(&t[..i + 2]).ok()?;
                let rest = body[i + 1..].trim_start().strip_prefix(':')?.trim_start();
                return Some((key, rest));
            }
            _ => escaped = false,
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The layout is `serde_json::to_string_pretty`'s line for line (its
    /// keys sorted here, as a `Value` sorts them), so that [`path_at_line`]
    /// reads it the same.
    #[test]
    fn one_value_per_line_is_the_pretty_layout_unindented() {
        let text = r#" { "a" : [1, {"b\"}": [ ], "c": { }} , "x,y:[" ],
            "d": {"e": -2.5, "f": [true, null, [ [] ]]} } "#;
        let value: serde_json::Value = serde_json::from_str(text).unwrap();
        let pretty = serde_json::to_string_pretty(&value).unwrap();
        let ours: Vec<String> = one_value_per_line(text)
            .lines()
            .map(str::to_string)
            .collect();
        let theirs: Vec<String> = pretty.lines().map(|l| l.trim().to_string()).collect();
        assert_eq!(ours, theirs);
        assert_eq!(
            serde_json::from_str::<serde_json::Value>(&one_value_per_line(text)).unwrap(),
            value
        );
    }
}

//! JSON read so that an error names the key at fault (architecture.md: one sentence naming the
//! file, key and value), for the design record and the other JSON files dob is given.
//!
//! serde_json reports where a value failed only as a line and column. The text is therefore
//! parsed twice: once into a [`serde_json::Value`] (a syntax error keeps its line and column),
//! then, pretty-printed so that every key and scalar has a line of its own, into the typed
//! shape; the line of a typed error then names one key path, which `path_at` recovers.

use serde::de::DeserializeOwned;

/// Why a JSON text is not of the expected shape.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum JsonError {
    /// Not JSON at all (serde_json's message, with its line and column).
    #[error("not JSON: {0}")]
    Syntax(String),
    /// JSON, but `key` (a path such as `gains.A[1][0]`; empty for the whole text) is not of
    /// the expected shape.
    #[error("{}{message}", key_prefix(.key))]
    Shape { key: String, message: String },
}

fn key_prefix(key: &str) -> String {
    if key.is_empty() {
        String::new()
    } else {
        format!("key '{key}': ")
    }
}

/// `text` as a `T`, or the error naming the key at fault.
pub fn from_str<T: DeserializeOwned>(text: &str) -> Result<T, JsonError> {
    let value: serde_json::Value =
        serde_json::from_str(text).map_err(|e| JsonError::Syntax(e.to_string()))?;
    let pretty = serde_json::to_string_pretty(&value).map_err(|e| JsonError::Shape {
        key: String::new(),
        message: e.to_string(),
    })?;
    serde_json::from_str(&pretty).map_err(|e| {
        let full = e.to_string();
        let suffix = format!(" at line {} column {}", e.line(), e.column());
        JsonError::Shape {
            key: path_at(&pretty, e.line()),
            message: full.strip_suffix(&suffix).unwrap_or(&full).to_string(),
        }
    })
}

/// One open container of the pretty text, and where in it the last line was.
enum Frame {
    Object(Option<String>),
    Array(Option<usize>),
}

/// The key path of line `line` (1-based) of serde_json's pretty text: the key or index of every
/// container open there and of the line's own value. The line of a closing brace names the
/// container it closes (serde_json reports a missing key there).
fn path_at(pretty: &str, line: usize) -> String {
    let mut stack: Vec<Frame> = Vec::new();
    for text in pretty.lines().take(line) {
        let text = text.trim().trim_end_matches(',');
        if text == "}" || text == "]" {
            stack.pop();
            continue;
        }
        let value = match stack.last_mut() {
            Some(Frame::Object(key)) => match split_key(text) {
                Some((k, rest)) => {
                    *key = Some(k);
                    rest
                }
                None => text,
            },
            Some(Frame::Array(index)) => {
                *index = Some(index.map_or(0, |i| i + 1));
                text
            }
            None => text,
        };
        match value {
            "{" => stack.push(Frame::Object(None)),
            "[" => stack.push(Frame::Array(None)),
            _ => {}
        }
    }
    let mut path = String::new();
    // The innermost frame was pushed by the line itself when it opens a container.
    for frame in &stack {
        match frame {
            Frame::Object(Some(key)) => {
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(key);
            }
            Frame::Array(Some(i)) => path.push_str(&format!("[{i}]")),
            Frame::Object(None) | Frame::Array(None) => {}
        }
    }
    path
}

/// `"key": rest` as the key and the rest.
fn split_key(text: &str) -> Option<(String, &str)> {
    let mut escaped = false;
    for (i, c) in text.char_indices().skip(1) {
        match c {
            _ if escaped => escaped = false,
            '\\' => escaped = true,
            '"' => {
                let key: String = serde_json::from_str(&text[..=i]).ok()?;
                let rest = text[i + 1..].strip_prefix(": ")?;
                return Some((key, rest));
            }
            _ => {}
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::{from_str, JsonError};
    use serde::Deserialize;

    #[derive(Debug, Deserialize)]
    #[allow(dead_code)]
    struct Inner {
        rows: Vec<Vec<f64>>,
        name: String,
    }

    #[derive(Debug, Deserialize)]
    #[allow(dead_code)]
    struct Outer {
        first: f64,
        inner: Inner,
        list: Vec<Inner>,
    }

    fn key(text: &str) -> (String, String) {
        match from_str::<Outer>(text) {
            Err(JsonError::Shape { key, message }) => (key, message),
            other => panic!("{other:?}"),
        }
    }

    /// A wrong value names its path; a missing key names the object it is missing from.
    #[test]
    fn an_error_names_the_key_path() {
        let inner = r#"{"rows": [[1, 2], [3]], "name": "a"}"#;
        let text = |first: &str, rows: &str, list: &str| {
            format!(
                r#"{{"first": {first}, "inner": {{"rows": {rows}, "name": "x"}}, "list": {list}}}"#
            )
        };
        let (k, m) = key(&text("\"one\"", "[]", "[]"));
        assert_eq!(k, "first");
        assert!(
            m.starts_with("invalid type: string \"one\", expected f64"),
            "{m}"
        );
        assert_eq!(
            key(&text("1", "[[1, 2], [3, \"x\"]]", "[]")).0,
            "inner.rows[1][1]"
        );
        let missing =
            format!(r#"{{"first": 1, "inner": {inner}, "list": [{inner}, {{"name": "b"}}]}}"#);
        let (k, m) = key(&missing);
        assert_eq!(k, "list[1]");
        assert_eq!(m, "missing field `rows`");
        assert_eq!(
            key(r#"{"first": 1}"#),
            (String::new(), "missing field `inner`".into())
        );
        assert!(matches!(
            from_str::<Outer>("{\"first\": 1e400}"),
            Err(JsonError::Syntax(_))
        ));
    }
}

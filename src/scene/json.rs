//! Typed access to a parsed JSON document that remembers where each value sits, so every error
//! and warning names the file and the JSON path (`objects[3].radius`).

use super::error::SceneError;
use super::suggest::nearest;
use glam::DVec3;
use serde_json::{Map, Value};
use std::path::PathBuf;

/// The largest accepted scene number: its square still fits in f32 (3.4e38) with room to spare.
pub const MAX_MAGNITUDE: f64 = 1e15;

/// One value and its path from the document root.
#[derive(Clone)]
pub struct Node<'a> {
    pub value: &'a Value,
    pub path: String,
}

pub fn describe(v: &Value) -> String {
    match v {
        Value::Null => "null".into(),
        Value::Bool(b) => format!("{b}"),
        Value::Number(n) => format!("{n}"),
        Value::String(s) => format!("the string {s:?}"),
        Value::Array(a) => format!("an array of {}", a.len()),
        Value::Object(_) => "an object".into(),
    }
}

/// The reader: the file it reads, and the warnings found so far.
pub struct Reader {
    pub file: PathBuf,
    pub warnings: Vec<String>,
}

impl Reader {
    pub fn error(&self, path: &str, message: impl Into<String>) -> SceneError {
        let path = if path.is_empty() { "(top level)".into() } else { path.to_string() };
        SceneError::Invalid { file: self.file.clone(), path, message: message.into() }
    }

    /// An object whose keys are checked: unknown keys warn with the nearest known key.
    pub fn object<'a>(&mut self, node: &Node<'a>, known: &[&str]) -> Result<&'a Map<String, Value>, SceneError> {
        let map = node
            .value
            .as_object()
            .ok_or_else(|| self.error(&node.path, format!("expected an object, got {}", describe(node.value))))?;
        for key in map.keys() {
            if key != "comment" && !known.contains(&key.as_str()) {
                let hint = nearest(key, known).map(|k| format!(" (did you mean `{k}`?)")).unwrap_or_default();
                let at = if node.path.is_empty() { "top level".to_string() } else { node.path.clone() };
                self.warnings.push(format!("{}: {at}: unknown key `{key}` ignored{hint}", self.file.display()));
            }
        }
        Ok(map)
    }

    pub fn field<'a>(&self, node: &Node<'a>, map: &'a Map<String, Value>, key: &str) -> Option<Node<'a>> {
        map.get(key).map(|value| Node { value, path: child(&node.path, key) })
    }

    /// The first present spelling of a key (e.g. `objFile` / `objfile`); both at once is an error.
    pub fn field_any<'a>(
        &self,
        node: &Node<'a>,
        map: &'a Map<String, Value>,
        keys: &[&str],
    ) -> Result<Option<Node<'a>>, SceneError> {
        let present: Vec<&str> = keys.iter().copied().filter(|k| map.contains_key(*k)).collect();
        if present.len() > 1 {
            return Err(self.error(&node.path, format!("both `{}` and `{}` given; use one", present[0], present[1])));
        }
        Ok(present.first().and_then(|k| self.field(node, map, k)))
    }

    pub fn required<'a>(
        &self,
        node: &Node<'a>,
        map: &'a Map<String, Value>,
        key: &str,
    ) -> Result<Node<'a>, SceneError> {
        self.field(node, map, key).ok_or_else(|| self.error(&node.path, format!("missing required key `{key}`")))
    }

    pub fn number(&self, node: &Node) -> Result<f64, SceneError> {
        let x = node
            .value
            .as_f64()
            .ok_or_else(|| self.error(&node.path, format!("expected a number, got {}", describe(node.value))))?;
        if !x.is_finite() {
            return Err(self.error(&node.path, format!("must be finite, got {x}")));
        }
        // The kernel computes in f32: beyond this, squares and products overflow to infinity.
        if x.abs() > MAX_MAGNITUDE {
            return Err(self.error(&node.path, format!("magnitude must be at most {MAX_MAGNITUDE:e}, got {x}")));
        }
        Ok(x)
    }

    pub fn positive(&self, node: &Node) -> Result<f64, SceneError> {
        let x = self.number(node)?;
        if x <= 0.0 {
            return Err(self.error(&node.path, format!("must be > 0, got {x}")));
        }
        Ok(x)
    }

    pub fn non_negative(&self, node: &Node) -> Result<f64, SceneError> {
        let x = self.number(node)?;
        if x < 0.0 {
            return Err(self.error(&node.path, format!("must be >= 0, got {x}")));
        }
        Ok(x)
    }

    /// An integer in [lo, hi].
    pub fn integer(&self, node: &Node, lo: u64, hi: u64) -> Result<u32, SceneError> {
        let x = self.number(node)?;
        if x.fract() != 0.0 || x < lo as f64 || x > hi as f64 {
            return Err(self.error(&node.path, format!("must be an integer in {lo}..={hi}, got {x}")));
        }
        Ok(x as u32)
    }

    pub fn vec3(&self, node: &Node) -> Result<DVec3, SceneError> {
        let bad = || self.error(&node.path, format!("expected an array of 3 numbers, got {}", describe(node.value)));
        let arr = node.value.as_array().ok_or_else(bad)?;
        if arr.len() != 3 {
            return Err(bad());
        }
        let mut out = [0.0; 3];
        for (i, v) in arr.iter().enumerate() {
            out[i] = self.number(&Node { value: v, path: format!("{}[{i}]", node.path) })?;
        }
        Ok(DVec3::from_array(out))
    }

    /// A colour: three components, none negative.
    pub fn colour(&self, node: &Node) -> Result<DVec3, SceneError> {
        let c = self.vec3(node)?;
        if c.min_element() < 0.0 {
            return Err(self.error(&node.path, format!("components must be >= 0, got {c}")));
        }
        Ok(c)
    }

    pub fn nonzero_vec3(&self, node: &Node) -> Result<DVec3, SceneError> {
        let v = self.vec3(node)?;
        if v.length_squared() == 0.0 {
            return Err(self.error(&node.path, "must not be the zero vector"));
        }
        Ok(v)
    }

    pub fn string<'a>(&self, node: &Node<'a>) -> Result<&'a str, SceneError> {
        node.value
            .as_str()
            .ok_or_else(|| self.error(&node.path, format!("expected a string, got {}", describe(node.value))))
    }

    /// A string from a fixed set of spellings, each mapped to a value.
    pub fn choice<T: Copy>(&self, node: &Node, options: &[(&str, T)]) -> Result<T, SceneError> {
        let s = self.string(node)?;
        if let Some((_, v)) = options.iter().find(|(name, _)| *name == s) {
            return Ok(*v);
        }
        let names: Vec<&str> = options.iter().map(|(n, _)| *n).collect();
        let hint = nearest(s, &names).map(|k| format!(" (did you mean {k:?}?)")).unwrap_or_default();
        Err(self.error(&node.path, format!("unknown value {s:?}{hint}; expected one of {}", names.join(", "))))
    }

    pub fn array<'a>(&self, node: &Node<'a>) -> Result<Vec<Node<'a>>, SceneError> {
        let arr = node
            .value
            .as_array()
            .ok_or_else(|| self.error(&node.path, format!("expected an array, got {}", describe(node.value))))?;
        Ok(arr.iter().enumerate().map(|(i, value)| Node { value, path: format!("{}[{i}]", node.path) }).collect())
    }
}

fn child(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

#![allow(dead_code)] // each test binary uses a part of it
//! A validator for the subset of JSON Schema 2020-12 that the schemas in `fixtures/` use
//! (`protocol.schema.json`, `gradescope-results.schema.json`,
//! `prairielearn-results.schema.json`), so that each is checked
//! against real traffic and real exports.
//!
//! Why not a crate: the full validators (`jsonschema` 0.60, `boon` 0.6) pull in regex,
//! URL/IDNA and big-number stacks; `jsonschema` alone took 158 s of CPU to build here
//! (release, 2 cores), a large share of the test budget for one fixture. This validator
//! knows exactly the keywords below and **rejects any other keyword**, so the schema cannot
//! silently rely on something that is not checked.

use serde_json::Value;

/// Keywords that only annotate.
const ANNOTATIONS: &[&str] = &["$schema", "$id", "title", "description", "$defs"];
/// Keywords that constrain, all implemented below.
const ASSERTIONS: &[&str] = &["$ref", "type", "properties", "required", "additionalProperties", "items", "minItems", "maxItems", "minimum", "maximum", "const", "enum", "oneOf", "anyOf"];

pub struct Schema {
    root: Value,
}

impl Schema {
    /// `fixtures/<file>`, with every keyword checked to be one this validator implements.
    pub fn load(file: &str) -> Schema {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures").join(file);
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let root: Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: not JSON: {e}", path.display()));
        let schema = Schema { root };
        schema.check_keywords(&schema.root, "#");
        schema
    }

    /// The definition `#/$defs/<name>`.
    pub fn def(&self, name: &str) -> &Value {
        self.root["$defs"].get(name).unwrap_or_else(|| panic!("the schema has no $defs/{name}"))
    }

    pub fn defs(&self) -> &serde_json::Map<String, Value> {
        self.root["$defs"].as_object().expect("$defs is an object")
    }

    /// Errors of `value` against `#/$defs/<name>`, each with its JSON path.
    pub fn errors(&self, name: &str, value: &Value) -> Vec<String> {
        let mut errors = Vec::new();
        self.validate(self.def(name), value, "$", &mut errors);
        errors
    }

    fn check_keywords(&self, s: &Value, at: &str) {
        let Some(map) = s.as_object() else {
            assert!(s.is_boolean(), "{at}: a schema must be an object or a boolean");
            return;
        };
        for (k, v) in map {
            assert!(ANNOTATIONS.contains(&k.as_str()) || ASSERTIONS.contains(&k.as_str()), "{at}: keyword `{k}` is not supported by the test validator");
            match k.as_str() {
                "$defs" | "properties" => v.as_object().unwrap_or_else(|| panic!("{at}/{k}: expected an object")).iter().for_each(|(n, s)| self.check_keywords(s, &format!("{at}/{k}/{n}"))),
                "oneOf" | "anyOf" => v.as_array().unwrap_or_else(|| panic!("{at}/{k}: expected an array")).iter().enumerate().for_each(|(i, s)| self.check_keywords(s, &format!("{at}/{k}/{i}"))),
                "items" | "additionalProperties" => self.check_keywords(v, &format!("{at}/{k}")),
                "$ref" => {
                    let name = v.as_str().and_then(|r| r.strip_prefix("#/$defs/")).unwrap_or_else(|| panic!("{at}: only #/$defs/ references are supported"));
                    self.def(name);
                }
                _ => {}
            }
        }
    }

    fn validate(&self, s: &Value, v: &Value, at: &str, errors: &mut Vec<String>) {
        let map = match s {
            Value::Bool(true) => return,
            Value::Bool(false) => return errors.push(format!("{at}: not allowed")),
            Value::Object(m) => m,
            _ => unreachable!("checked when loading"),
        };
        let mut fail = |why: String| errors.push(format!("{at}: {why}"));
        if let Some(r) = map.get("$ref").and_then(Value::as_str) {
            let mut sub = Vec::new();
            self.validate(self.def(&r["#/$defs/".len()..]), v, at, &mut sub);
            errors.append(&mut sub);
            return self.validate_rest(map, v, at, errors);
        }
        if let Some(t) = map.get("type") {
            let types: Vec<&str> = match t {
                Value::String(t) => vec![t.as_str()],
                Value::Array(ts) => ts.iter().filter_map(Value::as_str).collect(),
                _ => vec![],
            };
            if !types.iter().any(|t| has_type(v, t)) {
                fail(format!("expected {}, got {}", types.join(" or "), short(v)));
                return;
            }
        }
        if let Some(c) = map.get("const") {
            if c != v {
                fail(format!("expected {c}, got {}", short(v)));
            }
        }
        if let Some(e) = map.get("enum").and_then(Value::as_array) {
            if !e.contains(v) {
                fail(format!("{} is not one of {}", short(v), Value::Array(e.clone())));
            }
        }
        self.validate_rest(map, v, at, errors);
    }

    fn validate_rest(&self, map: &serde_json::Map<String, Value>, v: &Value, at: &str, errors: &mut Vec<String>) {
        if let (Some(o), Value::Object(obj)) = (map.get("properties").and_then(Value::as_object), v) {
            for (k, s) in o {
                if let Some(x) = obj.get(k) {
                    self.validate(s, x, &format!("{at}.{k}"), errors);
                }
            }
            match map.get("additionalProperties") {
                None => {}
                Some(extra) => {
                    for (k, x) in obj.iter().filter(|(k, _)| !o.contains_key(*k)) {
                        let mut sub = Vec::new();
                        self.validate(extra, x, &format!("{at}.{k}"), &mut sub);
                        if !sub.is_empty() {
                            errors.push(format!("{at}: unexpected member `{k}`"));
                        }
                    }
                }
            }
        }
        if let (Some(req), Value::Object(obj)) = (map.get("required").and_then(Value::as_array), v) {
            for k in req.iter().filter_map(Value::as_str) {
                if !obj.contains_key(k) {
                    errors.push(format!("{at}: missing member `{k}`"));
                }
            }
        }
        if let Some(x) = v.as_f64() {
            if let Some(min) = map.get("minimum").and_then(Value::as_f64).filter(|min| x < *min) {
                errors.push(format!("{at}: {x} is below the minimum {min}"));
            }
            if let Some(max) = map.get("maximum").and_then(Value::as_f64).filter(|max| x > *max) {
                errors.push(format!("{at}: {x} is above the maximum {max}"));
            }
        }
        if let Value::Array(items) = v {
            if let Some(n) = map.get("minItems").and_then(Value::as_u64) {
                if (items.len() as u64) < n {
                    errors.push(format!("{at}: {} items, at least {n} expected", items.len()));
                }
            }
            if let Some(n) = map.get("maxItems").and_then(Value::as_u64) {
                if (items.len() as u64) > n {
                    errors.push(format!("{at}: {} items, at most {n} expected", items.len()));
                }
            }
            if let Some(s) = map.get("items") {
                for (i, x) in items.iter().enumerate() {
                    self.validate(s, x, &format!("{at}[{i}]"), errors);
                }
            }
        }
        if let Some(alts) = map.get("oneOf").and_then(Value::as_array) {
            let passing: Vec<usize> = (0..alts.len()).filter(|&i| self.passes(&alts[i], v, at)).collect();
            if passing.len() != 1 {
                let why = if passing.is_empty() { self.closest_errors(alts, v, at) } else { format!("matches {} alternatives of oneOf ({passing:?})", passing.len()) };
                errors.push(format!("{at}: oneOf: {why}"));
            }
        }
        if let Some(alts) = map.get("anyOf").and_then(Value::as_array) {
            if !alts.iter().any(|s| self.passes(s, v, at)) {
                errors.push(format!("{at}: anyOf: {}", self.closest_errors(alts, v, at)));
            }
        }
    }

    fn passes(&self, s: &Value, v: &Value, at: &str) -> bool {
        let mut e = Vec::new();
        self.validate(s, v, at, &mut e);
        e.is_empty()
    }

    /// The errors of the alternative that fails least.
    fn closest_errors(&self, alts: &[Value], v: &Value, at: &str) -> String {
        let mut best: Option<Vec<String>> = None;
        for s in alts {
            let mut e = Vec::new();
            self.validate(s, v, at, &mut e);
            if best.as_ref().is_none_or(|b| e.len() < b.len()) {
                best = Some(e);
            }
        }
        format!("no alternative matches; nearest: {}", best.unwrap_or_default().join("; "))
    }
}

fn has_type(v: &Value, t: &str) -> bool {
    match t {
        "object" => v.is_object(),
        "array" => v.is_array(),
        "string" => v.is_string(),
        "boolean" => v.is_boolean(),
        "null" => v.is_null(),
        "number" => v.is_number(),
        "integer" => v.is_i64() || v.is_u64() || v.as_f64().is_some_and(|x| x.fract() == 0.0),
        other => panic!("unknown type `{other}` in the schema"),
    }
}

fn short(v: &Value) -> String {
    let s = v.to_string();
    if s.chars().count() > 60 {
        format!("{}…", s.chars().take(60).collect::<String>())
    } else {
        s
    }
}

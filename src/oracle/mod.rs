//! The oracle: every closed-form model function, served by stable name to other
//! implementations (`magbed oracle list`, `magbed oracle eval`).
//!
//! A request is one JSON object per line, `{"fn": NAME, "args": {...}}`, SI inputs, vectors as
//! 3-element arrays. The answer is one line per request, in order: `{"ok": {...}}` or
//! `{"error": "message"}`. A bad line never stops the stream.
//!
//! Each model family registers its functions in its own file (`drag.rs`, `lift.rs`, ...) as a
//! `pub const FUNCTIONS: &[OracleFn]`; [`registry`] concatenates them.

use serde_json::{Map, Value, json};

use crate::Vec3;

pub mod bed;
pub mod collision;
pub mod conformance;
mod dem_stage;
pub mod drag;
pub mod lift;
pub mod magnetic;
pub mod npy;
pub mod stage;
pub mod torque;
pub mod voidage;

/// The kind of an input argument.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A finite number.
    Scalar,
    /// A 3-element array of finite numbers.
    Vector,
    /// A list of 3-element arrays.
    VectorList,
    /// A string naming a choice.
    Text,
    /// `true` or `false`.
    Flag,
}

impl Kind {
    fn describe(self) -> &'static str {
        match self {
            Kind::Scalar => "number",
            Kind::Vector => "[x, y, z]",
            Kind::VectorList => "[[x, y, z], ...]",
            Kind::Text => "string",
            Kind::Flag => "boolean",
        }
    }
}

/// One input of an oracle function.
#[derive(Debug, Clone, Copy)]
pub struct Input {
    /// Argument name in the request.
    pub name: &'static str,
    /// SI unit (`"1"` for dimensionless; for text, the allowed choices).
    pub unit: &'static str,
    /// Its JSON kind.
    pub kind: Kind,
}

/// Shorthand constructor for an [`Input`].
pub const fn input(name: &'static str, unit: &'static str, kind: Kind) -> Input {
    Input { name, unit, kind }
}

/// One output of an oracle function: name and SI unit.
pub type Output = (&'static str, &'static str);

/// A model function the oracle serves.
pub struct OracleFn {
    /// Stable name, `family.function`.
    pub name: &'static str,
    /// Catalogue ids the function implements.
    pub ids: &'static [&'static str],
    /// Inputs, with units.
    pub inputs: &'static [Input],
    /// Outputs, with units.
    pub outputs: &'static [Output],
    /// The evaluation: arguments already checked for presence and kind.
    pub eval: fn(&Args) -> Result<Outputs, String>,
}

/// Every function the oracle serves, in a stable order.
pub fn registry() -> Vec<&'static OracleFn> {
    let families: [&'static [OracleFn]; 7] = [
        drag::FUNCTIONS,
        lift::FUNCTIONS,
        torque::FUNCTIONS,
        collision::FUNCTIONS,
        magnetic::FUNCTIONS,
        bed::FUNCTIONS,
        voidage::FUNCTIONS,
    ];
    families.iter().flat_map(|f| f.iter()).collect()
}

/// Looks up a function by its stable name.
pub fn find(name: &str) -> Option<&'static OracleFn> {
    registry().into_iter().find(|f| f.name == name)
}

/// The arguments of one request, checked against the function's [`Input`] list.
pub struct Args<'a> {
    map: &'a Map<String, Value>,
}

impl Args<'_> {
    fn get(&self, name: &str) -> Result<&Value, String> {
        self.map
            .get(name)
            .ok_or_else(|| format!("missing argument '{name}'"))
    }

    /// A finite number.
    pub fn scalar(&self, name: &str) -> Result<f64, String> {
        number(self.get(name)?, name)
    }

    /// A 3-element array of finite numbers.
    pub fn vector(&self, name: &str) -> Result<Vec3, String> {
        vector(self.get(name)?, name)
    }

    /// A list of 3-element arrays.
    pub fn vectors(&self, name: &str) -> Result<Vec<Vec3>, String> {
        match self.get(name)? {
            Value::Array(items) => items
                .iter()
                .enumerate()
                .map(|(i, v)| vector(v, &format!("{name}[{i}]")))
                .collect(),
            other => Err(format!(
                "argument '{name}' must be a list of [x, y, z], got {other}"
            )),
        }
    }

    /// A string.
    pub fn text(&self, name: &str) -> Result<&str, String> {
        match self.get(name)? {
            Value::String(s) => Ok(s),
            other => Err(format!("argument '{name}' must be a string, got {other}")),
        }
    }

    /// A boolean.
    pub fn flag(&self, name: &str) -> Result<bool, String> {
        match self.get(name)? {
            Value::Bool(b) => Ok(*b),
            other => Err(format!(
                "argument '{name}' must be true or false, got {other}"
            )),
        }
    }
}

fn number(v: &Value, name: &str) -> Result<f64, String> {
    match v.as_f64() {
        Some(x) if x.is_finite() => Ok(x),
        Some(x) => Err(format!("argument '{name}' must be finite, got {x}")),
        None => Err(format!("argument '{name}' must be a number, got {v}")),
    }
}

fn vector(v: &Value, name: &str) -> Result<Vec3, String> {
    match v {
        Value::Array(items) if items.len() == 3 => {
            let mut out = Vec3::zeros();
            for (k, item) in items.iter().enumerate() {
                out[k] = number(item, &format!("{name}[{k}]"))?;
            }
            Ok(out)
        }
        other => Err(format!("argument '{name}' must be [x, y, z], got {other}")),
    }
}

/// The outputs of one evaluation, in insertion order; every value is checked finite.
#[derive(Debug, Default)]
pub struct Outputs {
    map: Map<String, Value>,
    bad: Option<String>,
}

impl Outputs {
    /// An empty output set.
    pub fn new() -> Self {
        Self::default()
    }

    fn check(&mut self, name: &str, x: f64) {
        if !x.is_finite() && self.bad.is_none() {
            self.bad = Some(format!("output '{name}' is not finite ({x})"));
        }
    }

    /// Adds a scalar output.
    pub fn scalar(mut self, name: &str, x: f64) -> Self {
        self.check(name, x);
        self.map.insert(name.to_string(), json!(x));
        self
    }

    /// Adds a vector output as a 3-element array.
    pub fn vector(mut self, name: &str, v: Vec3) -> Self {
        for x in v.iter() {
            self.check(name, *x);
        }
        self.map.insert(name.to_string(), json!([v.x, v.y, v.z]));
        self
    }

    /// Adds a list of vectors.
    pub fn vectors(mut self, name: &str, vs: &[Vec3]) -> Self {
        for v in vs {
            for x in v.iter() {
                self.check(name, *x);
            }
        }
        let list: Vec<Value> = vs.iter().map(|v| json!([v.x, v.y, v.z])).collect();
        self.map.insert(name.to_string(), Value::Array(list));
        self
    }

    /// Adds a boolean output.
    pub fn flag(mut self, name: &str, b: bool) -> Self {
        self.map.insert(name.to_string(), Value::Bool(b));
        self
    }

    /// Adds an integer output.
    pub fn count(mut self, name: &str, n: usize) -> Self {
        self.map.insert(name.to_string(), json!(n));
        self
    }
}

/// Evaluates one request object and returns the answer object.
pub fn eval_value(request: &Value) -> Value {
    match eval_inner(request) {
        Ok(out) => json!({ "ok": Value::Object(out) }),
        Err(msg) => json!({ "error": msg }),
    }
}

fn eval_inner(request: &Value) -> Result<Map<String, Value>, String> {
    let obj = request.as_object().ok_or_else(|| {
        "request must be a JSON object {\"fn\": NAME, \"args\": {...}}".to_string()
    })?;
    for key in obj.keys() {
        if key != "fn" && key != "args" {
            return Err(format!("unknown request key '{key}' (allowed: fn, args)"));
        }
    }
    let name = match obj.get("fn") {
        Some(Value::String(s)) => s.as_str(),
        Some(other) => return Err(format!("'fn' must be a string, got {other}")),
        None => return Err("request has no 'fn'".to_string()),
    };
    let f = find(name).ok_or_else(|| {
        format!("unknown function '{name}' (`magbed oracle list` prints the served names)")
    })?;
    let empty = Map::new();
    let args = match obj.get("args") {
        Some(Value::Object(m)) => m,
        Some(other) => return Err(format!("{name}: 'args' must be an object, got {other}")),
        None if f.inputs.is_empty() => &empty,
        None => return Err(format!("{name}: request has no 'args'")),
    };
    for key in args.keys() {
        if !f.inputs.iter().any(|i| i.name == key) {
            let allowed: Vec<&str> = f.inputs.iter().map(|i| i.name).collect();
            return Err(format!(
                "{name}: unknown argument '{key}' (allowed: {})",
                allowed.join(", ")
            ));
        }
    }
    for inp in f.inputs {
        if !args.contains_key(inp.name) {
            return Err(format!(
                "{name}: missing argument '{}' ({}, {})",
                inp.name,
                inp.kind.describe(),
                inp.unit
            ));
        }
    }
    let out = (f.eval)(&Args { map: args }).map_err(|e| format!("{name}: {e}"))?;
    if let Some(bad) = out.bad {
        return Err(format!("{name}: {bad}"));
    }
    Ok(out.map)
}

/// Evaluates one line of the JSON Lines stream; never panics, whatever the line holds.
pub fn eval_line(line: &str) -> Value {
    match serde_json::from_str::<Value>(line) {
        Ok(v) => eval_value(&v),
        Err(e) => json!({ "error": format!("line is not valid JSON: {e}") }),
    }
}

/// The `oracle list` document: every function with its ids, inputs (with units) and outputs.
pub fn list() -> Value {
    let fns: Vec<Value> = registry()
        .iter()
        .map(|f| {
            json!({
                "name": f.name,
                "ids": f.ids,
                "inputs": f.inputs.iter().map(|i| json!({
                    "name": i.name, "unit": i.unit, "kind": i.kind.describe()
                })).collect::<Vec<_>>(),
                "outputs": f.outputs.iter().map(|(n, u)| json!({"name": n, "unit": u})).collect::<Vec<_>>(),
            })
        })
        .collect();
    Value::Array(fns)
}

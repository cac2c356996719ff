//! `--set dotted.key=value` overrides and sweep expansion, on YAML values.
//!
//! Both work on the document as a `serde_yaml::Value` before it is typed, so
//! any field at any depth can be overridden or swept, and the typed parse
//! afterwards checks the result exactly as if it had been written in the file.

use serde_yaml::{Mapping, Value};

/// One `--set key=value`.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// The dotted key (`failure.predeployment`, `robots.start.0`).
    pub key: String,
    /// The value, parsed as YAML (`0.2`, `[1, 2]`, `{node: 5}`, `2n`).
    pub value: Value,
    /// The text as given, for messages.
    pub text: String,
}

impl std::str::FromStr for Override {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let (key, value) = s
            .split_once('=')
            .ok_or_else(|| format!("`{s}`: expected KEY=VALUE, such as robots.count=4"))?;
        let key = key.trim();
        if key.is_empty() || key.split('.').any(str::is_empty) {
            return Err(format!(
                "`{s}`: `{key}` is not a dotted key such as robots.count"
            ));
        }
        let value = if value.trim().is_empty() {
            Value::Null
        } else if let Err((_, column, message)) = super::depth::check(value) {
            return Err(format!(
                "`{key}=...`: at column {column} the value is {message}"
            ));
        } else {
            serde_yaml::from_str::<Value>(value)
                .unwrap_or_else(|_| Value::String(value.to_string()))
        };
        Ok(Override {
            key: key.to_string(),
            value,
            text: s.to_string(),
        })
    }
}

/// Sets `key` (dotted; numeric segments index lists) in `doc` to `value`.
///
/// Missing maps are created. A bare enum name on the way (`algorithm:
/// random_walk` with key `algorithm.random_walk.stay`) becomes its map form.
pub fn set_path(doc: &mut Value, key: &str, value: Value) -> Result<(), String> {
    let segs: Vec<&str> = key.split('.').collect();
    let mut cur = doc;
    for (depth, seg) in segs.iter().enumerate() {
        let last = depth + 1 == segs.len();
        let here = segs[..depth].join(".");
        if let Value::String(name) = cur {
            if name == seg {
                let mut m = Mapping::new();
                m.insert(Value::String(name.clone()), Value::Null);
                *cur = Value::Mapping(m);
            }
        }
        if cur.is_null() {
            *cur = Value::Mapping(Mapping::new());
        }
        cur = match cur {
            Value::Mapping(m) => {
                let k = Value::String(seg.to_string());
                if last {
                    m.insert(k, value);
                    return Ok(());
                }
                if !m.contains_key(&k) {
                    m.insert(k.clone(), Value::Null);
                }
                m.get_mut(&k).expect("just inserted")
            }
            Value::Sequence(v) => {
                let i: usize = seg
                    .parse()
                    .map_err(|_| format!("`{here}` is a list: `{seg}` must be an index"))?;
                let len = v.len();
                let slot = v.get_mut(i).ok_or_else(|| {
                    format!("`{here}` has {len} entries; index {i} is out of range")
                })?;
                if last {
                    *slot = value;
                    return Ok(());
                }
                slot
            }
            other => {
                return Err(format!(
                    "cannot set `{key}`: `{here}` is the value `{}`, not a map",
                    compact(other)
                ))
            }
        };
    }
    Ok(())
}

/// `--set sweep=...` (replace or, with `null` / `{}`, drop the whole sweep) and
/// `--set sweep.KEY=[...]` (replace or add one key's list; the key keeps its dots).
pub fn set_sweep(doc: &mut Value, key: &str, value: Value) -> Result<(), String> {
    let Value::Mapping(top) = doc else {
        return Err("the document is not a map".into());
    };
    let sweep_key = Value::String("sweep".into());
    if key == "sweep" {
        match value {
            Value::Null => {
                top.remove(&sweep_key);
            }
            Value::Mapping(m) if m.is_empty() => {
                top.remove(&sweep_key);
            }
            v @ Value::Mapping(_) => {
                top.insert(sweep_key, v);
            }
            other => {
                return Err(format!(
                    "a sweep is a map of dotted keys to lists, not `{}`",
                    compact(&other)
                ))
            }
        }
        return Ok(());
    }
    let inner = &key["sweep.".len()..];
    if !matches!(value, Value::Sequence(_)) {
        return Err(format!(
            "sweep `{inner}` takes a list of values, such as [3, 4]"
        ));
    }
    let entry = top
        .entry(sweep_key)
        .or_insert_with(|| Value::Mapping(Mapping::new()));
    if entry.is_null() {
        *entry = Value::Mapping(Mapping::new());
    }
    match entry {
        Value::Mapping(m) => {
            m.insert(Value::String(inner.to_string()), value);
            Ok(())
        }
        _ => Err("`sweep` is not a map".into()),
    }
}

/// A value on one line (JSON-like), for messages and cell names.
pub fn compact(v: &Value) -> String {
    serde_json::to_string(v).unwrap_or_else(|_| format!("{v:?}"))
}

/// The separator of a joint sweep key (`graph+robots.start+target.start`):
/// its keys vary together, each value of the sweep being a list with one
/// value per key.
pub const JOINT: char = '+';

/// The `(key, value)` pairs of one value of sweep key `key`: itself, or for
/// a joint key its keys with the entries of the list `v` (checked when the
/// sweep is parsed: a list of one value per key).
fn pairs(key: &str, v: &Value) -> Vec<(String, Value)> {
    match v {
        Value::Sequence(items) if key.contains(JOINT) => key
            .split(JOINT)
            .zip(items)
            .map(|(k, x)| (k.to_string(), x.clone()))
            .collect(),
        _ => vec![(key.to_string(), v.clone())],
    }
}

/// The cross product of a sweep, in order (the last key varies fastest); a
/// joint key's values set all of its keys at once, written as separate
/// `key=value` pairs (so a cell's name and random key are those of the same
/// keys swept one by one).
pub fn cross_product(sweep: &[(String, Vec<Value>)]) -> Vec<Vec<(String, Value)>> {
    let mut cells: Vec<Vec<(String, Value)>> = vec![Vec::new()];
    for (key, values) in sweep {
        let mut next = Vec::with_capacity(cells.len() * values.len());
        for c in &cells {
            for v in values {
                let mut c2 = c.clone();
                c2.extend(pairs(key, v));
                next.push(c2);
            }
        }
        cells = next;
    }
    cells
}

/// `key=value,key=value`: a cell's name and the text its random key hashes.
pub fn assignment_text(a: &[(String, Value)]) -> String {
    a.iter()
        .map(|(k, v)| format!("{k}={}", compact(v)))
        .collect::<Vec<_>>()
        .join(",")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc(s: &str) -> Value {
        serde_yaml::from_str(s).unwrap()
    }

    #[test]
    fn sets_nested_keys_creating_maps() {
        let mut d = doc("robots: {count: 2}\n");
        set_path(&mut d, "robots.count", Value::from(5)).unwrap();
        set_path(&mut d, "failure.predeployment", Value::from(0.2)).unwrap();
        assert_eq!(
            d,
            doc("robots: {count: 5}\nfailure: {predeployment: 0.2}\n")
        );
    }

    #[test]
    fn indexes_lists_and_expands_bare_names() {
        let mut d = doc("robots: {start: [1, 2]}\nalgorithm: random_walk\n");
        set_path(&mut d, "robots.start.1", Value::from(7)).unwrap();
        set_path(&mut d, "algorithm.random_walk.stay", Value::from(false)).unwrap();
        assert_eq!(
            d,
            doc("robots: {start: [1, 7]}\nalgorithm: {random_walk: {stay: false}}\n")
        );
        assert!(set_path(&mut d, "robots.start.5", Value::from(1)).is_err());
        assert!(set_path(&mut d, "robots.start.x", Value::from(1)).is_err());
    }

    #[test]
    fn refuses_to_descend_into_scalars() {
        let mut d = doc("seed: 3\n");
        let e = set_path(&mut d, "seed.x", Value::from(1)).unwrap_err();
        assert!(e.contains("`seed` is the value `3`"), "{e}");
    }

    #[test]
    fn sweep_overrides_replace_lists_and_drop_the_sweep() {
        let mut d = doc("sweep: {robots.count: [3, 4, 5], seed: [1, 2]}\n");
        set_sweep(&mut d, "sweep.robots.count", doc("[4]")).unwrap();
        assert_eq!(d, doc("sweep: {robots.count: [4], seed: [1, 2]}\n"));
        assert!(set_sweep(&mut d, "sweep.seed", Value::from(3)).is_err());
        set_sweep(&mut d, "sweep", Value::Null).unwrap();
        assert_eq!(d, doc("{}"));
    }

    #[test]
    fn parses_overrides_as_yaml() {
        let o: Override = "failure.predeployment=[0.1, 0.2]".parse().unwrap();
        assert_eq!(o.value, doc("[0.1, 0.2]"));
        let o: Override = "horizon=2n".parse().unwrap();
        assert_eq!(o.value, Value::from("2n"));
        assert!("nokey".parse::<Override>().is_err());
        assert!("a..b=1".parse::<Override>().is_err());
    }

    #[test]
    fn cross_product_is_ordered_last_key_fastest() {
        let s = vec![
            ("a".to_string(), vec![Value::from(1), Value::from(2)]),
            (
                "b".to_string(),
                vec![Value::from("x"), Value::from("y"), Value::from("z")],
            ),
        ];
        let c = cross_product(&s);
        assert_eq!(c.len(), 6);
        assert_eq!(assignment_text(&c[0]), "a=1,b=\"x\"");
        assert_eq!(assignment_text(&c[5]), "a=2,b=\"z\"");
    }

    #[test]
    fn a_joint_key_sets_its_keys_together() {
        let s = vec![
            (
                "g+t.start".to_string(),
                vec![doc("[museum, 66]"), doc("[office, 54]")],
            ),
            ("n".to_string(), vec![Value::from(3), Value::from(4)]),
        ];
        let c = cross_product(&s);
        assert_eq!(c.len(), 4);
        assert_eq!(assignment_text(&c[0]), "g=\"museum\",t.start=66,n=3");
        assert_eq!(assignment_text(&c[3]), "g=\"office\",t.start=54,n=4");
    }
}

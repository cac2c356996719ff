//! Node labels as users write them: integers or strings.
//!
//! YAML files name nodes `1`, `"A"` or `depot`; the engine works with dense
//! indices. A [`Label`] keeps the user's spelling (and whether it was a number)
//! so that results print nodes exactly as the input named them.

use serde::de::{self, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;

/// A node label: the text of an integer or a string, compared by text.
///
/// `1` and `"1"` are the same label; an integer label is written back as a
/// JSON/YAML number, a string label as a string.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Label {
    text: String,
    numeric: bool,
}

impl Label {
    /// A label from an integer.
    pub fn int(v: i64) -> Self {
        Label {
            text: v.to_string(),
            numeric: true,
        }
    }

    /// A label from text; text that is a plain integer is treated as one.
    pub fn text(s: &str) -> Self {
        let numeric = s.parse::<i64>().is_ok_and(|v| v.to_string() == s);
        Label {
            text: s.to_string(),
            numeric,
        }
    }

    /// The label's text.
    pub fn as_str(&self) -> &str {
        &self.text
    }

    /// The label as an integer, if it is one.
    pub fn as_int(&self) -> Option<i64> {
        if self.numeric {
            self.text.parse().ok()
        } else {
            None
        }
    }

    /// The label as a YAML value (a number when it is one).
    pub fn to_yaml(&self) -> serde_yaml::Value {
        match self.as_int() {
            Some(v) => serde_yaml::Value::Number(v.into()),
            None => serde_yaml::Value::String(self.text.clone()),
        }
    }
}

impl fmt::Display for Label {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

impl Serialize for Label {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self.as_int() {
            Some(v) => s.serialize_i64(v),
            None => s.serialize_str(&self.text),
        }
    }
}

struct LabelVisitor;

impl Visitor<'_> for LabelVisitor {
    type Value = Label;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a node label (an integer or a string)")
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Label, E> {
        Ok(Label::int(v))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Label, E> {
        i64::try_from(v)
            .map(Label::int)
            .map_err(|_| E::custom("node label integer too large"))
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<Label, E> {
        if v.is_empty() {
            return Err(E::custom("a node label may not be empty"));
        }
        Ok(Label::text(v))
    }
}

impl<'de> Deserialize<'de> for Label {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(LabelVisitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integer_and_string_spellings_are_one_label() {
        assert_eq!(Label::int(7), Label::text("7"));
        assert_ne!(Label::text("07"), Label::int(7));
        assert_eq!(Label::text("A").as_int(), None);
        let l: Label = serde_yaml::from_str("12").unwrap();
        assert_eq!(serde_json::to_string(&l).unwrap(), "12");
        let l: Label = serde_yaml::from_str("depot").unwrap();
        assert_eq!(serde_json::to_string(&l).unwrap(), "\"depot\"");
    }

    #[test]
    fn floats_and_empty_strings_are_not_labels() {
        assert!(serde_yaml::from_str::<Label>("1.5").is_err());
        assert!(serde_yaml::from_str::<Label>("''").is_err());
    }
}

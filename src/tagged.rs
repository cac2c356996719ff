//! Enums written as a bare name or a one-key map, with precise errors.
//!
//! The schema's choices (`motion: random_walk` or `motion: {matrix: ...}`,
//! `algorithm: random_walk` or `algorithm: {fixed_paths: {...}}`) are
//! externally tagged enums. serde's derive would accept only one spelling
//! (or YAML `!tags`) and untagged enums lose the error location, so each such
//! enum implements [`Tagged`] and gets its `Deserialize` from
//! [`deserialize_tagged`]: the parser then reports an unknown name or a bad
//! parameter at its line and column, with the list of valid names.

use serde::de::{self, MapAccess, Visitor};
use serde::{Deserializer, Serialize, Serializer};
use std::fmt;
use std::marker::PhantomData;

/// An enum spelled `name` or `{name: parameters}`.
pub trait Tagged: Sized {
    /// What the value is, for messages ("a target motion").
    const WHAT: &'static str;
    /// Every accepted name.
    const NAMES: &'static [&'static str];
    /// The value for a bare name (or `{name: null}`); `None` if the name needs parameters.
    fn from_name(name: &str) -> Option<Self>;
    /// The value for `{name: <value>}`: read the value from `map`.
    fn from_entry<'de, A: MapAccess<'de>>(name: &str, map: &mut A) -> Result<Self, A::Error>;
}

struct TaggedVisitor<T>(PhantomData<T>);

impl<'de, T: Tagged> Visitor<'de> for TaggedVisitor<T> {
    type Value = T;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(
            f,
            "{}: one of `{}` (a name, or a one-key map of a name to its parameters)",
            T::WHAT,
            T::NAMES.join("`, `")
        )
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<T, E> {
        if !T::NAMES.contains(&v) {
            return Err(E::unknown_variant(v, T::NAMES));
        }
        T::from_name(v)
            .ok_or_else(|| E::custom(format!("`{v}` needs parameters: write `{{{v}: {{...}}}}`")))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<T, A::Error> {
        let Some(name) = map.next_key::<String>()? else {
            return Err(de::Error::custom(format!(
                "expected {}, found an empty map",
                T::WHAT
            )));
        };
        if !T::NAMES.contains(&name.as_str()) {
            return Err(de::Error::unknown_variant(&name, T::NAMES));
        }
        let value = T::from_entry(&name, &mut map)?;
        if let Some(extra) = map.next_key::<String>()? {
            return Err(de::Error::custom(format!(
                "{} takes exactly one of `{}`; found `{name}` and also `{extra}`",
                T::WHAT,
                T::NAMES.join("`, `")
            )));
        }
        Ok(value)
    }
}

/// `Deserialize` for a [`Tagged`] enum.
pub fn deserialize_tagged<'de, D: Deserializer<'de>, T: Tagged>(d: D) -> Result<T, D::Error> {
    d.deserialize_any(TaggedVisitor(PhantomData))
}

/// Reads `{name: params}` where `params` may be omitted (`null`) to mean the defaults.
pub fn params_or_default<'de, A, P>(map: &mut A) -> Result<P, A::Error>
where
    A: MapAccess<'de>,
    P: serde::Deserialize<'de> + Default,
{
    Ok(map.next_value::<Option<P>>()?.unwrap_or_default())
}

/// Implements `Deserialize` for a type that implements [`Tagged`].
#[macro_export]
macro_rules! impl_tagged_deserialize {
    ($t:ty) => {
        impl<'de> serde::Deserialize<'de> for $t {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                $crate::tagged::deserialize_tagged(d)
            }
        }
    };
}

/// Serializes `{key: value}`, the map form of a [`Tagged`] enum.
pub fn single_entry<S: Serializer, V: Serialize + ?Sized>(
    s: S,
    key: &str,
    value: &V,
) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeMap;
    let mut m = s.serialize_map(Some(1))?;
    m.serialize_entry(key, value)?;
    m.end()
}

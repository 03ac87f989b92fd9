//! Deserialisation of the internally tagged enums (`{"type": "sphere", ...}`) that keeps the
//! JSON path and the parser's position.
//!
//! serde's own `#[serde(tag = "type")]` buffers the whole object before it looks at the tag, and
//! errors inside the buffer lose both the inner path (`serde_path_to_error` stops at
//! `objects[2]`) and the line:column. Instead the enums derive serde's *externally* tagged
//! deserialiser as an inherent function (`#[serde(remote = "Self")]`), and the `Deserialize`
//! impls here feed it an adapter that reads the `type` key first and then hands the *rest of the
//! same streaming map* to the variant's derived visitor. So every field is read straight from
//! the tracked `serde_json` deserialiser: paths like `objects[2].radius` and positions survive.
//!
//! When `type` is not the first key, the object is buffered as a `serde_json::Value`, reordered
//! with `type` first and deserialised with a nested path tracker. serde's error type can only
//! carry a message, so the inner path travels inside the message behind a private marker
//! ([`encode_inner_path`]); `load.rs` takes it out again and joins it to the outer path.

use super::desc::{LightDesc, MaterialDesc, ObjectDesc, Scale};
use serde::Deserialize;
use serde::de::IntoDeserializer;
use serde::de::{
    self, DeserializeSeed, Deserializer, EnumAccess, MapAccess, VariantAccess, Visitor,
};
use std::fmt;
use std::marker::PhantomData;

/// Marks a message that carries a path relative to the value that raised it.
const INNER_PATH_MARK: &str = "\u{1}snell-inner-path:";

/// Puts `path` (relative to the value being deserialised) in front of `message`.
pub(crate) fn encode_inner_path(path: &str, message: &str) -> String {
    format!("{INNER_PATH_MARK}{path}\u{1}{message}")
}

/// Splits a message made by [`encode_inner_path`] into (path, message).
pub(crate) fn decode_inner_path(message: &str) -> Option<(&str, &str)> {
    message.strip_prefix(INNER_PATH_MARK)?.split_once('\u{1}')
}

/// Formats a tracked path as `objects[2].radius` (the empty string for the document itself).
pub(crate) fn path_string(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut out = String::new();
    for segment in path {
        match segment {
            Segment::Seq { index } => out.push_str(&format!("[{index}]")),
            Segment::Map { key } | Segment::Enum { variant: key } => join_key(&mut out, key),
            // A key the parser could not read (a syntax error inside an object): the path
            // stops at the object.
            Segment::Unknown => {}
        }
    }
    out
}

fn join_key(out: &mut String, key: &str) {
    if !out.is_empty() {
        out.push('.');
    }
    out.push_str(key);
}

/// Joins an outer path and a path relative to it.
pub(crate) fn join_paths(outer: &str, inner: &str) -> String {
    if outer.is_empty() || inner.is_empty() || inner.starts_with('[') {
        format!("{outer}{inner}")
    } else {
        format!("{outer}.{inner}")
    }
}

/// An internally tagged enum whose externally tagged deserialiser serde derived (`remote = "Self"`).
trait Tagged: Sized {
    /// What one of these is called in messages, with its article ("an object", "a light").
    const WHAT: &'static str;
    /// The derived deserialiser, which expects an enum: `{variant: {fields}}`.
    fn derived<'de, D: Deserializer<'de>>(d: D) -> Result<Self, D::Error>;
}

macro_rules! tagged_deserialize {
    ($ty:ident, $what:literal) => {
        impl Tagged for $ty {
            const WHAT: &'static str = $what;
            fn derived<'de, D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                // The inherent function that `#[serde(remote = "Self")]` generates.
                $ty::deserialize(d)
            }
        }

        impl<'de> Deserialize<'de> for $ty {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                d.deserialize_map(TaggedVisitor::<$ty>(PhantomData))
            }
        }
    };
}

tagged_deserialize!(MaterialDesc, "a material");
tagged_deserialize!(LightDesc, "a light");
tagged_deserialize!(ObjectDesc, "an object");

/// Visits the JSON object of a tagged enum.
struct TaggedVisitor<T>(PhantomData<T>);

impl<'de, T: Tagged> Visitor<'de> for TaggedVisitor<T> {
    type Value = T;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "{} (a JSON object with a \"type\" field)", T::WHAT)
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<T, A::Error> {
        let Some(first) = map.next_key::<String>()? else {
            return Err(de::Error::missing_field("type"));
        };
        if first == "type" {
            // Fast path: stream the rest of the object into the variant.
            return T::derived(TagFirst { map });
        }
        // Slow path: buffer, move `type` to the front, deserialise with a nested tracker.
        let mut entries = vec![(first, map.next_value::<serde_json::Value>()?)];
        while let Some(entry) = map.next_entry::<String, serde_json::Value>()? {
            entries.push(entry);
        }
        let Some(at) = entries.iter().position(|(k, _)| k == "type") else {
            return Err(de::Error::missing_field("type"));
        };
        let tag = entries.remove(at);
        entries.insert(0, tag);
        let buffered: de::value::MapDeserializer<'de, _, serde_json::Error> =
            de::value::MapDeserializer::new(entries.into_iter());
        let mut track = serde_path_to_error::Track::new();
        let result = serde_path_to_error::Deserializer::new(buffered, &mut track)
            .deserialize_map(TaggedVisitor::<T>(PhantomData));
        result.map_err(|err| {
            let mut path = path_string(&track.path());
            let message = err.to_string();
            let message = match decode_inner_path(&message) {
                Some((deeper, msg)) => {
                    path = join_paths(&path, deeper);
                    msg
                }
                None => &message,
            };
            de::Error::custom(encode_inner_path(&path, message))
        })
    }
}

/// The rest of a map whose first key, `type`, has been read: deserialises as an enum.
struct TagFirst<A> {
    map: A,
}

impl<'de, A: MapAccess<'de>> Deserializer<'de> for TagFirst<A> {
    type Error = A::Error;

    fn deserialize_enum<V: Visitor<'de>>(
        mut self,
        _name: &'static str,
        variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, A::Error> {
        let tag = self.map.next_value_seed(TagSeed { variants })?;
        visitor.visit_enum(TagAccess { tag, map: self.map })
    }

    fn deserialize_any<V: Visitor<'de>>(self, _visitor: V) -> Result<V::Value, A::Error> {
        Err(de::Error::custom(
            "internal error: a tagged object must deserialise as an enum",
        ))
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string
        bytes byte_buf option unit unit_struct newtype_struct seq tuple
        tuple_struct map struct identifier ignored_any
    }
}

/// Reads the `type` value and checks it names a variant.
struct TagSeed {
    variants: &'static [&'static str],
}

impl<'de> DeserializeSeed<'de> for TagSeed {
    type Value = &'static str;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<&'static str, D::Error> {
        d.deserialize_str(self)
    }
}

impl<'de> Visitor<'de> for TagSeed {
    type Value = &'static str;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a string naming the type")
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<&'static str, E> {
        match self.variants.iter().find(|name| **name == v) {
            Some(name) => Ok(name),
            None => Err(E::unknown_variant(v, self.variants)),
        }
    }
}

/// The enum seen by the derived visitor: the variant is the tag, its fields the rest of the map.
struct TagAccess<A> {
    tag: &'static str,
    map: A,
}

impl<'de, A: MapAccess<'de>> EnumAccess<'de> for TagAccess<A> {
    type Error = A::Error;
    type Variant = Self;

    fn variant_seed<S: DeserializeSeed<'de>>(self, seed: S) -> Result<(S::Value, Self), A::Error> {
        let tag: de::value::StrDeserializer<'_, A::Error> = self.tag.into_deserializer();
        Ok((seed.deserialize(tag)?, self))
    }
}

impl<'de, A: MapAccess<'de>> VariantAccess<'de> for TagAccess<A> {
    type Error = A::Error;

    fn unit_variant(self) -> Result<(), A::Error> {
        Err(de::Error::custom(
            "internal error: tagged variants must have fields",
        ))
    }

    fn newtype_variant_seed<S: DeserializeSeed<'de>>(self, _seed: S) -> Result<S::Value, A::Error> {
        Err(de::Error::custom(
            "internal error: tagged variants must have named fields",
        ))
    }

    fn tuple_variant<V: Visitor<'de>>(self, _len: usize, _v: V) -> Result<V::Value, A::Error> {
        Err(de::Error::custom(
            "internal error: tagged variants must have named fields",
        ))
    }

    fn struct_variant<V: Visitor<'de>>(
        self,
        _fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, A::Error> {
        visitor.visit_map(self.map)
    }
}

impl<'de> Deserialize<'de> for Scale {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(ScaleVisitor)
    }
}

/// A number (uniform scale) or an array of exactly 3 numbers (per-axis scale).
struct ScaleVisitor;

impl<'de> Visitor<'de> for ScaleVisitor {
    type Value = Scale;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a number or an array of 3 numbers")
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Scale, E> {
        Ok(Scale::Uniform(v))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Scale, E> {
        Ok(Scale::Uniform(v as f64))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Scale, E> {
        Ok(Scale::Uniform(v as f64))
    }

    fn visit_seq<S: de::SeqAccess<'de>>(self, mut seq: S) -> Result<Scale, S::Error> {
        let mut v = [0.0; 3];
        for (i, slot) in v.iter_mut().enumerate() {
            *slot = seq
                .next_element::<f64>()?
                .ok_or_else(|| de::Error::invalid_length(i, &self))?;
        }
        if seq.next_element::<de::IgnoredAny>()?.is_some() {
            return Err(de::Error::invalid_length(4, &self));
        }
        Ok(Scale::PerAxis(v))
    }
}

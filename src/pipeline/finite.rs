//! No stage publishes a number that is not finite. serde_json writes NaN and ±∞ as `null`, which
//! the reader then refuses (or, inside an `Option`, silently reads as "absent"), so one bad value
//! would poison the cache: the entry verifies and every later run fails. [`first_non_finite`]
//! walks a value as serde sees it and names the first NaN or ±∞ by its path.

use serde::Serialize;
use serde::ser;
use std::fmt;

/// Path (`young_modulus`, `frames[3].stress`) and value of the first non-finite number in `v`.
pub fn first_non_finite<T: Serialize + ?Sized>(v: &T) -> Option<(String, f64)> {
    let mut walker = Walker { path: Vec::new() };
    match v.serialize(&mut walker) {
        Err(Stop::NonFinite(path, value)) => Some((path, value)),
        _ => None,
    }
}

/// Why the walk stopped: a non-finite number, or a serializer's own error (not ours to judge).
#[derive(Debug)]
enum Stop {
    NonFinite(String, f64),
    Other,
}

impl fmt::Display for Stop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("stop")
    }
}

impl std::error::Error for Stop {}

impl ser::Error for Stop {
    fn custom<M: fmt::Display>(_: M) -> Self {
        Stop::Other
    }
}

struct Walker {
    path: Vec<String>,
}

impl Walker {
    fn float(&self, v: f64) -> Result<(), Stop> {
        if v.is_finite() {
            return Ok(());
        }
        let mut path = String::new();
        for p in &self.path {
            if !p.starts_with('[') && !path.is_empty() {
                path.push('.');
            }
            path.push_str(p);
        }
        Err(Stop::NonFinite(path, v))
    }

    fn at<T: Serialize + ?Sized>(&mut self, part: String, v: &T) -> Result<(), Stop> {
        self.path.push(part);
        v.serialize(&mut *self)?;
        self.path.pop();
        Ok(())
    }
}

/// Sequence elements and map entries are named by their index.
struct Compound<'a> {
    walker: &'a mut Walker,
    index: usize,
}

impl Compound<'_> {
    fn element<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Stop> {
        let part = format!("[{}]", self.index);
        self.index += 1;
        self.walker.at(part, v)
    }
}

macro_rules! ignore {
    ($($name:ident: $ty:ty),*) => {
        $(fn $name(self, _: $ty) -> Result<(), Stop> { Ok(()) })*
    };
}

impl<'a> ser::Serializer for &'a mut Walker {
    type Ok = ();
    type Error = Stop;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    ignore!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
        serialize_i64: i64, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32,
        serialize_u64: u64, serialize_char: char, serialize_str: &str, serialize_bytes: &[u8],
        serialize_unit_struct: &'static str);

    fn serialize_f32(self, v: f32) -> Result<(), Stop> {
        self.float(v as f64)
    }
    fn serialize_f64(self, v: f64) -> Result<(), Stop> {
        self.float(v)
    }
    fn serialize_none(self) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> Result<(), Stop> {
        v.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        v: &T,
    ) -> Result<(), Stop> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        v: &T,
    ) -> Result<(), Stop> {
        self.at(variant.to_string(), v)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Compound<'a>, Stop> {
        Ok(Compound {
            walker: self,
            index: 0,
        })
    }
    fn serialize_tuple(self, len: usize) -> Result<Compound<'a>, Stop> {
        self.serialize_seq(Some(len))
    }
    fn serialize_tuple_struct(self, _: &'static str, len: usize) -> Result<Compound<'a>, Stop> {
        self.serialize_seq(Some(len))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        len: usize,
    ) -> Result<Compound<'a>, Stop> {
        self.serialize_seq(Some(len))
    }
    fn serialize_map(self, len: Option<usize>) -> Result<Compound<'a>, Stop> {
        self.serialize_seq(len)
    }
    fn serialize_struct(self, _: &'static str, len: usize) -> Result<Compound<'a>, Stop> {
        self.serialize_seq(Some(len))
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        len: usize,
    ) -> Result<Compound<'a>, Stop> {
        self.serialize_seq(Some(len))
    }
}

/// Sequence-like compounds: each element is named by its index.
macro_rules! by_index {
    ($($trait:ident :: $method:ident),*) => {$(
        impl ser::$trait for Compound<'_> {
            type Ok = ();
            type Error = Stop;
            fn $method<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Stop> {
                self.element(v)
            }
            fn end(self) -> Result<(), Stop> {
                Ok(())
            }
        }
    )*};
}
by_index!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

/// Struct-like compounds: each field is named by its key.
macro_rules! by_key {
    ($($trait:ident),*) => {$(
        impl ser::$trait for Compound<'_> {
            type Ok = ();
            type Error = Stop;
            fn serialize_field<T: Serialize + ?Sized>(
                &mut self,
                key: &'static str,
                v: &T,
            ) -> Result<(), Stop> {
                self.walker.at(key.to_string(), v)
            }
            fn end(self) -> Result<(), Stop> {
                Ok(())
            }
        }
    )*};
}
by_key!(SerializeStruct, SerializeStructVariant);

impl ser::SerializeMap for Compound<'_> {
    type Ok = ();
    type Error = Stop;
    // Entries are named by their index: no output has a key that is not a string.
    fn serialize_key<T: Serialize + ?Sized>(&mut self, _: &T) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Stop> {
        self.element(v)
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    #[derive(Serialize)]
    struct Frame {
        stress: f64,
        strain: Option<f64>,
    }

    #[derive(Serialize)]
    struct Out {
        young_modulus: f64,
        frames: Vec<Frame>,
        by_name: BTreeMap<String, (f64, f32)>,
    }

    fn out() -> Out {
        Out {
            young_modulus: 7e10,
            frames: vec![
                Frame {
                    stress: 1.0,
                    strain: None,
                },
                Frame {
                    stress: 2.0,
                    strain: Some(0.1),
                },
            ],
            by_name: BTreeMap::from([("a".to_string(), (1.0, 2.0))]),
        }
    }

    #[test]
    fn finds_the_first_nan_or_infinity_by_its_path_and_nothing_in_a_finite_value() {
        assert_eq!(first_non_finite(&out()), None);
        let mut o = out();
        o.young_modulus = f64::NAN;
        let (path, v) = first_non_finite(&o).unwrap();
        assert_eq!(path, "young_modulus");
        assert!(v.is_nan());
        let mut o = out();
        o.frames[1].strain = Some(f64::INFINITY);
        assert_eq!(
            first_non_finite(&o),
            Some(("frames[1].strain".to_string(), f64::INFINITY))
        );
        let mut o = out();
        o.by_name.insert("b".into(), (0.0, f32::NEG_INFINITY));
        assert_eq!(
            first_non_finite(&o),
            Some(("by_name[1][1]".to_string(), f64::NEG_INFINITY))
        );
    }
}

//! Model families chosen in a scene by name (suspension drag laws, void-fraction schemes,
//! IB forcings). A family implements [`ByName`] once, from its one list of members, and
//! gets its serde form from [`serialize`] and [`deserialize`]: the scene writes the member's
//! name as a string (`drag = "difelice"`), and an unknown name is refused with the list of
//! the allowed ones.

use serde::{de, Deserializer, Serializer};

/// A model family whose members are written in scenes by name.
pub trait ByName: Sized {
    /// The names of all members, in the order of the family's list.
    const NAMES: &'static [&'static str];

    /// The member's name as a scene writes it.
    fn name(&self) -> &'static str;

    /// The member called `name` (with its default parameters), if there is one.
    fn from_name(name: &str) -> Option<Self>;
}

/// Write a member as its name.
pub fn serialize<T: ByName, S: Serializer>(value: &T, serializer: S) -> Result<S::Ok, S::Error> {
    serializer.serialize_str(value.name())
}

/// Read a member from its name; an unknown name is an "unknown variant" error listing
/// [`ByName::NAMES`].
pub fn deserialize<'de, T: ByName, D: Deserializer<'de>>(deserializer: D) -> Result<T, D::Error> {
    struct NameVisitor<T>(std::marker::PhantomData<T>);
    impl<T: ByName> de::Visitor<'_> for NameVisitor<T> {
        type Value = T;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            write!(f, "one of {:?}", T::NAMES)
        }
        fn visit_str<E: de::Error>(self, name: &str) -> Result<T, E> {
            T::from_name(name).ok_or_else(|| E::unknown_variant(name, T::NAMES))
        }
    }
    deserializer.deserialize_str(NameVisitor(std::marker::PhantomData))
}

/// Implement `serde::Serialize` and `serde::Deserialize` for a [`ByName`] family.
macro_rules! serde_by_name {
    ($family:ty) => {
        impl serde::Serialize for $family {
            fn serialize<S: serde::Serializer>(
                &self,
                serializer: S,
            ) -> std::result::Result<S::Ok, S::Error> {
                $crate::coupling::named::serialize(self, serializer)
            }
        }
        impl<'de> serde::Deserialize<'de> for $family {
            fn deserialize<D: serde::Deserializer<'de>>(
                deserializer: D,
            ) -> std::result::Result<Self, D::Error> {
                $crate::coupling::named::deserialize(deserializer)
            }
        }
    };
}
pub(crate) use serde_by_name;

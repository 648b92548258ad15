//! Typed value references and the values of one instance.
//!
//! A [`Vr<T>`] is what a declaration hands back: the FMI value reference
//! (the variable's index in its model's table, as written to the XML) and
//! its slot in the storage of its base type. [`Values`] keeps Reals as
//! `f64`, Integers as `i32`, Booleans as `bool` and Strings as `String`, and
//! is indexed by typed references: `values[beta]` is an `f64`,
//! `values[aux_layer]` a `bool`.

use mgfmu_fmi2::BaseType;
use serde::{Deserialize, Serialize};
use std::marker::PhantomData;

/// A Rust type that stores an FMI base type.
pub trait ValueType: Clone + PartialEq + std::fmt::Debug + Send + Sync + 'static {
    const BASE: BaseType;
    fn storage(values: &Values) -> &Vec<Self>;
    fn storage_mut(values: &mut Values) -> &mut Vec<Self>;
    /// The declared start value.
    fn start(self) -> Start;
}

impl ValueType for f64 {
    const BASE: BaseType = BaseType::Real;
    fn storage(values: &Values) -> &Vec<f64> {
        &values.real
    }
    fn storage_mut(values: &mut Values) -> &mut Vec<f64> {
        &mut values.real
    }
    fn start(self) -> Start {
        Start::Real(self)
    }
}

impl ValueType for i32 {
    const BASE: BaseType = BaseType::Integer;
    fn storage(values: &Values) -> &Vec<i32> {
        &values.integer
    }
    fn storage_mut(values: &mut Values) -> &mut Vec<i32> {
        &mut values.integer
    }
    fn start(self) -> Start {
        Start::Integer(self)
    }
}

impl ValueType for bool {
    const BASE: BaseType = BaseType::Boolean;
    fn storage(values: &Values) -> &Vec<bool> {
        &values.boolean
    }
    fn storage_mut(values: &mut Values) -> &mut Vec<bool> {
        &mut values.boolean
    }
    fn start(self) -> Start {
        Start::Boolean(self)
    }
}

impl ValueType for String {
    const BASE: BaseType = BaseType::String;
    fn storage(values: &Values) -> &Vec<String> {
        &values.string
    }
    fn storage_mut(values: &mut Values) -> &mut Vec<String> {
        &mut values.string
    }
    fn start(self) -> Start {
        Start::String(self)
    }
}

/// A typed value reference.
#[derive(Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Vr<T> {
    vr: u32,
    slot: u32,
    #[serde(skip)]
    _type: PhantomData<fn() -> T>,
}

impl<T> Vr<T> {
    pub(crate) fn new(vr: u32, slot: u32) -> Self {
        Vr { vr, slot, _type: PhantomData }
    }

    /// The FMI value reference (what dependency lists name).
    pub fn vr(self) -> u32 {
        self.vr
    }

    /// The index into the storage of this base type.
    pub(crate) fn slot(self) -> usize {
        self.slot as usize
    }
}

impl<T> Clone for Vr<T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<T> Copy for Vr<T> {}

impl<T> PartialEq for Vr<T> {
    fn eq(&self, other: &Self) -> bool {
        self.vr == other.vr
    }
}

impl<T> Eq for Vr<T> {}

impl<T> std::fmt::Debug for Vr<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Vr({})", self.vr)
    }
}

/// A declared start value, of the variable's own type.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Start {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

impl Start {
    /// As a number (Booleans 0/1); `None` for a String.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Start::Real(x) => Some(*x),
            Start::Integer(i) => Some(f64::from(*i)),
            Start::Boolean(b) => Some(if *b { 1.0 } else { 0.0 }),
            Start::String(_) => None,
        }
    }
}

/// The values of one instance, each base type in its own vector.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Values {
    pub real: Vec<f64>,
    pub integer: Vec<i32>,
    pub boolean: Vec<bool>,
    pub string: Vec<String>,
}

impl Values {
    pub fn set<T: ValueType>(&mut self, vr: Vr<T>, value: T) {
        T::storage_mut(self)[vr.slot()] = value;
    }
}

impl<T: ValueType> std::ops::Index<Vr<T>> for Values {
    type Output = T;
    fn index(&self, vr: Vr<T>) -> &T {
        &T::storage(self)[vr.slot()]
    }
}

impl<T: ValueType> std::ops::IndexMut<Vr<T>> for Values {
    fn index_mut(&mut self, vr: Vr<T>) -> &mut T {
        &mut T::storage_mut(self)[vr.slot()]
    }
}

//! [`NameIndex`]: variables by name without a second copy of the names.
//!
//! A 1024-DG attack FMU declares 104,116 variables; a map from each name
//! (cloned) to its index was a String allocation and two SipHash passes per
//! variable, on the FMU side at every `fmi2Instantiate` and on the master's
//! at every load. The index keeps a 64-bit hash of each name instead (xxh3,
//! and the map takes that hash as it is) and compares the name itself,
//! which the caller owns, on lookup; the rare name whose hash another name
//! already holds goes to a small map of owned names.

use std::collections::hash_map::Entry;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

#[derive(Debug, Clone)]
pub struct NameIndex {
    by_hash: HashMap<u64, u32, BuildHasherDefault<AlreadyHashed>>,
    overflow: HashMap<String, u32>,
    hash: fn(&str) -> u64,
}

/// The keys of `by_hash` are hashes already.
#[derive(Default)]
struct AlreadyHashed(u64);

impl Hasher for AlreadyHashed {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        // Only u64 keys are hashed here; fold anything else in all the same.
        for &b in bytes {
            self.0 = self.0.rotate_left(8) ^ u64::from(b);
        }
    }
    fn write_u64(&mut self, x: u64) {
        self.0 = x;
    }
}

impl Default for NameIndex {
    fn default() -> Self {
        NameIndex::with_capacity(0)
    }
}

fn name_hash(name: &str) -> u64 {
    twox_hash::XxHash3_64::oneshot(name.as_bytes())
}

impl NameIndex {
    pub fn with_capacity(n: usize) -> NameIndex {
        NameIndex::with_hash(n, name_hash)
    }

    fn with_hash(n: usize, hash: fn(&str) -> u64) -> NameIndex {
        NameIndex { by_hash: HashMap::with_capacity_and_hasher(n, Default::default()), overflow: HashMap::new(), hash }
    }

    /// The index of `len` names, the k-th being `name_of(k)`; of two equal
    /// names the later one is found, as a map of the names would have it.
    pub fn of<'n>(len: usize, name_of: impl Fn(u32) -> &'n str) -> NameIndex {
        let mut index = NameIndex::with_capacity(len);
        for k in 0..len as u32 {
            index.insert(name_of(k), k, &name_of);
        }
        index
    }

    /// The index stored for `name`; `name_of` gives the name of a stored index.
    pub fn get<'n>(&self, name: &str, name_of: impl Fn(u32) -> &'n str) -> Option<u32> {
        let i = *self.by_hash.get(&(self.hash)(name))?;
        if name_of(i) == name {
            Some(i)
        } else {
            self.overflow.get(name).copied()
        }
    }

    /// Store `index` for `name`, replacing what `name` had.
    pub fn insert<'n>(&mut self, name: &str, index: u32, name_of: impl Fn(u32) -> &'n str) {
        match self.by_hash.entry((self.hash)(name)) {
            Entry::Vacant(e) => {
                e.insert(index);
            }
            Entry::Occupied(mut e) if name_of(*e.get()) == name => {
                e.insert(index);
            }
            Entry::Occupied(_) => {
                self.overflow.insert(name.to_string(), index);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_every_name_and_the_last_of_a_duplicate_also_when_hashes_collide() {
        let names = ["dg[1].omega", "rx[1,4].omega", "beta", "rx[1,4].omega"];
        let name_of = |k: u32| names[k as usize];
        let mut colliding = NameIndex::with_hash(0, |_| 7);
        for (i, n) in names.iter().enumerate() {
            colliding.insert(n, i as u32, name_of);
        }
        for index in [NameIndex::of(names.len(), name_of), colliding] {
            assert_eq!(index.get("dg[1].omega", name_of), Some(0));
            assert_eq!(index.get("beta", name_of), Some(2));
            assert_eq!(index.get("rx[1,4].omega", name_of), Some(3));
            assert_eq!(index.get("gamma", name_of), None);
            assert_eq!(index.get("", name_of), None);
        }
    }
}

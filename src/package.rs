//! FMU packaging.

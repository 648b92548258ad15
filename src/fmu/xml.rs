//! modelDescription.xml generation.

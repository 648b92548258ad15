//! Base types, causality, variability and initial of FMI 2.0 section
//! 2.2.7, and the rules that tie them together: which combinations are
//! legal, which need a start value, which may be set in which state, which
//! are initial unknowns; and the structured naming convention (2.2.9).

use serde::{Deserialize, Serialize};

/// The type element of a ScalarVariable or SimpleType.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum BaseType {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

impl BaseType {
    pub fn name(self) -> &'static str {
        match self {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Boolean => "Boolean",
            BaseType::String => "String",
            BaseType::Enumeration => "Enumeration",
        }
    }

    pub(crate) fn from_element(name: &str) -> Option<Self> {
        Some(match name {
            "Real" => BaseType::Real,
            "Integer" => BaseType::Integer,
            "Boolean" => BaseType::Boolean,
            "String" => BaseType::String,
            "Enumeration" => BaseType::Enumeration,
            _ => return None,
        })
    }
}

macro_rules! xml_enum {
    ($(#[$m:meta])* $name:ident { $($variant:ident = $text:literal),* $(,)? }) => {
        $(#[$m])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
        pub enum $name {
            $(#[serde(rename = $text)] $variant,)*
        }

        impl $name {
            #[cfg(test)]
            const ALL: &'static [$name] = &[$($name::$variant,)*];

            /// The attribute text.
            pub fn xml_name(self) -> &'static str {
                match self {
                    $($name::$variant => $text,)*
                }
            }

            pub(crate) fn from_xml(s: &str) -> Option<Self> {
                match s {
                    $($text => Some($name::$variant),)*
                    _ => None,
                }
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.xml_name())
            }
        }
    };
}

xml_enum! {
    Causality {
        Parameter = "parameter",
        CalculatedParameter = "calculatedParameter",
        Input = "input",
        Output = "output",
        Local = "local",
        Independent = "independent",
    }
}

xml_enum! {
    Variability {
        Constant = "constant",
        Fixed = "fixed",
        Tunable = "tunable",
        Discrete = "discrete",
        Continuous = "continuous",
    }
}

xml_enum! {
    Initial {
        Exact = "exact",
        Approx = "approx",
        Calculated = "calculated",
    }
}

impl Causality {
    /// The schema default.
    pub(crate) const DEFAULT: Causality = Causality::Local;
}

impl Variability {
    /// The schema default.
    pub(crate) const DEFAULT: Variability = Variability::Continuous;
}

/// FMI 2.0 section 2.2.7, the table of causality x variability: which
/// combinations are legal, and for a legal one which `initial` values are
/// allowed (the first is the default). `None` for an illegal combination;
/// an empty list means `initial` must not be given.
pub fn allowed_initials(c: Causality, v: Variability) -> Option<&'static [Initial]> {
    use Causality as C;
    use Initial::*;
    use Variability as V;
    match (c, v) {
        (C::Parameter, V::Fixed | V::Tunable) => Some(&[Exact]),
        (C::CalculatedParameter, V::Fixed | V::Tunable) => Some(&[Calculated, Approx]),
        (C::Input, V::Discrete | V::Continuous) => Some(&[]),
        (C::Output, V::Constant) => Some(&[Exact]),
        (C::Output, V::Discrete | V::Continuous) => Some(&[Calculated, Exact, Approx]),
        (C::Local, V::Constant) => Some(&[Exact]),
        (C::Local, V::Fixed | V::Tunable) => Some(&[Calculated, Approx]),
        (C::Local, V::Discrete | V::Continuous) => Some(&[Calculated, Exact, Approx]),
        (C::Independent, V::Continuous) => Some(&[]),
        _ => None,
    }
}

/// The effective initial: as given, else the table's default (`None` where
/// `initial` does not apply, or for an illegal combination).
pub(crate) fn effective_initial(c: Causality, v: Variability, given: Option<Initial>) -> Option<Initial> {
    given.or_else(|| allowed_initials(c, v)?.first().copied())
}

/// Whether a variable with this causality and (effective) initial must
/// carry a start value; otherwise it must not.
pub fn start_required(c: Causality, initial: Option<Initial>) -> bool {
    match c {
        Causality::Input => true,
        Causality::Independent => false,
        _ => matches!(initial, Some(Initial::Exact | Initial::Approx)),
    }
}

/// May `fmi2Set*` change this variable before and during Initialization
/// Mode (FMI 2.0 section 4.2.4: variables with initial exact or approx,
/// and inputs)?
pub fn settable_before_init(c: Causality, v: Variability, initial: Option<Initial>) -> bool {
    v != Variability::Constant && (c == Causality::Input || matches!(initial, Some(Initial::Exact | Initial::Approx)))
}

/// May it change between communication points or in Event Mode (inputs and
/// tunable parameters)?
pub fn settable_during_run(c: Causality, v: Variability) -> bool {
    c == Causality::Input || (c == Causality::Parameter && v == Variability::Tunable)
}

/// FMI 2.0 section 2.2.8: the InitialUnknowns are the outputs with initial
/// approx or calculated and the calculated parameters (plus, for model
/// exchange, the continuous states and state derivatives with initial
/// approx or calculated; the caller adds those, which need the Derivatives).
pub fn is_initial_unknown(c: Causality, initial: Option<Initial>) -> bool {
    match c {
        Causality::Output => matches!(initial, Some(Initial::Approx | Initial::Calculated)),
        Causality::CalculatedParameter => true,
        _ => false,
    }
}

/// FMI 2.0 section 2.2.9 structured names as our models write them:
/// `a.b[1,2].c`, identifiers of letters, digits and `_` not starting with a
/// digit, array subscripts of unsigned integers.
pub fn is_structured_name(name: &str) -> bool {
    let b = name.as_bytes();
    let mut i = 0;
    loop {
        let s = i;
        while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
            i += 1;
        }
        if i == s || b[s].is_ascii_digit() {
            return false;
        }
        if i < b.len() && b[i] == b'[' {
            i += 1;
            loop {
                let s = i;
                while i < b.len() && b[i].is_ascii_digit() {
                    i += 1;
                }
                if i == s {
                    return false;
                }
                if i < b.len() && b[i] == b',' {
                    i += 1;
                    continue;
                }
                break;
            }
            if i >= b.len() || b[i] != b']' {
                return false;
            }
            i += 1;
        }
        if i == b.len() {
            return true;
        }
        if b[i] != b'.' {
            return false;
        }
        i += 1;
    }
}

/// The full grammar of section 2.2.9, as other tools write it: also
/// `der(...)` and quoted names (Q-name). Each quoted part is replaced by a
/// plain identifier and the result is checked with [`is_structured_name`].
pub fn is_structured(name: &str) -> bool {
    let name = match name.strip_prefix("der(").and_then(|r| r.strip_suffix(')')) {
        Some(inner) => match inner.rsplit_once(',') {
            Some((id, order)) if !order.is_empty() && order.trim().bytes().all(|b| b.is_ascii_digit()) => id,
            _ => inner,
        },
        None => name,
    };
    let mut plain = String::with_capacity(name.len());
    let mut chars = name.chars();
    while let Some(c) = chars.next() {
        if c != '\'' {
            plain.push(c);
            continue;
        }
        let mut len = 0;
        loop {
            match chars.next() {
                None => return false,
                Some('\'') => break,
                Some('\\') => match chars.next() {
                    Some('\'' | '"' | '?' | '\\' | 'a' | 'b' | 'f' | 'n' | 'r' | 't' | 'v') => len += 1,
                    _ => return false,
                },
                Some(q) if q.is_ascii_alphanumeric() || " _!#$%&()*+,-./:;<>=?@[]^{}|~".contains(q) => len += 1,
                Some(_) => return false,
            }
        }
        if len == 0 {
            return false;
        }
        plain.push('q');
    }
    is_structured_name(&plain)
}

/// Shortest decimal text that parses back to the same f64, with a `.0` on
/// whole numbers (`314.0`, `0.001`, `1e300`).
pub fn format_real(v: f64) -> String {
    if v == v.trunc() && v.abs() < 1e15 {
        format!("{v:.1}")
    } else {
        format!("{v:?}")
    }
}

/// An xs:double: also `INF`, `-INF` and `NaN` (but not Rust's `inf`).
pub(crate) fn parse_double(s: &str) -> Option<f64> {
    let t = s.trim();
    match t {
        "INF" => Some(f64::INFINITY),
        "-INF" => Some(f64::NEG_INFINITY),
        "NaN" => Some(f64::NAN),
        _ if t.eq_ignore_ascii_case("inf") || t.eq_ignore_ascii_case("nan") || t.eq_ignore_ascii_case("infinity") => {
            None
        }
        _ => t.parse().ok(),
    }
}

/// An xs:boolean.
pub(crate) fn parse_bool(s: &str) -> Option<bool> {
    match s.trim() {
        "true" | "1" => Some(true),
        "false" | "0" => Some(false),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn structured_names() {
        for ok in ["a", "dg[1].omega", "rx[1,4].omega", "lti.omega.F[1,2]", "x_1.y"] {
            assert!(is_structured_name(ok), "{ok}");
        }
        for bad in ["", "1a", "a.", "a[]", "a[1", "a[x]", "a..b", "a b", "a[1,]", ".a"] {
            assert!(!is_structured_name(bad), "{bad}");
        }
    }

    #[test]
    fn structured_names_with_quotes_and_der() {
        for ok in ["der(x)", "der(a.b[1],2)", "'a b'.c", "'x\\'y'", "a[1,2].'+'"] {
            assert!(is_structured(ok), "{ok}");
        }
        for bad in ["der(1x)", "''", "'abc", "a.'\u{7}'", "a b"] {
            assert!(!is_structured(bad), "{bad}");
        }
    }

    #[test]
    fn the_table_of_section_2_2_7() {
        use Causality as C;
        use Variability as V;
        assert_eq!(allowed_initials(C::Parameter, V::Fixed), Some(&[Initial::Exact][..]));
        assert_eq!(allowed_initials(C::Parameter, V::Continuous), None);
        assert_eq!(allowed_initials(C::Input, V::Continuous), Some(&[][..]));
        assert_eq!(effective_initial(C::Output, V::Continuous, None), Some(Initial::Calculated));
        assert!(start_required(C::Input, None));
        assert!(!start_required(C::Output, Some(Initial::Calculated)));
        assert!(settable_before_init(C::Parameter, V::Tunable, Some(Initial::Exact)));
        assert!(!settable_before_init(C::Output, V::Continuous, Some(Initial::Calculated)));
        assert!(settable_during_run(C::Parameter, V::Tunable));
        assert!(!settable_during_run(C::Parameter, V::Fixed));
        for c in Causality::ALL {
            assert_eq!(Causality::from_xml(c.xml_name()), Some(*c));
        }
        for v in Variability::ALL {
            assert_eq!(Variability::from_xml(v.xml_name()), Some(*v));
        }
        for i in Initial::ALL {
            assert_eq!(Initial::from_xml(i.xml_name()), Some(*i));
        }
    }

    #[test]
    fn real_formatting_round_trips() {
        for v in [0.0, 314.0, 2e-3, 0.1 + 0.2, -1.5e300, 338.8] {
            assert_eq!(format_real(v).parse::<f64>().unwrap(), v);
        }
        assert_eq!(format_real(314.0), "314.0");
        assert_eq!(parse_double("INF"), Some(f64::INFINITY));
        assert_eq!(parse_double("inf"), None);
    }
}

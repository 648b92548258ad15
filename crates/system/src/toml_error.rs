//! Where in a TOML file an error is: the line and the dotted field
//! (`controller.beta`, `electrical.dg[1].m_p`), for the system file and
//! the scenarios. The toml crate reports a byte span and a message; checks
//! made after parsing report a field; both become "FILE, line N, field F:
//! message".

/// The dotted field path of the key on (or, for a continuation line of a
/// multi-line value, above) 1-based `line`. Arrays of tables get their
/// 0-based index: `electrical.dg[2].m_p`.
fn field_at(text: &str, line: usize) -> Option<String> {
    let mut table = String::new();
    let mut counts: std::collections::HashMap<String, usize> = Default::default();
    let mut last_key: Option<(String, String)> = None;
    for (i, raw) in text.lines().enumerate() {
        if i + 1 > line {
            break;
        }
        let l = strip_comment(raw).trim();
        if let Some(h) = l.strip_prefix("[[").and_then(|r| r.strip_suffix("]]")) {
            let h = h.trim().to_string();
            let k = counts.entry(h.clone()).or_insert(0);
            table = format!("{h}[{k}]");
            *k += 1;
            last_key = None;
        } else if let Some(h) = l.strip_prefix('[').and_then(|r| r.strip_suffix(']')) {
            table = h.trim().to_string();
            last_key = None;
        } else if let Some((k, _)) = l.split_once('=') {
            let k = k.trim().trim_matches('"');
            if !k.is_empty() && !k.contains(['{', '[', ',']) {
                last_key = Some((table.clone(), k.to_string()));
            }
        }
        if i + 1 == line {
            return match &last_key {
                Some((t, k)) if t.is_empty() => Some(k.clone()),
                Some((t, k)) => Some(format!("{t}.{k}")),
                None if !table.is_empty() => Some(table.clone()),
                None => None,
            };
        }
    }
    None
}

fn strip_comment(l: &str) -> &str {
    // Good enough for our files: a '#' outside a string starts a comment.
    let mut in_str = false;
    for (i, c) in l.char_indices() {
        match c {
            '"' => in_str = !in_str,
            '#' if !in_str => return &l[..i],
            _ => {}
        }
    }
    l
}

/// The 1-based line where a dotted field (indices like `[3]` ignored for
/// keys, used for arrays of tables) is set, if it can be found.
fn line_of(text: &str, dotted: &str) -> Option<usize> {
    let parts: Vec<&str> = dotted.split('.').collect();
    let lines: Vec<&str> = text.lines().collect();
    let base = |p: &str| p.split('[').next().unwrap_or(p).to_string();
    let index = |p: &str| p.split('[').nth(1).and_then(|r| r.trim_end_matches(']').parse::<usize>().ok());
    for cut in (0..parts.len()).rev() {
        let header: Vec<String> = parts[..cut].iter().map(|p| base(p)).collect();
        let header = header.join(".");
        let key = base(parts[cut]);
        let want = parts[..cut].last().and_then(|p| index(p)).unwrap_or(0);
        let mut seen = 0usize;
        let mut inside = cut == 0;
        for (i, raw) in lines.iter().enumerate() {
            let l = strip_comment(raw).trim();
            let h = l
                .strip_prefix("[[")
                .and_then(|r| r.strip_suffix("]]"))
                .or_else(|| l.strip_prefix('[').and_then(|r| r.strip_suffix(']')));
            if let Some(h) = h {
                if cut > 0 && h.trim() == header {
                    inside = seen == want;
                    seen += 1;
                } else {
                    inside = false;
                }
                continue;
            }
            if inside {
                if let Some((k, _)) = l.split_once('=') {
                    if k.trim().trim_matches('"') == key {
                        return Some(i + 1);
                    }
                }
            }
        }
    }
    None
}

fn line_at_offset(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())].iter().filter(|&&b| b == b'\n').count() + 1
}

/// "line N, field `F`: message" for a toml parse or type error (the toml
/// crate's own message, without its source excerpt).
pub fn describe(text: &str, e: &toml::de::Error) -> String {
    let msg = e.message().trim().to_string();
    match e.span() {
        Some(span) => {
            let line = line_at_offset(text, span.start);
            match field_at(text, line) {
                Some(f) => format!("line {line}, field `{f}`: {msg}"),
                None => format!("line {line}: {msg}"),
            }
        }
        None => msg,
    }
}

/// The first dotted field a message names (`communication.pinning has 3
/// entries` -> `communication.pinning`), and its line in `text`.
pub(crate) fn locate_message(text: &str, message: &str) -> Option<(String, usize)> {
    for token in message.split([' ', ':', ',', '`', '(', ')']) {
        let t = token.trim_end_matches(['.', '=']);
        let ok = !t.is_empty()
            && t.chars().all(|c| c.is_ascii_alphanumeric() || "._[]".contains(c))
            && t.chars().next().is_some_and(|c| c.is_ascii_lowercase());
        if ok {
            if let Some(line) = line_of(text, t) {
                return Some((t.to_string(), line));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: &str = "name = \"x\"\n[a]\nb = 1 # c\nlist = [\n  1,\n  2,\n]\n[[dg]]\nm = 1\n[[dg]]\nm = 2\n";

    #[test]
    fn fields_and_lines() {
        assert_eq!(field_at(T, 1).as_deref(), Some("name"));
        assert_eq!(field_at(T, 3).as_deref(), Some("a.b"));
        assert_eq!(field_at(T, 6).as_deref(), Some("a.list"));
        assert_eq!(field_at(T, 11).as_deref(), Some("dg[1].m"));
        assert_eq!(line_of(T, "a.b"), Some(3));
        assert_eq!(line_of(T, "a.list"), Some(4));
        assert_eq!(line_of(T, "dg[1].m"), Some(11));
        assert_eq!(line_of(T, "name"), Some(1));
        assert_eq!(locate_message(T, "a.list has 2 entries for 4 DGs"), Some(("a.list".into(), 4)));
    }
}

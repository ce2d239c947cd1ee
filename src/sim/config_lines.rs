//! Where a key of a TOML file is: the 1-based line of a dotted key
//! (`body.mass_kg`, `rotors[2].position_m`, `body.inertia_kg_m2[1]`), so
//! that range errors found after parsing name the line as well as the key.

use toml_edit::{ImDocument, Item};

/// The 1-based line of `key` in the TOML `text`, if the text parses and holds it.
pub(crate) fn key_line(text: &str, key: &str) -> Option<usize> {
    let document = ImDocument::parse(text).ok()?;
    let mut item: &Item = document.as_item();
    for part in key.split('.') {
        let (name, indices) = match part.find('[') {
            Some(open) => (&part[..open], &part[open..]),
            None => (part, ""),
        };
        item = item.get(name)?;
        for index in indices.split(']').filter(|s| !s.is_empty()) {
            let index: usize = index.trim_start_matches('[').parse().ok()?;
            item = item.get(index)?;
        }
    }
    let start = item.span()?.start;
    Some(text[..start].matches('\n').count() + 1)
}

#[cfg(test)]
mod tests {
    use super::key_line;

    #[test]
    fn keys_tables_arrays_and_arrays_of_tables_have_their_line() {
        let text = "[body]\nmass_kg = 1.0\ninertia = [1, 2,\n  3]\n\n[[rotors]]\nx = 1\n\n[[rotors]]\nx = 2\n";
        assert_eq!(key_line(text, "body.mass_kg"), Some(2));
        assert_eq!(key_line(text, "body.inertia[2]"), Some(4));
        assert_eq!(key_line(text, "rotors[1].x"), Some(10));
        assert_eq!(key_line(text, "rotors[2].x"), None);
        assert_eq!(key_line(text, "nowhere"), None);
    }
}

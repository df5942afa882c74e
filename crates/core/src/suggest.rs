//! "Did you mean" suggestions for misspelt keys and variant names.

/// The candidate closest to `word` by normalised Damerau–Levenshtein
/// similarity, if it is close enough to be a plausible typo.
pub fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let mut best: Option<(&str, f64)> = None;
    for c in candidates {
        let score = strsim::normalized_damerau_levenshtein(word, c);
        // A shared prefix of a unit-suffixed key (`speed` for `speed_kmh`) is
        // also a good hint.
        let prefix_hint = c.starts_with(word) && word.len() >= 3;
        let score = if prefix_hint { score.max(0.8) } else { score };
        if best.is_none_or(|(_, s)| score > s) {
            best = Some((c, score));
        }
    }
    best.filter(|(_, s)| *s >= 0.6).map(|(c, _)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggests_typos_and_unitless_names() {
        let keys = [
            "spans_m",
            "beam_count",
            "beam_spacing_m",
            "element_length_m",
        ];
        assert_eq!(closest("spnas_m", keys), Some("spans_m"));
        assert_eq!(closest("beam_spacing", keys), Some("beam_spacing_m"));
        assert_eq!(closest("zzz", keys), None);
    }
}

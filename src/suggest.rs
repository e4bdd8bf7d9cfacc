//! "Did you mean …?": the valid name nearest to one that is not, for every
//! message about an unknown solver, column, unit, directive or choice.
//!
//! The rule follows cargo's `closest`/`closest_msg`
//! (`src/cargo/util/edit_distance.rs`) and rustc's
//! `find_best_match_for_name`: names are compared lowercased by
//! optimal-string-alignment distance (Damerau–Levenshtein where a
//! substring is edited once, [`strsim::osa_distance`]); a name equal but
//! for letter case wins outright; otherwise the nearest candidate is
//! suggested if it is within a third of the typed name's length (rustc's
//! bound, at least 1) and at most 3 edits (cargo's cap), and the distance
//! is less than the typed length, so a one-letter name never "suggests"
//! another. Ties go to the first candidate, so callers list names in the
//! order they would show them. This module imports nothing of the crate,
//! so any layer (the formula language included) may use it.

/// The candidate nearest to `typed`, if one is close enough (see the
/// module doc).
pub fn closest<'c>(typed: &str, candidates: impl IntoIterator<Item = &'c str>) -> Option<&'c str> {
    let lower = typed.to_lowercase();
    let candidates: Vec<(&str, String)> = candidates
        .into_iter()
        .map(|c| (c, c.to_lowercase()))
        .collect();
    if let Some((c, _)) = candidates.iter().find(|(_, l)| *l == lower) {
        return Some(c);
    }
    let len = lower.chars().count();
    let limit = (len.max(3) / 3).min(3);
    candidates
        .iter()
        .map(|(c, l)| (strsim::osa_distance(&lower, l), *c))
        .filter(|&(d, _)| d <= limit && d < len)
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
}

/// `"did you mean `NAME`? "` for the nearest candidate, or nothing: the
/// start of a help line, before the list of valid names.
pub fn did_you_mean<'c>(typed: &str, candidates: impl IntoIterator<Item = &'c str>) -> String {
    closest(typed, candidates)
        .map(|m| format!("did you mean `{m}`? "))
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    const SOLVERS: &[&str] = &[
        "parachute.linear",
        "parachute.two_body",
        "heating.flat_plate",
        "heating.glide",
        "boom.solar",
    ];

    #[test]
    fn a_typo_finds_the_name_meant() {
        let s = SOLVERS.iter().copied();
        assert_eq!(
            closest("parachute.linaer", s.clone()),
            Some("parachute.linear")
        );
        assert_eq!(
            closest("parachute.twobody", s.clone()),
            Some("parachute.two_body")
        );
        assert_eq!(closest("Heating.Glide", s.clone()), Some("heating.glide"));
        assert_eq!(closest("boom.solr", s), Some("boom.solar"));
        assert_eq!(closest("tf", ["t_f", "tf_T"]), Some("t_f"));
        assert_eq!(closest("TF_t", ["t_f", "tf_T"]), Some("tf_T"));
    }

    #[test]
    fn a_name_with_no_close_candidate_gets_none() {
        let s = SOLVERS.iter().copied();
        assert_eq!(closest("furlong", s.clone()), None);
        assert_eq!(closest("parachute", s.clone()), None);
        assert_eq!(
            closest("x", ["y", "z"]),
            None,
            "one letter suggests no other"
        );
        assert_eq!(
            closest("abcd", ["ab"]),
            None,
            "two edits in four letters is too far"
        );
        assert_eq!(closest("abcdef", ["ab"]), None);
        assert_eq!(did_you_mean("furlong", s), "");
    }

    #[test]
    fn the_bound_grows_with_the_name_and_stops_at_three() {
        // 7 or 8 letters: two edits pass, three do not.
        assert_eq!(closest("altxxde", ["altitude"]), None);
        assert_eq!(closest("altitdue", ["altitude"]), Some("altitude"));
        assert_eq!(closest("alxitudx", ["altitude"]), Some("altitude"));
        // 17 letters: a third would be 5, the cap is 3.
        assert_eq!(closest("hexting.flxtplatx", ["heating.flat_plate"]), None);
        assert_eq!(
            closest("hexting.flxtplate", ["heating.flat_plate"]),
            Some("heating.flat_plate")
        );
    }

    #[test]
    fn ties_go_to_the_first_candidate() {
        assert_eq!(closest("kn", ["kN", "KN"]), Some("kN"));
        assert_eq!(closest("lbx", ["lbf", "lbm"]), Some("lbf"));
        assert_eq!(did_you_mean("lbx", ["lbm", "lbf"]), "did you mean `lbm`? ");
    }
}

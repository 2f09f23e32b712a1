//! "Did you mean" for unknown keys: the known key at the smallest edit distance, where that is
//! close enough to be a slip (a third of the longer word, at least one edit): `foo` is no slip
//! for `spp`.

fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.to_lowercase().chars().collect();
    let b: Vec<char> = b.to_lowercase().chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut diag = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let next = (diag + usize::from(ca != cb)).min(row[j] + 1).min(row[j + 1] + 1);
            diag = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}

pub fn nearest<'a>(word: &str, known: &[&'a str]) -> Option<&'a str> {
    let (best, d) = known.iter().copied().map(|k| (k, edit_distance(word, k))).min_by_key(|&(_, d)| d)?;
    let slip = (word.chars().count().max(best.chars().count()) / 3).max(1);
    (d <= slip).then_some(best)
}

#[cfg(test)]
mod tests {
    #[test]
    fn nearest_key() {
        assert_eq!(super::nearest("radus", &["center", "radius"]), Some("radius"));
        assert_eq!(super::nearest("objfle", &["objFile", "scale"]), Some("objFile"));
        assert_eq!(super::edit_distance("kitten", "sitting"), 3);
        // Three edits in three letters is another word, not a slip.
        assert_eq!(super::nearest("foo", &["spp", "width"]), None);
        assert_eq!(super::nearest("sp", &["spp", "width"]), Some("spp"));
    }
}

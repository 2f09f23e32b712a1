//! "Did you mean" for unknown keys: the known key at the smallest edit distance.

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
    known.iter().copied().min_by_key(|k| edit_distance(word, k))
}

#[cfg(test)]
mod tests {
    #[test]
    fn nearest_key() {
        assert_eq!(super::nearest("radus", &["center", "radius"]), Some("radius"));
        assert_eq!(super::nearest("objfle", &["objFile", "scale"]), Some("objFile"));
        assert_eq!(super::edit_distance("kitten", "sitting"), 3);
    }
}

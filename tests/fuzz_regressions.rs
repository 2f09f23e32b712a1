//! Every input the fuzz targets (fuzz/, README "Fuzzing") once failed on, and their seeds, run
//! again through the same target bodies: each must load or be refused with an error, and what
//! loads must keep the kernel's invariants. Also the invariants themselves on every shipped
//! scene, so the checker is known to pass good data.

mod common;

#[test]
fn every_fuzz_finding_stays_fixed() {
    let mut ran = 0;
    for target in ["scene_json", "obj_mesh", "load_path"] {
        let dirs = [
            vkray::lab::fuzzing::regressions(&common::project(), target),
            common::project().join("fuzz/seeds").join(target),
        ];
        let mut files: Vec<_> = dirs
            .iter()
            .filter_map(|d| std::fs::read_dir(d).ok())
            .flat_map(|entries| entries.map(|e| e.unwrap().path()))
            .filter(|p| p.is_file())
            .collect();
        files.sort();
        for f in files {
            let data = std::fs::read(&f).unwrap();
            let outcome = std::panic::catch_unwind(|| vkray::lab::fuzzing::run(target, &data));
            assert!(outcome.is_ok(), "{target} still fails on {}", f.display());
            ran += 1;
        }
    }
    assert!(ran > 0, "no inputs found under fuzz/regressions or fuzz/seeds");
}

#[test]
fn shipped_scenes_keep_the_invariants() {
    let mut scenes = common::scenes_under(&common::project().join("scenes"));
    if let Some(d) = common::cos426_dir() {
        scenes.extend(common::scenes_under(&d));
    }
    for path in scenes {
        let scene = vkray::scene::load_scene(&path).unwrap();
        let data = vkray::flat::SceneData::<f32>::new(&scene, 64, 48);
        assert!(data.check_invariants().is_ok(), "{}: {:?}", path.display(), data.check_invariants());
        let data = vkray::flat::SceneData::<f64>::new(&scene, 64, 48);
        assert!(data.check_invariants().is_ok(), "{}: {:?}", path.display(), data.check_invariants());
    }
}

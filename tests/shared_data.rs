//! Suites over real third-party meshes in `../shared/data` (see its MANIFEST.md). They
//! skip, saying why, when that folder is absent.

#[test]
fn real_meshes_load_validate_and_give_an_ows() {
    let Some(dir) = tests::shared_data("objects") else { return };
    let files = tests::obj_files(&dir);
    assert!(!files.is_empty());
    for f in files {
        let name = f.file_name().unwrap().to_string_lossy().to_string();
        let opts = cli::ObjectOptions { samples: 800, ..cli::ObjectOptions::default() };
        let ctx = cli::ObjectContext::load(f.to_str().unwrap(), &opts).unwrap_or_else(|e| panic!("{name}: {e}"));
        let r = &ctx.report;
        // MANIFEST.md: the pybullet mugs are not watertight; the others are.
        let open_expected = name.starts_with("pybullet_mug");
        assert_eq!(!r.is_watertight(), open_expected, "{name}: {r:?}");
        match ctx.mass.method {
            object::MassMethod::Solid => assert!(ctx.mass.volume.unwrap() > 0.0, "{name}"),
            object::MassMethod::SurfaceFallback => assert!(ctx.mass.volume.is_none(), "{name}"),
        }
        // The ellipsoid encloses the samples on open meshes too.
        assert!(ctx.ows.wrenches().iter().all(|w| ctx.ellipsoid.level(w) <= 1.0 + 1e-9), "{name}");
        let (lo, hi) = ctx.mesh.bounding_box();
        let c = ctx.mass.center_of_mass;
        for k in 0..3 {
            assert!(lo[k] <= c[k] && c[k] <= hi[k], "{name}: centre of mass outside the box");
        }
        // Finite quality: random 4-contact grasps until one is force closure.
        use rand::SeedableRng;
        let sampler = object::SurfaceSampler::new(&ctx.mesh).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let friction = grasp::Friction::new(0.5).unwrap();
        let mut found = None;
        for _ in 0..200 {
            let contacts = sampler
                .samples(&ctx.mesh, 4, &mut rng)
                .iter()
                .map(|s| grasp::Contact::new(s.point.into(), s.normal.into_inner().into()).unwrap())
                .collect();
            let g = grasp::Grasp::new(contacts).unwrap();
            let q =
                ows_ellipsoid::ows_quality(&g, friction, &ctx.ellipsoid, &wrench::QualityConfig::default()).unwrap();
            let b = q.quality.bounds();
            assert!(b.lower.is_finite() && b.upper.is_finite() && b.lower <= b.upper, "{name}: {b:?}");
            if q.quality.is_force_closure() {
                found = Some(b);
                break;
            }
        }
        let b = found.unwrap_or_else(|| panic!("{name}: no force-closure grasp in 200"));
        println!(
            "{name}: {} triangles, {:?}, components {}, a Q_BF(OWS) of {:.4}",
            r.n_triangles,
            ctx.mass.method,
            r.components,
            b.mid()
        );
    }
}

use super::*;
use nalgebra::{Point3, Rotation3, Vector3};
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// One row per primitive: closed, oriented, components, and mass properties against the
/// analytic values (rel. error < 1e-3).
fn check(p: &primitives::Primitive, components: usize) {
    let report = p.mesh.report();
    assert!(report.is_closed_solid(), "{}: {report:?}", p.name);
    assert_eq!(report.components, components, "{}", p.name);
    let mass = p.mesh.mass_properties();
    assert_eq!(mass.method, MassMethod::Solid, "{}", p.name);
    let a = p.analytic.expect("analytic");
    let v = mass.volume.unwrap();
    assert!(((v - a.volume) / a.volume).abs() < 1e-3, "{}: volume {v} vs {}", p.name, a.volume);
    let (lo, hi) = p.mesh.bounding_box();
    let size = (hi - lo).norm();
    let d = (mass.center_of_mass - a.center_of_mass).norm();
    assert!(d / size < 1e-3, "{}: centre of mass {:?} vs {:?}", p.name, mass.center_of_mass, a.center_of_mass);
}

#[test]
fn primitives_match_analytic_mass_properties() {
    for p in primitives::all() {
        check(&p, if p.name == "mug" { 2 } else { 1 });
    }
}

#[test]
fn inertia_of_cube_and_sphere() {
    let cube = primitives::cube().mesh.mass_properties();
    let (v, a) = (cube.volume.unwrap(), 0.06);
    for k in 0..3 {
        assert!((cube.inertia[(k, k)] - v * a * a / 6.0).abs() < 1e-12 * v);
    }
    assert!(cube.inertia[(0, 1)].abs() < 1e-15);
    let sphere = primitives::sphere().mesh.mass_properties();
    let (v, r) = (sphere.volume.unwrap(), 0.04);
    for k in 0..3 {
        let expected = 0.4 * v * r * r;
        assert!(((sphere.inertia[(k, k)] - expected) / expected).abs() < 2e-3, "{}", sphere.inertia[(k, k)] / expected);
    }
}

#[test]
fn obj_round_trip_and_ngons() {
    let cube = primitives::cube().mesh;
    let text = cube.to_obj_string("cube");
    let back = Mesh::from_obj_str(&text).unwrap();
    assert_eq!(back.triangles().len(), 12);
    assert!(back.report().is_closed_solid());
    // The same cube as quads, with every face using its own copy of the vertices:
    // triangulation and welding must give a closed solid.
    let mut s = String::new();
    let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    let corner = |i: usize| {
        [if i & 1 == 1 { 1.0 } else { 0.0 }, if i & 2 == 2 { 1.0 } else { 0.0 }, if i & 4 == 4 { 1.0 } else { 0.0 }]
    };
    let mut n = 0;
    for q in quads {
        for &i in &q {
            let c = corner(i);
            s += &format!("v {} {} {}\n", c[0], c[1], c[2]);
        }
        s += &format!("f {} {} {} {}\n", n + 1, n + 2, n + 3, n + 4);
        n += 4;
    }
    let mut m = Mesh::from_obj_str(&s).unwrap();
    assert_eq!(m.triangles().len(), 12);
    assert_eq!(m.vertices().len(), 8);
    m.orient().unwrap();
    assert!(m.report().is_closed_solid());
    assert!((m.mass_properties().volume.unwrap() - 1.0).abs() < 1e-12);
}

fn check_bad(text: &str, what: &str) {
    match Mesh::from_obj_str(text) {
        Ok(m) => panic!("{what}: accepted {m:?}"),
        Err(e) => assert!(!e.to_string().is_empty(), "{what}"),
    }
}

#[test]
fn bad_meshes_are_typed_errors() {
    check_bad("", "empty");
    check_bad("v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no faces");
    check_bad("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "index out of range");
    assert!(matches!(
        Mesh::new(vec![Point3::new(f64::NAN, 0.0, 0.0)], vec![[0, 0, 0]]),
        Err(Error::NonFiniteVertex { index: 0, .. })
    ));
    assert!(matches!(
        Mesh::new(vec![Point3::origin()], vec![[0, 0, 1]]),
        Err(Error::IndexOutOfRange { triangle: 0, .. })
    ));
    let missing = Mesh::load("/nonexistent/x.obj", LoadOptions::default()).unwrap_err().to_string();
    assert!(missing.contains("/nonexistent/x.obj"), "{missing}");
    assert!(matches!(Mesh::load("x.ply2", LoadOptions::default()), Err(Error::Format { .. })));
    assert!(matches!(Mesh::load("x.obj", LoadOptions { scale: 0.0 }), Err(Error::Scale { .. })));
    // A tetrahedron 10³⁰⁰ m across: its area overflowed and was reported as none; one
    // 10⁻³⁰⁰ m across underflowed the same way. Both name the size now, also when the
    // scale makes them so.
    let tet = |s: f64| {
        let v = [[0.0, 0.0, 0.0], [s, 0.0, 0.0], [0.0, s, 0.0], [0.0, 0.0, s]].map(Point3::from);
        Mesh::new(v.to_vec(), vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    };
    for s in [1e300, 2e6] {
        let e = tet(s).unwrap_err();
        assert!(matches!(e, Error::Coordinate { index: 2, value } if value == s), "{e}");
        assert!(e.to_string().contains("scale"), "{e}");
    }
    assert!(matches!(tet(1e-300).unwrap_err(), Error::Extent { extent } if extent < 1e-299));
    assert!(tet(1e5).is_ok() && tet(1e-8).is_ok());
    let dir = std::env::temp_dir().join(format!("object-size-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("tet.obj");
    std::fs::write(&path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n").unwrap();
    let e = Mesh::load(&path, LoadOptions { scale: 1e-12 }).unwrap_err().to_string();
    assert!(e.contains("tet.obj") && e.contains("across"), "{e}");
    assert!(Mesh::load(&path, LoadOptions { scale: 1e-3 }).is_ok());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn stl_and_scale() {
    let dir = std::env::temp_dir().join(format!("object-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cube = primitives::cube().mesh;
    let tris: Vec<stl_io::Triangle> = (0..cube.triangles().len())
        .map(|t| {
            let c = cube
                .corners(t)
                .map(|p| stl_io::Vertex::new([1000.0 * p.x as f32, 1000.0 * p.y as f32, 1000.0 * p.z as f32]));
            let n = cube.area_normal(t).normalize();
            stl_io::Triangle { normal: stl_io::Normal::new([n.x as f32, n.y as f32, n.z as f32]), vertices: c }
        })
        .collect();
    let path = dir.join("cube_mm.stl");
    let mut f = std::fs::File::create(&path).unwrap();
    stl_io::write_stl(&mut f, tris.iter()).unwrap();
    drop(f);
    let m = Mesh::load(&path, LoadOptions { scale: 0.001 }).unwrap();
    assert!(m.report().is_closed_solid(), "{:?}", m.report());
    assert!((m.mass_properties().volume.unwrap() - 0.06f64.powi(3)).abs() < 1e-9);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn ply_ascii_with_a_quad() {
    // A unit cube as six quads in ASCII PLY.
    let mut text = String::from(
        "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\nelement face 6\nproperty list uchar int vertex_indices\nend_header\n",
    );
    for i in 0..8 {
        text += &format!("{} {} {}\n", i & 1, (i >> 1) & 1, (i >> 2) & 1);
    }
    for q in [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]] {
        text += &format!("4 {} {} {} {}\n", q[0], q[1], q[2], q[3]);
    }
    let mut m = Mesh::from_ply_reader(&mut text.as_bytes()).unwrap();
    assert_eq!(m.triangles().len(), 12);
    m.orient().unwrap();
    assert!((m.mass_properties().volume.unwrap() - 1.0).abs() < 1e-12);
    let bad = text.replace("4 0 2 3 1", "4 0 2 3 -1");
    assert!(Mesh::from_ply_reader(&mut bad.as_bytes()).is_err());
}

#[test]
fn nan_and_zero_area_in_files() {
    check_bad("v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "NaN vertex");
    // A zero-area triangle loads, and the report counts it, so the mesh is not a solid.
    let mut cube = primitives::cube().mesh.to_obj_string("");
    cube += "f 1 1 2\n";
    let m = Mesh::from_obj_str(&cube).unwrap();
    let r = m.report();
    assert_eq!(r.degenerate_triangles, 1);
    assert!(!r.is_closed_solid());
    assert_eq!(m.mass_properties().method, MassMethod::SurfaceFallback);
}

#[test]
fn winding_is_reported_and_fixed() {
    let mut cube = primitives::cube().mesh;
    let good = cube.mass_properties().volume.unwrap();
    cube.flip(3);
    cube.flip(7);
    let r = cube.report();
    assert!(r.inconsistent_edges > 0 && r.is_watertight() && !r.is_closed_solid());
    assert_eq!(cube.mass_properties().method, MassMethod::SurfaceFallback);
    assert_eq!(cube.orient(), Some(2));
    assert!(cube.report().is_closed_solid());
    assert!((cube.mass_properties().volume.unwrap() - good).abs() < 1e-15);
    // Inside out as a whole.
    for t in 0..12 {
        cube.flip(t);
    }
    assert_eq!(cube.orient(), Some(12));
    assert!((cube.mass_properties().volume.unwrap() - good).abs() < 1e-15);
    assert_eq!(cube.orient(), Some(0));
}

/// A Möbius strip has no consistent winding: `orient` says so and leaves the mesh as it
/// was.
#[test]
fn a_moebius_strip_cannot_be_oriented() {
    // A band of 12 quads whose ends join with a half twist.
    let n = 12;
    let mut vertices = Vec::new();
    for i in 0..n {
        let t = std::f64::consts::TAU * i as f64 / n as f64;
        for s in [-0.2, 0.2] {
            let (c, w) = ((t / 2.0).cos() * s, (t / 2.0).sin() * s);
            vertices.push(Point3::new((1.0 + c) * t.cos(), (1.0 + c) * t.sin(), w));
        }
    }
    let mut triangles = Vec::new();
    for i in 0..n as u32 {
        let (a, b) = (2 * i, 2 * i + 1);
        // The last quad joins the first pair the other way round.
        let (c, d) = if i + 1 == n as u32 { (1, 0) } else { (2 * i + 2, 2 * i + 3) };
        triangles.extend([[a, c, b], [b, c, d]]);
    }
    let mut strip = Mesh::new(vertices, triangles).unwrap();
    let before = strip.clone();
    assert_eq!(strip.orient(), None);
    assert_eq!(strip, before);
    let r = strip.report();
    assert_eq!((r.boundary_edges, r.non_manifold_edges, r.components), (2 * n, 0, 1), "{r:?}");
}

/// The report counts an edge of three triangles as non-manifold, and a sliver as
/// degenerate when its area is at most `DEGENERATE_AREA` times the squared diagonal of
/// the bounding box, whatever its indices: relative to the mesh's size, on a cube 100 m
/// across.
#[test]
fn the_report_counts_fins_and_slivers() {
    let big = primitives::cube().mesh.scaled(100.0 / 0.06);
    let mut text = big.to_obj_string("");
    // Three triangles on the segment from vertex 1 to vertex 2: a fin to the centre and
    // two slivers.
    let (a, b) = (big.vertices()[0], big.vertices()[1]);
    let (lo, hi) = big.bounding_box();
    let diag2 = (hi - lo).norm_squared();
    let at = |p: Point3<f64>| format!("v {:.17e} {:.17e} {:.17e}\n", p.x, p.y, p.z);
    let mid = a + (b - a) * 0.5;
    let side = (b - a).cross(&Vector3::new(0.3, 0.5, 0.7)).normalize();
    // Areas ½·|b − a|·h of 0.5 and 2 times the threshold.
    let h = |k: f64| 2.0 * k * DEGENERATE_AREA * diag2 / (b - a).norm();
    let n = big.vertices().len();
    text += &at(lo + (hi - lo) * 0.5);
    text += &at(mid + side * h(0.5));
    text += &at(mid + side * h(2.0));
    text += &format!("f 1 2 {}\nf 1 2 {}\nf 2 1 {}\n", n + 1, n + 2, n + 3);
    let m = Mesh::from_obj_str(&text).unwrap();
    let r = m.report();
    assert_eq!(r.degenerate_triangles, 1, "{r:?}");
    // Three triangles or more (five if it is one of the cube's edges) on the segment.
    assert_eq!(r.non_manifold_edges, 1, "{r:?}");
    assert!(!r.is_closed_solid());
}

#[test]
fn open_mesh_uses_the_surface_fallback() {
    let sphere = primitives::sphere().mesh;
    let open = Mesh::new(sphere.vertices().to_vec(), sphere.triangles()[1..].to_vec()).unwrap();
    let r = open.report();
    assert_eq!(r.boundary_edges, 3);
    assert!(!r.is_watertight());
    let m = open.mass_properties();
    assert_eq!(m.method, MassMethod::SurfaceFallback);
    assert!(m.volume.is_none());
    assert!((m.center_of_mass - Point3::new(0.0, 0.0, 0.04)).norm() < 1e-4);
}

#[test]
fn sampling_is_uniform_by_area_with_outward_normals() {
    let cube = primitives::cube().mesh;
    let sampler = SurfaceSampler::new(&cube).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let n = 60_000;
    let samples = sampler.samples(&cube, n, &mut rng);
    let centre = Point3::new(0.0, 0.0, 0.03);
    let mut top = 0;
    for s in &samples {
        assert!(s.normal.dot(&(s.point - centre)) > 0.0, "inward normal at {:?}", s.point);
        if s.normal.z > 0.5 {
            top += 1;
            assert!((s.point.z - 0.06).abs() < 1e-12);
        }
    }
    // One face of six: 10 000 expected, σ ≈ 91.
    assert!((top as f64 - n as f64 / 6.0).abs() < 400.0, "{top}");
    let mean = samples.iter().fold(Vector3::zeros(), |m, s| m + s.point.coords) / n as f64;
    assert!((mean - centre.coords).norm() < 5e-4);
    // Same seed, same samples.
    let again = sampler.samples(&cube, 10, &mut ChaCha8Rng::seed_from_u64(5));
    assert_eq!(again[..], samples[..10]);
}

#[test]
fn sharp_edges_of_cube_and_sphere() {
    let cube = primitives::cube().mesh;
    let edges = SharpEdges::new(&cube, DEFAULT_SHARP_ANGLE);
    assert_eq!(edges.segments().len(), 12);
    assert!((edges.length() - 0.72).abs() < 1e-12);
    assert!((edges.distance(&Point3::new(0.0, 0.0, 0.06)) - 0.03).abs() < 1e-12);
    assert!((edges.distance(&Point3::new(0.02, 0.01, 0.06)) - 0.01).abs() < 1e-12);
    let sphere = primitives::sphere().mesh;
    assert!(SharpEdges::new(&sphere, DEFAULT_SHARP_ANGLE).segments().is_empty());
    // The glass has its rim and foot edges.
    let glass = primitives::glass().mesh;
    let g = SharpEdges::new(&glass, DEFAULT_SHARP_ANGLE);
    assert!(g.length() > 2.0 * std::f64::consts::PI * 0.03);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, rng_seed: proptest::test_runner::RngSeed::Fixed(32), ..ProptestConfig::default() })]

    /// A rigid motion moves the centre of mass along and keeps volume and inertia
    /// eigenvalues.
    #[test]
    fn mass_properties_follow_rigid_motions(a in -3.0f64..3.0, b in -1.5f64..1.5, c in -3.0f64..3.0, t in prop::array::uniform3(-1.0f64..1.0)) {
        let rot = Rotation3::from_euler_angles(a, b, c);
        let shift = Vector3::from(t);
        let p = primitives::cone();
        let m0 = p.mesh.mass_properties();
        let m1 = p.mesh.transformed(&rot, &shift).mass_properties();
        prop_assert!((m0.volume.unwrap() - m1.volume.unwrap()).abs() < 1e-12);
        prop_assert!((rot * m0.center_of_mass + shift - m1.center_of_mass).norm() < 1e-12);
        let rotated = rot.matrix() * m0.inertia * rot.matrix().transpose();
        prop_assert!((rotated - m1.inertia).norm() < 1e-9 * m0.inertia.norm());
    }
}

/// A tetrahedron in ASCII PLY with coordinates of type `coord` and an index list of
/// type `list`: corners at the origin and 2 along each axis.
fn ply_tetrahedron(coord: &str, list: &str) -> String {
    let mut text = format!(
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty {coord} x\nproperty {coord} y\nproperty {coord} z\nelement face 4\nproperty list uchar {list} vertex_indices\nend_header\n"
    );
    text += "0 0 0\n2 0 0\n0 2 0\n0 0 2\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
    text
}

/// PLY vertex coordinates of every scalar type and index lists of every integer type
/// read as the same tetrahedron (volume 8/6), from a reader and from a `.ply` file; a
/// face of two vertices, or a negative index, is refused by number.
#[test]
fn ply_reads_every_scalar_and_list_type() {
    for coord in ["char", "uchar", "short", "ushort", "int", "uint", "float", "double"] {
        for list in ["char", "uchar", "short", "ushort", "int", "uint"] {
            let text = ply_tetrahedron(coord, list);
            let mut m = Mesh::from_ply_reader(&mut text.as_bytes()).unwrap_or_else(|e| panic!("{coord} {list}: {e}"));
            assert_eq!((m.vertices().len(), m.triangles().len()), (4, 4), "{coord} {list}");
            m.orient().unwrap();
            assert!((m.mass_properties().volume.unwrap() - 8.0 / 6.0).abs() < 1e-12, "{coord} {list}");
        }
    }
    let dir = std::env::temp_dir().join(format!("object-ply-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("tetra.PLY");
    std::fs::write(&path, ply_tetrahedron("double", "int")).unwrap();
    let m = Mesh::load(&path, LoadOptions { scale: 0.5 }).unwrap();
    assert_eq!(m.bounding_box().1, Point3::new(1.0, 1.0, 1.0));
    std::fs::remove_dir_all(&dir).ok();
    let two = ply_tetrahedron("float", "int").replace("3 0 2 1\n", "2 0 2\n");
    let e = Mesh::from_ply_reader(&mut two.as_bytes()).unwrap_err().to_string();
    assert!(e.contains("face 0 has 2 vertices"), "{e}");
    let negative = ply_tetrahedron("float", "int").replace("3 0 1 3\n", "3 0 -1 3\n");
    let e = Mesh::from_ply_reader(&mut negative.as_bytes()).unwrap_err().to_string();
    assert!(e.contains("face 1 has index -1"), "{e}");
}

/// The objects and groups of an OBJ file are one mesh, each object's faces on its own
/// vertices.
#[test]
fn obj_objects_keep_their_own_vertices() {
    let tetra = |x: f64| format!("v {x} 0 0\nv {} 0 0\nv {x} 1 0\nv {x} 0 1\n", x + 1.0);
    let faces = "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    let relative = "f -4 -2 -3\nf -4 -3 -1\nf -4 -1 -2\nf -3 -2 -1\n";
    let text = format!("o a\n{}{faces}o b\n{}{relative}g c\n{}{relative}", tetra(0.0), tetra(5.0), tetra(10.0));
    let mut m = Mesh::from_obj_str(&text).unwrap();
    assert_eq!((m.vertices().len(), m.triangles().len()), (12, 12));
    // Each triangle's corners lie in one tetrahedron.
    for t in 0..12 {
        let xs = m.corners(t).map(|p| (p.x / 5.0).floor());
        assert!(xs[0] == xs[1] && xs[1] == xs[2], "{:?}", m.corners(t));
    }
    m.orient().unwrap();
    assert!((m.mass_properties().volume.unwrap() - 3.0 / 6.0).abs() < 1e-12);
}

/// A vertex coordinate of exactly `MAX_COORDINATE` and an extent of exactly `MIN_EXTENT`
/// are allowed, and the extent is the box's diagonal wherever the mesh lies: a triangle
/// 10⁻¹⁰ m across 1 km out is refused.
#[test]
fn size_limits_include_their_ends() {
    let triangle =
        |a: [f64; 3], b: [f64; 3], c: [f64; 3]| Mesh::new(vec![a.into(), b.into(), c.into()], vec![[0, 1, 2]]);
    assert!(triangle([MAX_COORDINATE, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]).is_ok());
    let over = MAX_COORDINATE * (1.0 + f64::EPSILON);
    assert!(matches!(
        triangle([0.0, -over, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]),
        Err(Error::Coordinate { index: 0, value }) if value == -over
    ));
    assert!(triangle([0.0; 3], [MIN_EXTENT, 0.0, 0.0], [0.0; 3]).is_ok());
    let e = triangle([1e3, 0.0, 0.0], [1e3 + 1e-10, 0.0, 0.0], [1e3, 1e-10, 0.0]).unwrap_err();
    assert!(matches!(e, Error::Extent { extent } if extent < 2e-10), "{e}");
}

/// Welding merges +0.0 and −0.0 in every coordinate.
#[test]
fn welding_merges_signed_zeros() {
    for k in 0..3 {
        let mut negative = [0.0; 3];
        negative[k] = -0.0;
        let m = Mesh::new(
            vec![[0.0; 3].into(), negative.into(), [1.0, 0.0, 0.0].into(), [0.0, 1.0, 0.0].into()],
            vec![[0, 2, 3], [1, 3, 2]],
        )
        .unwrap()
        .welded();
        assert_eq!(m.vertices().len(), 3, "axis {k}");
        assert_eq!(m.triangles()[0][0], m.triangles()[1][0]);
    }
}

/// Samples lie in their triangles, uniformly: on one triangle, every barycentric
/// coordinate is in [0, 1], their mean is the centroid's, and the corner triangle of
/// half the size (a quarter of the area) gets a quarter of the samples.
#[test]
fn samples_lie_in_their_triangle_uniformly() {
    // Away from the origin, so that no corner's coordinates vanish.
    let o = Vector3::new(1.0, 2.0, 3.0);
    let m = Mesh::new(
        vec![Point3::from(o), Point3::new(2.0, 0.0, 0.0) + o, Point3::new(0.0, 1.0, 0.0) + o],
        vec![[0, 1, 2]],
    )
    .unwrap();
    let sampler = SurfaceSampler::new(&m).unwrap();
    let n = 40_000;
    let samples = sampler.samples(&m, n, &mut ChaCha8Rng::seed_from_u64(8));
    let (mut mean, mut corner) = (Vector3::zeros(), 0);
    for s in &samples {
        let p = s.point - o;
        let (u, v) = (p.x / 2.0, p.y);
        let w = 1.0 - u - v;
        assert!(p.z == 0.0 && [u, v, w].iter().all(|&x| (-1e-12..=1.0 + 1e-12).contains(&x)), "{:?}", s.point);
        mean += Vector3::new(u, v, w);
        corner += (w >= 0.5) as usize;
    }
    mean /= n as f64;
    // σ of a mean of 40,000 coordinates with variance 1/18: about 0.0012.
    assert!((mean - Vector3::repeat(1.0 / 3.0)).norm() < 0.006, "{mean}");
    // σ of the count: about 87.
    assert!((corner as f64 - n as f64 / 4.0).abs() < 400.0, "{corner}");
}

mod collada {
    use crate::{LoadOptions, Mesh, from_dae_str};

    const TWO_TRIANGLES: &str = r##"<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit meter="0.001"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="g"><mesh>
    <source id="pos"><float_array id="pos-array" count="12">0 0 0 10 0 0 0 10 0 0 0 10</float_array></source>
    <vertices id="verts"><input semantic="POSITION" source="#pos"/></vertices>
    <polylist count="1"><input semantic="VERTEX" source="#verts" offset="0"/><input semantic="NORMAL" source="#n" offset="1"/>
      <vcount>4</vcount><p>0 0 1 0 2 0 3 0</p></polylist>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n1"><translate>1000 0 0</translate>
    <instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
</COLLADA>"##;

    /// A COLLADA document: one triangle geometry `t` (corners (0,0,0), (1,0,0), (0,1,0),
    /// its VERTEX input second of two) and the given visual scene.
    fn scene(unit: &str, nodes: &str) -> String {
        format!(
            r##"<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit meter="{unit}"/></asset>
  <library_geometries><geometry id="t"><mesh>
    <source id="pos"><float_array id="pos-array" count="9">0 0 0 1 0 0 0 1 0</float_array></source>
    <vertices id="verts"><input semantic="POSITION" source="#pos"/></vertices>
    <triangles count="1"><input semantic="NORMAL" source="#n" offset="0"/><input semantic="VERTEX" source="#verts" offset="1"/>
      <p>7 0 7 1 7 2</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s">{nodes}</visual_scene></library_visual_scenes>
</COLLADA>"##
        )
    }

    /// Each triangle's corners, in order, rounded to 10⁻⁹.
    fn corners(m: &Mesh) -> Vec<[[f64; 3]; 3]> {
        let round = |x: f64| (x * 1e9).round() / 1e9 + 0.0;
        (0..m.triangles().len()).map(|t| m.corners(t).map(|p| [p.x, p.y, p.z].map(round))).collect()
    }

    /// Node transforms compose in document order (`T · R · S · p`), `<matrix>` is row
    /// major, sibling nodes do not inherit each other's transforms, and an empty node
    /// pushes nothing.
    #[test]
    fn node_transforms_compose_and_end_with_their_node() {
        let nodes = r##"
          <node id="a"><translate>1 2 3</translate><rotate>0 0 1 90</rotate><scale>2 3 4</scale><instance_geometry url="#t"/></node>
          <node id="b"><matrix>1 0 0 5 0 1 0 0 0 0 1 0 0 0 0 1</matrix><instance_geometry url="#t"/></node>
          <node id="c"><translate>0 0 7</translate><node id="e"/><instance_geometry url="#t"/></node>
          <node id="d"><instance_geometry url="#t"/></node>"##;
        let m = from_dae_str(&scene("1", nodes)).unwrap();
        assert_eq!(
            corners(&m),
            vec![
                [[1.0, 2.0, 3.0], [1.0, 4.0, 3.0], [-2.0, 2.0, 3.0]],
                [[5.0, 0.0, 0.0], [6.0, 0.0, 0.0], [5.0, 1.0, 0.0]],
                [[0.0, 0.0, 7.0], [1.0, 0.0, 7.0], [0.0, 1.0, 7.0]],
                [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            ]
        );
        // Units scale the placed points.
        let m = from_dae_str(&scene(
            "0.01",
            r##"<node><translate>100 0 0</translate><instance_geometry url="#t"/></node>"##,
        ))
        .unwrap();
        assert_eq!(corners(&m), vec![[[1.0, 0.0, 0.0], [1.01, 0.0, 0.0], [1.0, 0.01, 0.0]]]);
    }

    /// A bad unit, a transform with the wrong count of numbers or a zero rotation axis,
    /// and a `<vcount>` asking for more corners than `<p>` has, are refused by name.
    #[test]
    fn bad_units_transforms_and_counts_are_refused() {
        let placed = |transform: &str| format!(r##"<node>{transform}<instance_geometry url="#t"/></node>"##);
        for (unit, what) in
            [("0", "must be positive, got 0"), ("-1", "must be positive, got -1"), ("x", "bad <unit meter=\"x\">")]
        {
            let e = from_dae_str(&scene(unit, &placed(""))).unwrap_err().to_string();
            assert!(e.contains(what), "{unit}: {e}");
        }
        for (transform, what) in [
            ("<rotate>0 0 0 90</rotate>", "<rotate> has a zero axis"),
            ("<rotate>0 0 1</rotate>", "<rotate> needs 4 numbers, got 3"),
            ("<matrix>1 0 0 0</matrix>", "<matrix> needs 16 numbers, got 4"),
            ("<scale>1 2</scale>", "<scale> needs 3 numbers, got 2"),
            ("<translate>1 2 3 4</translate>", "<translate> needs 3 numbers, got 4"),
        ] {
            let e = from_dae_str(&scene("1", &placed(transform))).unwrap_err().to_string();
            assert!(e.contains(what), "{transform}: {e}");
        }
        let e =
            from_dae_str(&POLYGONS.replace("<vcount>4 3</vcount>", "<vcount>4 4</vcount>")).unwrap_err().to_string();
        assert!(e.contains("<vcount> asks for 8 corners, <p> has 7"), "{e}");
    }

    /// A square and a triangle beside it (area 1.5), as a `<polylist>` sized by
    /// `<vcount>`, as `<polygons>` with one `<p>` each, and as three `<triangles>` in one
    /// `<p>`.
    const POLYGONS: &str = r##"<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <library_geometries>
  <geometry id="list"><mesh>
    <source id="pos"><float_array id="pos-array" count="15">0 0 0 1 0 0 1 1 0 0 1 0 2 0 0</float_array></source>
    <vertices id="verts"><input semantic="POSITION" source="#pos"/></vertices>
    <polylist count="2"><input semantic="VERTEX" source="#verts" offset="0"/><vcount>4 3</vcount><p>0 1 2 3 1 4 2</p></polylist>
  </mesh></geometry>
  <geometry id="polygons"><mesh>
    <source id="pos2"><float_array id="pos2-array" count="15">0 0 5 1 0 5 1 1 5 0 1 5 2 0 5</float_array></source>
    <vertices id="verts2"><input semantic="POSITION" source="#pos2"/></vertices>
    <polygons count="2"><input semantic="VERTEX" source="#verts2" offset="0"/><input semantic="NORMAL" source="#n" offset="1"/>
      <p>0 9 1 9 2 9 3 9</p><p>1 9 4 9 2 9</p></polygons>
  </mesh></geometry>
  <geometry id="triangles"><mesh>
    <source id="pos3"><float_array id="pos3-array" count="15">0 0 9 1 0 9 1 1 9 0 1 9 2 0 9</float_array></source>
    <vertices id="verts3"><input semantic="POSITION" source="#pos3"/></vertices>
    <triangles count="3"><input semantic="VERTEX" source="#verts3" offset="0"/><p>0 1 2 0 2 3 1 4 2</p></triangles>
  </mesh></geometry>
  </library_geometries>
</COLLADA>"##;

    #[test]
    fn polylists_and_polygons_are_fanned_polygon_by_polygon() {
        let m = from_dae_str(POLYGONS).unwrap();
        let square = |z: f64| {
            vec![
                [[0.0, 0.0, z], [1.0, 0.0, z], [1.0, 1.0, z]],
                [[0.0, 0.0, z], [1.0, 1.0, z], [0.0, 1.0, z]],
                [[1.0, 0.0, z], [2.0, 0.0, z], [1.0, 1.0, z]],
            ]
        };
        assert_eq!(corners(&m), [square(0.0), square(5.0), square(9.0)].concat());
        assert!((m.area() - 4.5).abs() < 1e-12);
    }

    #[test]
    fn polylist_with_interleaved_inputs_units_and_node_transform() {
        let m = from_dae_str(TWO_TRIANGLES).unwrap();
        // A quad fan-triangulated into two triangles.
        assert_eq!(m.triangles().len(), 2);
        let (lo, hi) = m.bounding_box();
        // 1000 mm translation and 10 mm extent, in m.
        assert!((lo.x - 1.0).abs() < 1e-12 && (hi.x - 1.01).abs() < 1e-12, "{lo} {hi}");
        assert!((hi.z - 0.01).abs() < 1e-12);
    }

    #[test]
    fn bad_collada_names_the_problem() {
        let bad = TWO_TRIANGLES.replace("0 0 1 0 2 0 3 0", "0 0 1 0 2 0 9 0");
        let e = from_dae_str(&bad).unwrap_err().to_string();
        assert!(e.contains("vertex index 9"), "{e}");
        let bad = TWO_TRIANGLES.replace("10 0 0 0 10", "10 zz 0 0 10");
        let e = from_dae_str(&bad).unwrap_err().to_string();
        assert!(e.contains("\"zz\""), "{e}");
    }

    #[test]
    fn loads_by_extension() {
        let dir = std::env::temp_dir().join(format!("object-dae-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("quad.DAE");
        std::fs::write(&path, TWO_TRIANGLES).unwrap();
        let m = Mesh::load(&path, LoadOptions { scale: 2.0 }).unwrap();
        let (_, hi) = m.bounding_box();
        assert!((hi.x - 2.02).abs() < 1e-12);
        std::fs::remove_dir_all(&dir).ok();
    }
}

/// A COLLADA document with one geometry `id` of the given positions (`count` numbers)
/// and primitive element.
fn dae_document(id: &str, count: usize, positions: &str, primitive: &str) -> String {
    format!(
        r##"<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <library_geometries><geometry id="{id}"><mesh>
    <source id="pos"><float_array id="pos-array" count="{count}">{positions}</float_array></source>
    <vertices id="verts"><input semantic="POSITION" source="#pos"/></vertices>
    {primitive}
  </mesh></geometry></library_geometries>
</COLLADA>"##
    )
}

/// An L-shaped prism, 1 high over the L of corners (0,0), (2,0), (2,1), (1,1), (1,2),
/// (0,2), each cap one hexagon listed from the corner (2,1) next to the notch, and each
/// side a quad; every face wound outward. Vertices 0–5 are the bottom, 6–11 the top.
fn l_prism() -> (Vec<[f64; 3]>, Vec<Vec<usize>>) {
    let outline = [[2.0, 1.0], [1.0, 1.0], [1.0, 2.0], [0.0, 2.0], [0.0, 0.0], [2.0, 0.0]];
    let vertices = [0.0, 1.0].iter().flat_map(|&z| outline.iter().map(move |&[x, y]| [x, y, z])).collect();
    let mut faces = vec![(6..12).collect(), vec![0, 5, 4, 3, 2, 1]];
    faces.extend((0..6).map(|i| vec![i, (i + 1) % 6, 6 + (i + 1) % 6, 6 + i]));
    (vertices, faces)
}

/// Checks the L-shaped prism as read: nothing to flip, closed, volume 3 and area 14 (a
/// fan from the first corner of each cap put a triangle over the notch, wound the other
/// way, and the area came to 16), every cap triangle facing out.
fn check_l_prism(mut m: Mesh, what: &str) {
    assert_eq!(m.triangles().len(), 2 * 4 + 6 * 2, "{what}");
    assert!((m.area() - 14.0).abs() < 1e-12, "{what}: area {}", m.area());
    for t in 0..m.triangles().len() {
        let [a, b, c] = m.corners(t);
        let n = m.area_normal(t);
        if a.z == b.z && b.z == c.z {
            let outward = if a.z == 0.0 { -1.0 } else { 1.0 };
            assert!(n.z * outward > 0.0, "{what}: cap triangle {:?} faces in", m.corners(t));
        }
    }
    assert_eq!(m.orient(), Some(0), "{what}");
    assert!(m.report().is_closed_solid(), "{what}: {:?}", m.report());
    assert!((m.mass_properties().volume.unwrap() - 3.0).abs() < 1e-12, "{what}");
}

/// Non-convex polygons are ear-clipped in every format that has polygons; a polygon that
/// crosses itself is refused by number.
#[test]
fn non_convex_faces_keep_to_their_outline() {
    let (vertices, faces) = l_prism();
    let mut obj = String::new();
    for v in &vertices {
        obj += &format!("v {} {} {}\n", v[0], v[1], v[2]);
    }
    let obj_faces: String = faces
        .iter()
        .map(|f| format!("f {}\n", f.iter().map(|i| (i + 1).to_string()).collect::<Vec<_>>().join(" ")))
        .collect();
    check_l_prism(Mesh::from_obj_str(&(obj.clone() + &obj_faces)).unwrap(), "OBJ");

    let mut ply = format!(
        "ply\nformat ascii 1.0\nelement vertex 12\nproperty double x\nproperty double y\nproperty double z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
        faces.len()
    );
    for v in &vertices {
        ply += &format!("{} {} {}\n", v[0], v[1], v[2]);
    }
    for f in &faces {
        ply += &format!("{} {}\n", f.len(), f.iter().map(usize::to_string).collect::<Vec<_>>().join(" "));
    }
    check_l_prism(Mesh::from_ply_reader(&mut ply.as_bytes()).unwrap(), "PLY");

    let positions: String = vertices.iter().map(|v| format!("{} {} {} ", v[0], v[1], v[2])).collect();
    let list = |f: &[usize]| f.iter().map(usize::to_string).collect::<Vec<_>>().join(" ");
    let vcount: String = faces.iter().map(|f| format!("{} ", f.len())).collect();
    let p: String = faces.iter().map(|f| list(f) + " ").collect();
    let ps: String = faces.iter().map(|f| format!("<p>{}</p>", list(f))).collect();
    let dae = |primitive: &str| dae_document("l", 36, &positions, primitive);
    let polylist = format!(
        r##"<polylist count="8"><input semantic="VERTEX" source="#verts" offset="0"/><vcount>{vcount}</vcount><p>{p}</p></polylist>"##
    );
    check_l_prism(from_dae_str(&dae(&polylist)).unwrap(), "COLLADA polylist");
    let polygons =
        format!(r##"<polygons count="8"><input semantic="VERTEX" source="#verts" offset="0"/>{ps}</polygons>"##);
    check_l_prism(from_dae_str(&dae(&polygons)).unwrap(), "COLLADA polygons");

    // The top cap's corners as a pentagram, 0 2 4 1 3 of the first five: it crosses itself.
    let crossed = obj_faces.replacen("f 7 8 9 10 11 12", "f 7 9 11 8 10", 1);
    let e = Mesh::from_obj_str(&(obj + &crossed)).unwrap_err();
    assert!(matches!(e, Error::SelfCrossingFace { face: 0, corners: 5 }), "{e}");
    assert_eq!(e.to_string(), "face 0 (a polygon of 5 corners) crosses itself");
    let crossed = ply.replacen("4 1 2 8 7\n", "4 1 8 2 7\n", 1);
    assert_ne!(crossed, ply);
    let e = Mesh::from_ply_reader(&mut crossed.as_bytes()).unwrap_err();
    assert!(matches!(e, Error::SelfCrossingFace { face: 3, corners: 4 }), "{e}");
    let crossed = polylist.replacen("1 2 8 7", "1 8 2 7", 1);
    assert_ne!(crossed, polylist);
    let e = from_dae_str(&dae(&crossed)).unwrap_err().to_string();
    assert!(e.contains("polygon 3 of a <polylist> (4 corners) crosses itself"), "{e}");
}

/// A square plate, 4 wide and 1 thick, with a square hole 2 wide through it, as COLLADA
/// `<polygons>` whose caps are `<ph>` outlines with an `<h>` hole: a closed solid of
/// volume 12 and area 48. Read as their outlines, the caps covered the hole (volume 16,
/// and not closed). A hole not inside its outline, or crossing it, is refused by number.
#[test]
fn collada_polygons_with_holes_leave_them_open() {
    let square = |s: f64, o: f64, z: f64| [[o, o, z], [o + s, o, z], [o + s, o + s, z], [o, o + s, z]];
    let vertices: Vec<[f64; 3]> =
        [square(4.0, 0.0, 0.0), square(4.0, 0.0, 1.0), square(2.0, 1.0, 0.0), square(2.0, 1.0, 1.0)].concat();
    let positions: String = vertices.iter().map(|v| format!("{} {} {} ", v[0], v[1], v[2])).collect();
    let mut ps = String::from("<ph><p>4 5 6 7</p><h>12 13 14 15</h></ph><ph><p>3 2 1 0</p><h>8 9 10 11</h></ph>");
    for i in 0..4 {
        let j = (i + 1) % 4;
        ps += &format!("<p>{i} {j} {} {}</p>", 4 + j, 4 + i);
        ps += &format!("<p>{} {} {} {}</p>", 8 + i, 12 + i, 12 + j, 8 + j);
    }
    let dae = |ps: &str| {
        let polygons =
            format!(r##"<polygons count="10"><input semantic="VERTEX" source="#verts" offset="0"/>{ps}</polygons>"##);
        dae_document("plate", 48, &positions, &polygons)
    };
    let mut m = from_dae_str(&dae(&ps)).unwrap();
    assert_eq!(m.triangles().len(), 2 * 8 + 8 * 2);
    assert!((m.area() - 48.0).abs() < 1e-12, "{}", m.area());
    assert_eq!(m.orient(), Some(0));
    assert!(m.report().is_closed_solid(), "{:?}", m.report());
    assert!((m.mass_properties().volume.unwrap() - 12.0).abs() < 1e-12);
    // The hole moved off the plate (indices of the outer square's top, shifted out).
    let outside = ps.replacen("<h>12 13 14 15</h>", "<h>16 17 18 19</h>", 1);
    let shifted = dae(&outside)
        .replace(&format!("count=\"48\">{positions}"), &format!("count=\"60\">{positions}5 1 1 7 1 1 7 3 1 5 3 1 "));
    let e = from_dae_str(&shifted).unwrap_err().to_string();
    assert!(e.contains("hole 0 of polygon 0 of a <polygons> is not inside its outline"), "{e}");
    // A hole across the outline's edge.
    let across = shifted.replace("5 1 1 7 1 1 7 3 1 5 3 1 ", "-1 1 1 1 1 1 1 3 1 -1 3 1 ");
    let e = from_dae_str(&across).unwrap_err().to_string();
    assert!(e.contains("polygon 0 of a <polygons> (4 corners, 1 holes) crosses itself or its holes"), "{e}");
    let before = ps.replacen("<ph><p>3 2 1 0</p><h>8 9 10 11</h></ph>", "<ph><h>8 9 10 11</h><p>3 2 1 0</p></ph>", 1);
    assert_ne!(before, ps);
    let e = from_dae_str(&dae(&before)).unwrap_err().to_string();
    assert!(e.contains("<h> before the <p> of its <ph> (polygon 1)"), "{e}");
    let loose = ps.replacen("<p>0 1 5 4</p>", "<p>0 1 5 4</p><h>8 9 10</h>", 1);
    assert_ne!(loose, ps);
    let e = from_dae_str(&dae(&loose)).unwrap_err().to_string();
    assert!(e.contains("<h> outside a <ph>"), "{e}");
    let out_of_range = ps.replacen("<h>12 13 14 15</h>", "<h>12 13 14 99</h>", 1);
    let e = from_dae_str(&dae(&out_of_range)).unwrap_err().to_string();
    assert!(e.contains("vertex index 99 in a hole"), "{e}");
}

/// The size limits apply to the mesh in m, after the file's scale: a file in nm with
/// coordinates beyond 10⁶, or one in km less than 10⁻⁹ across, loads at its scale in
/// every format, and is refused without it. (They were refused in file units, with
/// the advice to set the scale that had been set.)
#[test]
fn size_limits_apply_after_the_scale() {
    let dir = std::env::temp_dir().join(format!("object-scale-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (vertices, faces) = l_prism();
    for (size, scale) in [(2e7, 1e-9), (1e-10, 1e3)] {
        let obj: String =
            vertices.iter().map(|v| format!("v {} {} {}\n", v[0] * size, v[1] * size, v[2] * size)).collect::<String>()
                + &faces
                    .iter()
                    .map(|f| format!("f {}\n", f.iter().map(|i| (i + 1).to_string()).collect::<Vec<_>>().join(" ")))
                    .collect::<String>();
        let mut ply = format!(
            "ply\nformat ascii 1.0\nelement vertex 12\nproperty double x\nproperty double y\nproperty double z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
            faces.len()
        );
        ply +=
            &vertices.iter().map(|v| format!("{} {} {}\n", v[0] * size, v[1] * size, v[2] * size)).collect::<String>();
        ply += &faces
            .iter()
            .map(|f| format!("{} {}\n", f.len(), f.iter().map(usize::to_string).collect::<Vec<_>>().join(" ")))
            .collect::<String>();
        let positions: String =
            vertices.iter().map(|v| format!("{} {} {} ", v[0] * size, v[1] * size, v[2] * size)).collect();
        let vcount: String = faces.iter().map(|f| format!("{} ", f.len())).collect();
        let p: String = faces.iter().flatten().map(|i| format!("{i} ")).collect();
        let polylist = format!(
            r##"<polylist count="8"><input semantic="VERTEX" source="#verts" offset="0"/><vcount>{vcount}</vcount><p>{p}</p></polylist>"##
        );
        let dae = dae_document("l", 36, &positions, &polylist);
        for (name, text) in [("l.obj", &obj), ("l.ply", &ply), ("l.dae", &dae)] {
            let path = dir.join(name);
            std::fs::write(&path, text).unwrap();
            let m = Mesh::load(&path, LoadOptions { scale }).unwrap_or_else(|e| panic!("{name} at {size}: {e}"));
            let volume = m.mass_properties().volume.unwrap();
            assert!((volume / (3.0 * (size * scale).powi(3)) - 1.0).abs() < 1e-9, "{name} at {size}: {volume}");
            let e = Mesh::load(&path, LoadOptions::default()).unwrap_err();
            let expected = if size > 1.0 { "beyond" } else { "across" };
            assert!(e.to_string().contains(expected), "{name} at {size}: {e}");
        }
        let e = Mesh::from_obj_str(&obj).unwrap_err();
        assert!(matches!(e, Error::Coordinate { .. } | Error::Extent { .. }), "{e}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// The thin-shell fallback's area, centre of mass and inertia against a brute-force
/// quadrature: each triangle cut into 60² similar pieces, each a point mass of its area
/// at its centroid (exact for the area and the first moment, within about 10⁻⁴ for the
/// second), on random open meshes placed away from the origin.
#[test]
fn the_shell_fallback_matches_quadrature() {
    use rand::RngExt;
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..10 {
        let offset =
            Vector3::new(rng.random_range(-2.0..2.0), rng.random_range(-2.0..2.0), rng.random_range(-2.0..2.0));
        let mut vertices = Vec::new();
        let mut triangles = Vec::new();
        for t in 0..rng.random_range(1..6u32) {
            for _ in 0..3 {
                let v = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
                vertices.push(Point3::from(v + offset));
            }
            triangles.push([3 * t, 3 * t + 1, 3 * t + 2]);
        }
        let mesh = Mesh::new(vertices, triangles).unwrap();
        let m = mesh.mass_properties();
        assert_eq!(m.method, MassMethod::SurfaceFallback);
        let n = 60;
        let (mut area, mut first, mut second) = (0.0, Vector3::zeros(), nalgebra::Matrix3::zeros());
        for t in 0..mesh.triangles().len() {
            let [a, b, c] = mesh.corners(t).map(|p| p.coords);
            let (e, f) = ((b - a) / n as f64, (c - a) / n as f64);
            let piece = 0.5 * e.cross(&f).norm();
            for i in 0..n {
                for j in 0..n - i {
                    // The upright piece at (i, j), and the inverted one beside it.
                    let mut centroids = vec![a + e * (i as f64 + 1.0 / 3.0) + f * (j as f64 + 1.0 / 3.0)];
                    if i + j + 1 < n {
                        centroids.push(a + e * (i as f64 + 2.0 / 3.0) + f * (j as f64 + 2.0 / 3.0));
                    }
                    for x in centroids {
                        area += piece;
                        first += piece * x;
                        second += piece * x * x.transpose();
                    }
                }
            }
        }
        let com = first / area;
        let central = second - area * com * com.transpose();
        let inertia = nalgebra::Matrix3::identity() * central.trace() - central;
        assert!((m.area - area).abs() < 1e-12 * area, "{} against {area}", m.area);
        assert!(
            (m.center_of_mass.coords - com).norm() < 1e-12 * (1.0 + com.norm()),
            "{} against {com}",
            m.center_of_mass
        );
        let scale = inertia.norm();
        assert!((m.inertia - inertia).norm() < 1e-3 * scale, "{} against {inertia}", m.inertia);
    }
}

/// A closed mesh with no volume (a triangle and its back face) or with a negative one
/// (a cube inside out, consistently) is not a solid: the shell fallback, with the
/// triangle's own centroid, not a division by zero or a negative volume.
#[test]
fn zero_and_negative_volumes_fall_back_to_the_shell() {
    let v = [[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [0.0, 1.0, 1.0]].map(Point3::from);
    let flat = Mesh::new(v.to_vec(), vec![[0, 1, 2], [0, 2, 1]]).unwrap();
    assert!(flat.report().is_watertight());
    let m = flat.mass_properties();
    assert_eq!(m.method, MassMethod::SurfaceFallback);
    assert!((m.center_of_mass - Point3::new(1.0 / 3.0, 1.0 / 3.0, 1.0)).norm() < 1e-15, "{}", m.center_of_mass);
    let mut cube = primitives::cube().mesh;
    for t in 0..cube.triangles().len() {
        cube.flip(t);
    }
    assert!(cube.report().is_closed_solid());
    let m = cube.mass_properties();
    assert_eq!(m.method, MassMethod::SurfaceFallback);
    assert!(m.volume.is_none());
    // No area at all: the corners' mean, not the origin.
    let line = [[1.0, 2.0, 3.0], [2.0, 2.0, 3.0], [3.0, 2.0, 3.0]].map(Point3::from);
    let m = Mesh::new(line.to_vec(), vec![[0, 1, 2]]).unwrap().mass_properties();
    assert_eq!((m.method, m.area), (MassMethod::SurfaceFallback, 0.0));
    assert!((m.center_of_mass - Point3::new(2.0, 2.0, 3.0)).norm() < 1e-15, "{}", m.center_of_mass);
}

/// A profile point on the axis after another adds no surface: the revolved mesh is
/// the one without it.
#[test]
fn a_profile_along_the_axis_adds_nothing() {
    let profile = [(0.0, 0.0), (1.0, 0.5), (0.0, 1.0)];
    let plain = primitives::revolve(&profile, 12);
    let along = primitives::revolve(&[profile.as_slice(), &[(0.0, 1.5)]].concat(), 12);
    assert_eq!(along.triangles(), plain.triangles());
    assert!((along.mass_properties().volume.unwrap() - plain.mass_properties().volume.unwrap()).abs() < 1e-15);
}

/// Each primitive has the dimensions its description gives: its bounding box, the
/// mug's volume from its own numbers (the cup by difference of cylinders, the handle by
/// Pappus) and the gap between handle and wall, and the torus's closed surface of genus
/// one (V − E + F = 0, with no caps at the seam).
#[test]
fn primitives_have_their_stated_dimensions() {
    let boxes = [
        ("sphere", [0.04, 0.04], [0.0, 0.08]),
        ("cube", [0.03, 0.03], [0.0, 0.06]),
        ("cylinder", [0.03, 0.03], [0.0, 0.10]),
        ("cone", [0.04, 0.04], [0.0, 0.08]),
        ("cone2", [0.05, 0.05], [0.0, 0.025]),
        ("glass", [0.035, 0.035], [0.0, 0.21]),
        ("torus", [0.065, 0.065], [0.0, 0.03]),
        ("bottle", [0.035, 0.035], [0.0, 0.25]),
    ];
    for p in primitives::all() {
        let (lo, hi) = p.mesh.bounding_box();
        let (expected_lo, expected_hi) = match boxes.iter().find(|b| b.0 == p.name) {
            Some(&(_, [x, y], [z0, z1])) => (Point3::new(-x, -y, z0), Point3::new(x, y, z1)),
            // The mug's handle reaches out along +x: wall, ring and tube.
            None => (Point3::new(-0.04, -0.04, 0.0), Point3::new(0.04 + 0.03 + 0.005, 0.04, 0.095)),
        };
        assert!((lo - expected_lo).norm() < 1e-9 && (hi - expected_hi).norm() < 1e-9, "{}: {lo} .. {hi}", p.name);
    }
    use std::f64::consts::PI;
    let mug = primitives::mug();
    let (ro, h, wall, bottom, ring, tube): (f64, f64, f64, f64, f64, f64) = (0.04, 0.095, 0.004, 0.006, 0.03, 0.005);
    let start = (0.0055 / ring).asin();
    let handle = PI * tube * tube * ring * (PI - 2.0 * start);
    let cup = PI * ro * ro * h - PI * (ro - wall) * (ro - wall) * (h - bottom);
    let a = mug.analytic.unwrap();
    assert!((a.volume - (cup + handle)).abs() < 1e-12 * a.volume, "{} against {}", a.volume, cup + handle);
    let mass = mug.mesh.mass_properties();
    assert!(
        (mass.center_of_mass - a.center_of_mass).norm() < 2e-5,
        "{} against {}",
        mass.center_of_mass,
        a.center_of_mass
    );
    // The capped ends, cut square to the ring, come nearest the wall at their inner
    // rims: sin(start)·(ring − tube) = 4.58 mm off it.
    let gap = mug.mesh.vertices().iter().map(|v| v.x - ro).filter(|&d| d > 1e-9).fold(f64::INFINITY, f64::min);
    assert!((gap - start.sin() * (ring - tube)).abs() < 1e-12, "{gap}");
    assert!((gap - 0.0045833).abs() < 1e-7);
    // The mug's area: the cup's faces (outer bottom and side, rim, inner side and bottom)
    // and the handle's (Pappus, and two end disks), within the 128- and 32-gons' 10⁻³.
    let ri = ro - wall;
    let cup_area =
        PI * ro * ro + 2.0 * PI * ro * h + PI * (ro * ro - ri * ri) + 2.0 * PI * ri * (h - bottom) + PI * ri * ri;
    let handle_area = 2.0 * PI * tube * ring * (PI - 2.0 * start) + 2.0 * PI * tube * tube;
    let area = mug.mesh.area();
    assert!((area / (cup_area + handle_area) - 1.0).abs() < 1e-3, "{area} against {}", cup_area + handle_area);
    let torus = primitives::torus();
    let (v, f) = (torus.mesh.vertices().len(), torus.mesh.triangles().len());
    assert_eq!((v, f), (128 * 128, 2 * 128 * 128));
    assert_eq!(torus.mesh.report().components, 1);
}

use parry3d_f64::math::Vector;
use parry3d_f64::shape::ConvexPolyhedron;
fn main() {
    for path in std::env::args().skip(1) {
        let mesh = object::Mesh::load(std::path::Path::new(&path), object::LoadOptions::default()).unwrap();
        let pts: Vec<Vector> = mesh.vertices().iter().map(|v| Vector::new(v.x, v.y, v.z)).collect();
        let hull = ConvexPolyhedron::from_convex_hull(&pts).unwrap();
        println!("{path}: {} vertices, hull {} vertices {} faces", pts.len(), hull.points().len(), hull.faces().len());
    }
}

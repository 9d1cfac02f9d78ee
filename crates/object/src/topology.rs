//! Mesh validation and orientation: watertightness, non-manifold and degenerate parts,
//! winding consistency and connected components.

use crate::Mesh;
use std::collections::HashMap;

/// What [`Mesh::report`] found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MeshReport {
    /// Vertex count.
    pub n_vertices: usize,
    /// Triangle count.
    pub n_triangles: usize,
    /// Edges used by one triangle only: the rims of holes.
    pub boundary_edges: usize,
    /// Edges used by more than two triangles.
    pub non_manifold_edges: usize,
    /// Edges whose two triangles traverse them in the same direction.
    pub inconsistent_edges: usize,
    /// Triangles with a repeated vertex or an area below the degeneracy tolerance.
    pub degenerate_triangles: usize,
    /// Connected components over shared edges.
    pub components: usize,
}

impl MeshReport {
    /// Closed and manifold: every edge has exactly two triangles.
    pub fn is_watertight(&self) -> bool {
        self.boundary_edges == 0 && self.non_manifold_edges == 0
    }

    /// Watertight, consistently wound and without degenerate triangles: volume and
    /// inside tests can be trusted once the mesh is oriented outward.
    pub fn is_closed_solid(&self) -> bool {
        self.is_watertight() && self.inconsistent_edges == 0 && self.degenerate_triangles == 0
    }
}

/// Relative area, as a fraction of the squared bounding-box diagonal, below which a
/// triangle counts as degenerate (dimensionless).
pub const DEGENERATE_AREA: f64 = 1e-14;

/// The triangles around each undirected edge, with the direction each traverses it.
pub(crate) fn edge_map(mesh: &Mesh) -> HashMap<(u32, u32), Vec<(u32, bool)>> {
    let mut map: HashMap<(u32, u32), Vec<(u32, bool)>> = HashMap::with_capacity(mesh.triangles().len() * 2);
    for (t, tri) in mesh.triangles().iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            if a == b {
                continue;
            }
            let key = (a.min(b), a.max(b));
            map.entry(key).or_default().push((t as u32, a < b));
        }
    }
    map
}

fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        parent[x as usize] = parent[parent[x as usize] as usize];
        x = parent[x as usize];
    }
    x
}

/// The component of every triangle (over edges with exactly two triangles or more).
pub(crate) fn components(mesh: &Mesh, edges: &HashMap<(u32, u32), Vec<(u32, bool)>>) -> (usize, Vec<u32>) {
    let n = mesh.triangles().len();
    let mut parent: Vec<u32> = (0..n as u32).collect();
    for users in edges.values() {
        for w in users.windows(2) {
            let (a, b) = (find(&mut parent, w[0].0), find(&mut parent, w[1].0));
            parent[a as usize] = b;
        }
    }
    let mut label = vec![u32::MAX; n];
    let mut roots: HashMap<u32, u32> = HashMap::new();
    for (t, l) in label.iter_mut().enumerate() {
        let r = find(&mut parent, t as u32);
        let next = roots.len() as u32;
        *l = *roots.entry(r).or_insert(next);
    }
    (roots.len(), label)
}

impl Mesh {
    /// Validates the mesh.
    pub fn report(&self) -> MeshReport {
        let edges = edge_map(self);
        let (lo, hi) = self.bounding_box();
        let min_area = DEGENERATE_AREA * (hi - lo).norm_squared();
        let degenerate_triangles = self
            .triangles()
            .iter()
            .enumerate()
            .filter(|(t, tri)| {
                tri[0] == tri[1]
                    || tri[1] == tri[2]
                    || tri[0] == tri[2]
                    || 0.5 * self.area_normal(*t).norm() <= min_area
            })
            .count();
        let mut report = MeshReport {
            n_vertices: self.vertices().len(),
            n_triangles: self.triangles().len(),
            boundary_edges: 0,
            non_manifold_edges: 0,
            inconsistent_edges: 0,
            degenerate_triangles,
            components: components(self, &edges).0,
        };
        for users in edges.values() {
            match users.len() {
                1 => report.boundary_edges += 1,
                2 => {
                    if users[0].1 == users[1].1 {
                        report.inconsistent_edges += 1;
                    }
                }
                _ => report.non_manifold_edges += 1,
            }
        }
        report
    }

    /// Makes the winding consistent across every manifold edge, then turns each closed
    /// component outward (positive signed volume). Returns the number of triangles
    /// flipped, or `None` where a component cannot be oriented consistently (a Möbius
    /// strip or a non-manifold tangle), in which case the mesh is left as it was.
    pub fn orient(&mut self) -> Option<usize> {
        let original = self.clone();
        let edges = edge_map(self);
        let n = self.triangles().len();
        let mut adjacency: Vec<Vec<(u32, bool)>> = vec![Vec::new(); n];
        for users in edges.values() {
            if let [(a, da), (b, db)] = users[..] {
                // Consistent winding traverses the shared edge in opposite directions.
                adjacency[a as usize].push((b, da == db));
                adjacency[b as usize].push((a, da == db));
            }
        }
        let mut flip = vec![None::<bool>; n];
        let mut flipped = 0;
        let (n_components, label) = components(self, &edges);
        for seed in 0..n {
            if flip[seed].is_some() {
                continue;
            }
            flip[seed] = Some(false);
            let mut stack = vec![seed];
            while let Some(t) = stack.pop() {
                let ft = flip[t].expect("set");
                for &(u, must_differ) in &adjacency[t] {
                    let want = ft ^ must_differ;
                    match flip[u as usize] {
                        None => {
                            flip[u as usize] = Some(want);
                            stack.push(u as usize);
                        }
                        Some(f) if f != want => {
                            *self = original;
                            return None;
                        }
                        Some(_) => {}
                    }
                }
            }
        }
        for (t, f) in flip.iter().enumerate() {
            if f == &Some(true) {
                self.flip(t);
                flipped += 1;
            }
        }
        // Outward: a closed component with negative signed volume is inside out. An open
        // component has no inside, and its signed volume depends on the origin: leave it.
        let mut open = vec![false; n_components];
        for users in edges.values().filter(|u| u.len() != 2) {
            for &(t, _) in users {
                open[label[t as usize] as usize] = true;
            }
        }
        let mut volume = vec![0.0; n_components];
        for t in 0..n {
            let [a, b, c] = self.corners(t);
            volume[label[t] as usize] += a.coords.dot(&b.coords.cross(&c.coords)) / 6.0;
        }
        for t in 0..n {
            let c = label[t] as usize;
            if !open[c] && volume[c] < 0.0 {
                self.flip(t);
                flipped += 1;
            }
        }
        Some(flipped)
    }
}

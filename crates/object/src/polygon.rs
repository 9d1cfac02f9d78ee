//! Triangulating the polygons (n-gons) of mesh files by ear clipping.
//!
//! A fan from the first corner, which is what most readers do (`tobj` among them),
//! covers a non-convex polygon wrongly: some of its triangles lie outside the outline
//! and overlap others. Ear clipping in the polygon's own plane keeps to the outline.
//! On a convex polygon it gives the fan from the first corner, so convex faces come
//! out as they always did.

use nalgebra::{Point3, Vector2, Vector3};

/// A corner whose turn, the 2-D cross product of its two edges in the polygon's plane,
/// is at most this times the square of the polygon's size (its largest distance from
/// the first corner) counts as straight, not convex: it is never cut off as an ear, so
/// no triangle of zero area comes from three corners on a line. Dimensionless.
pub const STRAIGHT_TURN: f64 = 1e-12;

/// The polygon `corners` (indices into `points`, in order round the outline) crosses
/// itself: two of its edges cross, or it has no area in any plane but is not flat on a
/// line (a bow tie), or no corner is left that can be cut off as an ear, or the last
/// triangle left is wound against the outline (a fin).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct SelfCrossing;

/// Appends the triangles of the polygon `corners` (indices into `points`) to `out`,
/// wound as the polygon is.
///
/// Triangles, polygons with an index out of range or a non-finite corner, polygons so
/// large that their areas overflow, and polygons whose corners all lie on a line (every
/// cross product below [`STRAIGHT_TURN`] times the size squared) are fanned from the
/// first corner, so that the mesh's own checks report them as before. Every other
/// polygon is projected onto the plane normal to its Newell normal and fanned there if it
/// is strictly convex, or else checked for crossing edges and ear-clipped. A fin (a spike
/// out and back along one line) is refused too: ears cut across it leave a last triangle
/// wound the other way.
pub(crate) fn triangulate(
    points: &[Point3<f64>],
    corners: &[u32],
    out: &mut Vec<[u32; 3]>,
) -> Result<(), SelfCrossing> {
    let n = corners.len();
    let fan = |out: &mut Vec<[u32; 3]>| {
        for k in 1..n.saturating_sub(1) {
            out.push([corners[0], corners[k], corners[k + 1]]);
        }
    };
    if n <= 3 {
        fan(out);
        return Ok(());
    }
    let p: Option<Vec<Point3<f64>>> = corners.iter().map(|&i| points.get(i as usize).copied()).collect();
    let Some(p) = p.filter(|p| p.iter().all(|v| v.iter().all(|x| x.is_finite()))) else {
        fan(out);
        return Ok(());
    };
    let (q, tolerance) = match plane(&p, n) {
        Plane::Line => {
            fan(out);
            return Ok(());
        }
        Plane::NoArea => return Err(SelfCrossing),
        Plane::Projected { q, tolerance } => (q, tolerance),
    };
    if strictly_convex(&q, tolerance) {
        fan(out);
        return Ok(());
    }
    if crosses(&q, tolerance) {
        return Err(SelfCrossing);
    }
    ear_clip(&q, tolerance, &mut |[a, b, c]| out.push([corners[a], corners[b], corners[c]]))
}

/// Points seen in the plane of a polygon.
enum Plane {
    /// The outline's corners all lie on a line (every cross product within the
    /// tolerance), or its areas overflow (corners far beyond `MAX_COORDINATE`).
    Line,
    /// The outline has no area in any plane, but does not lie on a line: a bow tie.
    NoArea,
    /// The points in 2-D, from the first, in axes about the outline's Newell normal (it
    /// winds counter-clockwise in them), and the tolerance of a turn: [`STRAIGHT_TURN`]
    /// times the largest squared distance of a point from the first.
    Projected { q: Vec<Vector2<f64>>, tolerance: f64 },
}

/// The points `p`, whose first `n` are a polygon's outline (the rest, its holes'
/// corners), seen in the outline's plane.
fn plane(p: &[Point3<f64>], n: usize) -> Plane {
    let mut normal = Vector3::zeros();
    let mut largest: f64 = 0.0;
    for i in 1..n {
        let twice_area = (p[i] - p[0]).cross(&(p[(i + 1) % n] - p[0]));
        normal += twice_area;
        largest = largest.max(twice_area.norm());
    }
    let tolerance = STRAIGHT_TURN * p.iter().map(|x| (x - p[0]).norm_squared()).fold(0.0, f64::max);
    if !(largest.is_finite() && normal.norm().is_finite()) || largest <= tolerance {
        return Plane::Line;
    }
    if normal.norm() <= tolerance {
        return Plane::NoArea;
    }
    let (u, v) = frame(&normal.normalize());
    Plane::Projected { q: p.iter().map(|x| Vector2::new((x - p[0]).dot(&u), (x - p[0]).dot(&v))).collect(), tolerance }
}

/// Axes `u`, `v` of the plane normal to the unit vector `w`, with `u × v = w`, so that a
/// polygon wound counter-clockwise about `w` is counter-clockwise in them: `u` is the
/// world axis most nearly in the plane, projected onto it. A polygon in the xy-plane
/// facing +z is thus seen in its own x and y.
fn frame(w: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let k = w.iamin();
    let e = Vector3::ith(k, 1.0);
    let u = (e - w * w[k]).normalize();
    (u, w.cross(&u))
}

/// Why a polygon with holes cannot be triangulated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum HoleRefusal {
    /// The outline, a hole, or the two together cross themselves, or the outline has no
    /// area.
    Crossing,
    /// The hole of this number (from 0, as given) does not lie inside the outline, or
    /// lies in a hole taken before it.
    Outside(usize),
}

/// Appends the triangles of the polygon `outline` with the given `holes` (each a ring of
/// indices into `points`, in either winding) to `out`, wound as the outline is.
///
/// Each hole is joined to the outline by a bridge, two coincident edges from its
/// rightmost corner to a corner of the outline it sees (in the plane of the outline's
/// Newell normal; holes in order of their rightmost corners, from the right), and the one
/// ring that results is ear-clipped as [`triangulate`] does. Without holes this is
/// [`triangulate`]. A corner that is not finite or out of range fans the outline alone,
/// so that the mesh's own checks report it.
pub(crate) fn triangulate_with_holes(
    points: &[Point3<f64>],
    outline: &[u32],
    holes: &[Vec<u32>],
    out: &mut Vec<[u32; 3]>,
) -> Result<(), HoleRefusal> {
    if holes.is_empty() {
        return triangulate(points, outline, out).map_err(|SelfCrossing| HoleRefusal::Crossing);
    }
    let all: Vec<u32> = outline.iter().chain(holes.iter().flatten()).copied().collect();
    let p: Option<Vec<Point3<f64>>> = all.iter().map(|&i| points.get(i as usize).copied()).collect();
    let Some(p) = p.filter(|p| outline.len() >= 3 && p.iter().all(|v| v.iter().all(|x| x.is_finite()))) else {
        return triangulate(points, outline, out).map_err(|SelfCrossing| HoleRefusal::Crossing);
    };
    let n = outline.len();
    let Plane::Projected { q, tolerance } = plane(&p, n) else { return Err(HoleRefusal::Crossing) };
    let at = |ring: &[usize]| ring.iter().map(|&i| q[i]).collect::<Vec<_>>();
    let mut ring: Vec<usize> = (0..n).collect();
    if crosses(&at(&ring), tolerance) {
        return Err(HoleRefusal::Crossing);
    }
    // Each hole as positions in `all`, clockwise, and its rightmost corner.
    let mut start = n;
    let mut rings: Vec<(usize, Vec<usize>, usize)> = Vec::new();
    for (h, hole) in holes.iter().enumerate() {
        let mut r: Vec<usize> = (start..start + hole.len()).collect();
        start += hole.len();
        if r.len() < 3 {
            return Err(HoleRefusal::Crossing);
        }
        if signed_area(&at(&r)) > 0.0 {
            r.reverse();
        }
        let right = (0..r.len()).max_by(|&a, &b| q[r[a]].x.total_cmp(&q[r[b]].x)).unwrap_or(0);
        rings.push((h, r, right));
    }
    rings.sort_by(|a, b| q[b.1[b.2]].x.total_cmp(&q[a.1[a.2]].x));
    for (h, r, right) in rings {
        let m = q[r[right]];
        let current = at(&ring);
        if !inside(&current, m) {
            return Err(HoleRefusal::Outside(h));
        }
        let k = bridge(&current, m, tolerance).ok_or(HoleRefusal::Outside(h))?;
        let mut joined = Vec::with_capacity(ring.len() + r.len() + 2);
        joined.extend_from_slice(&ring[..=k]);
        joined.extend(r[right..].iter().chain(&r[..=right]));
        joined.extend_from_slice(&ring[k..]);
        ring = joined;
    }
    let joined = at(&ring);
    if crosses(&joined, tolerance) {
        return Err(HoleRefusal::Crossing);
    }
    ear_clip(&joined, tolerance, &mut |t| out.push(t.map(|i| all[ring[i]])))
        .map_err(|SelfCrossing| HoleRefusal::Crossing)
}

/// Twice the signed area of the ring `q` (positive counter-clockwise).
fn signed_area(q: &[Vector2<f64>]) -> f64 {
    (0..q.len()).map(|i| q[i].perp(&q[(i + 1) % q.len()])).sum()
}

/// Even–odd test of `x` against the ring `q` (a bridge's two edges cancel).
fn inside(q: &[Vector2<f64>], x: Vector2<f64>) -> bool {
    let n = q.len();
    let mut odd = false;
    for i in 0..n {
        let (a, b) = (q[i], q[(i + 1) % n]);
        if (a.y > x.y) != (b.y > x.y) && x.x < a.x + (x.y - a.y) * (b.x - a.x) / (b.y - a.y) {
            odd = !odd;
        }
    }
    odd
}

/// The corner of the counter-clockwise ring `q` that the point `m` inside it sees
/// first to its right (Eberly's construction): the nearer end of the first edge the ray
/// `m + t·x̂` meets, or the corner not convex within the triangle of `m`, that meeting
/// point and that end which lies nearest the ray in angle. Of corners at one place (an
/// earlier bridge's), the one whose interior angle holds the direction to `m`.
fn bridge(q: &[Vector2<f64>], m: Vector2<f64>, tolerance: f64) -> Option<usize> {
    let n = q.len();
    let mut hit: Option<(f64, usize)> = None;
    for i in 0..n {
        let (a, b) = (q[i], q[(i + 1) % n]);
        if (a.y > m.y) != (b.y > m.y) {
            let x = a.x + (m.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if x >= m.x && hit.is_none_or(|(best, _)| x < best) {
                hit = Some((x, i));
            }
        }
    }
    let (x, i) = hit?;
    let meet = Vector2::new(x, m.y);
    let (a, b) = (i, (i + 1) % n);
    let mut pick = if q[a].x > q[b].x { a } else { b };
    if q[pick] != meet {
        // A corner in the triangle m, meet, pick would block the view of `pick`.
        let (t0, t1, t2) = if turn(m, meet, q[pick]) >= 0.0 { (m, meet, q[pick]) } else { (m, q[pick], meet) };
        let mut best = (q[pick] - m).normalize().x;
        let mut best_distance = (q[pick] - m).norm();
        for j in 0..n {
            let convex = turn(q[(j + n - 1) % n], q[j], q[(j + 1) % n]) > tolerance;
            if j == pick || convex || q[j] == m || !in_triangle(q[j], t0, t1, t2) {
                continue;
            }
            let d = q[j] - m;
            let cos = d.normalize().x;
            if cos > best || (cos == best && d.norm() < best_distance) {
                (pick, best, best_distance) = (j, cos, d.norm());
            }
        }
    }
    // Of the corners at `pick`'s place, the one whose angle holds the direction to `m`.
    let at_pick: Vec<usize> = (0..n).filter(|&j| q[j] == q[pick]).collect();
    if at_pick.len() > 1 {
        let d = m - q[pick];
        if let Some(&j) = at_pick.iter().find(|&&j| in_wedge(q[(j + n - 1) % n], q[j], q[(j + 1) % n], d)) {
            pick = j;
        }
    }
    Some(pick)
}

/// Whether direction `d` from corner `p` of a counter-clockwise ring, between edges from
/// `a` and to `b`, points into the ring's interior.
fn in_wedge(a: Vector2<f64>, p: Vector2<f64>, b: Vector2<f64>, d: Vector2<f64>) -> bool {
    let (left_of_in, left_of_out) = ((p - a).perp(&d) > 0.0, (b - p).perp(&d) > 0.0);
    if turn(a, p, b) >= 0.0 { left_of_in && left_of_out } else { left_of_in || left_of_out }
}

/// The 2-D cross product of `b − a` and `c − b`: positive for a left turn at `b`.
fn turn(a: Vector2<f64>, b: Vector2<f64>, c: Vector2<f64>) -> f64 {
    let (e, f) = (b - a, c - b);
    e.x * f.y - e.y * f.x
}

/// Whether the counter-clockwise polygon `q` turns left by more than `tolerance` at
/// every corner and once round in all, so that it is convex and simple and the fan from
/// its first corner is what ear clipping would give, found in linear time.
fn strictly_convex(q: &[Vector2<f64>], tolerance: f64) -> bool {
    let n = q.len();
    let mut turning = 0.0;
    for i in 0..n {
        let (a, b, c) = (q[(i + n - 1) % n], q[i], q[(i + 1) % n]);
        let cross = turn(a, b, c);
        if cross <= tolerance {
            return false;
        }
        turning += cross.atan2((b - a).dot(&(c - b)));
    }
    // Once round is 2π, twice (a pentagram) 4π.
    (turning - std::f64::consts::TAU).abs() < 1.0
}

/// Whether two edges of the closed polygon `q` that share no corner cross properly,
/// each one's ends more than `tolerance` (a turn) on either side of the other. Edges
/// that only touch or overlap on a line do not count.
fn crosses(q: &[Vector2<f64>], tolerance: f64) -> bool {
    let n = q.len();
    let side = |a: Vector2<f64>, b: Vector2<f64>, c: Vector2<f64>| {
        let t = turn(a, b, c);
        if t > tolerance {
            1
        } else if t < -tolerance {
            -1
        } else {
            0
        }
    };
    (0..n).any(|i| {
        let (a, b) = (q[i], q[(i + 1) % n]);
        (i + 2..n).filter(|&j| (j + 1) % n != i).any(|j| {
            let (c, d) = (q[j], q[(j + 1) % n]);
            side(a, b, c) * side(a, b, d) < 0 && side(c, d, a) * side(c, d, b) < 0
        })
    })
}

/// Whether `x` lies in the counter-clockwise triangle `a b c` or on its boundary.
fn in_triangle(x: Vector2<f64>, a: Vector2<f64>, b: Vector2<f64>, c: Vector2<f64>) -> bool {
    turn(a, b, x) >= 0.0 && turn(b, c, x) >= 0.0 && turn(c, a, x) >= 0.0
}

/// Ear clipping of the counter-clockwise polygon `q`, handing each triangle (positions
/// in `q`) to `emit`. The search for an ear starts at the second corner and, after each
/// cut, goes on at the corner after the ear's tip, so a convex polygon gives the fan
/// from its first corner.
fn ear_clip(q: &[Vector2<f64>], tolerance: f64, emit: &mut impl FnMut([usize; 3])) -> Result<(), SelfCrossing> {
    let n = q.len();
    let mut prev: Vec<usize> = (0..n).map(|i| (i + n - 1) % n).collect();
    let mut next: Vec<usize> = (0..n).map(|i| (i + 1) % n).collect();
    let convex = |prev: &[usize], next: &[usize], i: usize| turn(q[prev[i]], q[i], q[next[i]]) > tolerance;
    let (mut left, mut i, mut tried) = (n, 1 % n, 0);
    while left > 3 {
        let (a, c) = (prev[i], next[i]);
        let ear = convex(&prev, &next, i) && {
            // Only a corner that is not convex can lie in an ear of a simple polygon;
            // a corner at the same place as one of the ear's is not in its way.
            let mut j = next[c];
            let mut clear = true;
            while j != a {
                let at_corner = q[j] == q[a] || q[j] == q[i] || q[j] == q[c];
                if !at_corner && !convex(&prev, &next, j) && in_triangle(q[j], q[a], q[i], q[c]) {
                    clear = false;
                    break;
                }
                j = next[j];
            }
            clear
        };
        if ear {
            emit([a, i, c]);
            next[a] = c;
            prev[c] = a;
            left -= 1;
            i = c;
            tried = 0;
        } else {
            tried += 1;
            if tried > left {
                return Err(SelfCrossing);
            }
            i = next[i];
        }
    }
    // The last triangle is no ear: where earlier ears were cut across a fin, or a
    // bridge, it is wound the other way.
    if turn(q[prev[i]], q[i], q[next[i]]) < -tolerance {
        return Err(SelfCrossing);
    }
    emit([prev[i], i, next[i]]);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(points: &[Point3<f64>], t: &[[u32; 3]]) -> Vector3<f64> {
        t.iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| points[i as usize]);
                (b - a).cross(&(c - a)) / 2.0
            })
            .sum()
    }

    fn planar(xy: &[[f64; 2]]) -> Vec<Point3<f64>> {
        xy.iter().map(|&[x, y]| Point3::new(x, y, 0.0)).collect()
    }

    fn run(points: &[Point3<f64>]) -> Result<Vec<[u32; 3]>, SelfCrossing> {
        let corners: Vec<u32> = (0..points.len() as u32).collect();
        let mut out = Vec::new();
        triangulate(points, &corners, &mut out).map(|()| out)
    }

    /// How many of the triangles (in the xy-plane, either winding) hold the point, by
    /// barycentric coordinates.
    fn covered(points: &[Point3<f64>], t: &[[u32; 3]], x: Vector2<f64>) -> usize {
        t.iter()
            .filter(|t| {
                let [a, b, c] = t.map(|i| points[i as usize].xy().coords);
                let m = nalgebra::Matrix2::from_columns(&[b - a, c - a]);
                m.try_inverse().is_some_and(|inv| {
                    let l = inv * (x - a);
                    l.x >= 0.0 && l.y >= 0.0 && l.x + l.y <= 1.0
                })
            })
            .count()
    }

    /// Even–odd point-in-polygon test, the reference.
    fn inside(points: &[Point3<f64>], x: Vector2<f64>) -> bool {
        let n = points.len();
        let mut odd = false;
        for i in 0..n {
            let (a, b) = (points[i].xy().coords, points[(i + 1) % n].xy().coords);
            if (a.y > x.y) != (b.y > x.y) && x.x < a.x + (x.y - a.y) * (b.x - a.x) / (b.y - a.y) {
                odd = !odd;
            }
        }
        odd
    }

    #[test]
    fn a_convex_polygon_is_the_fan_from_its_first_corner() {
        let hexagon: Vec<[f64; 2]> =
            (0..6).map(|k| f64::from(k) * std::f64::consts::FRAC_PI_3).map(|t| [t.cos(), t.sin()]).collect();
        let t = run(&planar(&hexagon)).unwrap();
        assert_eq!(t, vec![[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5]]);
        let t = run(&planar(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])).unwrap();
        assert_eq!(t, vec![[0, 1, 2], [0, 2, 3]]);
    }

    #[test]
    fn a_non_convex_polygon_keeps_to_its_outline() {
        // An arrow head starting at a barb: the fan from corner 0 covers the notch.
        let arrow = planar(&[[2.0, 1.0], [1.0, 0.0], [2.0, -1.0], [0.0, 0.0]]);
        let fan_covers = covered(&arrow, &[[0, 1, 2], [0, 2, 3]], Vector2::new(1.5, 0.0));
        assert_eq!(fan_covers, 2, "the reference: the fan covers a point outside, twice");
        let t = run(&arrow).unwrap();
        assert_eq!(t, vec![[1, 2, 3], [1, 3, 0]]);
        assert_eq!(covered(&arrow, &t, Vector2::new(1.5, 0.0)), 0);
        assert!((area(&arrow, &t) - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-12, "{:?}", area(&arrow, &t));
    }

    /// Straight is relative to the polygon's size: the square with a corner halfway along
    /// each side, each nudged out or in by 10⁻¹⁴ of the side, gives no flat triangle and
    /// no refusal at 10⁻⁴, 1 and 10⁴ m.
    #[test]
    fn straightness_is_relative_to_the_size() {
        for scale in [1e-4, 1.0, 1e4] {
            for nudge in [1e-14, -1e-14] {
                let mut xy = vec![[0.0, 0.0], [0.5, -nudge], [1.0, 0.0], [1.0 + nudge, 0.5]];
                xy.extend([[1.0, 1.0], [0.5, 1.0 + nudge], [0.0, 1.0], [-nudge, 0.5]]);
                let square = planar(&xy.iter().map(|&[x, y]| [x * scale, y * scale]).collect::<Vec<_>>());
                let t = run(&square).unwrap_or_else(|e| panic!("{e:?} at {scale}, {nudge}"));
                for tri in &t {
                    let a = area(&square, &[*tri]).z;
                    assert!(a > 1e-3 * scale * scale, "at {scale}, {nudge}: flat triangle {tri:?} of area {a}");
                }
            }
        }
    }

    /// A polygon touching itself at a corner, two triangles meeting at a point, is not
    /// taken for one that crosses itself, whichever of the two edges comes first.
    #[test]
    fn a_polygon_touching_itself_is_triangulated() {
        let touching = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [2.0, 0.0], [0.0, 4.0]];
        for start in 0..5 {
            let xy: Vec<[f64; 2]> = (0..5).map(|k| touching[(start + k) % 5]).collect();
            let polygon = planar(&xy);
            let t = run(&polygon).unwrap_or_else(|e| panic!("{e:?} from corner {start}"));
            assert!((area(&polygon, &t).z - 8.0).abs() < 1e-12, "from corner {start}");
            for x in [Vector2::new(3.5, 1.0), Vector2::new(0.5, 1.0), Vector2::new(2.0, 3.0)] {
                assert_eq!(covered(&polygon, &t, x), usize::from(x.y < 2.0), "{x:?} from corner {start}");
            }
        }
    }

    /// Edges that cross are found wherever they lie in the ring, here between edges 2
    /// and 4 of a hexagon (and at every rotation of its corners).
    #[test]
    fn every_pair_of_edges_is_checked() {
        let hexagon = [[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [1.0, 3.0], [3.0, 3.0], [0.0, 2.0]];
        for start in 0..6 {
            let xy: Vec<[f64; 2]> = (0..6).map(|k| hexagon[(start + k) % 6]).collect();
            assert_eq!(run(&planar(&xy)), Err(SelfCrossing), "from corner {start}");
        }
    }

    /// A curl, whose edges cross once where it loops over itself, ear-clips into
    /// triangles all wound as the outline, covering the loop twice; only the check of its
    /// edges finds it. Refused at every rotation of its corners, and mirrored.
    #[test]
    fn a_curl_is_refused() {
        let curl = [[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [1.0, 3.0], [1.0, 1.0], [3.0, 1.0], [3.0, 4.0], [0.0, 4.0]];
        let q: Vec<Vector2<f64>> = curl.iter().map(|&[x, y]| Vector2::new(x, y)).collect();
        let mut clipped = Vec::new();
        ear_clip(&q, 1e-12, &mut |t| clipped.push(t)).unwrap();
        assert!(
            clipped.iter().all(|t| turn(q[t[0]], q[t[1]], q[t[2]]) > 0.0),
            "the reference: clipping alone accepts it"
        );
        for mirror in [1.0, -1.0] {
            for start in 0..8 {
                let xy: Vec<[f64; 2]> = (0..8).map(|k| curl[(start + k) % 8]).map(|[x, y]| [mirror * x, y]).collect();
                assert_eq!(run(&planar(&xy)), Err(SelfCrossing), "from corner {start}, mirror {mirror}");
                let q: Vec<Vector2<f64>> = xy.iter().map(|&[x, y]| Vector2::new(x, y)).collect();
                assert!(crosses(&q, 1e-12), "from corner {start}, mirror {mirror}");
            }
        }
    }

    /// A square with a fin (a spike out and back along one line) is refused: its ears
    /// are cut across the fin, and the last triangle left is wound the other way.
    #[test]
    fn a_fin_is_refused() {
        let fin = planar(&[[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0], [0.0, 2.0], [-2.0, 2.0], [0.0, 2.0]]);
        assert_eq!(run(&fin), Err(SelfCrossing));
        let fin = planar(&[[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [6.0, 2.0], [4.0, 2.0], [4.0, 4.0], [0.0, 4.0]]);
        assert_eq!(run(&fin), Err(SelfCrossing));
        // A slit (a fin into the square) is a square, covered by triangles all wound as it.
        for slit in [
            [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0], [0.0, 2.0], [2.0, 2.0], [0.0, 2.0]],
            [[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [2.0, 2.0], [4.0, 2.0], [4.0, 4.0], [0.0, 4.0]],
            [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [2.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]],
        ] {
            let slit = planar(&slit);
            let t = run(&slit).unwrap();
            assert!((area(&slit, &t).z - 16.0).abs() < 1e-12);
            assert!(t.iter().all(|tri| area(&slit, &[*tri]).z > 0.0), "{t:?}");
        }
    }

    #[test]
    fn straight_corners_give_no_flat_triangles() {
        // A square with a corner halfway along each side.
        let square =
            planar(&[[0.0, 0.0], [0.5, 0.0], [1.0, 0.0], [1.0, 0.5], [1.0, 1.0], [0.5, 1.0], [0.0, 1.0], [0.0, 0.5]]);
        let t = run(&square).unwrap();
        assert_eq!(t.len(), 6);
        for tri in &t {
            let a = area(&square, &[*tri]).z;
            assert!(a > 1e-3, "flat or flipped triangle {tri:?}: area {a}");
        }
        assert!((area(&square, &t).z - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_clockwise_polygon_stays_clockwise() {
        let notch = planar(&[[0.0, 0.0], [0.0, 2.0], [1.0, 1.0], [2.0, 2.0], [2.0, 0.0]]);
        let t = run(&notch).unwrap();
        for tri in &t {
            assert!(area(&notch, &[*tri]).z < 0.0, "{tri:?}");
        }
        assert!((area(&notch, &t).z + 3.0).abs() < 1e-12);
        assert_eq!(covered(&notch, &t, Vector2::new(1.0, 1.5)), 0);
    }

    #[test]
    fn a_tilted_polygon_is_clipped_in_its_own_plane() {
        let rotation = nalgebra::Rotation3::from_euler_angles(0.3, -1.1, 2.0);
        let arrow: Vec<Point3<f64>> = planar(&[[2.0, 1.0], [1.0, 0.0], [2.0, -1.0], [0.0, 0.0]])
            .iter()
            .map(|x| rotation * x + Vector3::new(5.0, -3.0, 1.0))
            .collect();
        let t = run(&arrow).unwrap();
        assert_eq!(t, vec![[1, 2, 3], [1, 3, 0]]);
        let normal = area(&arrow, &t);
        assert!((normal - rotation * Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-12);
    }

    #[test]
    fn a_crossing_polygon_is_refused() {
        // A bow tie: no area, but not on a line either.
        let bow_tie = planar(&[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]);
        assert_eq!(run(&bow_tie), Err(SelfCrossing));
        // A lopsided bow tie has area.
        let lopsided = planar(&[[0.0, 0.0], [2.0, 1.0], [2.0, 0.0], [0.0, 2.0]]);
        assert_eq!(run(&lopsided), Err(SelfCrossing));
        // A pentagram: every corner is convex and every corner's triangle is empty.
        let star: Vec<[f64; 2]> =
            (0..5).map(|k| f64::from(2 * k) * std::f64::consts::TAU / 5.0).map(|t| [t.cos(), t.sin()]).collect();
        assert_eq!(run(&planar(&star)), Err(SelfCrossing));
    }

    #[test]
    fn bad_corners_fall_back_to_the_fan() {
        let mut square = planar(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
        let mut out = Vec::new();
        triangulate(&square, &[0, 1, 2, 7], &mut out).unwrap();
        assert_eq!(out, vec![[0, 1, 2], [0, 2, 7]]);
        square[1].x = f64::NAN;
        assert_eq!(run(&square).unwrap(), vec![[0, 1, 2], [0, 2, 3]]);
        let line = planar(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]]);
        assert_eq!(run(&line).unwrap(), vec![[0, 1, 2], [0, 2, 3]]);
        let huge = planar(&[[0.0, 0.0], [1e200, 0.0], [0.5e200, 0.1e200], [0.0, 1e200]]);
        assert_eq!(run(&huge).unwrap(), vec![[0, 1, 2], [0, 2, 3]]);
    }

    /// `n` random angles in [0, 2π), in increasing order.
    fn sorted_angles(rng: &mut impl rand::Rng, n: usize) -> Vec<f64> {
        use rand::RngExt;
        let mut angles: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..std::f64::consts::TAU)).collect();
        angles.sort_by(f64::total_cmp);
        angles
    }

    type Triangulated = Result<Vec<[u32; 3]>, HoleRefusal>;

    fn run_holes(outline: &[[f64; 2]], holes: &[Vec<[f64; 2]>]) -> (Vec<Point3<f64>>, Triangulated) {
        let mut points = planar(outline);
        let corners: Vec<u32> = (0..outline.len() as u32).collect();
        let mut rings = Vec::new();
        for h in holes {
            let first = points.len() as u32;
            points.extend(planar(h));
            rings.push((first..points.len() as u32).collect::<Vec<u32>>());
        }
        let mut out = Vec::new();
        let result = triangulate_with_holes(&points, &corners, &rings, &mut out).map(|()| out);
        (points, result)
    }

    fn square(x: f64, y: f64, side: f64) -> Vec<[f64; 2]> {
        vec![[x, y], [x + side, y], [x + side, y + side], [x, y + side]]
    }

    /// Checks a triangulation of an outline with holes against the even–odd reference:
    /// the right number of triangles, all wound as the outline, the area of the outline
    /// less the holes', and random points covered once inside and never in a hole.
    fn check_holes(outline: &[[f64; 2]], holes: &[Vec<[f64; 2]>], rng: &mut impl rand::Rng) {
        use rand::RngExt;
        let (points, t) = run_holes(outline, holes);
        let t = t.unwrap_or_else(|e| panic!("{e:?} for {outline:?} with {holes:?}"));
        let corners = outline.len() + holes.iter().map(Vec::len).sum::<usize>();
        assert_eq!(t.len(), corners + 2 * holes.len() - 2);
        let shoelace = |r: &[[f64; 2]]| {
            (0..r.len()).map(|i| r[i][0] * r[(i + 1) % r.len()][1] - r[(i + 1) % r.len()][0] * r[i][1]).sum::<f64>()
                / 2.0
        };
        let expected = shoelace(outline).abs() - holes.iter().map(|h| shoelace(h).abs()).sum::<f64>();
        assert!((area(&points, &t).z - expected).abs() < 1e-9, "{} against {expected}", area(&points, &t).z);
        for tri in &t {
            assert!(area(&points, &[*tri]).z > 0.0, "{tri:?}");
        }
        let (lo, hi) = outline.iter().fold(([f64::MAX; 2], [f64::MIN; 2]), |(lo, hi), p| {
            ([lo[0].min(p[0]), lo[1].min(p[1])], [hi[0].max(p[0]), hi[1].max(p[1])])
        });
        for _ in 0..400 {
            let x = Vector2::new(rng.random_range(lo[0]..hi[0]), rng.random_range(lo[1]..hi[1]));
            let within = inside(&planar(outline), x) && !holes.iter().any(|h| inside(&planar(h), x));
            assert_eq!(covered(&points, &t, x), usize::from(within), "{x:?}");
        }
    }

    #[test]
    fn holes_are_bridged_and_left_uncovered() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        // A square hole in a square, given counter-clockwise like the outline.
        check_holes(&square(0.0, 0.0, 4.0), &[square(1.0, 1.0, 2.0)], &mut rng);
        // Two holes side by side, one clockwise, and three in a row at one height (the
        // outline's plane is seen in its own x and y), whose bridges meet an earlier
        // hole's corners.
        let mut cw = square(5.0, 1.0, 2.0);
        cw.reverse();
        check_holes(&square(0.0, 0.0, 8.0), &[square(1.0, 1.0, 2.0), cw], &mut rng);
        check_holes(
            &square(0.0, 0.0, 10.0),
            &[square(1.0, 4.0, 2.0), square(4.0, 4.0, 2.0), square(7.0, 4.0, 2.0)],
            &mut rng,
        );
        // A notched outline whose reflex corner hides the end of the edge the ray meets.
        let notched = [[0.0, 0.0], [6.0, 0.0], [6.0, 6.0], [3.0, 6.0], [2.5, 2.8], [2.0, 6.0], [0.0, 6.0]];
        check_holes(&notched, &[vec![[0.5, 2.0], [1.5, 2.5], [0.5, 3.0]]], &mut rng);
        // The same at the end of a long bar (positions are taken from the first corner),
        // far from the origin, and turned.
        let bar = [[-100.0, 0.0], [6.0, 0.0], [6.0, 6.0], [3.0, 6.0], [2.5, 2.8], [2.0, 6.0], [-100.0, 6.0]];
        check_holes(&bar, &[vec![[0.5, 2.0], [1.5, 2.5], [0.5, 3.0]]], &mut rng);
        for (shift, turned) in [([100.0, -40.0], false), ([0.0, 0.0], true), ([-30.0, 70.0], true)] {
            let place = |r: &[[f64; 2]]| -> Vec<[f64; 2]> {
                r.iter()
                    .map(|&[x, y]| if turned { [-y + shift[0], x + shift[1]] } else { [x + shift[0], y + shift[1]] })
                    .collect()
            };
            check_holes(&place(&notched), &[place(&[[0.5, 2.0], [1.5, 2.5], [0.5, 3.0]])], &mut rng);
        }
        // Two holes bridged to one corner of the outline: the second bridge must leave
        // from the copy of that corner on its own side of the first.
        let arrows = [vec![[6.0, 4.0], [8.0, 5.0], [6.0, 6.0]], vec![[6.0, 7.5], [8.0, 8.0], [6.0, 8.5]]];
        check_holes(&square(0.0, 0.0, 10.0), &arrows, &mut rng);
        let arrows = [arrows[1].clone(), arrows[0].clone()];
        check_holes(&square(0.0, 0.0, 10.0), &arrows, &mut rng);
        // Random star-shaped holes in a star-shaped outline, on a grid so that they keep apart.
        for _ in 0..40 {
            let star = |rng: &mut rand_chacha::ChaCha8Rng, c: [f64; 2], r: f64, n: std::ops::Range<u32>| {
                let n = rng.random_range(n);
                (0..n)
                    .map(|k| {
                        let t = (f64::from(k) + rng.random_range(0.0..0.8)) * std::f64::consts::TAU / f64::from(n);
                        let r = r * rng.random_range(0.5..1.0);
                        [c[0] + r * t.cos(), c[1] + r * t.sin()]
                    })
                    .collect::<Vec<_>>()
            };
            // At least 8 corners at 5 to 10 from the centre: the holes, within 1.75 of it,
            // lie inside.
            let outline = star(&mut rng, [0.0, 0.0], 10.0, 8..16);
            let cells: Vec<[f64; 2]> = [[-1.0, -1.0], [1.0, -1.0], [-1.0, 1.0], [1.0, 1.0], [0.0, 0.0]]
                .iter()
                .map(|&[x, y]| [1.2 * x, 1.2 * y])
                .filter(|_| rng.random_range(0.0..1.0) < 0.7)
                .collect();
            let holes: Vec<Vec<[f64; 2]>> = cells.iter().map(|&c| star(&mut rng, c, 0.55, 3..12)).collect();
            check_holes(&outline, &holes, &mut rng);
        }
    }

    /// Random holes in random spiky outlines (star-shaped, radii 3 to 10 round the
    /// centre), each hole kept off the outline and the other holes by a margin: every
    /// bridge must find a corner it sees, which spikes hide from most.
    #[test]
    fn holes_in_spiky_outlines() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        let mut holes_tested = 0;
        for _ in 0..150 {
            let n = rng.random_range(8..40);
            let angles = sorted_angles(&mut rng, n);
            let outline: Vec<[f64; 2]> = angles
                .iter()
                .map(|&t| {
                    let r = rng.random_range(3.0..10.0);
                    [r * t.cos(), r * t.sin()]
                })
                .collect();
            let ring = planar(&outline);
            // A disk of radius 0.8 about c lies inside when its rim and centre do and no
            // corner of the outline is within it.
            let clear = |c: Vector2<f64>| {
                (0..32).all(|k| {
                    let t = f64::from(k) * std::f64::consts::TAU / 32.0;
                    inside(&ring, c + 0.8 * Vector2::new(t.cos(), t.sin()))
                }) && inside(&ring, c)
                    && outline.iter().all(|p| (Vector2::new(p[0], p[1]) - c).norm() > 0.9)
            };
            let mut centres: Vec<Vector2<f64>> = Vec::new();
            for _ in 0..40 {
                let c = Vector2::new(rng.random_range(-9.0..9.0), rng.random_range(-9.0..9.0));
                if centres.len() < 4 && clear(c) && centres.iter().all(|d| (c - d).norm() > 1.7) {
                    centres.push(c);
                }
            }
            let holes: Vec<Vec<[f64; 2]>> = centres
                .iter()
                .map(|c| {
                    let k = rng.random_range(3..9);
                    (0..k)
                        .map(|i| {
                            let t = (f64::from(i) + rng.random_range(0.0..0.7)) * std::f64::consts::TAU / f64::from(k);
                            let r = rng.random_range(0.3..0.75);
                            [c.x + r * t.cos(), c.y + r * t.sin()]
                        })
                        .collect()
                })
                .collect();
            holes_tested += holes.len();
            if !holes.is_empty() {
                check_holes(&outline, &holes, &mut rng);
            }
        }
        assert!(holes_tested > 150, "only {holes_tested} holes");
    }

    /// Holes at any size: the square plate with a square hole, at 10⁻⁴ and 10⁴ m; and a
    /// corner that is not finite leaves the outline's fan for the mesh's own check to
    /// report, as without holes.
    #[test]
    fn holes_at_any_size_and_bad_corners() {
        use rand::SeedableRng;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        for scale in [1e-4, 1e4] {
            let at = |r: Vec<[f64; 2]>| r.iter().map(|&[x, y]| [x * scale, y * scale]).collect::<Vec<_>>();
            check_holes(&at(square(0.0, 0.0, 4.0)), &[at(square(1.0, 1.0, 2.0))], &mut rng);
        }
        let mut points = planar(&square(0.0, 0.0, 4.0));
        points.extend(planar(&square(1.0, 1.0, 2.0)));
        points[5].y = f64::NAN;
        let mut out = Vec::new();
        triangulate_with_holes(&points, &[0, 1, 2, 3], &[vec![4, 5, 6, 7]], &mut out).unwrap();
        assert_eq!(out, vec![[0, 1, 2], [0, 2, 3]]);
        out.clear();
        triangulate_with_holes(&points, &[0, 1], &[vec![4, 6, 7]], &mut out).unwrap();
        assert!(out.is_empty());
    }

    #[test]
    fn holes_outside_or_crossing_are_refused() {
        let outline = square(0.0, 0.0, 4.0);
        assert_eq!(run_holes(&outline, &[square(5.0, 1.0, 1.0)]).1, Err(HoleRefusal::Outside(0)));
        assert_eq!(run_holes(&outline, &[square(-2.0, 1.0, 1.0)]).1, Err(HoleRefusal::Outside(0)));
        // Holes poking out, and holes that overlap. Which of the two refusals comes first
        // depends on the corner that is rightmost in the plane's own frame.
        let refused = |holes: &[Vec<[f64; 2]>]| {
            let r = run_holes(&outline, holes).1;
            let named = matches!(r, Err(HoleRefusal::Outside(h)) if h < holes.len());
            assert!(named || r == Err(HoleRefusal::Crossing), "{holes:?}: {r:?}");
        };
        refused(&[square(3.0, 1.0, 2.0)]);
        refused(&[square(-1.0, 1.0, 2.0)]);
        refused(&[square(1.0, -1.0, 2.0)]);
        refused(&[square(1.0, 3.0, 2.0)]);
        refused(&[square(0.5, 0.5, 2.0), square(1.5, 1.5, 2.0)]);
        refused(&[square(0.5, 0.5, 2.0), vec![[1.5, 1.0], [3.0, 1.5], [1.5, 2.0]]]);
        // A hole in a hole: the outer one is taken first, whichever way is right.
        let nested = [square(0.5, 0.5, 3.0), square(1.0, 1.0, 1.0)];
        assert_eq!(run_holes(&outline, &nested).1, Err(HoleRefusal::Outside(1)));
        let flat = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]];
        assert_eq!(run_holes(&flat, &[square(0.5, 0.0, 0.1)]).1, Err(HoleRefusal::Crossing));
        assert_eq!(run_holes(&outline, &[vec![[1.0, 1.0], [2.0, 2.0]]]).1, Err(HoleRefusal::Crossing));
        // No holes is the plain triangulation.
        let (_, t) = run_holes(&outline, &[]);
        assert_eq!(t.unwrap(), vec![[0, 1, 2], [0, 2, 3]]);
    }

    /// The linear-time fan of a strictly convex polygon is what ear clipping gives it;
    /// a polygon with one straight corner, or winding twice, is not taken for one.
    #[test]
    fn the_convex_shortcut_is_the_ear_clipping() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(8);
        for _ in 0..100 {
            let n = rng.random_range(4..60);
            let angles = sorted_angles(&mut rng, n);
            let q: Vec<Vector2<f64>> = angles.iter().map(|&t| Vector2::new(t.cos(), t.sin())).collect();
            assert!(strictly_convex(&q, 1e-12));
            let mut clipped = Vec::new();
            ear_clip(&q, 1e-12, &mut |t| clipped.push(t.map(|i| i as u32))).unwrap();
            let polygon: Vec<Point3<f64>> = q.iter().map(|v| Point3::new(v.x, v.y, 0.0)).collect();
            assert_eq!(run(&polygon).unwrap(), clipped);
            let mut straight = q.clone();
            straight.insert(1, (q[0] + q[1]) / 2.0);
            assert!(!strictly_convex(&straight, 1e-12));
            let twice: Vec<Vector2<f64>> = q.iter().chain(&q).copied().collect();
            assert!(!strictly_convex(&twice, 1e-12));
        }
    }

    #[test]
    fn random_star_shaped_polygons_are_covered_exactly() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let mut polygons = 0;
        for _ in 0..200 {
            let n = rng.random_range(4..40);
            let angles = sorted_angles(&mut rng, n);
            let widest = (1..n)
                .map(|i| angles[i] - angles[i - 1])
                .fold(angles[0] + std::f64::consts::TAU - angles[n - 1], f64::max);
            if widest > 3.0 {
                continue;
            }
            let xy: Vec<[f64; 2]> = angles
                .iter()
                .map(|&t| {
                    let r = rng.random_range(0.2..1.0);
                    [r * t.cos(), r * t.sin()]
                })
                .collect();
            let polygon = planar(&xy);
            polygons += 1;
            let t = run(&polygon).unwrap();
            assert_eq!(t.len(), n - 2);
            let shoelace: f64 =
                (0..n).map(|i| xy[i][0] * xy[(i + 1) % n][1] - xy[(i + 1) % n][0] * xy[i][1]).sum::<f64>() / 2.0;
            assert!((area(&polygon, &t).z - shoelace).abs() < 1e-12 * n as f64);
            for tri in &t {
                assert!(area(&polygon, &[*tri]).z > 0.0);
            }
            for _ in 0..50 {
                let x = Vector2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
                let expected = usize::from(inside(&polygon, x));
                let got = covered(&polygon, &t, x);
                assert_eq!(got, expected, "{x:?} in {xy:?}");
            }
        }
        assert!(polygons > 150, "only {polygons} polygons tested");
    }
}

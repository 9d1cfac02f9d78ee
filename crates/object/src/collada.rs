//! A small COLLADA (`.dae`) reader: the triangles of every `<mesh>`, placed by the
//! visual scene's node transforms and scaled by `<unit meter>`.
//!
//! It reads what URDF hand meshes use: `<float_array>` positions referenced through
//! `<vertices>`, and `<triangles>`, `<polylist>` (sized by `<vcount>`) or `<polygons>`
//! (one polygon per `<p>`, or per `<ph>` with its holes in `<h>`) index lists with any
//! number of interleaved inputs. Node
//! `<matrix>`, `<translate>`, `<rotate>` and `<scale>` are applied. `<up_axis>` is not: URDF tools take COLLADA coordinates as
//! written in the link frame (the hand meshes in `../shared/data` are `Y_UP`-tagged
//! MeshLab exports whose coordinates are already in the link frame).

use crate::polygon::HoleRefusal;
use crate::{Error, Mesh};
use nalgebra::{Matrix4, Point3, Vector3};
use quick_xml::events::Event;
use std::collections::HashMap;

/// How a primitive's `<p>` splits into polygons.
#[derive(Default, Clone, Copy, PartialEq)]
enum Kind {
    /// Three corners each.
    #[default]
    Triangles,
    /// As many corners as `<vcount>` says, polygon by polygon.
    Polylist,
    /// One polygon per `<p>`.
    Polygons,
}

impl Kind {
    fn element(self) -> &'static str {
        match self {
            Kind::Triangles => "triangles",
            Kind::Polylist => "polylist",
            Kind::Polygons => "polygons",
        }
    }
}

#[derive(Default)]
struct Primitive {
    kind: Kind,
    stride: usize,
    vertex_offset: usize,
    vertices_ref: String,
    vcount: Vec<usize>,
    p: Vec<usize>,
    /// The length of `p` at the end of each `<p>` element.
    p_ends: Vec<usize>,
    /// The holes (`<h>` in a `<ph>`) of `<polygons>`: the polygon's number and the
    /// hole's index list, interleaved as `p` is.
    holes: Vec<(usize, Vec<usize>)>,
    /// Within a `<ph>`: the number its polygon gets.
    ph_polygon: Option<usize>,
}

#[derive(Default)]
struct Geometry {
    primitives: Vec<Primitive>,
}

fn parse_numbers<T: std::str::FromStr>(text: &str, what: &str) -> Result<Vec<T>, String> {
    text.split_ascii_whitespace().map(|s| s.parse::<T>().map_err(|_| format!("bad number {s:?} in <{what}>"))).collect()
}

fn strip_hash(s: &str) -> String {
    s.strip_prefix('#').unwrap_or(s).to_string()
}

/// Parses COLLADA text into one mesh (in the file's units times `<unit meter>`).
pub fn from_dae_str(text: &str) -> Result<Mesh, Error> {
    let mesh = read_dae(text)?;
    mesh.check_size()?;
    Ok(mesh)
}

/// [`from_dae_str`] before the scale of [`crate::LoadOptions`], its size not checked.
pub(crate) fn read_dae(text: &str) -> Result<Mesh, Error> {
    let (points, triangles) = parse(text).map_err(|message| Error::Parse { path: String::new(), message })?;
    Mesh::read(points, triangles)
}

fn attribute(e: &quick_xml::events::BytesStart<'_>, name: &str) -> Option<String> {
    e.try_get_attribute(name).ok().flatten().and_then(|a| a.unescape_value().ok()).map(|v| v.into_owned())
}

/// A mesh's vertices (in m) and triangles, not yet checked.
type Soup = (Vec<Point3<f64>>, Vec<[u32; 3]>);

fn parse(text: &str) -> Result<Soup, String> {
    let mut reader = quick_xml::Reader::from_str(text);
    let mut arrays: HashMap<String, Vec<f64>> = HashMap::new();
    let mut vertices_source: HashMap<String, String> = HashMap::new();
    let mut geometries: HashMap<String, Geometry> = HashMap::new();
    let mut instances: Vec<(String, Matrix4<f64>)> = Vec::new();
    let mut unit = 1.0;

    let mut geometry: Option<String> = None;
    let mut vertices_id: Option<String> = None;
    let mut primitive: Option<Primitive> = None;
    let mut array_id: Option<String> = None;
    let mut node_stack: Vec<Matrix4<f64>> = Vec::new();
    let mut text_target: Option<String> = None;

    loop {
        let event = reader.read_event().map_err(|e| format!("XML error at byte {}: {e}", reader.buffer_position()))?;
        match event {
            Event::Start(ref e) | Event::Empty(ref e) => {
                let empty = matches!(event, Event::Empty(_));
                let name = String::from_utf8_lossy(e.local_name().as_ref()).into_owned();
                match name.as_str() {
                    "unit" => {
                        if let Some(m) = attribute(e, "meter") {
                            unit = m.parse::<f64>().map_err(|_| format!("bad <unit meter={m:?}>"))?;
                            if !(unit.is_finite() && unit > 0.0) {
                                return Err(format!("<unit meter> must be positive, got {unit}"));
                            }
                        }
                    }
                    "geometry" => {
                        let id = attribute(e, "id").unwrap_or_default();
                        geometries.entry(id.clone()).or_default();
                        geometry = Some(id);
                    }
                    "float_array" => {
                        array_id = attribute(e, "id");
                        text_target = Some("float_array".into());
                    }
                    "vertices" => vertices_id = attribute(e, "id"),
                    "input" => {
                        let semantic = attribute(e, "semantic").unwrap_or_default();
                        let source = strip_hash(&attribute(e, "source").unwrap_or_default());
                        if let Some(p) = primitive.as_mut() {
                            let offset: usize = attribute(e, "offset").and_then(|o| o.parse().ok()).unwrap_or(0);
                            p.stride = p.stride.max(offset + 1);
                            if semantic == "VERTEX" {
                                p.vertex_offset = offset;
                                p.vertices_ref = source;
                            }
                        } else if let (Some(v), "POSITION") = (&vertices_id, semantic.as_str()) {
                            vertices_source.insert(v.clone(), source);
                        }
                    }
                    "triangles" | "polylist" | "polygons" => {
                        let kind = match name.as_str() {
                            "triangles" => Kind::Triangles,
                            "polylist" => Kind::Polylist,
                            _ => Kind::Polygons,
                        };
                        primitive = Some(Primitive { kind, ..Default::default() });
                    }
                    "vcount" | "p" if primitive.is_some() => text_target = Some(name.clone()),
                    "ph" => {
                        if let Some(p) = primitive.as_mut() {
                            p.ph_polygon = Some(p.p_ends.len());
                        }
                    }
                    "h" if primitive.is_some() => {
                        let Some(p) = primitive.as_mut() else { continue };
                        let Some(polygon) = p.ph_polygon else { return Err("an <h> outside a <ph>".into()) };
                        if p.p_ends.len() != polygon + 1 {
                            return Err(format!("an <h> before the <p> of its <ph> (polygon {polygon})"));
                        }
                        p.holes.push((polygon, Vec::new()));
                        text_target = Some(name.clone());
                    }
                    "node" if !empty => node_stack.push(node_stack.last().copied().unwrap_or_else(Matrix4::identity)),
                    "matrix" | "translate" | "rotate" | "scale" if !node_stack.is_empty() => {
                        text_target = Some(name.clone());
                    }
                    "instance_geometry" => {
                        let url = strip_hash(&attribute(e, "url").unwrap_or_default());
                        instances.push((url, node_stack.last().copied().unwrap_or_else(Matrix4::identity)));
                    }
                    _ => {}
                }
            }
            Event::Text(t) => {
                let Some(target) = text_target.as_deref() else { continue };
                let s = t.decode().map_err(|e| e.to_string())?;
                match target {
                    "float_array" => {
                        if let Some(id) = &array_id {
                            arrays.entry(id.clone()).or_default().extend(parse_numbers::<f64>(&s, "float_array")?);
                        }
                    }
                    "p" => {
                        if let Some(p) = primitive.as_mut() {
                            p.p.extend(parse_numbers::<usize>(&s, "p")?);
                        }
                    }
                    "vcount" => {
                        if let Some(p) = primitive.as_mut() {
                            p.vcount.extend(parse_numbers::<usize>(&s, "vcount")?);
                        }
                    }
                    "h" => {
                        if let Some((_, hole)) = primitive.as_mut().and_then(|p| p.holes.last_mut()) {
                            hole.extend(parse_numbers::<usize>(&s, "h")?);
                        }
                    }
                    kind @ ("matrix" | "translate" | "rotate" | "scale") => {
                        let v = parse_numbers::<f64>(&s, kind)?;
                        let m = transform(kind, &v)?;
                        if let Some(top) = node_stack.last_mut() {
                            *top *= m;
                        }
                    }
                    _ => {}
                }
            }
            Event::End(e) => {
                let name = String::from_utf8_lossy(e.local_name().as_ref()).into_owned();
                match name.as_str() {
                    "float_array" | "vcount" | "h" | "matrix" | "translate" | "rotate" | "scale" => text_target = None,
                    "p" => {
                        text_target = None;
                        if let Some(p) = primitive.as_mut() {
                            p.p_ends.push(p.p.len());
                        }
                    }
                    "vertices" => vertices_id = None,
                    "ph" => {
                        if let Some(p) = primitive.as_mut() {
                            p.ph_polygon = None;
                        }
                    }
                    "triangles" | "polylist" | "polygons" => {
                        if let (Some(p), Some(g)) = (primitive.take(), &geometry) {
                            geometries.entry(g.clone()).or_default().primitives.push(p);
                        }
                    }
                    "geometry" => geometry = None,
                    "node" => {
                        node_stack.pop();
                    }
                    _ => {}
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if instances.is_empty() {
        instances = geometries.keys().map(|g| (g.clone(), Matrix4::identity())).collect();
        instances.sort_by(|a, b| a.0.cmp(&b.0));
    }
    let mut points = Vec::new();
    let mut triangles = Vec::new();
    for (url, m) in &instances {
        let Some(g) = geometries.get(url) else { return Err(format!("<instance_geometry url=\"#{url}\"> not found")) };
        for p in &g.primitives {
            let source = vertices_source.get(&p.vertices_ref).unwrap_or(&p.vertices_ref);
            let Some(positions) = arrays.get(source).or_else(|| arrays.get(&format!("{source}-array"))) else {
                return Err(format!("position source {source:?} not found"));
            };
            let base = points.len();
            let n_positions = positions.len() / 3;
            for c in positions.chunks_exact(3) {
                let q = m * nalgebra::Vector4::new(c[0], c[1], c[2], 1.0);
                points.push(Point3::from(Vector3::new(q.x, q.y, q.z) * unit));
            }
            let stride = p.stride.max(1);
            let corners: Vec<usize> = p.p.chunks_exact(stride).map(|c| c[p.vertex_offset]).collect();
            if let Some(&bad) = corners.iter().find(|&&i| i >= n_positions) {
                return Err(format!("vertex index {bad} out of range for {n_positions} positions"));
            }
            let counts: Vec<usize> = match p.kind {
                Kind::Polygons => std::iter::once(0)
                    .chain(p.p_ends.iter().copied())
                    .zip(&p.p_ends)
                    .map(|(a, &b)| (b - a) / stride)
                    .collect(),
                Kind::Polylist if !p.vcount.is_empty() => p.vcount.clone(),
                _ => vec![3; corners.len() / 3],
            };
            let mut at = 0;
            for (face, n) in counts.into_iter().enumerate() {
                if at + n > corners.len() {
                    return Err(format!("<vcount> asks for {} corners, <p> has {}", at + n, corners.len()));
                }
                let polygon: Vec<u32> = corners[at..at + n].iter().map(|&i| (base + i) as u32).collect();
                let mut holes = Vec::new();
                for (_, h) in p.holes.iter().filter(|(f, _)| *f == face) {
                    let hole: Vec<usize> = h.chunks_exact(stride).map(|c| c[p.vertex_offset]).collect();
                    if let Some(&bad) = hole.iter().find(|&&i| i >= n_positions) {
                        return Err(format!("vertex index {bad} in a hole out of range for {n_positions} positions"));
                    }
                    holes.push(hole.iter().map(|&i| (base + i) as u32).collect::<Vec<u32>>());
                }
                let element = p.kind.element();
                crate::polygon::triangulate_with_holes(&points, &polygon, &holes, &mut triangles).map_err(
                    |e| match e {
                        HoleRefusal::Crossing if holes.is_empty() => {
                            format!("polygon {face} of a <{element}> ({n} corners) crosses itself")
                        }
                        HoleRefusal::Crossing => format!(
                            "polygon {face} of a <{element}> ({n} corners, {} holes) crosses itself or its holes",
                            holes.len()
                        ),
                        HoleRefusal::Outside(h) => {
                            format!("hole {h} of polygon {face} of a <{element}> is not inside its outline")
                        }
                    },
                )?;
                at += n;
            }
        }
    }
    Ok((points, triangles))
}

fn transform(kind: &str, v: &[f64]) -> Result<Matrix4<f64>, String> {
    let need = match kind {
        "matrix" => 16,
        "rotate" => 4,
        _ => 3,
    };
    if v.len() != need {
        return Err(format!("<{kind}> needs {need} numbers, got {}", v.len()));
    }
    Ok(match kind {
        "matrix" => Matrix4::from_row_slice(v),
        "translate" => Matrix4::new_translation(&Vector3::new(v[0], v[1], v[2])),
        "scale" => Matrix4::new_nonuniform_scaling(&Vector3::new(v[0], v[1], v[2])),
        _ => {
            let axis = Vector3::new(v[0], v[1], v[2]);
            if axis.norm() == 0.0 {
                return Err("<rotate> has a zero axis".into());
            }
            Matrix4::from_axis_angle(&nalgebra::Unit::new_normalize(axis), v[3].to_radians())
        }
    })
}

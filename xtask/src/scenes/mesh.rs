//! The meshes of the demo scenes as they are built: flat-shaded quads from boxes, walls and
//! rectangles, grouped by object and material (what the OBJ writer in [`super::obj`] writes).

/// A material as written to the MTL file: `Kd` diffuse reflectance, `Ks`/`Ns` Blinn–Phong specular.
pub(super) struct Material {
    pub(super) name: &'static str,
    pub(super) kd: [f32; 3],
    pub(super) ks: f32,
    pub(super) ns: f32,
}

/// A material with a specular lobe, as the scenes' tables list them.
pub(super) const fn glossy(name: &'static str, kd: [f32; 3], ks: f32, ns: f32) -> Material {
    Material { name, kd, ks, ns }
}

/// A purely diffuse material (paint, wool): no specular lobe.
pub(super) const fn matte(name: &'static str, kd: [f32; 3]) -> Material {
    glossy(name, kd, 0.0, 1.0)
}

/// A triangle mesh being assembled: flat-shaded quads grouped by object and material.
#[derive(Default)]
pub(super) struct Mesh {
    pub(super) positions: Vec<[f32; 3]>,
    pub(super) normals: Vec<[f32; 3]>,
    /// Objects in order: name, material and the quads `(normal index, [position indices])`.
    pub(super) objects: Vec<Object>,
}

pub(super) struct Object {
    pub(super) name: String,
    pub(super) material: &'static str,
    pub(super) quads: Vec<(usize, [usize; 4])>,
}

impl Mesh {
    pub(super) fn object(&mut self, name: impl Into<String>, material: &'static str) -> &mut Self {
        self.objects.push(Object {
            name: name.into(),
            material,
            quads: Vec::new(),
        });
        self
    }

    /// Adds a quad with corners in counter-clockwise order seen from the side its normal faces.
    pub(super) fn quad(&mut self, corners: [[f32; 3]; 4]) {
        let normal = quad_normal(&corners);
        let base = self.positions.len();
        self.positions.extend_from_slice(&corners);
        self.normals.push(normal);
        let n = self.normals.len() - 1;
        let object = self
            .objects
            .last_mut()
            .expect("an object is started before any quad is added");
        object.quads.push((n, [base, base + 1, base + 2, base + 3]));
    }

    /// An axis-aligned box from `min` to `max`; `inward` flips the faces for a room shell.
    /// Faces listed in `skip` (indices into [-X, +X, -Y, +Y, -Z, +Z]) are left out, e.g. the
    /// bottom of furniture that stands on the floor and is never seen.
    pub(super) fn cuboid(&mut self, min: [f32; 3], max: [f32; 3], inward: bool, skip: &[usize]) {
        let [x0, y0, z0] = min;
        let [x1, y1, z1] = max;
        // Each face counter-clockwise seen from outside the box.
        let faces = [
            [[x0, y0, z0], [x0, y0, z1], [x0, y1, z1], [x0, y1, z0]], // -X
            [[x1, y0, z1], [x1, y0, z0], [x1, y1, z0], [x1, y1, z1]], // +X
            [[x0, y0, z0], [x1, y0, z0], [x1, y0, z1], [x0, y0, z1]], // -Y
            [[x0, y1, z1], [x1, y1, z1], [x1, y1, z0], [x0, y1, z0]], // +Y
            [[x1, y0, z0], [x0, y0, z0], [x0, y1, z0], [x1, y1, z0]], // -Z
            [[x0, y0, z1], [x1, y0, z1], [x1, y1, z1], [x0, y1, z1]], // +Z
        ];
        for (i, mut face) in faces.into_iter().enumerate() {
            if skip.contains(&i) {
                continue;
            }
            if inward {
                face.reverse();
            }
            self.quad(face);
        }
    }

    /// A horizontal rectangle at height `y` over `x` × `z` (each low to high), facing up (a
    /// floor) or down (a ceiling).
    pub(super) fn horizontal(&mut self, y: f32, [x0, x1]: [f32; 2], [z0, z1]: [f32; 2], up: bool) {
        if up {
            self.quad([[x0, y, z1], [x1, y, z1], [x1, y, z0], [x0, y, z0]]);
        } else {
            self.quad([[x0, y, z0], [x1, y, z0], [x1, y, z1], [x0, y, z1]]);
        }
    }

    /// A wall standing on y = 0, `height` high, along the floor line from `from` to `to` (x, z).
    /// It faces the right-hand side of that walk seen from above (normal (−dz, 0, dx)), so a room
    /// walked round clockwise on the plan (north, −Z, up) gets inward-facing walls.
    pub(super) fn wall(&mut self, from: [f32; 2], to: [f32; 2], height: f32) {
        let ([xa, za], [xb, zb]) = (from, to);
        self.quad([
            [xa, 0.0, za],
            [xb, 0.0, zb],
            [xb, height, zb],
            [xa, height, za],
        ]);
    }

    /// Four legs from the floor to `height`, each `side` square, with their −X/−Z corners at
    /// `corners` (x, z).
    pub(super) fn legs(&mut self, corners: [(f32, f32); 4], side: f32, height: f32) {
        for (x, z) in corners {
            self.block([x, 0.0, z], [x + side, height, z + side]);
        }
    }

    /// A box standing on its lower face (that face is never visible, so it is skipped).
    pub(super) fn block(&mut self, min: [f32; 3], max: [f32; 3]) {
        self.cuboid(min, max, false, &[2]);
    }

    pub(super) fn triangle_count(&self) -> usize {
        self.objects.iter().map(|o| o.quads.len() * 2).sum()
    }
}

pub(super) fn quad_normal(c: &[[f32; 3]; 4]) -> [f32; 3] {
    let a = sub(c[1], c[0]);
    let b = sub(c[2], c[0]);
    let n = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    [n[0] / len, n[1] / len, n[2] / len]
}

pub(super) fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// A floor facing up over `x` × `z` and a wall `height` high along its back (−Z) edge, facing
/// the floor: the stage of the test room and the showroom.
pub(super) fn floor_and_back_wall(
    x: [f32; 2],
    z: [f32; 2],
    height: f32,
    floor: &'static str,
    wall: &'static str,
) -> Mesh {
    let mut m = Mesh::default();
    m.object("floor", floor);
    m.horizontal(0.0, x, z, true);
    m.object("back_wall", wall);
    m.wall([x[0], z[0]], [x[1], z[0]], height);
    m
}

#[cfg(test)]
mod tests {
    use super::quad_normal;
    use crate::scenes::living_room;

    /// Every quad's stored normal must agree with its winding, or lighting and culling break.
    #[test]
    fn normals_follow_winding_and_are_unit() {
        let mesh = living_room::mesh();
        for object in &mesh.objects {
            for (n, q) in &object.quads {
                let normal = mesh.normals[*n];
                let len = (normal[0].powi(2) + normal[1].powi(2) + normal[2].powi(2)).sqrt();
                assert!(
                    (len - 1.0).abs() < 1e-5,
                    "{}: normal length {len}",
                    object.name
                );
                let c = [
                    mesh.positions[q[0]],
                    mesh.positions[q[1]],
                    mesh.positions[q[2]],
                    mesh.positions[q[3]],
                ];
                // The other triangle of the quad must face the same way.
                let other = quad_normal(&[c[0], c[2], c[3], c[0]]);
                let dot: f32 = (0..3).map(|i| other[i] * normal[i]).sum();
                assert!(dot > 0.999, "{}: quad is not planar or flips", object.name);
            }
        }
    }
}

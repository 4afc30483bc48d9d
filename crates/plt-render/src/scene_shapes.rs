//! The scene's shapes as the renderer numbers them (`Hit::shape`): every plain `<shape>` in file
//! order, then the shapes of each `shapegroup` (once per group, however often it is instanced),
//! each with its BSDF; and the `instance`s placing the groups (see [`plt_geometry::instance`]).
//!
//! Mitsuba 0.6's rules: a shape without a BSDF gets `diffuse` with reflectance 0.5; a shapegroup
//! is not rendered by itself; its shapes keep their own BSDFs and may not be emitters; an
//! instance takes exactly one shapegroup and no BSDF or emitter of its own; groups do not nest.
//! Breaking a rule is an error at the offending element.

use glam::Affine3A;
use plt_geometry::{Instance, ShapeGeometry};
use plt_materials::{build_bsdf, Bsdf, BuildCache};
use plt_xml::{Error, Object, ObjectKind, Properties, Result};
use std::collections::HashMap;
use std::sync::Arc;

/// The shapes of a scene, ready for [`plt_geometry::Geometry::build_instanced`].
#[derive(Default)]
pub struct SceneShapes {
    pub shapes: Vec<ShapeGeometry>,
    /// The `<shape>` of each shape (same index): what emitters are read from.
    pub objects: Vec<Arc<Object>>,
    pub bsdfs: Vec<Bsdf>,
    /// The `<bsdf>` of each shape (same index): the shape's own, Mitsuba's default, or one built
    /// from a glTF file's material ([`crate::gltf_bsdf`]). What `bdpt_plt`'s wave model reads.
    pub bsdf_objects: Vec<Arc<Object>>,
    /// Shape indices of each group.
    pub groups: Vec<Vec<u32>>,
    pub instances: Vec<Instance>,
    /// Group index by the address of its `<shape type="shapegroup">` (references share it).
    group_index: HashMap<usize, u32>,
}

impl SceneShapes {
    /// Loads the top-level `<shape>`s of a scene.
    pub fn load(top: &[&Arc<Object>], cache: &mut BuildCache) -> Result<SceneShapes> {
        let mut s = SceneShapes::default();
        for obj in top {
            match obj.plugin_type.as_str() {
                "shapegroup" => {
                    s.group(obj, cache)?;
                }
                "instance" => s.instance(obj, cache)?,
                _ => {
                    s.push(obj, false, cache)?;
                }
            }
        }
        Ok(s)
    }

    /// Adds the shapes of `obj` (one; a glTF file without a `<bsdf>`: one per material) and
    /// returns the index of the first; the others follow it.
    fn push(&mut self, obj: &Arc<Object>, in_group: bool, cache: &mut BuildCache) -> Result<u32> {
        let first = self.shapes.len() as u32;
        if obj.plugin_type == "gltf" && obj.props.objects(ObjectKind::Bsdf).is_empty() {
            for s in crate::gltf_shapes::load(obj, in_group, cache)? {
                self.add(&s.shape_object, s.geometry, s.bsdf_object, s.bsdf);
            }
        } else {
            let shape = plt_geometry::load_shape(obj)?;
            let o = shape_bsdf_object(obj)?;
            let bsdf = build_bsdf(&o, cache)?;
            self.add(obj, shape, o, bsdf);
        }
        Ok(first)
    }

    fn add(&mut self, obj: &Arc<Object>, shape: ShapeGeometry, o: Arc<Object>, bsdf: Bsdf) {
        self.shapes.push(shape);
        self.bsdfs.push(bsdf);
        self.bsdf_objects.push(o);
        self.objects.push(obj.clone());
    }

    /// The index of group `obj`, loading its shapes the first time.
    fn group(&mut self, obj: &Arc<Object>, cache: &mut BuildCache) -> Result<u32> {
        let key = Arc::as_ptr(obj) as usize;
        if let Some(&g) = self.group_index.get(&key) {
            return Ok(g);
        }
        refuse_own(
            obj,
            ObjectKind::Bsdf,
            "a shapegroup has no BSDF of its own; give it to the shapes inside",
        )?;
        refuse_own(
            obj,
            ObjectKind::Emitter,
            "a shapegroup cannot be an emitter",
        )?;
        let mut members = Vec::new();
        for child in obj.props.objects(ObjectKind::Shape) {
            if plt_geometry::INSTANCING_TYPES.contains(&child.plugin_type.as_str()) {
                return Err(Error::at(
                    &child.location,
                    format!(
                        "a shapegroup may not contain a {} (Mitsuba 0.6 does not nest instancing)",
                        child.plugin_type
                    ),
                ));
            }
            if let Some(e) = child.props.objects(ObjectKind::Emitter).first() {
                return Err(Error::at(
                    &e.location,
                    "shapes inside a shapegroup may not be emitters (Mitsuba 0.6); \
                     place the emitting shape outside the group",
                ));
            }
            let first = self.push(child, true, cache)?;
            members.extend(first..self.shapes.len() as u32);
        }
        self.groups.push(members);
        let g = self.groups.len() as u32 - 1;
        self.group_index.insert(key, g);
        Ok(g)
    }

    fn instance(&mut self, obj: &Arc<Object>, cache: &mut BuildCache) -> Result<()> {
        refuse_own(
            obj,
            ObjectKind::Bsdf,
            "an instance uses the BSDFs of its group's shapes and takes none of its own",
        )?;
        refuse_own(
            obj,
            ObjectKind::Emitter,
            "an instance cannot be an emitter (Mitsuba 0.6)",
        )?;
        let group = match obj.props.objects(ObjectKind::Shape).as_slice() {
            [g] if g.plugin_type == "shapegroup" => (*g).clone(),
            [other] => {
                return Err(Error::at(
                    &other.location,
                    format!(
                        "an instance references a shapegroup, not a {} shape",
                        other.plugin_type
                    ),
                ))
            }
            _ => {
                return Err(Error::at(
                    &obj.location,
                    "an instance takes exactly one shapegroup (<ref id=\"...\"/>)",
                ))
            }
        };
        let g = self.group(&group, cache)?;
        let m = obj.props.transform("toWorld")?;
        let to_world = Affine3A::from_mat4(m.as_mat4());
        let Some(inst) = Instance::new(g, to_world).filter(|_| is_affine(&m)) else {
            return Err(Error::at(
                &obj.location,
                "the instance's toWorld must be an invertible affine transform",
            ));
        };
        self.instances.push(inst);
        Ok(())
    }
}

fn is_affine(m: &glam::DMat4) -> bool {
    let r = m.row(3);
    r.x == 0.0 && r.y == 0.0 && r.z == 0.0 && r.w == 1.0
}

fn refuse_own(obj: &Object, kind: ObjectKind, why: &str) -> Result<()> {
    match obj.props.objects(kind).first() {
        Some(o) => Err(Error::at(&o.location, why)),
        None => Ok(()),
    }
}

/// A shape's `<bsdf>` element; Mitsuba 0.6 gives a shape without one a diffuse BSDF with
/// reflectance 0.5.
pub fn shape_bsdf_object(obj: &Object) -> Result<Arc<Object>> {
    match obj.props.objects(ObjectKind::Bsdf).as_slice() {
        [] => Ok(Arc::new(Object {
            kind: ObjectKind::Bsdf,
            plugin_type: "diffuse".into(),
            id: None,
            props: Properties::new("diffuse", obj.location.clone()),
            location: obj.location.clone(),
        })),
        [b] => Ok((*b).clone()),
        [_, second, ..] => Err(Error::at(
            &second.location,
            "a shape takes at most one bsdf",
        )),
    }
}

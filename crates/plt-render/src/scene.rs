//! [`Scene`]: everything a render needs, built from a loaded [`SceneTree`].
//!
//! Construction follows the architecture's plugin tables: each object is handed to the table of its
//! kind ([`SENSORS`](crate::sensors::SENSORS), [`FILMS`](crate::films::FILMS),
//! [`RFILTERS`](crate::rfilters::RFILTERS), [`SAMPLER_TYPES`](crate::sampler::SAMPLER_TYPES),
//! [`INTEGRATORS`](crate::integrators::INTEGRATORS), plt-geometry's `SHAPE_TYPES`, plt-materials'
//! `BSDF_PLUGINS`/`TEXTURE_PLUGINS`, the emitters' table). Before building, every unimplemented plugin
//! in the whole tree is reported in one error; after building, every property no plugin read becomes
//! a warning with its file:line.
//!
//! Mitsuba 0.6 rules applied here: a shape without a BSDF gets `diffuse` with reflectance 0.5
//! (shapes and instancing: [`crate::scene_shapes`]); the first `<sensor>` is used; a scene without `<integrator>` uses `path`; a sensor without
//! `<film>`/`<sampler>` gets a 768×576 `hdrfilm` with a gaussian filter and `independent` with 4 spp.

use crate::check::{unsupported_plugins, unused_properties};
use crate::emitters::Emitters;
use crate::films::Film;
use crate::integrators::IntegratorSettings;
use crate::sampler::SamplerSettings;
use crate::sensors::{Camera, Importance};
use glam::Vec2;
use plt_geometry::Geometry;
use plt_materials::{Bsdf, BuildCache};
use plt_xml::{Error, Object, ObjectKind, Result, SceneTree};

/// A scene ready to render. Immutable and `Sync`: shared by all render threads.
pub struct Scene {
    pub geometry: Geometry,
    /// The BSDF of each shape (index = `Hit::shape`).
    pub bsdfs: Vec<Bsdf>,
    /// Per shape: its BSDF reads the surface tangents (bump/normal maps), see
    /// [`Bsdf::uses_tangents`].
    pub bsdf_uses_tangents: Vec<bool>,
    /// True when a texture filters over pixel footprints: camera rays then carry differentials.
    pub texture_footprints: bool,
    /// True when a `vertexcolors` texture is used: hits then interpolate vertex colours.
    pub vertex_colors: bool,
    pub emitters: Emitters,
    pub camera: Camera,
    /// The camera as a light-path endpoint over the film's crop window (bdpt).
    pub importance: Importance,
    pub film: Film,
    pub sampler: SamplerSettings,
    pub integrator: IntegratorSettings,
    /// `bdpt_plt`: the light model rendered and why (`coherent: grating at scene.xml:12:5`).
    pub wave_model: Option<plt_materials::wave::model::Choice>,
    /// Loader warnings, dropped-geometry warnings, ignored declarations and unused properties.
    pub warnings: Vec<String>,
}

/// Render-time requests that [`Scene::build_with`] must know before it chooses `bdpt_plt`'s model.
#[derive(Clone, Copy, Debug, Default)]
pub struct BuildOptions {
    /// Write the image-frame Stokes layers (`plt render --stokes`, `--dop`): `bdpt_plt` only. The
    /// Stokes output counts as a diattenuating event for `model = auto`, as the analyser does, so
    /// that a scene whose image alone needs the radiometric model still gets its polarisation.
    pub stokes: bool,
}

impl Scene {
    /// Builds the scene of a loaded tree.
    pub fn build(tree: &SceneTree) -> Result<Scene> {
        Scene::build_with(tree, BuildOptions::default())
    }

    /// Builds the scene of a loaded tree with render-time requests that change what the scene
    /// needs (see [`BuildOptions`]).
    pub fn build_with(tree: &SceneTree, options: BuildOptions) -> Result<Scene> {
        let root = &tree.root;
        let mut warnings = tree.warnings.clone();

        let unsupported = unsupported_plugins(root, &mut warnings);
        if !unsupported.is_empty() {
            // Each line carries its own file:line:col, so the error itself has no single location.
            return Err(Error::new(format!(
                "the scene uses {} plugin{} plt does not implement:\n  {}",
                unsupported.len(),
                if unsupported.len() == 1 { "" } else { "s" },
                unsupported.join("\n  ")
            )));
        }

        let props = &root.props;
        let integrator = match props.objects(ObjectKind::Integrator).as_slice() {
            [] => IntegratorSettings::default(),
            [one] => IntegratorSettings::from_object(one)?,
            [first, rest @ ..] => {
                for r in rest {
                    warnings.push(format!("{}: extra <integrator> ignored", r.location));
                }
                IntegratorSettings::from_object(first)?
            }
        };
        let mut integrator = integrator;
        if options.stokes {
            match &mut integrator {
                IntegratorSettings::BdptPlt(p) => p.stokes = true,
                _ => {
                    return Err(Error::new(
                        "the Stokes layers (plt render --stokes, --dop): the scene's integrator is not bdpt_plt (only it carries polarisation)",
                    ))
                }
            }
        }

        let sensors = props.objects(ObjectKind::Sensor);
        let Some(sensor) = sensors.first() else {
            return Err(Error::at(&root.location, "the scene has no <sensor>"));
        };
        for extra in &sensors[1..] {
            warnings.push(format!(
                "{}: extra <sensor> ignored (plt renders the first)",
                extra.location
            ));
        }
        let film = match sensor.props.objects(ObjectKind::Film).as_slice() {
            [] => Film::default_hdr(),
            [f] => Film::from_object(f)?,
            [_, second, ..] => return Err(Error::at(&second.location, "a sensor takes one film")),
        };
        let sampler = match sensor.props.objects(ObjectKind::Sampler).as_slice() {
            [] => SamplerSettings::default(),
            [s] => SamplerSettings::from_object(s)?,
            [_, second, ..] => {
                return Err(Error::at(&second.location, "a sensor takes one sampler"))
            }
        };
        let camera = Camera::from_object(sensor, Vec2::new(film.width as f32, film.height as f32))?;
        if camera.analyser.is_some() && !matches!(integrator, IntegratorSettings::BdptPlt(_)) {
            warnings.push(format!(
                "{}: the sensor's polarizer (analyser) is applied by bdpt_plt only; this integrator ignores it",
                sensor.location
            ));
        }

        let mut cache = BuildCache::new();
        let top_shapes = props.objects(ObjectKind::Shape);
        let loaded = crate::scene_shapes::SceneShapes::load(&top_shapes, &mut cache)?;
        let shape_objs: Vec<&std::sync::Arc<Object>> = loaded.objects.iter().collect();
        let (bsdfs, wave_model) = match &integrator {
            IntegratorSettings::BdptPlt(p) => {
                let (b, choice) = crate::scene_wave::materials(
                    root,
                    &loaded.bsdf_objects,
                    loaded.bsdfs,
                    p,
                    &mut cache,
                )?;
                (b, Some(choice))
            }
            _ => (loaded.bsdfs, None),
        };
        let geometry = Geometry::build_instanced(loaded.shapes, &loaded.groups, &loaded.instances);
        warnings.extend(geometry.warnings().iter().cloned());

        let emitters =
            crate::emitters::build_scene_emitters(root, &shape_objs, &geometry, &mut cache)?;
        // The classical materials are built for every integrator; their notes that the full model
        // needs bdpt_plt ("… needs --integrator bdpt_plt") do not apply when it is the integrator.
        let wave = matches!(integrator, IntegratorSettings::BdptPlt(_));
        warnings.extend(
            cache
                .take_warnings()
                .into_iter()
                .filter(|w| !(wave && w.ends_with("--integrator bdpt_plt"))),
        );
        let texture_footprints = cache.uses_footprints();

        // Declarations at the top level (materials, textures referenced by id) count as used.
        for kind in [
            ObjectKind::Bsdf,
            ObjectKind::Texture,
            ObjectKind::Medium,
            ObjectKind::Phase,
        ] {
            let _ = props.objects(kind);
        }
        warnings.extend(unused_properties(root));

        let importance = Importance::new(&camera, &film.crop);
        Ok(Scene {
            importance,
            geometry,
            bsdf_uses_tangents: bsdfs.iter().map(Bsdf::uses_tangents).collect(),
            texture_footprints,
            vertex_colors: cache.uses_vertex_colors(),
            bsdfs,
            emitters,
            camera,
            film,
            sampler,
            integrator,
            wave_model,
            warnings,
        })
    }
}

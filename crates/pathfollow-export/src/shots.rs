//! What rides with the object in an export ([`Shots`]): the cars of a
//! [`Train`], one node each with the model's mesh, and a
//! camera ([`ExportCamera`]), a glTF perspective camera node. Each method's clip keys them
//! as it keys the object, every `1/fps` seconds (also where a tolerance thins the object's
//! keys), LINEAR, so that glTF's own interpolation gives `sample`'s poses at the keys.

use glam::DQuat;
use gltf::json::{self, validation::Checked::Valid};
use pathfollow_core::numerics::same_hemisphere;
use pathfollow_core::shot::{CameraRig, Moment, Train};
use pathfollow_core::{Orienter, Path};

use super::{Builder, f32_quat, f32x3};

/// A camera of an export: the rig that moves it, its vertical field of view and the aspect
/// of the picture it is for.
#[derive(Debug, Clone)]
pub struct ExportCamera {
    /// Where it stands and looks, given the object.
    pub rig: CameraRig,
    /// Vertical field of view, radians.
    pub fov_y: f64,
    /// Width over height of the picture.
    pub aspect: f64,
}

/// What an export adds beside the object: a train's other cars and a camera.
#[derive(Debug, Clone, Default)]
pub struct Shots {
    /// Copies of the object one spacing apart along the arc (the object is the first car).
    pub train: Option<Train>,
    /// A camera node, turned in each method's clip by that method.
    pub camera: Option<ExportCamera>,
}

/// The nodes of [`Shots`] in the file.
pub(super) struct ShotNodes {
    /// The cars after the first, in order.
    cars: Vec<json::Index<json::Node>>,
    camera: Option<json::Index<json::Node>>,
}

impl ShotNodes {
    /// The nodes to add to the scene.
    pub(super) fn all(&self) -> impl Iterator<Item = json::Index<json::Node>> + '_ {
        self.cars.iter().copied().chain(self.camera)
    }
}

/// What one clip moves beside the object.
struct Track {
    node: json::Index<json::Node>,
    translations: Vec<[f32; 3]>,
    rotations: Vec<[f32; 4]>,
    /// A car's scale, 0 while its place is before an open path's start and 1 from when it
    /// is on it (STEP); `None` for a car always on the path and for the camera.
    scales: Option<Vec<[f32; 3]>>,
}

/// The poses of what rides with the object, for one method at the clip's keys.
pub(super) struct ShotKeys<'s> {
    pub(super) path: &'s Path,
    pub(super) shots: &'s Shots,
    pub(super) to_canonical: DQuat,
    pub(super) model_size: f64,
    /// The key times, seconds, and the object's `u` at each.
    pub(super) times: &'s [f64],
    pub(super) us: &'s [f64],
    pub(super) duration: f64,
}

impl ShotKeys<'_> {
    /// Whether there is anything beside the object.
    pub(super) fn any(&self) -> bool {
        self.shots.camera.is_some() || self.shots.train.is_some_and(|t| t.count() > 1)
    }

    /// Each car's `u` (or `None` off the path) at every key: `cars[key][car]`, the first car
    /// (the object) left out.
    fn cars(&self) -> Vec<Vec<Option<f64>>> {
        let Some(train) = self.shots.train else {
            return Vec::new();
        };
        self.us
            .iter()
            .map(|&u| train.cars(self.path, u).split_off(1))
            .collect()
    }

    /// The tracks of `orienter`'s clip: each car's, then the camera's.
    fn tracks(&self, orienter: &Orienter, nodes: &ShotNodes) -> Vec<Track> {
        let cars = self.cars();
        let mut tracks: Vec<Track> = nodes
            .cars
            .iter()
            .enumerate()
            .map(|(k, &node)| {
                let mut previous = DQuat::IDENTITY;
                let mut translations = Vec::with_capacity(cars.len());
                let mut rotations = Vec::with_capacity(cars.len());
                let mut scales = Vec::with_capacity(cars.len());
                for at in &cars {
                    // off the path: waiting at its start, unseen
                    let u = at[k].unwrap_or(0.0);
                    translations.push(f32x3(self.path.position(u)));
                    previous =
                        same_hemisphere(orienter.at(u).rotation * self.to_canonical, previous);
                    rotations.push(f32_quat(previous));
                    scales.push([if at[k].is_some() { 1.0 } else { 0.0 }; 3]);
                }
                let hidden = scales.iter().any(|s| s[0] == 0.0);
                Track {
                    node,
                    translations,
                    rotations,
                    scales: hidden.then_some(scales),
                }
            })
            .collect();
        if let (Some(camera), Some(node)) = (&self.shots.camera, nodes.camera) {
            let mut previous = DQuat::IDENTITY;
            let (translations, rotations) = self
                .times
                .iter()
                .zip(self.us)
                .map(|(&t, &u)| {
                    let pose = self.camera_pose(camera, orienter, t, u);
                    previous = same_hemisphere(pose.rotation, previous);
                    (f32x3(pose.eye), f32_quat(previous))
                })
                .unzip();
            tracks.push(Track {
                node,
                translations,
                rotations,
                scales: None,
            });
        }
        tracks
    }

    fn camera_pose(
        &self,
        camera: &ExportCamera,
        orienter: &Orienter,
        t: f64,
        u: f64,
    ) -> pathfollow_core::shot::CameraPose {
        let fraction = if self.duration > 0.0 {
            (t / self.duration).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let moment = Moment::of(orienter, u, fraction);
        camera
            .rig
            .pose(self.path, orienter.method(), &moment, self.model_size)
    }
}

impl Builder<'_> {
    /// The nodes of `keys`' shots, at their first poses by `first` (the method the object
    /// rests in): the cars with the model's `mesh`, the camera with a perspective camera.
    pub(super) fn shot_nodes(
        &mut self,
        keys: &ShotKeys<'_>,
        first: &Orienter,
        mesh: json::Index<json::Mesh>,
    ) -> ShotNodes {
        let count = keys.shots.train.map_or(0, |t| t.count().saturating_sub(1));
        let first_cars = keys
            .us
            .first()
            .map(|&u| {
                keys.shots
                    .train
                    .map(|t| t.cars(keys.path, u).split_off(1))
                    .unwrap_or_default()
            })
            .unwrap_or_default();
        let cars = (0..count)
            .map(|k| {
                let at = first_cars.get(k).copied().flatten();
                let u = at.unwrap_or(0.0);
                self.root.push(json::Node {
                    name: Some(format!("car {}", k + 2)),
                    mesh: Some(mesh),
                    translation: Some(f32x3(keys.path.position(u))),
                    rotation: Some(json::scene::UnitQuaternion(f32_quat(
                        first.at(u).rotation * keys.to_canonical,
                    ))),
                    scale: at.is_none().then_some([0.0; 3]),
                    ..Default::default()
                })
            })
            .collect();
        let camera = keys.shots.camera.as_ref().map(|camera| {
            let (lo, hi) = keys.path.curve().bounding_box();
            let diagonal = (hi - lo).length().max(keys.model_size);
            let index = self.root.push(json::Camera {
                name: Some("camera".into()),
                type_: Valid(json::camera::Type::Perspective),
                perspective: Some(json::camera::Perspective {
                    aspect_ratio: Some(camera.aspect as f32),
                    yfov: camera.fov_y as f32,
                    // as the renderer's camera on a rig: the near plane close enough for a
                    // seat, the far one past the scene
                    znear: (diagonal / 400.0) as f32,
                    zfar: Some((4.0 * diagonal) as f32),
                    extensions: None,
                    extras: Default::default(),
                }),
                orthographic: None,
                extensions: None,
                extras: Default::default(),
            });
            let pose = keys.camera_pose(
                camera,
                first,
                keys.times.first().copied().unwrap_or(0.0),
                keys.us.first().copied().unwrap_or(0.0),
            );
            self.root.push(json::Node {
                name: Some("camera".into()),
                camera: Some(index),
                translation: Some(f32x3(pose.eye)),
                rotation: Some(json::scene::UnitQuaternion(f32_quat(pose.rotation))),
                ..Default::default()
            })
        });
        ShotNodes { cars, camera }
    }

    /// Adds to `animation` the channels of what `orienter`'s clip moves beside the object,
    /// keyed at `keys`' times (`input`, their accessor).
    pub(super) fn shot_channels(
        &mut self,
        animation: &mut json::Animation,
        input: json::Index<json::Accessor>,
        keys: &ShotKeys<'_>,
        orienter: &Orienter,
        nodes: &ShotNodes,
    ) {
        for track in keys.tracks(orienter, nodes) {
            let translations =
                self.floats(&track.translations, json::accessor::Type::Vec3, None, true);
            let rotations = self.floats(&track.rotations, json::accessor::Type::Vec4, None, false);
            let channel = |animation: &mut json::Animation, output, interpolation, property| {
                let sampler = animation.samplers.len() as u32;
                animation.samplers.push(json::animation::Sampler {
                    input,
                    interpolation: Valid(interpolation),
                    output,
                    extensions: None,
                    extras: Default::default(),
                });
                animation.channels.push(json::animation::Channel {
                    sampler: json::Index::new(sampler),
                    target: json::animation::Target {
                        node: track.node,
                        path: Valid(property),
                        extensions: None,
                        extras: Default::default(),
                    },
                    extensions: None,
                    extras: Default::default(),
                });
            };
            use json::animation::{Interpolation, Property};
            channel(
                animation,
                translations,
                Interpolation::Linear,
                Property::Translation,
            );
            channel(
                animation,
                rotations,
                Interpolation::Linear,
                Property::Rotation,
            );
            if let Some(scales) = &track.scales {
                let scales = self.floats(scales, json::accessor::Type::Vec3, None, false);
                channel(animation, scales, Interpolation::Step, Property::Scale);
            }
        }
    }
}

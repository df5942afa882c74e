//! Drawing the track beams and the train: [`SceneBuilder`] keeps one
//! [`SceneUpdate`] and updates its points and poses in place each frame.

use super::messages::{
    Color, CubePrimitive, KeyValuePair, LinePrimitive, LineType, Point3, Pose, Quaternion,
    SceneEntity, SceneUpdate, Time, Vector3,
};
use crate::io::OutputError;
use nalgebra::{UnitQuaternion, Vector3 as NVector3};

/// How the scene is drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneStyle {
    /// Frame of every entity (default `world`).
    pub frame_id: String,
    /// Magnification of beam deflections and of the cars' dynamic
    /// displacements (default 200: 5 mm is drawn as 1 m).
    pub deflection_scale: f64,
    /// Magnification of the cars' dynamic rotations (default 200, the
    /// deflection scale: a box pitches with the magnified slope of the beam
    /// under it, so that both its bogies stay on the drawn beam).
    pub rotation_scale: f64,
    /// Colour of the deflected beams.
    pub beam_color: Color,
    /// Colour of the undeformed reference line drawn under each beam.
    pub reference_color: Color,
    /// Colour of the car bodies.
    pub car_color: Color,
}

impl Default for SceneStyle {
    fn default() -> Self {
        SceneStyle {
            frame_id: "world".into(),
            deflection_scale: 200.0,
            rotation_scale: 200.0,
            beam_color: Color {
                r: 0.65,
                g: 0.65,
                b: 0.62,
                a: 1.0,
            },
            reference_color: Color {
                r: 0.3,
                g: 0.8,
                b: 0.3,
                a: 0.5,
            },
            car_color: Color {
                r: 0.15,
                g: 0.45,
                b: 0.85,
                a: 0.9,
            },
        }
    }
}

/// A track beam to draw: its undeformed running-surface centreline (where
/// the cars stand).
#[derive(Debug, Clone, PartialEq)]
pub struct BeamGeometry {
    /// Entity id suffix (`beam/<id>`).
    pub id: String,
    /// Node positions in the scene frame, m (at least two).
    pub nodes_m: Vec<[f64; 3]>,
    /// Beam width, drawn as the line thickness, m.
    pub width_m: f64,
}

/// A car body to draw as a box.
#[derive(Debug, Clone, PartialEq)]
pub struct CarGeometry {
    /// Entity id suffix (`car/<id>`).
    pub id: String,
    /// Length, width, height of the box, m.
    pub size_m: [f64; 3],
}

/// A pier column to draw (undeformed: piers are drawn at rest), from its
/// foot to the bearing seats.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PierLine {
    /// Foot of the column in the scene frame, m.
    pub base_m: [f64; 3],
    /// Top (the bearing seats), m.
    pub top_m: [f64; 3],
    /// Column width, drawn as the line thickness, m.
    pub width_m: f64,
}

/// The ground to draw: a thin flat box under the bridge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundGeometry {
    /// x range, m.
    pub x_m: [f64; 2],
    /// Width across the line (centred on y = 0), m.
    pub width_m: f64,
    /// Height of the ground surface, m.
    pub z_m: f64,
}

/// Where a car is at one instant: its reference motion along the track
/// (drawn true to scale) plus its dynamic response (drawn magnified).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CarPose {
    /// Reference position of the box centre in the scene frame, m.
    pub position_m: [f64; 3],
    /// Reference heading (yaw of the track at the car), rad.
    pub heading_rad: f64,
    /// Dynamic displacement in the car's reference frame (x forward,
    /// y left, z up), m, measured from the static equilibrium (so without
    /// the static sag of the suspension); drawn × [`SceneStyle::deflection_scale`].
    pub displacement_m: [f64; 3],
    /// Dynamic roll, pitch, yaw from the static equilibrium, rad; drawn ×
    /// [`SceneStyle::rotation_scale`].
    pub rotation_rad: [f64; 3],
}

/// Builds the `/scene` messages: entities are created once, then
/// [`SceneBuilder::set_beam`] and [`SceneBuilder::set_car`] update their
/// points and poses in place, so a frame costs no allocation.
#[derive(Debug, Clone)]
pub struct SceneBuilder {
    style: SceneStyle,
    beams: Vec<BeamGeometry>,
    n_beams: usize,
    n_cars: usize,
    update: SceneUpdate,
}

impl SceneBuilder {
    /// Entities `beam/<id>` (a reference line and the deflected line strip)
    /// and `car/<id>` (one box), at rest.
    pub fn new(style: SceneStyle, beams: Vec<BeamGeometry>, cars: &[CarGeometry]) -> Self {
        let mut entities = Vec::with_capacity(beams.len() + cars.len());
        for b in &beams {
            let mut e = SceneEntity::new(&style.frame_id, &format!("beam/{}", b.id));
            let points: Vec<Point3> = b.nodes_m.iter().map(|&p| Point3::from_array(p)).collect();
            let line = |points: Vec<Point3>, thickness: f64, color: Color| LinePrimitive {
                kind: LineType::LineStrip,
                pose: Pose::default(),
                thickness,
                scale_invariant: false,
                points,
                color,
                colors: Vec::new(),
                indices: Vec::new(),
            };
            e.lines
                .push(line(points.clone(), 0.1, style.reference_color));
            e.lines.push(line(points, b.width_m, style.beam_color));
            e.metadata.push(KeyValuePair {
                key: "deflection_scale".into(),
                value: style.deflection_scale.to_string(),
            });
            entities.push(e);
        }
        for c in cars {
            let mut e = SceneEntity::new(&style.frame_id, &format!("car/{}", c.id));
            e.cubes.push(CubePrimitive {
                pose: Pose::default(),
                size: Vector3 {
                    x: c.size_m[0],
                    y: c.size_m[1],
                    z: c.size_m[2],
                },
                color: style.car_color,
            });
            entities.push(e);
        }
        SceneBuilder {
            style,
            n_beams: beams.len(),
            n_cars: cars.len(),
            beams,
            update: SceneUpdate {
                deletions: Vec::new(),
                entities,
            },
        }
    }

    /// Adds the static entities `piers` (one line per column, grey) and
    /// `ground` (a thin brown box), drawn at rest in every frame.
    pub fn with_surroundings(mut self, piers: &[PierLine], ground: Option<GroundGeometry>) -> Self {
        let frame = self.style.frame_id.clone();
        if !piers.is_empty() {
            let mut e = SceneEntity::new(&frame, "piers");
            for p in piers {
                e.lines.push(LinePrimitive {
                    kind: LineType::LineStrip,
                    pose: Pose::default(),
                    thickness: p.width_m,
                    scale_invariant: false,
                    points: vec![Point3::from_array(p.base_m), Point3::from_array(p.top_m)],
                    color: self.style.beam_color,
                    colors: Vec::new(),
                    indices: Vec::new(),
                });
            }
            self.update.entities.push(e);
        }
        if let Some(g) = ground {
            let mut e = SceneEntity::new(&frame, "ground");
            const THICKNESS_M: f64 = 0.2;
            e.cubes.push(CubePrimitive {
                pose: Pose {
                    position: Vector3 {
                        x: 0.5 * (g.x_m[0] + g.x_m[1]),
                        y: 0.0,
                        z: g.z_m - 0.5 * THICKNESS_M,
                    },
                    orientation: Quaternion::IDENTITY,
                },
                size: Vector3 {
                    x: g.x_m[1] - g.x_m[0],
                    y: g.width_m,
                    z: THICKNESS_M,
                },
                color: Color {
                    r: 0.45,
                    g: 0.38,
                    b: 0.3,
                    a: 1.0,
                },
            });
            self.update.entities.push(e);
        }
        self
    }

    /// The pose of car `index`'s box as last set (the `car<k>` frame of
    /// `/tf`).
    pub fn car_pose(&self, index: usize) -> Option<Pose> {
        if index >= self.n_cars {
            return None;
        }
        self.update
            .entities
            .get(self.n_beams + index)
            .and_then(|e| e.cubes.first())
            .map(|c| c.pose)
    }

    /// The style.
    pub fn style(&self) -> &SceneStyle {
        &self.style
    }

    /// Sets beam `index`'s deflected line: node + scale × displacement, with
    /// `displacement_m` per node in the scene frame (rotate a curved beam's
    /// local displacements first).
    pub fn set_beam(
        &mut self,
        index: usize,
        displacement_m: &[[f64; 3]],
    ) -> Result<(), OutputError> {
        let n_beams = self.n_beams;
        let (Some(beam), Some(entity)) =
            (self.beams.get(index), self.update.entities.get_mut(index))
        else {
            return Err(index_error("beam index", n_beams, index));
        };
        if displacement_m.len() != beam.nodes_m.len() {
            return Err(OutputError::Mismatch {
                path: "scene".into(),
                what: format!("displacements of beam {}", beam.id),
                expected: format!("{} nodes", beam.nodes_m.len()),
                got: displacement_m.len().to_string(),
            });
        }
        let s = self.style.deflection_scale;
        if let Some(line) = entity.lines.get_mut(1) {
            for ((p, n), d) in line
                .points
                .iter_mut()
                .zip(&beam.nodes_m)
                .zip(displacement_m)
            {
                *p = Point3 {
                    x: n[0] + s * d[0],
                    y: n[1] + s * d[1],
                    z: n[2] + s * d[2],
                };
            }
        }
        Ok(())
    }

    /// Sets car `index`'s box pose: position + Rz(heading)·(scale ×
    /// displacement), orientation Rz(heading)·R(rotation_scale × rotation).
    pub fn set_car(&mut self, index: usize, pose: &CarPose) -> Result<(), OutputError> {
        let n_cars = self.n_cars;
        let Some(cube) = self
            .update
            .entities
            .get_mut(self.n_beams + index)
            .filter(|_| index < n_cars)
            .and_then(|e| e.cubes.first_mut())
        else {
            return Err(index_error("car index", n_cars, index));
        };
        let heading = UnitQuaternion::from_euler_angles(0.0, 0.0, pose.heading_rad);
        let s = self.style.deflection_scale;
        let r = self.style.rotation_scale;
        let d = heading
            * NVector3::new(
                s * pose.displacement_m[0],
                s * pose.displacement_m[1],
                s * pose.displacement_m[2],
            );
        let dynamic = UnitQuaternion::from_euler_angles(
            r * pose.rotation_rad[0],
            r * pose.rotation_rad[1],
            r * pose.rotation_rad[2],
        );
        cube.pose = Pose {
            position: Vector3 {
                x: pose.position_m[0] + d.x,
                y: pose.position_m[1] + d.y,
                z: pose.position_m[2] + d.z,
            },
            orientation: Quaternion::from_unit(&(heading * dynamic)),
        };
        Ok(())
    }

    /// The update for time `t_ns`, with every entity stamped.
    pub fn frame(&mut self, t_ns: u64) -> &SceneUpdate {
        let t = Time::from_ns(t_ns);
        for e in &mut self.update.entities {
            e.timestamp = t;
        }
        &self.update
    }
}

fn index_error(what: &str, n: usize, index: usize) -> OutputError {
    OutputError::Mismatch {
        path: "scene".into(),
        what: what.into(),
        expected: format!("an index below {n}"),
        got: index.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::foxglove::messages::tests::{matrix, rot_x, rot_z};

    fn two_node_beam() -> BeamGeometry {
        BeamGeometry {
            id: "b1".into(),
            nodes_m: vec![[0.0, 0.0, 10.0], [22.0, 0.0, 10.0]],
            width_m: 0.85,
        }
    }

    #[test]
    fn beam_points_are_nodes_plus_magnified_displacement() {
        let style = SceneStyle {
            deflection_scale: 100.0,
            ..SceneStyle::default()
        };
        let mut sb = SceneBuilder::new(style, vec![two_node_beam()], &[]);
        sb.set_beam(0, &[[0.0, 0.001, -0.002], [0.0, 0.0, -0.004]])
            .unwrap();
        let u = sb.frame(1_500_000_000);
        let e = &u.entities[0];
        assert_eq!(e.id, "beam/b1");
        assert_eq!(
            e.timestamp,
            Time {
                sec: 1,
                nsec: 500_000_000
            }
        );
        // Reference line stays undeformed; the beam line is node + 100 d.
        assert_eq!(e.lines[0].points[1].z, 10.0);
        let p = e.lines[1].points[0];
        assert!((p.y - 0.1).abs() < 1e-15 && (p.z - 9.8).abs() < 1e-14);
        assert!((e.lines[1].points[1].z - 9.6).abs() < 1e-14);
        assert_eq!(e.lines[1].thickness, 0.85);
        assert!(sb.set_beam(0, &[[0.0; 3]]).is_err());
        assert!(sb.set_beam(1, &[[0.0; 3]; 2]).is_err());
    }

    #[test]
    fn car_pose_rotates_dynamic_displacement_by_heading() {
        let car = CarGeometry {
            id: "c1".into(),
            size_m: [15.0, 3.0, 3.5],
        };
        let style = SceneStyle {
            deflection_scale: 10.0,
            rotation_scale: 1.0,
            ..SceneStyle::default()
        };
        let mut sb = SceneBuilder::new(style, vec![two_node_beam()], &[car]);
        let heading = std::f64::consts::FRAC_PI_2;
        sb.set_car(
            0,
            &CarPose {
                position_m: [5.0, 0.0, 12.0],
                heading_rad: heading,
                displacement_m: [0.0, 0.01, -0.02],
                rotation_rad: [0.05, 0.0, 0.0],
            },
        )
        .unwrap();
        let cube = sb.frame(0).entities[1].cubes[0];
        // Heading 90°: the car's left (+y) points to world -x.
        assert!((cube.pose.position.x - (5.0 - 0.1)).abs() < 1e-14);
        assert!(cube.pose.position.y.abs() < 1e-14);
        assert!((cube.pose.position.z - 11.8).abs() < 1e-14);
        let want = rot_z(heading) * rot_x(0.05);
        assert!((matrix(cube.pose.orientation) - want).amax() < 8.0 * f64::EPSILON);
        assert_eq!(cube.size.x, 15.0);
        assert!(sb.set_car(1, &CarPose::default()).is_err());
        assert_eq!(sb.car_pose(0), Some(cube.pose));
    }

    #[test]
    fn piers_and_ground_are_static_entities_after_the_cars() {
        let car = CarGeometry {
            id: "c1".into(),
            size_m: [15.0, 3.0, 3.5],
        };
        let pier = PierLine {
            base_m: [22.0, 0.0, 0.0],
            top_m: [22.0, 0.0, 8.0],
            width_m: 1.8,
        };
        let ground = GroundGeometry {
            x_m: [-10.0, 50.0],
            width_m: 30.0,
            z_m: 0.0,
        };
        let mut sb = SceneBuilder::new(SceneStyle::default(), vec![two_node_beam()], &[car])
            .with_surroundings(&[pier], Some(ground));
        // The car keeps its index; the piers and the ground are not cars.
        sb.set_car(0, &CarPose::default()).unwrap();
        assert!(sb.set_car(1, &CarPose::default()).is_err());
        assert!(sb.car_pose(1).is_none());
        let u = sb.frame(0);
        let ids: Vec<&str> = u.entities.iter().map(|e| e.id.as_str()).collect();
        assert_eq!(ids, ["beam/b1", "car/c1", "piers", "ground"]);
        let p = &u.entities[2].lines[0];
        assert_eq!((p.points[0].z, p.points[1].z, p.thickness), (0.0, 8.0, 1.8));
        let g = u.entities[3].cubes[0];
        // Top face of the ground box at z = 0, spanning the x range.
        assert!((g.pose.position.z + 0.5 * g.size.z).abs() < 1e-15);
        assert_eq!((g.pose.position.x, g.size.x), (20.0, 60.0));
    }
}

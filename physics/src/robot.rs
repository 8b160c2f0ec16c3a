//! The robot in the engine: construction from a plan's robot and start, the fixed step, the
//! servo set-points, the contact forces, and the hal traits.

use hexapose::hal::{
    self, AttitudeSensor, ErrorType, ImuReading, Instant, JointActuators, JointSensors,
};
use hexapose::nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use hexapose::{
    Attitude, DriverFault, Error, LegMotion, MassProperties, Plane, PosturePlan, Robot,
};
use rapier3d_f64::math::{Pose, Rotation, Vector};
use rapier3d_f64::prelude::MassProperties as EngineMass;
use rapier3d_f64::prelude::{
    ColliderBuilder, ColliderHandle, FrictionModel, GenericJoint, GenericJointBuilder, Group,
    ImpulseJointHandle, InteractionGroups, InteractionTestMode, JointAxesMask, JointAxis,
    MotorModel, PhysicsWorld, RigidBodyBuilder, RigidBodyHandle,
};

use crate::config::PhysicsConfig;
use crate::imu::Imu;

/// A vector of the library (nalgebra) as one of the engine (glam).
pub(crate) fn to_engine(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// A vector of the engine as one of the library.
pub(crate) fn to_lib(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

fn rot_to_engine(q: &UnitQuaternion<f64>) -> Rotation {
    Rotation::from_xyzw(q.i, q.j, q.k, q.w)
}

fn rot_to_lib(q: &Rotation) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q.w, q.x, q.y, q.z))
}

/// The rotation about z by `a`.
fn rz(a: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), a)
}

/// The rotation about y by `a`.
fn ry(a: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::y_axis(), a)
}

/// The side of the square pad under each footing (m).
pub const PAD_SIZE: f64 = 0.05;

/// How far below the ground plane the floor lies when the ground is made of pads (m).
pub const FLOOR_DROP: f64 = 0.05;

/// One foot's contact with the ground at one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootContact {
    /// The normal force (N) the ground exerts on the foot (zero when it does not touch).
    pub normal_force: f64,
    /// The friction force's magnitude (N).
    pub friction_force: f64,
    /// Where the force acts, on the ground surface, in W (m); the foot sphere's lowest point
    /// when it does not touch.
    pub point: Vector3<f64>,
}

/// Why the hal traits failed: never, the engine has no bus; the type exists for the traits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PhysicsFault {}

impl hal::Error for PhysicsFault {
    fn kind(&self) -> DriverFault {
        match *self {}
    }
}

/// The hexapod (any `N` legs) as rigid bodies in rapier3d: a body, three links per leg joined by
/// motorised revolute joints, a foot sphere at each tibia's end, and the ground: boxes parallel
/// to the plan's ground plane whose top faces lie a foot radius below the foot centres they
/// carry (so a foot sphere's centre, the kinematic foot point, rests where the plan puts it);
/// see [`PhysicsRobot::from_plan`].
///
/// The world frame is the library's W: z up, origin at the body origin at the start.
pub struct PhysicsRobot<const N: usize> {
    world: PhysicsWorld,
    robot: Robot<f64, N>,
    config: PhysicsConfig,
    body: RigidBodyHandle,
    links: [[RigidBodyHandle; 3]; N],
    joints: [[ImpulseJointHandle; 3]; N],
    feet: [ColliderHandle; N],
    ground: Vec<ColliderHandle>,
    plane: Plane<f64>,
    steps: u64,
    command: [LegMotion<f64>; N],
    set_point: [[f64; 3]; N],
    torque: [[f64; 3]; N],
    contacts: [FootContact; N],
    imu: Imu,
}

impl<const N: usize> core::fmt::Debug for PhysicsRobot<N> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("PhysicsRobot")
            .field("time", &self.time())
            .field("config", &self.config)
            .finish_non_exhaustive()
    }
}

impl<const N: usize> PhysicsRobot<N> {
    /// The robot of `plan`, standing at the plan's start: body at the start attitude with its
    /// origin at W's origin, joints at the plan's start angles, at rest, servos holding them.
    ///
    /// The ground is the plan's ground plane where the plan's feet go: a footing (a pad
    /// [`PAD_SIZE`] square, parallel to the plane) under every grounded foot at the start, at
    /// that foot's own height, and one at every follower's foothold; and a floor
    /// [`FLOOR_DROP`] below the plane that catches a falling robot. The paper's measured stance
    /// does not put its four grounded feet on one plane (leg 1's foot is 14 mm below the plane
    /// of the support feet 2, 3 and 6), so one flat ground would lift or bury a foot.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] from [`PhysicsConfig::validate`], and the plan's sampling
    /// errors.
    pub fn from_plan<P: hexapose::Profile<f64>>(
        plan: &PosturePlan<f64, N, P>,
        config: PhysicsConfig,
    ) -> Result<Self, Error> {
        let start = plan.sample(0.0)?;
        let joints = start.legs.map(|m| m.joints);
        let mut footings: Vec<Vector3<f64>> = (0..N)
            .filter(|&i| plan.request().grounded[i])
            .map(|i| start.feet[i])
            .collect();
        footings.extend(plan.footholds().iter().flatten().copied());
        Self::new(
            plan.robot(),
            &joints,
            start.attitude,
            plan.ground(),
            &footings,
            config,
        )
    }

    /// A robot with its body at `attitude` (origin at W's origin) and its legs at `joints`.
    /// With no `footings` the ground is the plane `ground` itself (the foot centres rest on
    /// it); otherwise it is a pad at each footing (a foot centre's position, W) and a floor
    /// [`FLOOR_DROP`] below the plane.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] from [`PhysicsConfig::validate`].
    pub fn new(
        robot: &Robot<f64, N>,
        joints: &[Vector3<f64>; N],
        attitude: Attitude<f64>,
        ground: &Plane<f64>,
        footings: &[Vector3<f64>],
        config: PhysicsConfig,
    ) -> Result<Self, Error> {
        config.validate()?;
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -config.gravity);
        world.integration_parameters.dt = config.timestep;
        world.integration_parameters.num_solver_iterations = config.solver_iterations;
        // One Coulomb friction constraint per contact point (the default groups them).
        world.integration_parameters.friction_model = FrictionModel::Coulomb;

        // Collision groups: the ground (group 1) meets the robot (group 2); robot parts never
        // meet each other.
        let robot_groups =
            InteractionGroups::new(Group::GROUP_2, Group::GROUP_1, InteractionTestMode::And);
        let ground_groups =
            InteractionGroups::new(Group::GROUP_1, Group::GROUP_2, InteractionTestMode::And);

        // The ground: boxes parallel to the plane, their top faces a foot radius below the
        // foot centres they carry.
        let n = ground.normal;
        let tilt = UnitQuaternion::rotation_between(&Vector3::z(), &n)
            .unwrap_or_else(UnitQuaternion::identity);
        let mut ground_handles = Vec::with_capacity(footings.len() + 1);
        let floor_drop = if footings.is_empty() { 0.0 } else { FLOOR_DROP };
        let mut add_box = |top: Vector3<f64>, half: f64, thick: f64| {
            let centre = top - n * (config.foot_radius + thick / 2.0);
            let c = ColliderBuilder::cuboid(half, half, thick / 2.0)
                .position(Pose::from_parts(to_engine(&centre), rot_to_engine(&tilt)))
                .friction(config.friction)
                .collision_groups(ground_groups)
                .build();
            ground_handles.push(world.insert_collider(c, None));
        };
        add_box(ground.point - n * floor_drop, 5.0, 0.1);
        for f in footings {
            add_box(*f, PAD_SIZE / 2.0, 0.02);
        }
        // The body.
        let r_body = attitude.quaternion();
        let mp = config.body;
        let inertia = mp.inertia;
        let body_mass = EngineMass::with_inertia_matrix(
            to_engine(&mp.com_offset),
            mp.mass,
            rapier3d_f64::math::Matrix::from_cols(
                to_engine(&inertia.column(0).into_owned()),
                to_engine(&inertia.column(1).into_owned()),
                to_engine(&inertia.column(2).into_owned()),
            ),
        );
        let body = world.insert_body(
            RigidBodyBuilder::dynamic()
                .pose(Pose::from_parts(Vector::ZERO, rot_to_engine(&r_body)))
                .additional_mass_properties(body_mass)
                .can_sleep(false)
                .build(),
        );
        let [bx, by, bz] = config.body_size;
        world.insert_collider(
            ColliderBuilder::cuboid(bx / 2.0, by / 2.0, bz / 2.0)
                .density(0.0)
                .friction(config.friction)
                .collision_groups(robot_groups)
                .build(),
            Some(body),
        );

        let placeholder_body = body;
        let mut links = [[placeholder_body; 3]; N];
        let mut joint_handles: Vec<[ImpulseJointHandle; 3]> = Vec::with_capacity(N);
        let mut feet = Vec::with_capacity(N);
        let masses = [config.links.coxa, config.links.femur, config.links.tibia];
        for (i, leg) in robot.legs().iter().enumerate() {
            let spec = leg.spec();
            let sigma = leg.side_sign();
            let mount = Vector3::from(spec.mount);
            let l = [spec.links.coxa, spec.links.femur, spec.links.tibia];
            let q = joints[i];
            let phi = spec.mount_yaw + sigma * q.x;
            // Link frames in B: x along the link (see the crate's Eq. 1): the coxa turned by φ
            // about z, the femur and tibia pitched by θ2 and θ2 + θ3 about −y of the leg plane.
            let frames_b = [rz(phi), rz(phi) * ry(-q.y), rz(phi) * ry(-(q.y + q.z))];
            let mut origin_b = mount;
            let mut handles = [body; 3];
            for k in 0..3 {
                let rot_w = r_body * frames_b[k];
                let pos_w = r_body * origin_b;
                let (m, len, rad) = (masses[k], l[k], config.link_radius);
                let axial = m * rad * rad / 2.0;
                let transverse = m * (3.0 * rad * rad + len * len) / 12.0;
                let mprops = EngineMass::new(
                    Vector::new(len / 2.0, 0.0, 0.0),
                    m,
                    Vector::new(axial, transverse, transverse),
                );
                let h = world.insert_body(
                    RigidBodyBuilder::dynamic()
                        .pose(Pose::from_parts(to_engine(&pos_w), rot_to_engine(&rot_w)))
                        .additional_mass_properties(mprops)
                        .can_sleep(false)
                        .build(),
                );
                handles[k] = h;
                origin_b += frames_b[k] * Vector3::new(len, 0.0, 0.0);
            }
            // The joints. Joint frames map the revolute joint's free axis (its local x) onto the
            // joint axis: σ·z for the heel (θ1 > 0 swings the foot forward on either side),
            // −y of the leg plane for hip and knee (θ > 0 lifts). At zero angles the two frames
            // coincide, so the engine's joint angle is the library's θ.
            let to_heel_axis = ry(-sigma * core::f64::consts::FRAC_PI_2);
            let to_pitch_axis = rz(-core::f64::consts::FRAC_PI_2);
            let frame = |t: Vector3<f64>, r: UnitQuaternion<f64>| {
                Pose::from_parts(to_engine(&t), rot_to_engine(&r))
            };
            let servo = config.servo;
            let make = |f1: Pose, f2: Pose, target: f64| -> GenericJoint {
                GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
                    .local_frame1(f1)
                    .local_frame2(f2)
                    .contacts_enabled(false)
                    .motor_model(JointAxis::AngX, MotorModel::ForceBased)
                    .motor_position(JointAxis::AngX, target, servo.stiffness, servo.damping)
                    .motor_max_force(JointAxis::AngX, servo.max_torque)
                    .build()
            };
            let j0 = make(
                frame(mount, rz(spec.mount_yaw) * to_heel_axis),
                frame(Vector3::zeros(), to_heel_axis),
                q.x,
            );
            let j1 = make(
                frame(Vector3::new(l[0], 0.0, 0.0), to_pitch_axis),
                frame(Vector3::zeros(), to_pitch_axis),
                q.y,
            );
            let j2 = make(
                frame(Vector3::new(l[1], 0.0, 0.0), to_pitch_axis),
                frame(Vector3::zeros(), to_pitch_axis),
                q.z,
            );
            let h0 = world.impulse_joints.insert(body, handles[0], j0, true);
            let h1 = world
                .impulse_joints
                .insert(handles[0], handles[1], j1, true);
            let h2 = world
                .impulse_joints
                .insert(handles[1], handles[2], j2, true);
            joint_handles.push([h0, h1, h2]);
            let foot = world.insert_collider(
                ColliderBuilder::ball(config.foot_radius)
                    .translation(Vector::new(l[2], 0.0, 0.0))
                    .density(0.0)
                    .friction(config.friction)
                    .collision_groups(robot_groups)
                    .build(),
                Some(handles[2]),
            );
            feet.push(foot);
            links[i] = handles;
        }
        let joints_arr: [[ImpulseJointHandle; 3]; N] = joint_handles
            .try_into()
            .map_err(|_| Error::Degenerate { what: "leg count" })?;
        let feet_arr: [ColliderHandle; N] = feet
            .try_into()
            .map_err(|_| Error::Degenerate { what: "leg count" })?;
        let command = core::array::from_fn(|i| LegMotion {
            joints: joints[i],
            rates: Vector3::zeros(),
        });
        let set_point = core::array::from_fn(|i| [joints[i].x, joints[i].y, joints[i].z]);
        let imu = Imu::new(config.imu);
        let mut me = PhysicsRobot {
            world,
            robot: *robot,
            config,
            body,
            links,
            joints: joints_arr,
            feet: feet_arr,
            ground: ground_handles,
            plane: *ground,
            steps: 0,
            command,
            set_point,
            torque: [[0.0; 3]; N],
            contacts: [FootContact {
                normal_force: 0.0,
                friction_force: 0.0,
                point: Vector3::zeros(),
            }; N],
            imu,
        };
        me.update_contacts();
        let (att, gyro) = (me.body_attitude(), me.body_gyro());
        me.imu.sample(0.0, att, gyro);
        Ok(me)
    }

    /// The configuration.
    pub fn config(&self) -> &PhysicsConfig {
        &self.config
    }

    /// The robot description.
    pub fn robot(&self) -> &Robot<f64, N> {
        &self.robot
    }

    /// The ground plane the foot centres rest on (the plan's ground).
    pub fn ground(&self) -> &Plane<f64> {
        &self.plane
    }

    /// The simulated time (s).
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.config.timestep
    }

    /// The simulated time as an [`Instant`] on the controller's clock (whole microseconds,
    /// which a 1 ms step hits exactly).
    pub fn now(&self) -> Instant {
        Instant::from_nanos((self.time() * 1e9).round() as u64)
    }

    /// One engine step: the servo set-points slew toward the command, the motors take them,
    /// the world steps, then the contacts and the IMU are updated.
    pub fn step(&mut self) {
        let dt = self.config.timestep;
        for i in 0..N {
            let lim = self.robot.legs()[i].limits();
            let lims = [&lim.coxa, &lim.femur, &lim.tibia];
            for k in 0..3 {
                let rate = self.config.servo.max_rate.unwrap_or(lims[k].max_rate);
                let goal = self.command[i].joints[k];
                let sp = &mut self.set_point[i][k];
                *sp += (goal - *sp).clamp(-rate * dt, rate * dt);
                let ff = self.command[i].rates[k].clamp(-rate, rate);
                let s = self.config.servo;
                if let Some(j) = self.world.impulse_joints.get_mut(self.joints[i][k], false) {
                    j.data
                        .set_motor(JointAxis::AngX, *sp, ff, s.stiffness, s.damping);
                }
            }
        }
        self.world.step();
        self.steps += 1;
        // The servo law at the new state, clamped to the stall torque: the torque the motor
        // applies (the engine solves the same law implicitly).
        let angles = self.joint_angles();
        let rates = self.joint_rates();
        let s = self.config.servo;
        for i in 0..N {
            for k in 0..3 {
                let sp = self.set_point[i][k];
                let ff = self.command[i].rates[k];
                let tau = s.stiffness * (sp - angles[i][k]) + s.damping * (ff - rates[i][k]);
                self.torque[i][k] = tau.clamp(-s.max_torque, s.max_torque);
            }
        }
        self.update_contacts();
        let (t, att, gyro) = (self.time(), self.body_attitude(), self.body_gyro());
        self.imu.sample(t, att, gyro);
    }

    /// Steps until the simulated time reaches `t` (s) (to the step at or after it).
    pub fn advance_to(&mut self, t: f64) {
        while self.time() + 1e-9 < t {
            self.step();
        }
    }

    fn update_contacts(&mut self) {
        let dt = self.config.timestep;
        for i in 0..N {
            let foot = self.feet[i];
            let mut normal = 0.0;
            let mut friction = 0.0;
            let mut moment = Vector3::zeros();
            for &g in &self.ground {
                let Some(pair) = self.world.narrow_phase.contact_pair(g, foot) else {
                    continue;
                };
                let ground_first = pair.collider1 == g;
                let (c1, c2) = (pair.collider1, pair.collider2);
                let pose1 = self.world.colliders.get(c1).map(|c| *c.position());
                let pose2 = self.world.colliders.get(c2).map(|c| *c.position());
                for m in pair.manifolds() {
                    for p in &m.points {
                        let fnorm = p.data.impulse / dt;
                        let ft = p.data.tangent_impulse;
                        let ft = (ft.x * ft.x + ft.y * ft.y).sqrt() / dt;
                        let world_point = if ground_first {
                            pose1.map(|q| q.transform_point(p.local_p1))
                        } else {
                            pose2.map(|q| q.transform_point(p.local_p2))
                        };
                        if let Some(wp) = world_point {
                            if fnorm > 0.0 {
                                normal += fnorm;
                                friction += ft;
                                moment += to_lib(wp) * fnorm;
                            }
                        }
                    }
                }
            }
            let point = if normal > 0.0 {
                moment / normal
            } else {
                self.foot_position(i) - self.plane.normal * self.config.foot_radius
            };
            self.contacts[i] = FootContact {
                normal_force: normal,
                friction_force: friction,
                point,
            };
        }
    }

    /// Every foot's contact at the last step.
    pub fn contacts(&self) -> &[FootContact; N] {
        &self.contacts
    }

    /// The measured centre of pressure: the normal forces' weighted mean of the contact points,
    /// moved up by the foot radius onto the plan's ground plane (where the planner's CoP lies);
    /// `None` when no foot touches.
    pub fn centre_of_pressure(&self) -> Option<Vector3<f64>> {
        let total: f64 = self.contacts.iter().map(|c| c.normal_force).sum();
        if total <= 0.0 {
            return None;
        }
        let p = self
            .contacts
            .iter()
            .fold(Vector3::zeros(), |a, c| a + c.point * c.normal_force)
            / total;
        Some(self.plane.project(&p))
    }

    /// The static centre of pressure of the whole robot (legs included): its CoM projected
    /// along gravity onto the contact surface (the ground plane a foot radius lower), then
    /// moved along the normal onto the plan's plane, as [`centre_of_pressure`](Self::centre_of_pressure)
    /// is. At rest the measured CoP is this point.
    pub fn static_pressure_centre(&self) -> Vector3<f64> {
        let n = self.plane.normal;
        let r = self.config.foot_radius;
        let contact = Plane {
            normal: n,
            point: self.plane.point - n * r,
        };
        contact.project_vertically(&self.centre_of_mass()) + n * r
    }

    /// The whole robot's centre of mass (body and every link) in W (m).
    pub fn centre_of_mass(&self) -> Vector3<f64> {
        let (m, s) = self
            .mass_elements()
            .iter()
            .fold((0.0, Vector3::zeros()), |(m, s), (mi, ci, _)| {
                (m + mi, s + ci * *mi)
            });
        s / m
    }

    /// The whole robot's mass properties (body, load and every link) in the form the planner
    /// takes, in the body frame at the present pose: total mass, inertia about the whole CoM,
    /// and the whole CoM's offset from the body origin. The planner neglects the legs' masses;
    /// giving it these tells it where the real robot's mass is (the legs' share as it stands
    /// now: they move a little during a maneuver).
    pub fn whole_mass_properties(&self) -> MassProperties<f64> {
        let com = self.centre_of_mass();
        let mut mass = 0.0;
        let mut inertia = Matrix3::zeros();
        for (m, c, i) in self.mass_elements() {
            let d = c - com;
            // Parallel axis: m·(|d|²·1 − d·dᵀ).
            inertia += i + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * m;
            mass += m;
        }
        let rb = self.body_rotation().to_rotation_matrix().into_inner();
        let inertia_b = rb.transpose() * inertia * rb;
        MassProperties {
            mass,
            inertia: (inertia_b + inertia_b.transpose()) / 2.0,
            com_offset: rb.transpose() * (com - self.body_position()),
        }
    }

    /// Every rigid body's mass (kg), CoM in W (m) and inertia about its CoM in W (kg·m²), from
    /// the configuration and the bodies' present poses.
    fn mass_elements(&self) -> Vec<(f64, Vector3<f64>, Matrix3<f64>)> {
        let mut out = Vec::with_capacity(1 + 3 * N);
        let pose = |h: RigidBodyHandle| {
            self.world.bodies.get(h).map(|b| {
                let p = b.position();
                (
                    to_lib(p.translation),
                    rot_to_lib(&p.rotation).to_rotation_matrix().into_inner(),
                )
            })
        };
        if let Some((t, r)) = pose(self.body) {
            let mp = self.config.body;
            out.push((
                mp.mass,
                t + r * mp.com_offset,
                r * mp.inertia * r.transpose(),
            ));
        }
        let c = self.config;
        let masses = [c.links.coxa, c.links.femur, c.links.tibia];
        for (i, leg) in self.robot.legs().iter().enumerate() {
            let l = leg.links();
            let lens = [l.coxa, l.femur, l.tibia];
            for k in 0..3 {
                if let Some((t, r)) = pose(self.links[i][k]) {
                    let (m, len, rad) = (masses[k], lens[k], c.link_radius);
                    let axial = m * rad * rad / 2.0;
                    let transverse = m * (3.0 * rad * rad + len * len) / 12.0;
                    let local =
                        Matrix3::from_diagonal(&Vector3::new(axial, transverse, transverse));
                    out.push((
                        m,
                        t + r * Vector3::new(len / 2.0, 0.0, 0.0),
                        r * local * r.transpose(),
                    ));
                }
            }
        }
        out
    }

    /// The body's rotation body → world.
    pub fn body_rotation(&self) -> UnitQuaternion<f64> {
        self.world
            .bodies
            .get(self.body)
            .map_or(UnitQuaternion::identity(), |b| rot_to_lib(b.rotation()))
    }

    /// The body's attitude E (rad).
    pub fn body_attitude(&self) -> Attitude<f64> {
        Attitude::from_quaternion(&self.body_rotation())
    }

    /// The body origin's position in W (m).
    pub fn body_position(&self) -> Vector3<f64> {
        self.world
            .bodies
            .get(self.body)
            .map_or(Vector3::zeros(), |b| to_lib(b.translation()))
    }

    /// The body's angular velocity in W (rad/s).
    pub fn body_omega(&self) -> Vector3<f64> {
        self.world
            .bodies
            .get(self.body)
            .map_or(Vector3::zeros(), |b| to_lib(b.angvel()))
    }

    /// The body's angular velocity in the body frame (rad/s), what a gyro measures.
    pub fn body_gyro(&self) -> Vector3<f64> {
        self.body_rotation().inverse() * self.body_omega()
    }

    /// The body's Euler rates (rad/s), `None` at gimbal lock.
    pub fn body_attitude_rates(&self) -> Option<Attitude<f64>> {
        let e = self.body_attitude();
        let m: Matrix3<f64> = e.euler_rate_matrix();
        m.try_inverse()
            .map(|inv| Attitude::from_vector(&(inv * self.body_omega())))
    }

    /// Foot `i`'s kinematic foot point (the foot sphere's centre) in W (m).
    pub fn foot_position(&self, i: usize) -> Vector3<f64> {
        let len = self.robot.legs()[i].links().tibia;
        self.world
            .bodies
            .get(self.links[i][2])
            .map_or(Vector3::zeros(), |b| {
                to_lib(b.position().transform_point(Vector::new(len, 0.0, 0.0)))
            })
    }

    /// The sliding velocity of foot `i` over the ground at its contact point (m/s): the foot
    /// material's velocity there, less its component along the ground normal. A ball foot that
    /// rolls has none, though its centre moves.
    pub fn foot_slip_velocity(&self, i: usize) -> Vector3<f64> {
        let p = self.contacts[i].point;
        let v = self
            .world
            .bodies
            .get(self.links[i][2])
            .map_or(Vector3::zeros(), |b| {
                to_lib(b.velocity_at_point(to_engine(&p)))
            });
        let n = self.plane.normal;
        v - n * n.dot(&v)
    }

    /// Every joint's angle (rad), measured from the link bodies' rotations.
    pub fn joint_angles(&self) -> [[f64; 3]; N] {
        let mut out = [[0.0; 3]; N];
        for i in 0..N {
            for k in 0..3 {
                let Some(j) = self.world.impulse_joints.get(self.joints[i][k]) else {
                    continue;
                };
                let (Some(b1), Some(b2)) = (
                    self.world.bodies.get(j.body1()),
                    self.world.bodies.get(j.body2()),
                ) else {
                    continue;
                };
                let r1 = *b1.rotation() * j.data.local_frame1.rotation;
                let r2 = *b2.rotation() * j.data.local_frame2.rotation;
                let rel = r1.inverse() * r2;
                let a = 2.0 * rel.x.clamp(-1.0, 1.0).asin();
                out[i][k] = if r1.dot(r2) < 0.0 { -a } else { a };
            }
        }
        out
    }

    /// Every joint's rate (rad/s): the relative angular velocity of its two links about the
    /// joint axis.
    pub fn joint_rates(&self) -> [[f64; 3]; N] {
        let mut out = [[0.0; 3]; N];
        for i in 0..N {
            for k in 0..3 {
                let Some(j) = self.world.impulse_joints.get(self.joints[i][k]) else {
                    continue;
                };
                let (Some(b1), Some(b2)) = (
                    self.world.bodies.get(j.body1()),
                    self.world.bodies.get(j.body2()),
                ) else {
                    continue;
                };
                let axis = (*b1.rotation() * j.data.local_frame1.rotation) * Vector::X;
                out[i][k] = (b2.angvel() - b1.angvel()).dot(axis);
            }
        }
        out
    }

    /// Every joint's servo torque at the last step (N·m).
    pub fn joint_torques(&self) -> &[[f64; 3]; N] {
        &self.torque
    }
}

impl<const N: usize> ErrorType for PhysicsRobot<N> {
    type Error = PhysicsFault;
}

impl<const N: usize> JointActuators<f64, N> for PhysicsRobot<N> {
    fn write_joints(&mut self, targets: &[LegMotion<f64>; N]) -> Result<(), PhysicsFault> {
        self.command = *targets;
        Ok(())
    }
}

impl<const N: usize> JointSensors<f64, N> for PhysicsRobot<N> {
    fn read_joints(&mut self) -> Result<[Vector3<f64>; N], PhysicsFault> {
        Ok(self.joint_angles().map(Vector3::from))
    }
}

impl<const N: usize> AttitudeSensor<f64> for PhysicsRobot<N> {
    fn read_attitude(&mut self) -> Result<ImuReading<f64>, PhysicsFault> {
        Ok(self.imu.read(self.time()))
    }
}

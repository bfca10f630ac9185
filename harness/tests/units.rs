//! Unit tests of the harness library (record/replay and the soak's energy),
//! kept out of the library so that `cargo test` compiles the harness's scene
//! code once per profile.

mod replay {
    use smolpbd::scenes::Scene;
    use smolpbd::{ScalarKind, Vec3, World, WorldConfig};
    use smolpbd_harness::replay::{diff, record, replay};

    #[test]
    fn a_recording_replays_with_every_hash_matching() {
        for scalar in [ScalarKind::F32, ScalarKind::Q16_16] {
            let rec = record(Scene::Chain, scalar, 95).unwrap();
            let r = replay(&rec, None).unwrap();
            assert_eq!(r.diverged_at, None, "{scalar:?}: {}", r.text);
        }
    }

    #[test]
    fn a_perturbed_replay_reports_the_frame_and_the_particle_that_moved() {
        let rec = record(Scene::Chain, ScalarKind::F32, 95).unwrap();
        let r = replay(&rec, Some(40)).unwrap();
        assert_eq!(r.diverged_at, Some(40), "{}", r.text);
        // Keyframe 60 is the first after frame 40; particle 1 is the first
        // free link (slot 0 is the pin), which got the extra impulse.
        assert!(r.text.contains("keyframe 60"), "{}", r.text);
        assert!(r.text.contains("particle 1 (gen 0): position"), "{}", r.text);
    }

    #[test]
    fn a_rigid_scene_recording_with_body_inputs_replays_and_a_perturbed_body_is_named() {
        // capsule_chain has no particles: the script's inputs are body
        // impulses, and the perturbation hits the first dynamic body
        // (slot 1; slot 0 is the static anchor).
        let rec = record(Scene::CapsuleChain, ScalarKind::F32, 95).unwrap();
        assert_eq!(replay(&rec, None).unwrap().diverged_at, None);
        let r = replay(&rec, Some(40)).unwrap();
        assert_eq!(r.diverged_at, Some(40), "{}", r.text);
        assert!(r.text.contains("keyframe 60"), "{}", r.text);
        assert!(r.text.contains("body 1 (gen 0): position."), "{}", r.text);
        assert!(r.text.contains("body 1 (gen 0): orientation."), "{}", r.text);
    }

    #[test]
    fn the_diff_names_the_body_field_and_the_joint_field_that_differ_with_both_values() {
        use smolpbd::{BodyDesc, Frame, JointDesc, JointKind, MassProperties, Motor};
        type Wd = World<f32, 1, 1, 1, 1, 2, 2, 2>;
        let build = |speed: f32, y: f32| {
            let mut w = Wd::new(WorldConfig::default());
            let props = MassProperties::sphere(0.5, 1000.0).unwrap();
            let b = w.add_body(BodyDesc::dynamic(Vec3::new(0.0, y, 0.0), props)).unwrap();
            let motor = Motor::Velocity { speed, max_torque: 5.0 };
            let hinge = JointKind::Hinge { limits: None, motor };
            w.add_joint(JointDesc::new(hinge, Some(b), Frame::at(Vec3::ZERO), None, Frame::at(Vec3::Y))).unwrap();
            w
        };
        let same = diff(&build(1.0, 2.0), &build(1.0, 2.0), 20);
        assert!(same.contains("no difference"), "{same}");
        let d = diff(&build(1.0, 2.0), &build(1.5, 2.5), 20);
        // The body's position.y (2 vs 2.5 with their bits) and the motor's
        // speed (1 vs 1.5), and nothing else.
        assert!(d.contains("body 0 (gen 0): position.y 2 (bits 40000000) vs 2.5 (bits 40200000)"), "{d}");
        let joint: Vec<&str> = d.lines().filter(|l| l.contains("joint 0 (gen 0)")).collect();
        assert_eq!(joint.len(), 1, "{d}");
        assert!(joint[0].contains("motor") && joint[0].contains("speed 1.0 vs 1.5"), "{d}");
        assert_eq!(d.lines().count(), 2, "{d}");
    }

    #[test]
    fn a_damaged_recording_is_an_error_or_a_divergence_never_a_match() {
        let rec = record(Scene::Chain, ScalarKind::F32, 35).unwrap();
        // Cut anywhere: an error (truncated), never "all hashes match".
        for len in [0, 3, 10, rec.len() / 2, rec.len() - 1] {
            assert!(replay(&rec[..len], None).is_err(), "cut to {len}");
        }
        // A flipped bit in the last frame's hash is a divergence at that frame.
        let mut bad = rec.clone();
        let last_hash = bad.len() - 8;
        bad[last_hash] ^= 1;
        assert_eq!(replay(&bad, None).unwrap().diverged_at, Some(35));
    }
}

mod soak {
    use smolpbd::{ParticleDesc, Vec3, World, WorldConfig, Q16, Q32};
    use smolpbd_harness::soak::{energy, quantum, view_energy, Ledger};

    #[test]
    fn bound_adds_solver_lattice_walk_and_motor_terms_as_documented() {
        // (S J, q, h s, substeps, frames since the reference, K_max,
        // motor J, travel kg·m, expected bound J), worked by hand from the
        // module doc: solver 0.05 S; lattice q/(2h²)·travel (2⁻¹⁶·480²/2 =
        // 1.7578125 per kg·m); walk 4·(2q/h)·√(substeps·frames)·K
        // (2⁻¹⁶·2·480·4·√16·3 = 0.703125); motor as given. Tolerance 1e-12.
        let q = 2f64.powi(-16);
        let table = [
            (10.0, q, 1.0 / 480.0, 8, 0, 0.0, 0.0, 0.0, 0.5),
            (1.0, q, 1.0 / 480.0, 8, 0, 0.0, 0.0, 1.0, 0.05 + 1.7578125),
            (1.0, q, 1.0 / 480.0, 8, 2, 3.0, 0.0, 0.0, 0.05 + 0.703125),
            (1.0, q, 1.0 / 480.0, 8, 2, 3.0, 2.5, 2.0, 0.05 + 2.0 * 1.7578125 + 0.703125 + 2.5),
            (2.0, 0.0, 1.0 / 480.0, 8, 100, 9.0, 0.0, 5.0, 0.1),
        ];
        for (scale, q, h, substeps, frames, k_max, motor, travel, want) in table {
            let l = Ledger { scale, q, h, substeps, frames, k_max, motor, ..Ledger::default() };
            let got = l.bound(travel);
            assert!((got - want).abs() < 1e-12, "S={scale} q={q} n={frames}x{substeps} K={k_max}: {got}, want {want}");
        }
    }

    #[test]
    fn quantum_is_the_scalars_resolution_at_the_scenes_size() {
        // (scalar, largest |x| m, expected q): f32 spacing 2⁻²³·max(1, |x|)
        // (an upper bound on the ulp at |x|), fixed point its lsb. Exact.
        let f = f64::from(f32::EPSILON);
        let table = [
            (quantum::<f32>(0.5), f),
            (quantum::<f32>(8.0), 8.0 * f),
            (quantum::<Q16>(8.0), 2f64.powi(-16)),
            (quantum::<Q32>(1000.0), 2f64.powi(-32)),
        ];
        for (got, want) in table {
            assert_eq!(got, want);
        }
    }

    #[test]
    fn energy_is_kinetic_plus_gravitational_potential_of_finite_mass_particles() {
        // (mass kg, height m, speed m/s, expected J) with g = 9.81 m/s² down;
        // a fixed particle at 10 m moving at 5 m/s is added to each world and
        // must contribute nothing. Tolerance 1e-4 J (f32 inputs).
        let table = [(1.0, 0.0, 0.0, 0.0), (2.0, 10.0, 0.0, 196.2), (0.5, 0.0, 4.0, 4.0), (3.0, -2.0, 1.0, -57.36)];
        for (m, y, v, want) in table {
            let mut w: World<f32, 4, 1, 1> = World::new(WorldConfig::default());
            let d = ParticleDesc::new(Vec3::new(0.0, y as f32, 0.0)).with_velocity(Vec3::new(v as f32, 0.0, 0.0));
            w.add_particle(d.with_mass(m as f32)).unwrap();
            let fixed = ParticleDesc::new(Vec3::new(0.0, 10.0, 0.0)).with_velocity(Vec3::new(5.0, 0.0, 0.0)).fixed();
            w.add_particle(fixed).unwrap();
            let e = energy(&w);
            assert!((e - want).abs() < 1e-4, "m={m} y={y} v={v}: E={e}, want {want}");
        }
    }

    #[test]
    fn body_energy_counts_linear_rotational_and_potential_parts_through_the_view() {
        // A 2 m sphere-less body with explicit mass properties: (mass kg,
        // principal inertia kg·m², height m, speed m/s, spin rad/s about x,
        // expected J = ½ m v² + ½ I ω² + m g h). A static body moving at
        // 3 m/s must add nothing. Tolerance 1e-3 J (f32 inputs, the spin
        // goes through the quaternion of the body).
        let table = [
            (1.0, 1.0, 0.0, 0.0, 0.0, 0.0),
            (2.0, 0.5, 3.0, 0.0, 0.0, 58.86),
            (4.0, 2.0, 0.0, 1.5, 0.0, 4.5),
            (1.0, 0.25, 0.0, 0.0, 4.0, 2.0),
            (3.0, 1.0, -1.0, 2.0, 2.0, -29.43 + 6.0 + 2.0),
        ];
        for (m, inertia, y, v, spin, want) in table {
            let mut w: World<f32, 1, 1, 1, 1, 2> = World::new(WorldConfig::default());
            let props = smolpbd::MassProperties::new(m as f32, Vec3::splat(inertia as f32)).unwrap();
            let d = smolpbd::BodyDesc::dynamic(Vec3::new(0.0, y as f32, 0.0), props)
                .with_velocity(Vec3::new(0.0, 0.0, v as f32))
                .with_angular_velocity(Vec3::new(spin as f32, 0.0, 0.0));
            w.add_body(d).unwrap();
            w.add_body(smolpbd::BodyDesc::fixed(Vec3::Y).with_velocity(Vec3::new(3.0, 0.0, 0.0))).unwrap();
            let (direct, viewed) = (energy(&w), view_energy::<f32>(&w));
            assert!((direct - want).abs() < 1e-3, "m={m} I={inertia} y={y} v={v} w={spin}: E={direct}, want {want}");
            assert!((viewed - direct).abs() < 1e-9, "view {viewed} vs world {direct}");
        }
    }
}

mod roundtrip {
    use smolpbd::scenes::Scene;
    use smolpbd::ScalarKind;
    use smolpbd_harness::replay::roundtrip;

    /// The release-length snapshot check (`roundtrip`) passes on the chain
    /// and the stack in every scalar over a short run (CI runs it at 600
    /// steps for every scene).
    #[test]
    fn the_chain_and_the_stack_round_trip_in_every_scalar() {
        for scalar in [ScalarKind::F32, ScalarKind::Q16_16, ScalarKind::Q32_32] {
            for scene in [Scene::Chain, Scene::Stack] {
                assert_eq!(roundtrip(scene, scalar, 40), Ok(()), "{} {scalar:?}", scene.name());
            }
        }
    }
}

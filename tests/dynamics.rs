//! The MP's dynamics: the linearised model against hand values and finite differences, and the
//! rapier simulation's free vibration, energy, gear and dynamic run against it.
//! Run with `cargo test --release` (the README's test command).

mod common;

use cableloop::model::dynamics::{self, DOF};
use cableloop::model::{ContactModel, Loads, Robot, angle_diff, stability};
use cableloop::scene::Scene;
use cableloop::sim::{Config, SimWorld};
use cableloop::study::modes::{Release, modes_at, ring_down};
use cableloop::study::{Models, solve_query};
use nalgebra::{DVector, SVector, Vector2};
use rayon::prelude::*;

const CONTACTS: [ContactModel; 2] = [ContactModel::Fixed, ContactModel::Wrap];

/// The mass matrix of Table 1's split (support 10 kg at (0.05, −0.3875) m with 0.9 kg·m², drum
/// 0.5 kg at (−0.25, 0.25) with 0.002, end-effector 1.5 kg at (−0.25, 0.1) with 0.02), by hand:
/// M_pp = 12 I; M_θθ = Σ m |c|² + Σ I = 10 (0.0025 + 0.15015625) + 0.9 + 0.5 · 0.125 + 0.002
/// plus 1.5 · 0.0725 + 0.02, that is 2.6198125 kg·m²; M_pθ = m E R h = 12 (0.3, 0) at θ = 0
/// (h = (0, −0.3) and E h = (0.3, 0)); M_θφ = M_φφ = 0.002, M_θψ = M_ψψ = 0.02.
#[test]
fn mass_matrix_by_hand() {
    let scene = common::cirp2018();
    let m = dynamics::mass_matrix(&scene.mechanism.unwrap(), 0.0);
    let expected = [
        [12.0, 0.0, 3.6, 0.0, 0.0],
        [0.0, 12.0, 0.0, 0.0, 0.0],
        [3.6, 0.0, 2.6198125, 0.002, 0.02],
        [0.0, 0.0, 0.002, 0.002, 0.0],
        [0.0, 0.0, 0.02, 0.0, 0.02],
    ];
    for (a, row) in expected.iter().enumerate() {
        for (b, v) in row.iter().enumerate() {
            assert!((m[(a, b)] - v).abs() < 1e-12, "M[{a},{b}] = {}", m[(a, b)]);
        }
    }
}

/// The total potential of the articulated MP, written out here: the stability potential of
/// (p, θ, φ), the gear mesh ½ k_g (ψ − n φ)² and the load −τ ψ.
fn potential5(
    robot: &Robot,
    scene: &Scene,
    contact: ContactModel,
    q: &SVector<f64, DOF>,
    rest: &[f64],
    delta_t: f64,
) -> f64 {
    let mech = scene.mechanism.unwrap();
    let r = robot.loops[0].radius;
    let q4 = DVector::from_column_slice(&q.as_slice()[..4]);
    let v = stability::potential(robot, contact, &q4, rest, &[-r * delta_t]).unwrap();
    // The stability potential's drum is free against m_fr; here the load acts through the
    // gear: remove its −m_fr φ and add the gear and the end-effector's load.
    let v = v + (-r * delta_t) * q[3];
    let n = mech.gear_ratio;
    let tau = -r * delta_t / n;
    let e = q[4] - n * q[3];
    v + 0.5 * mech.gear_stiffness * e * e - tau * q[4]
}

/// K (the stability Hessian extended by the gear) equals central second differences of the
/// articulated MP's potential at the equilibrium, and its gradient vanishes there, for both
/// contact models; C equals Σ c_i ∇ℓ_i ∇ℓ_iᵀ with ∇ℓ_i taken by finite differences of the
/// cables' effective lengths, plus the gear's c_g.
#[test]
fn stiffness_and_damping_against_finite_differences() {
    let scene = common::cirp2018();
    let (robot, mech) = (&scene.robot, scene.mechanism.unwrap());
    for contact in CONTACTS {
        for (p_b, d) in [(scene.path.via_b[0], 20.0), (scene.path.via_b[3], 0.0)] {
            let a = modes_at(robot, &mech, contact, &p_b, d).unwrap();
            let c0 = a.config.unwrap();
            let e = a.pose.equilibrium().unwrap();
            let q0 = SVector::<f64, DOF>::from([c0.p_b.x, c0.p_b.y, c0.theta, c0.phi, c0.psi]);
            let rest: Vec<f64> = robot
                .cables
                .iter()
                .enumerate()
                .map(|(i, c)| {
                    // At φ = 0 a strand's drum term (±r φ) is zero under both models.
                    let anchor = robot.anchor(contact, i);
                    let l = anchor
                        .effective_length(&c.a_b, c.pulley.as_ref(), &p_b, e.theta, 0.0)
                        .unwrap();
                    l - e.tensions[i] / c.stiffness
                })
                .collect();
            let v = |q: &SVector<f64, DOF>| potential5(robot, &scene, contact, q, &rest, d);
            let k = dynamics::stiffness_matrix(robot, &mech, contact, &p_b, e.theta, &e.tensions)
                .unwrap();
            let kd = nalgebra::DMatrix::from_fn(DOF, DOF, |a, b| k[(a, b)]);
            let qd = DVector::from_column_slice(q0.as_slice());
            let vd = |q: &DVector<f64>| v(&SVector::<f64, DOF>::from_column_slice(q.as_slice()));
            common::assert_stationary_with_hessian(vd, &qd, &kd, &format!("{contact} {p_b}"));
            // C from finite differences of each cable's effective length.
            let c = dynamics::damping_matrix(robot, &mech, contact, &p_b, e.theta).unwrap();
            let mut expected = nalgebra::DMatrix::<f64>::zeros(DOF, DOF);
            for (i, cable) in robot.cables.iter().enumerate() {
                let anchor = robot.anchor(contact, i);
                let sr = robot.loop_of(i).map_or(0.0, |(j, side)| {
                    let r = robot.loops[j].radius;
                    if side == 0 { r } else { -r }
                });
                let len = |q: &SVector<f64, DOF>| {
                    let p = Vector2::new(q[0], q[1]);
                    let l = anchor
                        .effective_length(&cable.a_b, cable.pulley.as_ref(), &p, q[2], q[3])
                        .unwrap();
                    match anchor {
                        // A fixed strand's drum term is the stability model's ±r φ.
                        cableloop::model::Anchor::Point { .. } => l + sr * q[3],
                        _ => l,
                    }
                };
                let h = 1e-7;
                let grad: Vec<f64> = (0..DOF)
                    .map(|a| {
                        let (mut qp, mut qm) = (q0, q0);
                        qp[a] += h;
                        qm[a] -= h;
                        (len(&qp) - len(&qm)) / (2.0 * h)
                    })
                    .collect();
                for a in 0..DOF {
                    for b in 0..DOF {
                        expected[(a, b)] += cable.damping * grad[a] * grad[b];
                    }
                }
            }
            let n = mech.gear_ratio;
            let g = mech.gear_damping;
            expected[(3, 3)] += g * n * n;
            expected[(3, 4)] -= g * n;
            expected[(4, 3)] -= g * n;
            expected[(4, 4)] += g;
            for a in 0..DOF {
                for b in 0..DOF {
                    assert!(
                        (c[(a, b)] - expected[(a, b)]).abs()
                            < 1e-5 * expected[(a, b)].abs().max(1.0),
                        "{contact}: C[{a},{b}] = {} vs {}",
                        c[(a, b)],
                        expected[(a, b)]
                    );
                }
            }
        }
    }
}

/// The check, two independent codes agreeing: at the seven via points, for δt = 0 and
/// 20 N and both contact models, the simulation settles the pose on its own, is released from
/// the settled state displaced along each linearised mode (1e-5 of its largest component)
/// with every damping off, at a step with ω·dt ≤ 0.15 for that mode (the semi-implicit Euler
/// frequency error (ω·dt)²/24 then stays below 0.1 %), and its frequency — from the zero
/// crossings of the modal coordinate over 10 periods — equals the eigenvalue's within 0.5 %.
#[test]
fn free_vibration_matches_the_linearised_frequencies() {
    let scene = common::cirp2018();
    let cases: Vec<(ContactModel, Vector2<f64>, f64, usize)> = CONTACTS
        .iter()
        .flat_map(|&c| {
            scene.path.via_b.iter().flat_map(move |&v| {
                [0.0, 20.0]
                    .into_iter()
                    .flat_map(move |d| (0..DOF).map(move |m| (c, v, d, m)))
            })
        })
        .collect();
    let results: Vec<(ContactModel, Vector2<f64>, f64, usize, f64, f64)> = cases
        .par_iter()
        .map(|&(contact, v, d, mode)| {
            let release = Release {
                mode,
                amplitude: 1e-5,
                duration: None,
                damping: false,
                timestep: None,
                every: usize::MAX,
            };
            let modes = modes_at(
                &scene.robot,
                scene.mechanism.as_ref().unwrap(),
                contact,
                &v,
                d,
            )
            .unwrap();
            let mut r = ring_down(&scene, modes, &v, &Loads::every(d), &release, &|| {}).unwrap();
            // 10 periods suffice.
            let periods = 10.0 / (r.linearised_hz() * r.timestep);
            r.eta.truncate(periods as usize + 1);
            (
                contact,
                v,
                d,
                mode,
                r.linearised_hz(),
                r.measured_hz().unwrap(),
            )
        })
        .collect();
    let mut worst: f64 = 0.0;
    for (contact, v, d, mode, lin, sim) in &results {
        let err = (sim / lin - 1.0).abs();
        worst = worst.max(err);
        assert!(
            err < 5e-3,
            "{contact} P = {v:?} δt = {d}: mode {} linearised {lin} Hz, simulated {sim} Hz",
            mode + 1
        );
    }
    let freqs: Vec<f64> = results.iter().take(DOF).map(|r| r.4).collect();
    eprintln!(
        "free vibration: worst |f_sim / f_lin − 1| = {worst:.2e} over {} modes; V1 fixed 0 N: {freqs:?} Hz",
        results.len()
    );
}

/// The energy of the undamped simulation over 100 periods of the slowest mode, released from
/// it at the scene's time step (1 ms). The bound: for ẍ = −ω² x, the semi-implicit Euler step
/// (v ← v − dt ω² x, then x ← x + dt v) keeps H̃ = ½ v² + ½ ω² x² − ½ dt ω² x v exactly
/// constant, so the energy E = ½ v² + ½ ω² x² = H̃ + ½ dt ω² x v oscillates about H̃ with
/// |x v| ≤ E/ω (AM–GM), i.e. within ±½ ω dt E; two instants differ by at most ω dt E. Released
/// in mode 1, E − E₀ must stay within ω₁ dt of the mode's energy (0.66 % here), and the mean
/// over the last 10 periods must equal that over the first 10 (no secular drift) to a tenth of
/// that bound.
#[test]
fn energy_stays_within_the_integrators_bound_without_drift() {
    let scene = common::cirp2018();
    let v1 = scene.path.via_b[0];
    let probe = modes_at(
        &scene.robot,
        &scene.mechanism.unwrap(),
        ContactModel::Fixed,
        &v1,
        20.0,
    )
    .unwrap();
    let omega = probe.modes.unwrap().omega[0];
    let dt = scene.simulation.timestep.get();
    let period = std::f64::consts::TAU / omega;
    let release = Release {
        mode: 0,
        amplitude: 1e-3,
        duration: Some(100.0 * period),
        damping: false,
        timestep: Some(dt),
        every: 1,
    };
    let modes = modes_at(
        &scene.robot,
        scene.mechanism.as_ref().unwrap(),
        ContactModel::Fixed,
        &v1,
        20.0,
    )
    .unwrap();
    let r = ring_down(&scene, modes, &v1, &Loads::every(20.0), &release, &|| {}).unwrap();
    let energy: Vec<f64> = r.samples.iter().map(|s| s.energy.total()).collect();
    let e0 = energy[0];
    // The mode's energy: ½ ω² η₀² with mass-normalised shapes (η₀ the released amplitude's).
    let eta0 = r.samples[0].eta;
    let mode_energy = 0.5 * omega * omega * eta0 * eta0;
    let bound = omega * dt * mode_energy;
    let worst = energy.iter().map(|e| (e - e0).abs()).fold(0.0, f64::max);
    let per = (period / dt) as usize;
    let mean = |s: &[f64]| s.iter().sum::<f64>() / s.len() as f64;
    let drift = mean(&energy[energy.len() - 10 * per..]) - mean(&energy[..10 * per]);
    eprintln!(
        "energy: ω₁ = {omega:.3} rad/s, mode energy {mode_energy:.3e} J, max |E − E₀| = {worst:.3e} J \
         ({:.3} of the bound {bound:.3e} J), drift of the mean over 100 periods {drift:.3e} J \
         ({:.3} of the bound)",
        worst / bound,
        drift.abs() / bound
    );
    assert!(
        worst <= bound,
        "max |E − E₀| {worst:e} J over the bound {bound:e} J"
    );
    assert!(
        drift.abs() <= 0.1 * bound,
        "drift {drift:e} J (bound {bound:e} J)"
    );
}

/// The gear alone: gravity off and every cable slack, the gear mesh starts with an error of
/// 0.01 rad and an error rate of 2 rad/s. Its torques on the three bodies sum to zero, so the
/// total angular momentum is conserved (to 1e-9 of itself), while the error obeys
/// ë = −μ (k e + c ė) with the mobility μ = 1/I_e + n²/I_d + (1 − n)²/I_c, I_c being the
/// support's inertia with the drum's and end-effector's masses carried on it, about the MP's
/// centre of mass (the parallel-axis sum of the three parts): a damped oscillator whose
/// amplitude decays at μ c / 2 and rings at √(μ k − (μ c / 2)²). The support's term is 0.84 %
/// of μ here; the tolerances (0.6 % on the decay, 0.3 % on the ringing) are tighter than what
/// leaving it out would move the predictions by, which the test checks too: without that term
/// the prediction misses the measurement by more than the tolerance.
#[test]
fn the_gear_error_decays_as_its_stiffness_damping_and_inertias_predict() {
    let scene = common::cirp2018();
    let mech = scene.mechanism.unwrap();
    let mut settings = scene.simulation;
    settings.timestep = cableloop::scene::values::Positive::new(1e-5).unwrap();
    let at = Config {
        p_b: Vector2::new(0.0, 1.0),
        theta: 0.0,
        phi: 0.0,
        psi: 0.01,
    };
    let mut world =
        SimWorld::new(&scene.robot, &mech, &settings, ContactModel::Fixed, &at).unwrap();
    world.set_gravity(Vector2::zeros());
    world.set_body_damping(0.0);
    for c in &mut world.cables {
        c.winch.rest_length += 100.0;
    }
    // The end-effector turning at 2 rad/s, the rest at rest: ė = 2 rad/s.
    world.set_velocities(
        [Vector2::zeros(), Vector2::zeros(), Vector2::zeros()],
        [0.0, 0.0, 2.0],
    );
    let n = mech.gear_ratio;
    let h = mech.com_p();
    let i_c: f64 = mech
        .parts()
        .iter()
        .map(|p| p.mass * (p.com_p - h).norm_squared())
        .sum::<f64>()
        + mech.support.inertia;
    let without_support = 1.0 / mech.end_effector.inertia + n * n / mech.drum.inertia;
    let mu = without_support + (1.0 - n).powi(2) / i_c;
    let (k, c) = (mech.gear_stiffness, mech.gear_damping);
    let predict = |mu: f64| {
        let decay = mu * c / 2.0;
        (decay, (mu * k - decay * decay).sqrt())
    };
    let (decay, omega_d) = predict(mu);
    let l0 = world.angular_momentum();
    let mut errors = Vec::new();
    let mut worst_l: f64 = 0.0;
    for _ in 0..3000 {
        let s = world.state().config;
        errors.push(world.gear.error(s.psi, s.phi));
        world.step().unwrap();
        worst_l = worst_l.max((world.angular_momentum() - l0).abs());
    }
    // L₀ = I_e · 2 rad/s = 0.04 kg·m²/s.
    assert!(
        worst_l <= 1e-9 * l0.abs(),
        "angular momentum changed by {worst_l:e} (L₀ = {l0})"
    );
    // Peaks of |e|: successive maxima decay as exp(−decay · t), half a period apart.
    let dt = 1e-5;
    let peaks: Vec<(f64, f64)> = (1..errors.len() - 1)
        .filter(|&k| {
            errors[k].abs() > errors[k - 1].abs() && errors[k].abs() >= errors[k + 1].abs()
        })
        .map(|k| (k as f64 * dt, errors[k].abs()))
        .collect();
    assert!(peaks.len() >= 4, "{} peaks", peaks.len());
    let (t0, a0) = peaks[0];
    let (t3, a3) = peaks[3];
    let measured_decay = (a0 / a3).ln() / (t3 - t0);
    let measured_omega = std::f64::consts::PI * 3.0 / (t3 - t0);
    eprintln!(
        "gear: decay {measured_decay:.2} /s (predicted {decay:.2}), ω_d {measured_omega:.1} rad/s \
         (predicted {omega_d:.1}), |ΔL| ≤ {worst_l:.1e}"
    );
    let (decay_tol, omega_tol) = (0.006, 0.003);
    assert!(
        (measured_decay / decay - 1.0).abs() < decay_tol,
        "decay {measured_decay} vs {decay}"
    );
    assert!(
        (measured_omega / omega_d - 1.0).abs() < omega_tol,
        "ω_d {measured_omega} vs {omega_d}"
    );
    // The support's term decides: without it both predictions miss by more than the
    // tolerances.
    let (decay_0, omega_0) = predict(without_support);
    assert!(
        (measured_decay / decay_0 - 1.0).abs() > decay_tol
            && (measured_omega / omega_0 - 1.0).abs() > omega_tol,
        "without the support's term: decay {decay_0}, ω_d {omega_0} (measured {measured_decay}, \
         {measured_omega}): the test cannot see the term"
    );
}

/// The dynamic run, with P resting 6 s at every via point: at the end of each rest the MP's θ
/// equals the quasi-static θm of the run's contact model at the measured P within 0.01°, and
/// θ − θn equals θp within 5 % — the load is seen: without it (or reversed) θ − θn would be 0
/// (or −θp) where θp is 0.24–0.41°.
#[test]
fn the_dynamic_run_rests_on_the_quasi_static_answer() {
    for contact in CONTACTS {
        let mut scene = common::cirp2018();
        scene.dynamic.duration = cableloop::scene::values::Positive::new(14.0).unwrap();
        scene.dynamic.dwell = cableloop::scene::values::NonNegative::new(6.0).unwrap();
        scene.dynamic.body_damping = cableloop::scene::values::NonNegative::new(2.0).unwrap();
        let loads = cableloop::model::Loads::every(scene.dynamic.delta_t.get());
        let run = cableloop::study::run_dynamic_study(&scene, contact, &loads, &|| {}).unwrap();
        let models = Models::approach1(contact);
        let mut checked = 0;
        for (k, s) in run.samples.iter().enumerate() {
            let next = run.samples.get(k + 1);
            // The last row of a rest: P still at the via point, about to leave it.
            let resting = s.row.resting && next.is_none_or(|n| !n.row.resting);
            if !resting {
                continue;
            }
            let q = solve_query(&scene.robot, models, &s.row.config.p_b, 20.0).unwrap();
            let (tm, tn) = (q.loaded.theta1().unwrap(), q.natural.theta1().unwrap());
            let theta = s.row.config.theta;
            let gap = angle_diff(theta, tm).to_degrees();
            assert!(
                gap.abs() < 0.01,
                "{contact} t = {}: θ − θm = {gap}°",
                s.row.time
            );
            let (tp, measured) = (angle_diff(tm, tn), angle_diff(theta, tn));
            assert!(
                (measured / tp - 1.0).abs() < 0.05,
                "{contact} t = {}: θ − θn = {}° vs θp = {}°",
                s.row.time,
                measured.to_degrees(),
                tp.to_degrees()
            );
            checked += 1;
        }
        assert_eq!(checked, scene.path.via_b.len(), "{contact}: rests checked");
    }
}

/// With rests at the via points, the end-effector's clock τ starts and stops with P: at each end
/// of every rest its rate is zero to O(h²), so ψ(τ) leaves and reaches each rest at zero speed.
/// (A clock at a constant rate between rests has dτ/dt = 1/duration there, 0.071 /s here:
/// ψ stopped dead and the drum's impulse spiked the strand tensions from 24 to 90 N on
/// `grab33_loop.toml`.)
#[test]
fn the_end_effector_clock_stops_smoothly_at_every_rest() {
    use cableloop::sim::dynamic::run_phase;
    let scene = common::cirp2018();
    let via_s = scene.path.via_s();
    let (duration, dwell, h) = (14.0, 6.0, 1e-4);
    let mut checked = 0;
    let mut t = 0.0;
    let mut last = run_phase(0.0, duration, dwell, &via_s);
    while t < duration + dwell * via_s.len() as f64 {
        t += h;
        let now = run_phase(t, duration, dwell, &via_s);
        if now.resting != last.resting {
            // A boundary: the rate on the travelling side, over one step.
            let rate = (now.tau - last.tau).abs() / h;
            assert!(rate < 1e-4, "t = {t}: dτ/dt = {rate}");
            checked += 1;
        }
        last = now;
    }
    // Each inner via point has two boundaries, the first and last one each.
    assert_eq!(checked, 2 * (via_s.len() - 1));
}

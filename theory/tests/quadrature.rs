//! The closed forms against an independent quadrature of the deposit shape, to 1e-9 relative,
//! on the grid a ∈ {0.3, 0.55, 0.81, 1, 2, 5.5} × α_r ∈ {20°, 25°, 30°}.

use crate::common;

use common::{deposit_over_r, deposit_over_z, rel, Deposit};
use talus_theory::{energy, predict, regime::Regime, volume};

const ASPECTS: [f64; 6] = [0.3, 0.55, 0.81, 1.0, 2.0, 5.5];
const ANGLES: [f64; 3] = [20.0, 25.0, 30.0];
const TOL: f64 = 1e-9;

fn check_prediction_against(q: &Deposit, a: f64, deg: f64, how: &str) {
    let p = predict(a, deg).unwrap();
    let cases = [
        ("h_f/r_i", p.h_f_over_r_i, q.h_f),
        ("r_f/r_i", p.r_f_over_r_i, q.r_f),
        ("(r_f-r_i)/r_i", p.runout_over_r_i, q.runout()),
        ("d/V^(1/3)", p.d_over_cbrt_v, q.d_over_cbrt_v(a)),
        ("dE/E_Pi", p.dissipated_fraction, q.dissipated_fraction()),
    ];
    for (name, closed, quad) in cases {
        assert!(
            rel(closed, quad) < TOL,
            "{how}: a={a}, α_r={deg}°: {name} closed {closed} vs quadrature {quad} (rel {:e})",
            rel(closed, quad)
        );
    }
    // The regime agrees unless a sits on a_t itself (a = 1 at 30°, where both shapes coincide).
    if (a - p.a_t).abs() > 1e-9 {
        assert_eq!(
            p.regime == Regime::TruncatedCone,
            q.flat_top,
            "{how}: regime at a={a}, {deg}°"
        );
    }
}

#[test]
fn prediction_matches_quadrature_over_z() {
    for deg in ANGLES {
        for a in ASPECTS {
            let q = deposit_over_z(a, deg);
            assert!(
                rel(q.v_f, q.v_i) < 1e-13,
                "volume not conserved by the root finder"
            );
            check_prediction_against(&q, a, deg, "over z");
        }
    }
}

#[test]
fn prediction_matches_quadrature_over_r() {
    for deg in ANGLES {
        for a in ASPECTS {
            let q = deposit_over_r(a, deg);
            check_prediction_against(&q, a, deg, "over r");
        }
    }
}

#[test]
fn the_two_quadratures_agree() {
    // Guards the test model itself: two different integration variables and rules.
    for deg in ANGLES {
        for a in ASPECTS {
            let (z, r) = (deposit_over_z(a, deg), deposit_over_r(a, deg));
            assert!(
                rel(z.r_f, r.r_f) < 1e-11 && rel(z.e_pf, r.e_pf) < 1e-10,
                "a={a} {deg}°"
            );
        }
    }
}

#[test]
fn volume_and_energy_closed_forms_match_quadrature() {
    // Eqs. 20a–c, E_Pi, 25a and the corrected 26a, evaluated at the quadrature's r_f and h_f
    // (r_i = 1, ρ g = 1).
    for deg in ANGLES {
        let t = deg.to_radians().tan();
        for a in ASPECTS {
            let q = deposit_over_z(a, deg);
            assert!(rel(volume::initial_volume(1.0, a), q.v_i) < TOL);
            assert!(rel(energy::initial_potential_energy(1.0, 1.0, 1.0, a), q.e_pi) < TOL);
            let (v_f, e_pf) = if q.flat_top {
                (
                    volume::truncated_cone_volume(a, q.r_f, t),
                    energy::truncated_cone_potential_energy(1.0, 1.0, a, q.r_f, t),
                )
            } else {
                (
                    volume::cone_volume(q.r_f, q.h_f),
                    energy::cone_potential_energy(1.0, 1.0, 1.0, a, t),
                )
            };
            assert!(
                rel(v_f, q.v_f) < TOL,
                "V_f at a={a}, {deg}°: {v_f} vs {}",
                q.v_f
            );
            assert!(
                rel(e_pf, q.e_pf) < TOL,
                "E_Pf at a={a}, {deg}°: {e_pf} vs {}",
                q.e_pf
            );
        }
    }
}

#[test]
fn independent_table_is_reproduced_by_quadrature() {
    // A table from an independent (Python, adaptive Simpson) quadrature at 25°, 4 decimals.
    let rows = [
        (0.3, 0.3000, 0.3043, 0.4358, 0.2107),
        (0.55, 0.5500, 0.5300, 0.6365, 0.3697),
        (0.81, 0.8084, 0.7337, 0.8005, 0.5010),
        (1.0, 0.8673, 0.8599, 0.9005, 0.5664),
        (2.0, 1.0927, 1.3433, 1.3056, 0.7268),
        (5.5, 1.5309, 2.2830, 2.3034, 0.8608),
    ];
    for (a, h_f, runout, d, de) in rows {
        let q = deposit_over_z(a, 25.0);
        assert!((q.h_f - h_f).abs() < 5e-5, "a={a}");
        assert!((q.runout() - runout).abs() < 5e-5, "a={a}");
        assert!((q.d_over_cbrt_v(a) - d).abs() < 5e-5, "a={a}");
        assert!((q.dissipated_fraction() - de).abs() < 5e-5, "a={a}");
    }
}

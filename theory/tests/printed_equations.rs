//! Each equation exactly as printed in the paper, against the independent quadrature.
//! These tests are the evidence for the discrepancy table in `theory/README.md`: a printed form
//! that is right agrees with the quadrature to 1e-9; one with a slip misses it by more than 1 %.

use crate::common;

use common::{deposit_over_z, rel};
use talus_theory::predict;

fn tan(deg: f64) -> f64 {
    deg.to_radians().tan()
}

/// Literal transcriptions (r_i = 1, ρ g = 1, t = tan α_r), named by equation.
mod printed {
    use std::f64::consts::PI;
    pub fn eq20b(h_i: f64, r_f: f64, t: f64) -> f64 {
        PI * h_i.powi(3) * ((r_f / h_i).powi(2) - r_f / (t * h_i) + 1.0 / (3.0 * t * t))
    }
    pub fn eq20c(r_f: f64, h_f: f64) -> f64 {
        PI * r_f * r_f * h_f / 3.0
    }
    pub fn eq21b(a: f64, t: f64) -> f64 {
        (a + (4.0 * t * t - a * a / 3.0).sqrt()) / (2.0 * t)
    }
    /// Left-hand side of 22a: h_f = r_i (3 a tan² α_r)^(1/3).
    pub fn eq22a_left(a: f64, t: f64) -> f64 {
        (3.0 * a * t * t).cbrt()
    }
    /// Right-hand side of 22a: h_f/r_i = (3 tan² α_r a^(1/3))^(1/3).
    pub fn eq22a_right(a: f64, t: f64) -> f64 {
        (3.0 * t * t * a.cbrt()).cbrt()
    }
    /// Left-hand side of 22b: r_f = r_i (3a / tan α_r)^(1/3).
    pub fn eq22b_left(a: f64, t: f64) -> f64 {
        (3.0 * a / t).cbrt()
    }
    /// Right-hand side of 22b: (r_f − r_i)/r_i = (3 a^(1/3) / tan α_r)^(1/3) − 1, returned as r_f/r_i.
    pub fn eq22b_right(a: f64, t: f64) -> f64 {
        (3.0 / t * a.cbrt()).cbrt()
    }
    pub fn eq23(t: f64) -> f64 {
        3f64.sqrt() * t
    }
    pub fn eq24a(a: f64) -> f64 {
        ((1.07 * (a + (0.87 - a * a / 3.0).sqrt()) - 1.0).powi(2) + a * a).sqrt()
            / (1.46 * a.cbrt())
    }
    pub fn eq24b(a: f64) -> f64 {
        ((1.86 * a.cbrt() - 1.0).powi(2) + a * a).sqrt() / (1.46 * a.cbrt())
    }
    pub fn e_pi(a: f64) -> f64 {
        PI * a * a / 2.0
    }
    pub fn eq25a(h_i: f64, r_f: f64, t: f64) -> f64 {
        PI * h_i.powi(4) / 4.0
            * (2.0 * (r_f / h_i).powi(2) - 8.0 / (3.0 * t) * (r_f / h_i) + 1.0 / (t * t))
    }
    pub fn eq25b(a: f64, t: f64) -> f64 {
        a / (6.0 * t * t) * (4.0 * t * t - a * a).sqrt()
    }
    pub fn eq26a(a: f64, t: f64) -> f64 {
        PI / 4.0 * (3.0 * t * t * a.powf(4.0 / 3.0)).cbrt()
    }
    pub fn eq26b(a: f64, t: f64) -> f64 {
        1.0 - (3.0 * t * t).cbrt() / 2.0 * a.powf(-2.0 / 3.0)
    }
}

const SMALL: [f64; 2] = [0.3, 0.55]; // truncated cone at 20°, 25°, 30°
const LARGE: [f64; 3] = [2.0, 3.5, 5.5]; // cone at 20°, 25°, 30°
const ANGLES: [f64; 3] = [20.0, 25.0, 30.0];

#[test]
fn correct_as_printed_truncated_cone_eqs_20b_21a_21b_25a() {
    for deg in ANGLES {
        let t = tan(deg);
        for a in SMALL {
            let q = deposit_over_z(a, deg);
            assert!(q.flat_top);
            assert!(
                rel(printed::eq20b(a, q.r_f, t), q.v_f) < 1e-9,
                "20b a={a} {deg}°"
            );
            assert!(rel(a, q.h_f) < 1e-12, "21a a={a} {deg}°");
            assert!(rel(printed::eq21b(a, t), q.r_f) < 1e-9, "21b a={a} {deg}°");
            assert!(rel(printed::e_pi(a), q.e_pi) < 1e-9, "E_Pi a={a} {deg}°");
            assert!(
                rel(printed::eq25a(a, q.r_f, t), q.e_pf) < 1e-9,
                "25a a={a} {deg}°"
            );
        }
    }
}

#[test]
fn correct_as_printed_cone_eqs_20c_26b_and_left_sides_of_22a_22b() {
    for deg in ANGLES {
        let t = tan(deg);
        for a in LARGE {
            let q = deposit_over_z(a, deg);
            assert!(!q.flat_top);
            assert!(
                rel(printed::eq20c(q.r_f, q.h_f), q.v_f) < 1e-9,
                "20c a={a} {deg}°"
            );
            assert!(
                rel(printed::eq22a_left(a, t), q.h_f) < 1e-9,
                "22a lhs a={a} {deg}°"
            );
            assert!(
                rel(printed::eq22b_left(a, t), q.r_f) < 1e-9,
                "22b lhs a={a} {deg}°"
            );
            assert!(
                rel(printed::eq26b(a, t), q.dissipated_fraction()) < 1e-9,
                "26b a={a} {deg}°"
            );
        }
    }
}

#[test]
fn eq_23_is_where_the_flat_top_vanishes() {
    for deg in ANGLES {
        let a_t = printed::eq23(tan(deg));
        let q = deposit_over_z(a_t, deg);
        // At a_t the quadrature's top radius R − a/tan α_r is zero.
        assert!((q.r_f - a_t / tan(deg)).abs() < 1e-9, "{deg}°");
        assert!(deposit_over_z(a_t * (1.0 - 1e-6), deg).flat_top);
        assert!(!deposit_over_z(a_t * (1.0 + 1e-6), deg).flat_top);
    }
}

#[test]
fn slip_eq_22a_right_side_misplaces_the_cube_root() {
    for deg in ANGLES {
        for a in LARGE {
            let q = deposit_over_z(a, deg);
            let err = rel(printed::eq22a_right(a, tan(deg)), q.h_f);
            assert!(err > 0.05, "22a rhs a={a} {deg}°: rel {err}");
            assert!(rel(predict(a, deg).unwrap().h_f_over_r_i, q.h_f) < 1e-9);
        }
    }
    // The printed and derived forms coincide only at a = 1 (a^(1/3) = a there).
    let t = tan(25.0);
    assert!(rel(printed::eq22a_right(1.0, t), printed::eq22a_left(1.0, t)) < 1e-15);
    // Eq. 22a: 0.9367 printed vs 1.0927 derived at a = 2, 25°.
    assert!((printed::eq22a_right(2.0, t) - 0.9367).abs() < 5e-5);
}

#[test]
fn slip_eq_22b_right_side_misplaces_the_cube_root() {
    for deg in ANGLES {
        for a in LARGE {
            let q = deposit_over_z(a, deg);
            let err = rel(printed::eq22b_right(a, tan(deg)) - 1.0, q.runout());
            assert!(err > 0.05, "22b rhs a={a} {deg}°: rel {err}");
            assert!(rel(predict(a, deg).unwrap().runout_over_r_i, q.runout()) < 1e-9);
        }
    }
    assert!((printed::eq22b_right(2.0, tan(25.0)) - 1.0 - 1.0088).abs() < 5e-5);
}

#[test]
fn slip_eq_25b_drops_the_third_under_the_root() {
    for deg in ANGLES {
        for a in SMALL {
            let q = deposit_over_z(a, deg);
            let err = rel(printed::eq25b(a, tan(deg)), q.dissipated_fraction());
            assert!(err > 0.01, "25b a={a} {deg}°: rel {err}");
            assert!(
                rel(
                    predict(a, deg).unwrap().dissipated_fraction,
                    q.dissipated_fraction()
                ) < 1e-9
            );
        }
    }
    // Eq. 25b: 0.3175 printed vs 0.3697 derived at a = 0.55, 25°.
    assert!((printed::eq25b(0.55, tan(25.0)) - 0.3175).abs() < 5e-5);
}

#[test]
fn slip_eq_26a_puts_a_to_the_4_3_inside_the_cube_root() {
    for deg in ANGLES {
        for a in LARGE {
            let q = deposit_over_z(a, deg);
            let err = rel(printed::eq26a(a, tan(deg)), q.e_pf);
            assert!(err > 0.05, "26a a={a} {deg}°: rel {err}");
            let closed = talus_theory::energy::cone_potential_energy(1.0, 1.0, 1.0, a, tan(deg));
            assert!(rel(closed, q.e_pf) < 1e-9);
        }
    }
}

#[test]
fn eq_24_rounded_constants_hold_only_near_25_degrees() {
    // At 25° the rounded 1.07, 0.87, 1.46, 1.86 are within 0.5 % of the quadrature but not
    // within 1e-9; at 30° they are off by several per cent, so talus uses the exact form.
    for a in SMALL {
        let q25 = deposit_over_z(a, 25.0).d_over_cbrt_v(a);
        let q30 = deposit_over_z(a, 30.0).d_over_cbrt_v(a);
        let e25 = rel(printed::eq24a(a), q25);
        assert!(e25 < 5e-3 && e25 > 1e-6, "24a a={a}: {e25}");
        assert!(rel(printed::eq24a(a), q30) > 0.02, "24a at 30° a={a}");
        assert!(rel(predict(a, 30.0).unwrap().d_over_cbrt_v, q30) < 1e-9);
    }
    for a in LARGE {
        let q25 = deposit_over_z(a, 25.0).d_over_cbrt_v(a);
        let q20 = deposit_over_z(a, 20.0).d_over_cbrt_v(a);
        let e25 = rel(printed::eq24b(a), q25);
        assert!(e25 < 5e-3 && e25 > 1e-7, "24b a={a}: {e25}");
        assert!(rel(printed::eq24b(a), q20) > 0.01, "24b at 20° a={a}");
        assert!(rel(predict(a, 20.0).unwrap().d_over_cbrt_v, q20) < 1e-9);
    }
}

#[test]
fn printed_set_jumps_at_a_t_while_the_derived_set_is_continuous() {
    // Printed Eqs. 21–26: h_f 0.8077 → 0.8469, runout 0.7321 → 0.8162, ΔE 0.2887 → 0.5 at a_t.
    let t = tan(25.0);
    let a_t = printed::eq23(t);
    assert!((printed::eq22a_right(a_t, t) - a_t).abs() > 0.03);
    assert!((printed::eq22b_right(a_t, t) - printed::eq21b(a_t, t)).abs() > 0.05);
    assert!((printed::eq25b(a_t, t) - printed::eq26b(a_t, t)).abs() > 0.2);
    assert!((printed::eq26a(a_t, t) - printed::eq25a(a_t, printed::eq21b(a_t, t), t)).abs() > 0.1);
}

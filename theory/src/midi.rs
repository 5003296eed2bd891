//! The inertial (MiDi) number of the expanding-wall test and the wall speed it implies (Eq. 19).

/// Eq. (19): inertial number I = u_r d_p / (r_i √(g h_i)) \[-\] (GDR MiDi 2004 with shear rate
/// u_r/r_i and pressure ρ g h_i). The paper keeps I < 1e-3 for a quasi-static collapse.
/// `u_r` radial wall speed \[m/s\], `d_p` particle size \[m\], `r_i`, `h_i` initial radius and
/// height \[m\], `g` gravity \[m/s²\].
pub fn midi_number(u_r: f64, d_p: f64, r_i: f64, h_i: f64, g: f64) -> f64 {
    u_r * d_p / (r_i * (g * h_i).sqrt())
}

/// Eq. (19) solved for the wall speed: u_r = I r_i √(g h_i) / d_p \[m/s\].
/// `midi` inertial number I \[-\]; other arguments as in [`midi_number`].
pub fn wall_speed_from_midi(midi: f64, d_p: f64, r_i: f64, h_i: f64, g: f64) -> f64 {
    midi * r_i * (g * h_i).sqrt() / d_p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sph_wall_speed_at_a_055() {
        // Eq. 19 by hand: r_i = 4.98 cm, a = 0.55, d_p = 5 mm, I = 1e-3 → u_r = 5.16e-3 m/s.
        let (r_i, d_p) = (0.0498, 0.005);
        let u = wall_speed_from_midi(1e-3, d_p, r_i, 0.55 * r_i, 9.81);
        assert!((u - 5.16e-3).abs() < 0.01e-3, "{u}");
    }

    #[test]
    fn round_trip() {
        let (d_p, r_i, h_i, g) = (3.2e-4, 5.68e-3, 1.136e-2, 9.81);
        let u = wall_speed_from_midi(1e-4, d_p, r_i, h_i, g);
        assert!((midi_number(u, d_p, r_i, h_i, g) / 1e-4 - 1.0).abs() < 1e-14);
    }
}
